"""The perception as a condition reaches it (`p`): every reading a plain float, bool or an index-only pose."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # lemmo.skills imports these conditions: only the type, to keep the packages acyclic
    from lemmo.skills.controller import Perception


class SandboxPose:
    """The end-effector pose as a condition sees it: (x, y, z, qw, qx, qy, qz), metres, table frame.

    It supports indexing with a constant and unpacking, nothing else (no arithmetic that could grow it).
    """

    __slots__ = ("_values",)

    def __init__(self, values: tuple[float, ...]):
        self._values = values

    def __getitem__(self, index: int) -> float:
        return self._values[index]

    def __iter__(self) -> Iterator[float]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)


class SandboxPerception:
    """The perception interface as a condition sees it: every reading converted to a plain float, bool or pose."""

    __slots__ = ("_p",)

    def __init__(self, perception: Perception):
        self._p = perception

    def time_s(self) -> float:
        return float(self._p.time_s())

    def resistance_force_n(self, robot: str | None = None) -> float:
        return float(self._p.resistance_force_n(robot))

    def resistance_torque_nm(self, robot: str | None = None) -> float:
        return float(self._p.resistance_torque_nm(robot))

    def is_grasped(self, robot: str | None = None) -> bool:
        return bool(self._p.is_grasped(robot))

    def gripper_width_m(self, robot: str | None = None) -> float:
        return float(self._p.gripper_width_m(robot))

    def ee_pose(self, robot: str | None = None) -> SandboxPose:
        pose = self._p.ee_pose(robot)
        return SandboxPose((*pose.position_m.tolist(), *pose.quat_wxyz.tolist()))
