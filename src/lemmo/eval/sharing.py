"""When a group's execution is an earlier group's: the same plan, and a planner that would decide every step alike;
and, where it is not, the skills it runs from a state an earlier execution of the trial already simulated.

The executor reads the plan (its steps, their conditions, the library and the domain), the planner's domain and
problem, and after every skill the planner's decision; the simulated world is deterministic for a scene and a seed.
A later group whose plan equals an earlier group's (provenance and demonstration task plan aside), whose planner
has the same domain and problem, and which, asked after each skill what the earlier planner was asked, answers each
time the same, would run exactly the earlier execution: it shares it instead of running it again. The question is
put to a copy of the later planner, so that a planner that answers differently executes from its own fresh state.

Executions that differ part of the way (ours and C move and grasp alike, then insert under other conditions) share
the skills up to where they part: `TrialSkills` keeps every skill a trial's executions ran, with the robot's world
and the library's memory after it, and a later execution recalls a skill it would run after the same skills
(`lemmo.planning.executor.SkillMemory`) instead of simulating it again.
"""

from __future__ import annotations

import copy
import json
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from lemmo.planning import Plan, Planner, PlanStep, SkillRecord, StepDecision
from lemmo.planning.state import AbstractState
from lemmo.scene import Scene
from lemmo.skills.library import SkillLibrary, SkillReturn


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


@runtime_checkable
class Restorable(Protocol):
    """A robot whose whole state can be copied and put back (the simulator's `SimRobot`; no real robot)."""

    def snapshot(self) -> dict[str, Any]: ...

    def restore(self, snapshot: dict[str, Any]) -> None: ...


@dataclass(frozen=True)
class _Ran:
    """One skill as an execution ran it, and where it left the robot and the library."""

    record: SkillRecord
    ret: SkillReturn
    robot: dict[str, Any]  # `SimRobot.snapshot()`
    library: dict[str, Any]  # `SkillLibrary.memory()`


class TrialSkills:
    """The skills one trial's executions ran (one scene, one execution seed, each from a fresh world), by what they
    ran after: `for_robot` gives an execution's `SkillMemory`. `recalled` and `recalled_s` count the skills recalled
    and the simulated seconds they stand for, over the trial."""

    def __init__(self) -> None:
        self._ran: dict[tuple[str, ...], _Ran] = {}
        self.recalled = 0
        self.recalled_s = 0.0

    def for_robot(self, robot) -> _RobotMemory | None:
        """The memory of an execution on `robot` (a fresh `SimRobot` of the trial's scene and seed); None for a
        robot that cannot be put back where a skill left it."""
        return _RobotMemory(self, robot) if isinstance(robot, Restorable) else None


class _RobotMemory:
    def __init__(self, skills: TrialSkills, robot: Restorable):
        self.skills = skills
        self.robot = robot

    def recall(self, key: tuple[str, ...], library: SkillLibrary) -> tuple[SkillRecord, SkillReturn] | None:
        ran = self.skills._ran.get(key)
        if ran is None:
            return None
        self.robot.restore(ran.robot)
        library.recall(ran.library)
        self.skills.recalled += 1
        self.skills.recalled_s += ran.record.end_s - ran.record.start_s
        return ran.record, ran.ret  # the executor numbers and decides on a copy

    def keep(self, key: tuple[str, ...], library: SkillLibrary, record: SkillRecord, ret: SkillReturn) -> None:
        self.skills._ran[key] = _Ran(record, ret, self.robot.snapshot(), library.memory())
