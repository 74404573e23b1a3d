"""When a group's execution is an earlier group's: the same plan, and a planner that would decide every step alike.

The executor reads the plan (its steps, their conditions, the library and the domain), the planner's domain and
problem, and after every skill the planner's decision; the simulated world is deterministic for a scene and a seed.
A later group whose plan equals an earlier group's (provenance and demonstration task plan aside), whose planner
has the same domain and problem, and which, asked after each skill what the earlier planner was asked, answers each
time the same, would run exactly the earlier execution: it shares it instead of running it again. The question is
put to a copy of the later planner, so that a planner that answers differently executes from its own fresh state.

Executions that differ part of the way share the skills up to where they part (`lemmo.eval.recall`).
"""

from __future__ import annotations

import copy
import json
from collections.abc import Sequence
from dataclasses import dataclass

from lemmo.planning import Plan, Planner, PlanStep, SkillRecord, StepDecision
from lemmo.planning.state import AbstractState
from lemmo.scene import Scene


def plan_key(plan: Plan) -> str:
    """What the executor reads of a plan: everything but its provenance and its demonstration task plan."""
    return json.dumps(plan.model_dump(mode="json", exclude={"provenance", "demonstration"}), sort_keys=True)


@dataclass(frozen=True)
class Asked:
    """One decision the planner made after a skill: what it saw, and what it answered."""

    state: AbstractState
    history: tuple[SkillRecord, ...]  # as the planner saw them: the last one before its decision was written
    remaining: tuple[PlanStep, ...]
    decision: StepDecision


class RecordingPlanner:
    """A planner that keeps every decision it is asked for during an execution (`asked`)."""

    def __init__(self, planner: Planner):
        self.planner = planner
        self.name = planner.name
        self.domain = planner.domain
        self.asked: list[Asked] = []

    def problem(self, scene: Scene, state: AbstractState | None = None):
        return self.planner.problem(scene, state)

    def plan(self, scene: Scene, image=None) -> Plan:
        return self.planner.plan(scene, image)

    def next_step(
        self, scene: Scene, state: AbstractState, history: Sequence[SkillRecord], remaining: Sequence[PlanStep]
    ) -> StepDecision:
        decision = self.planner.next_step(scene, state, history, remaining)
        seen = (*history[:-1], history[-1].model_copy()) if history else ()
        self.asked.append(Asked(state, seen, tuple(remaining), decision))
        return decision


def decides_alike(recorded: RecordingPlanner, planner: Planner, scene: Scene) -> bool:
    """Whether `planner` would have made every decision `recorded` made, on the same domain and problem."""
    if planner.name != recorded.name or planner.domain != recorded.domain:
        return False
    if planner.problem(scene) != recorded.problem(scene):
        return False
    fresh = copy.deepcopy(planner)
    return all(
        fresh.next_step(scene, asked.state, list(asked.history), list(asked.remaining)) == asked.decision
        for asked in recorded.asked
    )
