"""µs per evaluation of sandboxed success conditions on a 1 kHz F/T stream (target: at most 20 µs per sample).

Compares a threshold and a stateful condition (peak-then-drop, rate, held) compiled by the sandbox with the same
threshold as a plain Python callable, and times the costliest condition the sandbox's size limits let through
(as many end-effector pose readings, the costliest call, as MAX_CALLS and MAX_SYNTAX_NODES allow), and the
costliest composite the composite bounds let through (an all_of of one of those and as many force thresholds as
MAX_COMPOSITE_CALLS allows). Prints a table and writes bench/results/sandbox.json.
"""

from __future__ import annotations

import json
import platform
import time
from pathlib import Path

import numpy as np

from lemmo.conditions.builtin import AllOf, ForceAbove
from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.conditions.sandbox.errors import ConditionRejected, ConditionTooLarge
from lemmo.geometry import Pose

SAMPLES = 20_000
REPEATS = 5
TARGET_US = 20.0
RESULTS = Path(__file__).parent / "results" / "sandbox.json"

THRESHOLD = "p.resistance_force_n() > 30.0"
STATEFUL = """
def is_inserted(p, s):
    t = p.time_s()
    f = p.resistance_force_n()
    pressed = s.peak("f", f) > 8.0
    falling = s.rate("f", f, t, 0.02) < -50.0
    dropped = s.dropped_from_peak("f", f, 0.5)
    return p.is_grasped() and s.held("drop", pressed and (dropped or falling), 0.005, t)
"""


def largest_allowed() -> str:
    """A sum of pose readings, grown term by term until the sandbox rejects it."""
    terms: list[str] = []
    while True:
        term = f"p.ee_pose()[{len(terms) % 7}] ** 2.0 / 3.0"
        source = "def largest(p, s):\n    return " + " + ".join([*terms, term]) + " > 1e300\n"
        try:
            compile_condition(source)
        except ConditionRejected:
            return "def largest(p, s):\n    return " + " + ".join(terms) + " > 1e300\n"
        terms.append(term)


def largest_composite() -> AllOf:
    """The largest sandboxed condition and force thresholds, grown one by one until the composite bounds refuse it."""
    parts = [compile_condition(largest_allowed())]
    while True:
        try:
            AllOf((*parts, ForceAbove(30.0)))
        except ConditionTooLarge:
            return AllOf(tuple(parts))
        parts.append(ForceAbove(30.0))


class StreamPerception:
    """A recorded F/T stream replayed one sample at a time."""

    def __init__(self, force_n: np.ndarray, rate_hz: float):
        self.force_n = force_n.tolist()
        self.t = (np.arange(force_n.size) / rate_hz).tolist()
        self.i = 0
        self.pose = Pose(np.array([0.5, 0.0, 0.2]))

    def time_s(self) -> float:
        return self.t[self.i]

    def resistance_force_n(self, robot=None) -> float:
        return self.force_n[self.i]

    def resistance_torque_nm(self, robot=None) -> float:
        return 0.0

    def is_grasped(self, robot=None) -> bool:
        return True

    def gripper_width_m(self, robot=None) -> float:
        return 0.01

    def ee_pose(self, robot=None) -> Pose:
        return self.pose


def us_per_eval(cond, perception: StreamPerception) -> float:
    """Best of REPEATS runs over the whole stream (the condition never stops it: SAMPLES evaluations each)."""
    best = float("inf")
    for _ in range(REPEATS):
        if hasattr(cond, "reset"):
            cond.reset()
        start = time.perf_counter()
        for i in range(SAMPLES):
            perception.i = i
            cond(perception)
        best = min(best, time.perf_counter() - start)
    return best / SAMPLES * 1e6


def main() -> None:
    rng = np.random.default_rng(0)
    t = np.arange(SAMPLES) / 1000.0
    force = 6.0 * np.sin(2 * np.pi * 0.5 * t) ** 2 + rng.normal(0, 0.2, SAMPLES)  # never triggers either one
    perception = StreamPerception(force, 1000.0)
    rows = [
        ("threshold, plain Python callable", ForceAbove(30.0)),
        ("threshold, sandboxed", compile_condition(THRESHOLD, name="threshold")),
        ("peak/rate/held, sandboxed", compile_condition(STATEFUL)),
        ("largest allowed (pose readings), sandboxed", compile_condition(largest_allowed())),
        ("largest composite allowed (all_of)", largest_composite()),
    ]
    results = []
    print(f"{'condition':42s} {'µs/eval':>9s}  target ≤ {TARGET_US:g} µs")
    for label, cond in rows:
        us = us_per_eval(cond, perception)
        results.append({"condition": label, "us_per_eval": round(us, 3), "within_target": us <= TARGET_US})
        print(f"{label:42s} {us:9.2f}  {'ok' if us <= TARGET_US else 'OVER'}")
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(
        json.dumps(
            {
                "benchmark": "sandbox",
                "samples": SAMPLES,
                "repeats": REPEATS,
                "target_us": TARGET_US,
                "python": platform.python_version(),
                "machine": platform.machine(),
                "results": results,
            },
            indent=2,
        )
        + "\n"
    )
    print(f"wrote {RESULTS}")


if __name__ == "__main__":
    main()
