"""When a guarded action has acted: its hand's travel from its pose at the action's start, or the resistance it met.

A success condition is judged on what the action did, not on its start-up: a hand that starts a push accelerates
its own mass while its controller lags, so the wrist reads a force before anything was pushed (the cable leader's
draw at 30 mm/s reads 1.5 N within 20 ms), and a twist meets the thread's breakaway torque in its first
milliseconds (0.03 N*m 9 ms into a stroke in the simulated cap world). A push (or push together) has acted once one
of its hands is ACTED_M from where it started or its resistance force has peaked at ACTED_N; a twist once its hand
has turned ACTED_RAD or its resistance torque has peaked at ACTED_NM (a cap that seats a few degrees into its last
stroke acts by torque, not by turning). The levels lie above the start-ups' readings and below the conditions
learned on the shipped demonstrations (stretch 9.9 N, tighten 0.16-0.27 N*m); docs/planning.md says where each was
measured. A learned condition may carry its own arming (`Arming`, learned from the demonstration where its action
acts with less). The executor's monitor applies it to learned conditions (`lemmo.planning.monitor`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lemmo.geometry import Pose

ACTED_M = 0.001  # a push has acted once a hand is this far from where it started ...
ACTED_N = 2.0  # ... or its resistance force has reached this
ACTED_RAD = 0.05  # a twist has acted once the hand has turned this far (about 3 degrees) ...
ACTED_NM = 0.05  # ... or its resistance torque has reached this


@dataclass(frozen=True)
class Arming:
    """How far the action must have moved its hand, or how hard it must have pushed (turned), before its success
    condition's holding counts: either arms it.

    Attributes:
        distance_m: a push's travel (any of its hands, from where it started).
        force_n: a push's peak resistance force so far.
        angle_rad: a twist's turn.
        torque_nm: a twist's peak resistance torque so far.
    """

    distance_m: float = ACTED_M
    force_n: float = ACTED_N
    angle_rad: float = ACTED_RAD
    torque_nm: float = ACTED_NM

    def acted(self, twist: bool, travel: float, peak: float) -> bool:
        """Whether an action that went `travel` (m, or rad for a twist) and met a peak resistance `peak` (N, or N*m)
        has acted.

        Args:
            twist: whether the action turns the hand.
            travel: the hand's travel from where the action started.
            peak: the peak resistance so far.

        Returns:
            True once either reached its arming.
        """
        if twist:
            return travel >= self.angle_rad or peak >= self.torque_nm
        return travel >= self.distance_m or peak >= self.force_n

    def said(self, twist: bool, travel: float, peak: float) -> str:
        """The travel and peak against what arms them, in words (for a condition that held before acting)."""
        if twist:
            return (
                f"the hand had turned {travel:.3f} rad of the {self.angle_rad:.3f} rad and the resistance torque "
                f"peaked at {peak:.3f} of the {self.torque_nm:.3f} N*m, either of which arms it"
            )
        return (
            f"the hand had moved {travel * 1000:.2f} mm of the {self.distance_m * 1000:.2f} mm and the resistance "
            f"force peaked at {peak:.2f} of the {self.force_n:.2f} N, either of which arms it"
        )


def travel(start: Pose, now: Pose, twist: bool) -> float:
    """How far the hand went from `start` to `now`: the angle turned (rad) for a twist, else the distance (m).

    Args:
        start: the hand's pose at the action's start.
        now: its pose now.
        twist: whether the action turns the hand.

    Returns:
        The angle (rad) or the distance (m).
    """
    if not twist:
        return float(np.linalg.norm(now.position_m - start.position_m))
    dot = abs(float(np.dot(start.quat_wxyz, now.quat_wxyz)))
    return float(2.0 * np.arccos(min(dot, 1.0)))
