"""A learned condition's arming, from the demonstration: how far the demonstrated action had moved its hand when its
condition first held on the demonstrated signal.

At execution a learned condition counts only once its action has acted (`lemmo.skills.acting`: a hand ACTED_M from
where it started or a resistance of ACTED_N; ACTED_RAD turned or ACTED_NM for a twist). Where the demonstration
shows its action's condition holding before either (a light press on something stiff that hardly moves the hand),
the default would make the demonstrated action itself a condition error: the condition is then armed at
ARMING_FRACTION of the demonstrated travel and peak resistance. Where the demonstrated action had acted by the
default when its condition held, or the condition never held on the demonstration, the default stays (`None`).

Only a rising condition ("signal > t") is armed so: a falling one ("signal < t", the peak-then-drop indicator) holds
before any load, on the demonstration as anywhere, and is consulted only once its skill's own gate has opened
(`lemmo.conditions.builtin.Engaged`: the resistance passed the engage force), which is that skill's arming.
"""

from __future__ import annotations

import numpy as np

from lemmo.geometry import Pose
from lemmo.reasoning.condition_source import checked
from lemmo.reasoning.demo_plan import ConditionArming, ConditionVersion
from lemmo.reasoning.signals import ResistanceSignal
from lemmo.skills.acting import ACTED_M, ACTED_N, ACTED_NM, ACTED_RAD, Arming, travel

ARMING_FRACTION = 0.5  # an execution whose condition holds at half the demonstrated travel is still the action


class _Replay:
    """The perception interface over one demonstrated segment, sample by sample of its resistance signal."""

    def __init__(self, demo, signal: ResistanceSignal):
        self.signal = signal
        poses = demo.ee_pose[signal.robot]
        nearest = np.clip(np.searchsorted(np.asarray(poses.t_s), signal.t_s), 0, len(poses.t_s) - 1)
        self.poses = np.asarray(poses.pose)[nearest]
        gripper = demo.gripper.get(signal.robot)
        self.width_m = (
            np.full(len(signal.t_s), np.nan)
            if gripper is None
            else np.asarray(gripper.width_m)[
                np.clip(np.searchsorted(np.asarray(gripper.t_s), signal.t_s), 0, len(gripper.t_s) - 1)
            ]
        )
        self.i = 0

    def time_s(self) -> float:
        return float(self.signal.t_s[self.i])

    def resistance_force_n(self, robot: str | None = None) -> float:
        return float(self.signal.values[self.i]) if self.signal.kind == "force" else 0.0

    def resistance_torque_nm(self, robot: str | None = None) -> float:
        return float(self.signal.values[self.i]) if self.signal.kind == "torque" else 0.0

    def is_grasped(self, robot: str | None = None) -> bool:
        return True

    def gripper_width_m(self, robot: str | None = None) -> float:
        return float(self.width_m[self.i])

    def ee_pose(self, robot: str | None = None) -> Pose:
        return Pose(self.poses[self.i, :3], self.poses[self.i, 3:])


def learned_arming(demo, signal: ResistanceSignal, condition: ConditionVersion, name: str) -> ConditionArming | None:
    """The arming the demonstration teaches the condition, or None where the default fits.

    Args:
        demo: the demonstration.
        signal: the resistance signal of the condition's demonstrated segment (its robot, times and values).
        condition: the learned condition version.
        name: the condition's name (for a compile error's message).

    Returns:
        The arming, where the condition first held on the demonstration before the hand had acted by the default:
        ARMING_FRACTION of the travel and of the peak resistance the demonstrated action had reached then.
    """
    compiled = checked(condition.source, name)
    compiled.reset()
    replay = _Replay(demo, signal)
    start = replay.ee_pose()
    twist = signal.kind == "torque"
    default = Arming()
    for i in range(len(signal.t_s)):
        replay.i = i
        if not compiled(replay):
            continue
        went, peak = travel(start, replay.ee_pose(), twist), float(np.max(signal.values[: i + 1]))
        if default.acted(twist, went, peak):
            return None
        armed = (round(ARMING_FRACTION * went, 6), round(ARMING_FRACTION * max(peak, 0.0), 6))
        evidence = (
            f"in the demonstration the condition first held {signal.t_s[i] - signal.t_s[0]:.3f} s into its segment, "
            f"when {default.said(twist, went, peak)}: armed at {ARMING_FRACTION:g} of that travel and peak"
        )
        if twist:
            return ConditionArming(
                distance_m=ACTED_M, force_n=ACTED_N, angle_rad=armed[0], torque_nm=armed[1], evidence=evidence
            )
        return ConditionArming(
            distance_m=armed[0], force_n=armed[1], angle_rad=ACTED_RAD, torque_nm=ACTED_NM, evidence=evidence
        )
    return None
