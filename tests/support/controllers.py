"""Stand-ins for a robot: a recording controller that logs every action and scripts what the sensors report."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lemmo.geometry import Pose
from lemmo.skills.controller import ActionResult, Outcome


@dataclass
class Call:
    action: str
    robot: str
    args: dict


@dataclass
class ScriptedPerception:
    """Sensor readings a test sets; resistance readings of a push/twist come from `profile` one sample at a time."""

    robots: tuple[str, ...]
    grasped: dict = field(default_factory=dict)
    poses: dict = field(default_factory=dict)
    force_n: float = 0.0
    torque_nm: float = 0.0
    active: str | None = None

    def time_s(self) -> float:
        return 0.0

    def resistance_force_n(self, robot=None) -> float:
        return self.force_n

    def resistance_torque_nm(self, robot=None) -> float:
        return self.torque_nm

    def is_grasped(self, robot=None) -> bool:
        return self.grasped.get(robot or self.active, False)

    def gripper_width_m(self, robot=None) -> float:
        return 0.0 if self.is_grasped(robot) else 0.04

    def ee_pose(self, robot=None) -> Pose:
        return self.poses[robot or self.active]


STEP_M = 0.001  # a push moves the pushing hands this far along its direction per sample


class RecordingController:
    """Implements RobotController: move_to/grasp/release succeed (grasp holds when `grasp_holds`), and push/twist
    consume `profiles[robot]` (force or torque samples) until the condition holds or the samples run out; each push
    sample moves the pushing hands `STEP_M` along the push."""

    def __init__(self, robots=("leader", "follower")):
        self._robots = tuple(robots)
        self.perception_ = ScriptedPerception(self._robots)
        for i, r in enumerate(self._robots):
            self.perception_.poses[r] = Pose(np.array([0.5, -0.3 + 0.2 * i, 0.2]))
        self.calls: list[Call] = []
        self.grasp_holds = True
        self.profiles: dict[str, list[float]] = {}
        self.fail_next: dict[str, Outcome] = {}

    @property
    def robots(self):
        return self._robots

    @property
    def perception(self):
        return self.perception_

    def _scripted_failure(self, action: str) -> ActionResult | None:
        outcome = self.fail_next.pop(action, None)
        return None if outcome is None else ActionResult(outcome, f"scripted {outcome.value}")

    def move_to(self, robot, pose, speed_m_s=0.1, timeout_s=10.0):
        self.calls.append(Call("move_to", robot, {"pose": pose, "speed_m_s": speed_m_s, "timeout_s": timeout_s}))
        if (failed := self._scripted_failure("move_to")) is not None:
            return failed
        self.perception_.poses[robot] = pose
        return ActionResult(Outcome.SUCCESS, duration_s=1.0)

    def grasp(self, robot, force_n=20.0, timeout_s=3.0):
        self.calls.append(Call("grasp", robot, {"force_n": force_n}))
        self.perception_.grasped[robot] = self.grasp_holds
        return ActionResult(Outcome.SUCCESS, duration_s=0.5)

    def release(self, robot, width_m=0.04, timeout_s=3.0):
        self.calls.append(Call("release", robot, {"width_m": width_m}))
        self.perception_.grasped[robot] = False
        return ActionResult(Outcome.SUCCESS, duration_s=0.5)

    def _run_profile(self, kind, robot, until, limit, attr, moving=(), direction=None):
        self.perception_.active = robot
        samples = self.profiles.setdefault(robot, [])
        while samples:
            value = samples.pop(0)
            setattr(self.perception_, attr, value)
            for r in moving:
                pose = self.perception_.poses[r]
                self.perception_.poses[r] = Pose(
                    pose.position_m + STEP_M * np.asarray(direction, dtype=float), pose.quat_wxyz
                )
            if value >= limit:
                return ActionResult(kind, "limit reached")
            if until(self.perception_):
                return ActionResult(Outcome.SUCCESS, duration_s=1.0)
        return ActionResult(Outcome.CONDITION_NEVER_MET, "motion budget spent")

    def push(self, robot, direction, until, force_limit_n, speed_m_s=0.01, max_distance_m=0.05, timeout_s=10.0):
        self.calls.append(
            Call(
                "push",
                robot,
                {
                    "direction": np.asarray(direction),
                    "until": until,
                    "force_limit_n": force_limit_n,
                    "max_distance_m": max_distance_m,
                },
            )
        )
        return self._run_profile(Outcome.FORCE_LIMIT, robot, until, force_limit_n, "force_n", (robot,), direction)

    def twist(self, robot, axis, until, torque_limit_nm, speed_rad_s=0.5, max_angle_rad=1.5, timeout_s=10.0):
        self.calls.append(
            Call(
                "twist",
                robot,
                {
                    "axis": np.asarray(axis),
                    "until": until,
                    "torque_limit_nm": torque_limit_nm,
                    "max_angle_rad": max_angle_rad,
                },
            )
        )
        return self._run_profile(Outcome.TORQUE_LIMIT, robot, until, torque_limit_nm, "torque_nm")


class TwoHandController(RecordingController):
    """The same, and it can push several robots at once (`PushesTogether`)."""

    def push_together(
        self, robots, direction, until, force_limit_n, speed_m_s=0.01, max_distance_m=0.05, timeout_s=10.0
    ):
        self.calls.append(
            Call(
                "push_together",
                robots[0],
                {
                    "robots": tuple(robots),
                    "direction": np.asarray(direction),
                    "until": until,
                    "max_distance_m": max_distance_m,
                },
            )
        )
        return self._run_profile(
            Outcome.FORCE_LIMIT, robots[0], until, force_limit_n, "force_n", tuple(robots), direction
        )
