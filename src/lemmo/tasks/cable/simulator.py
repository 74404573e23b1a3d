"""The cable task's simulator: its world, scripted demonstrator, judge and reference model, and its Table I trial."""

from __future__ import annotations

from lemmo.task import TaskSimulator
from lemmo.tasks.cable import judge
from lemmo.tasks.cable.demonstrator import record_cable
from lemmo.tasks.cable.table1 import cable_trial
from lemmo.tasks.cable.world import build_world


class CableSimulator(TaskSimulator):
    """The simulated cable rig (`lemmo.tasks.cable.world`) and its ground truth (`lemmo.tasks.cable.judge`)."""

    world = staticmethod(build_world)
    record = staticmethod(record_cable)
    outcome = staticmethod(judge.outcome)
    reference = staticmethod(judge.reference)
    condition_trial = staticmethod(cable_trial)
