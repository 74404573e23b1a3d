"""A scripted perception for condition tests: one sample per `step()`, every robot argument recorded."""

from __future__ import annotations

import numpy as np

from lemmo.conditions.sandbox.compiled import CompiledCondition
from lemmo.geometry import Pose


class ScriptedPerception:
    """A test double of the perception interface: one sample per `step()`, every robot argument recorded."""

    def __init__(
        self, force_n=(), torque_nm=(), rate_hz: float = 1000.0, grasped: bool = True, position_m=(0.5, 0.0, 0.2)
    ):
        n = max(len(force_n), len(torque_nm), 1)
        self.force_n = np.resize(np.asarray(force_n if len(force_n) else [0.0], float), n)
        self.torque_nm = np.resize(np.asarray(torque_nm if len(torque_nm) else [0.0], float), n)
        self.t = np.arange(n) / rate_hz
        self.i = 0
        self.grasped = grasped
        self.pose = Pose(np.asarray(position_m, float))
        self.robots_asked: list[str | None] = []

    def __len__(self) -> int:
        return len(self.t)

    def step(self, i: int) -> ScriptedPerception:
        self.i = i
        return self

    def time_s(self) -> float:
        return float(self.t[self.i])

    def resistance_force_n(self, robot=None) -> float:
        self.robots_asked.append(robot)
        return self.force_n[self.i]  # a numpy float, as a real sensor stack gives

    def resistance_torque_nm(self, robot=None) -> float:
        self.robots_asked.append(robot)
        return self.torque_nm[self.i]

    def is_grasped(self, robot=None) -> bool:
        self.robots_asked.append(robot)
        return np.bool_(self.grasped)

    def gripper_width_m(self, robot=None) -> float:
        return 0.012

    def ee_pose(self, robot=None) -> Pose:
        self.robots_asked.append(robot)
        return self.pose


def first_true(cond: CompiledCondition, perception: ScriptedPerception) -> int | None:
    """Index of the first sample at which the condition holds (the action would stop there), None if never."""
    cond.reset()
    for i in range(len(perception)):
        if cond(perception.step(i)):
            return i
    return None
