"""The observed state at a time, from what sensors give: per robot the tactile status, whether the hand holds
something (gripper), where the hand is, and the scene object it is at.

The symbolic reasoner recognises skills from changes between these states; nothing here reads the simulator.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lemmo.reasoning.errors import ReasoningError
from lemmo.reasoning.signals import position_at
from lemmo.scene.model import Scene
from lemmo.tactile.segment import Segmentation

MIN_HELD_WIDTH_M = 0.0015  # a hand closed below this width holds nothing
NEAR_RADIUS_M = 0.08  # a hand is at an object when within this distance of it in the table plane


@dataclass(frozen=True)
class HandState:
    """One robot at one time: tactile status (None when withheld), held or not, position, the object it is at."""

    robot: str
    status: str | None
    holding: bool
    position_m: tuple[float, float, float]
    near: str | None


@dataclass(frozen=True)
class ObservedState:
    t_s: float
    hands: dict[str, HandState]

    def statuses(self) -> dict[str, str] | None:
        """robot -> tactile status, or None when statuses are withheld."""
        if any(h.status is None for h in self.hands.values()):
            return None
        return {r: h.status for r, h in self.hands.items()}


def status_at(segmentation: Segmentation, robot: str, t_s: float) -> str:
    """The robot's tactile status at `t_s` ('no_contact' before its first interval and after its last)."""
    for interval in segmentation.timeline:
        if interval.robot == robot and interval.start_s <= t_s < interval.end_s:
            return interval.status.value
    return "no_contact"


def holding_at(demo, robot: str, t_s: float) -> bool:
    """Whether the gripper is commanded closed and stopped on something (wider than MIN_HELD_WIDTH_M)."""
    stream = demo.gripper.get(robot)
    if stream is None:
        raise ReasoningError(f"{demo.path or '(in memory)'}: gripper/{robot}: no such stream; the grasp state needs it")
    t = np.asarray(stream.t_s)
    i = int(np.clip(np.searchsorted(t, t_s), 0, len(t) - 1))
    width = float(stream.width_m[i])
    return width > MIN_HELD_WIDTH_M and float(stream.command_width_m[i]) < width


def nearest_object(scene: Scene | None, position_m: np.ndarray, radius_m: float = NEAR_RADIUS_M) -> str | None:
    """The placed scene object nearest `position_m` in the table plane, if within `radius_m`."""
    placed = [o for o in (scene.objects if scene else []) if hasattr(o, "position")]
    if not placed:
        return None
    distances = [float(np.linalg.norm(np.asarray(o.position[:2]) - position_m[:2])) for o in placed]
    best = int(np.argmin(distances))
    return placed[best].name if distances[best] <= radius_m else None


def observe(
    demo, times_s: list[float], segmentation: Segmentation | None, robots: list[str] | None = None
) -> list[ObservedState]:
    """The abstract state at each time; `segmentation=None` withholds the tactile statuses (ablations A, B)."""
    robots = robots or sorted(demo.ee_pose)
    scene = demo.meta.scene
    states = []
    for t in times_s:
        hands = {}
        for robot in robots:
            position = position_at(demo, robot, t)
            status = status_at(segmentation, robot, t) if segmentation is not None else None
            hands[robot] = HandState(
                robot,
                status,
                holding_at(demo, robot, t),
                tuple(float(v) for v in position),
                nearest_object(scene, position),
            )
        states.append(ObservedState(float(t), hands))
    return states
