"""The peg task's simulator: its world, scripted demonstrator, judge and reference model, and its Table I trial."""

from __future__ import annotations

from lemmo.task import TaskSimulator
from lemmo.tasks.peg import judge
from lemmo.tasks.peg.demonstrator import record_peg
from lemmo.tasks.peg.table1 import peg_trial
from lemmo.tasks.peg.world import build_world


class PegSimulator(TaskSimulator):
    """The simulated peg rig (`lemmo.tasks.peg.world`) and its ground truth (`lemmo.tasks.peg.judge`)."""

    world = staticmethod(build_world)
    record = staticmethod(record_peg)
    outcome = staticmethod(judge.outcome)
    reference = staticmethod(judge.reference)
    condition_trial = staticmethod(peg_trial)
