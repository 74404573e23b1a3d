"""The cap task's simulator: its world, scripted demonstrator, judge and reference model, and its Table I trial."""

from __future__ import annotations

from lemmo.task import TaskSimulator
from lemmo.tasks.cap import judge
from lemmo.tasks.cap.demonstrator import record_cap
from lemmo.tasks.cap.table1 import cap_trial
from lemmo.tasks.cap.world import build_world


class CapSimulator(TaskSimulator):
    """The simulated cap rig (`lemmo.tasks.cap.world`) and its ground truth (`lemmo.tasks.cap.judge`)."""

    expected_returns = frozenset({("tighten", "condition_never_met")})
    world = staticmethod(build_world)
    record = staticmethod(record_cap)
    outcome = staticmethod(judge.outcome)
    reference = staticmethod(judge.reference)
    condition_trial = staticmethod(cap_trial)
