"""Signals from a demonstration's streams for one robot over a time span: the hand's track and its resistance.

The resistance mirrors what `Perception.resistance_force_n` / `resistance_torque_nm` report during an action: the
wrist wrench rotated into the table frame (the sensor shares the hand's axes, whose pose `ee_pose` gives), the
value at the span's start removed (the tare an action takes), projected on the motion observed over the span and
signed positive when it opposes the motion.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy.spatial.transform import Rotation

from lemmo.reasoning.errors import ReasoningError

MIN_MOTION_M = 0.001  # a hand that moved less than this over a span gives no direction
MIN_ROTATION_RAD = 0.02
TARE_S = 0.01  # the tare is the mean over the span's first 10 ms


@dataclass(frozen=True)
class Track:
    """The hand's positions (N, 3) m and orientations (N, 4) wxyz over a span."""

    t_s: np.ndarray
    position_m: np.ndarray
    quat_wxyz: np.ndarray

    def displacement_m(self) -> np.ndarray:
        return self.position_m[-1] - self.position_m[0] if len(self.t_s) else np.zeros(3)


@dataclass(frozen=True)
class ResistanceSignal:
    """Resistance of `robot` over a span: force (N) along `direction`, or torque (N*m) about it."""

    robot: str
    kind: Literal["force", "torque"]
    t_s: np.ndarray
    values: np.ndarray
    direction: np.ndarray

    @property
    def unit(self) -> str:
        return "N" if self.kind == "force" else "N*m"

    @property
    def name(self) -> str:
        return "resistance_force_n" if self.kind == "force" else "resistance_torque_nm"


def _where(demo) -> str:
    return str(demo.path) if getattr(demo, "path", None) else "(in memory)"


def track(demo, robot: str, t0_s: float, t1_s: float) -> Track:
    """The hand's pose samples within [t0_s, t1_s] (at least the nearest one)."""
    stream = demo.ee_pose.get(robot)
    if stream is None:
        raise ReasoningError(f"{_where(demo)}: ee_pose/{robot}: no such stream; the hand's motion needs it")
    t = np.asarray(stream.t_s)
    pose = np.asarray(stream.pose)
    inside = (t >= t0_s) & (t <= t1_s)
    if not inside.any():
        inside[int(np.clip(np.searchsorted(t, t0_s), 0, len(t) - 1))] = True
    return Track(t[inside], pose[inside, :3], pose[inside, 3:])


def position_at(demo, robot: str, t_s: float) -> np.ndarray:
    """The hand's position at the pose sample nearest `t_s`."""
    stream = demo.ee_pose.get(robot)
    if stream is None:
        raise ReasoningError(f"{_where(demo)}: ee_pose/{robot}: no such stream; the hand's position needs it")
    t = np.asarray(stream.t_s)
    i = int(np.clip(np.searchsorted(t, t_s), 0, len(t) - 1))
    return np.asarray(stream.pose[i][:3], dtype=float)


def motion_direction(hand: Track) -> np.ndarray | None:
    """Unit direction of the hand's displacement over the track, None when it moved less than MIN_MOTION_M."""
    d = hand.displacement_m()
    n = float(np.linalg.norm(d))
    return d / n if n >= MIN_MOTION_M else None


def rotation_axis(hand: Track) -> np.ndarray | None:
    """Unit axis (table frame) of the hand's rotation over the track, None when it turned less than 0.02 rad."""
    if len(hand.t_s) < 2:
        return None
    first, last = (Rotation.from_quat(q, scalar_first=True) for q in (hand.quat_wxyz[0], hand.quat_wxyz[-1]))
    rotvec = (last * first.inv()).as_rotvec()
    n = float(np.linalg.norm(rotvec))
    return rotvec / n if n >= MIN_ROTATION_RAD else None


def resistance(
    demo,
    robot: str,
    t0_s: float,
    t1_s: float,
    kind: Literal["force", "torque"],
    along: Sequence[float] | None = None,
) -> ResistanceSignal | None:
    """The resistance signal over [t0_s, t1_s] (along `along`, else along the hand's motion over the span), or None
    when the hand did not move (or turn) enough to tell."""
    stream = demo.wrench.get(robot)
    if stream is None:
        raise ReasoningError(f"{_where(demo)}: wrench/{robot}: no such stream; the resistance signal needs it")
    hand = track(demo, robot, t0_s, t1_s)
    if along is not None:
        direction = np.asarray(along, dtype=float)
    else:
        direction = motion_direction(hand) if kind == "force" else rotation_axis(hand)
    if direction is None:
        return None
    t = np.asarray(stream.t_s)
    inside = (t >= t0_s) & (t <= t1_s)
    if inside.sum() < 2:
        return None
    t = t[inside]
    wrench = np.asarray(stream.wrench)[inside]
    pose_stream = demo.ee_pose[robot]
    pose_t = np.asarray(pose_stream.t_s)
    nearest = np.clip(np.searchsorted(pose_t, t), 0, len(pose_t) - 1)
    rotations = Rotation.from_quat(np.asarray(pose_stream.pose)[nearest, 3:], scalar_first=True)
    part = wrench[:, :3] if kind == "force" else wrench[:, 3:]
    in_table = rotations.apply(part)
    tare = in_table[t <= t[0] + TARE_S].mean(axis=0)
    values = -(in_table - tare) @ direction
    return ResistanceSignal(robot, kind, t, values, direction)
