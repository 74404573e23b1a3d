"""The evaluator's reference model: would a planned skill sequence accomplish the task if every skill succeeded?

Each task's simulator brings its own (`TaskSimulator.reference(scene, steps)`, raising `Unreasonable`): the
physical needs of the task that no reasoner sees (the reasoners only see the library's declared domain and the
demonstration). It judges the PLANNED sequence, not the reasoner's domain.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from lemmo.errors import LemmoError
from lemmo.registry import simulated_task
from lemmo.scene.model import Scene


@dataclass(frozen=True)
class Step:
    """One planned skill, as the reference model reads it."""

    skill: str
    target: str
    context: str | None = None

    def __str__(self) -> str:
        return f"({' '.join([self.skill, self.target] + ([self.context] if self.context else []))})"


@dataclass(frozen=True)
class Judgement:
    """Whether the plan is reasonable and, if not, the first step that breaks it (index and why)."""

    reasonable: bool
    reason: str = ""
    step: int | None = None


class Unreasonable(Exception):
    """Raised by a task's reference model: the plan would not accomplish the task, and why."""


def need(ok: bool, why: str) -> None:
    """Unreasonable(why) unless `ok`."""
    if not ok:
        raise Unreasonable(why)


def judge(scene: Scene, steps: Sequence[Step]) -> Judgement:
    """Judge a planned sequence against the task's physical needs, assuming every skill succeeds."""
    simulator = simulated_task(scene.task).simulator
    if not simulator.judges_plans:
        raise LemmoError(f"task: '{scene.task}' has no reference model (its TaskSimulator has no `reference`)")
    check = simulator.reference
    if not steps:
        return Judgement(False, "the plan is empty")
    counted = _Counted(steps)
    try:
        check(scene, counted)
    except Unreasonable as why:
        return Judgement(False, str(why), counted.at)
    return Judgement(True)


class _Counted(list):
    """The steps, remembering which one is being judged (for the Judgement's `step`)."""

    def __init__(self, steps: Sequence[Step]):
        super().__init__(steps)
        self.at: int | None = None

    def __iter__(self):
        for i, step in enumerate(super().__iter__()):
            self.at = i
            yield step
        self.at = None
