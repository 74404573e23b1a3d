"""Planners: a demonstration task plan and a new scene -> a validated Plan; during execution, each skill's return
-> continue, retry, re-plan or abort.

- `SymbolicPlanner` plans with the learned domain (a classical planner through `lemmo.pddl`) and re-plans from the
  abstract state after a failed skill; a skill whose motion ran out before its condition held, and which the
  demonstration repeated after a recovery (e.g. release, grasp), gets that recovery and the skill again, a bounded
  number of times per target (`RecoveryCycle`).
- `LLMPlanner` asks a chat model, with the demonstration task plan as its in-context example and the new scene's
  camera image and description. Its plan is validated against the domain; an invalid one goes back with the
  validator's reason, for at most `max_rounds` rounds, and is never returned. After a failed skill it gets the
  skill's return and the state and decides; its new steps are validated the same way.

`make_planner(spec, demo_plan, ...)` builds the registered planner `spec` names (`symbolic`, `llm:MODEL`,
`lemmo.planning.registry`); `planner_for(plan)` rebuilds the planner that made a plan from what the plan carries
(its demonstration task plan and settings).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, Protocol

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from lemmo.errors import LemmoError
from lemmo.llm import LLMClient, LLMConfig, LLMError, assistant, system, user
from lemmo.llm.prompts import PromptLibrary
from lemmo.pddl.domain import Domain
from lemmo.pddl.grounded import GroundedSkill
from lemmo.pddl.planner import PlanningError, solve
from lemmo.pddl.problem import Problem, problem_from_scene
from lemmo.pddl.reader import parse_domain
from lemmo.pddl.validate import validate_plan
from lemmo.planning.errors import PlanningFailed
from lemmo.planning.grounding import ground_steps
from lemmo.planning.log import Decision, SkillRecord
from lemmo.planning.plan import Plan, PlanProvenance, PlanStep
from lemmo.planning.registry import PlannerOptions, parse_planner
from lemmo.planning.state import AbstractState
from lemmo.reasoning.demo_plan import DemoTaskPlan
from lemmo.scene.model import Scene
from lemmo.skills.library import SkillLibrary
from lemmo.skills.loading import library_by_name

PROMPTS = PromptLibrary(Path(__file__).parent / "prompts")
DEFAULT_MAX_ROUNDS = 3
# A new target may lie anywhere in the range the demonstrated one was drawn from, so it may need more cycles than
# the demonstration showed: at most this many times as many, and never fewer than MIN_CYCLES (the recorded cap
# demonstration makes 4 cycles, so 8; a new cap 210-360 deg from its seat needs at most 4 cycles: 5 strokes of
# about 1.44 rad, what a 1.5 rad stroke turns the held cap).
CYCLES_PER_DEMONSTRATED = 2
MIN_CYCLES = 2


@dataclass(frozen=True)
class StepDecision:
    """What to do after a skill: go on with the remaining steps, or run `steps` from here (retry / re-plan)."""

    decision: Decision
    reason: str = ""
    steps: tuple[PlanStep, ...] = ()
    cycle: bool = False  # a demonstrated recovery cycle: bounded by the planner per target, not per step


@dataclass(frozen=True)
class RecoveryCycle:
    """A skill the demonstration repeated on the same objects after `recovery`, skills on its target alone."""

    skill: str
    recovery: tuple[str, ...]
    demonstrated: int  # the most cycles the demonstration made on one target

    @property
    def max_cycles(self) -> int:
        """How many cycles a target of a new scene may get."""
        return max(MIN_CYCLES, CYCLES_PER_DEMONSTRATED * self.demonstrated)

    def steps(self, target: str, context: str | None) -> tuple[GroundedSkill, ...]:
        """The recovery on `target`, then the skill again."""
        return (
            *(GroundedSkill(s, (target,)) for s in self.recovery),
            GroundedSkill(self.skill, (target, *([context] if context else []))),
        )


def recovery_cycles(demo_plan: DemoTaskPlan) -> dict[str, RecoveryCycle]:
    """Per skill, the cycle the demonstration shows: the same grounded step again after a non-empty run of steps
    whose only object is that step's target (tighten cap bottle, release cap, grasp cap, tighten cap bottle)."""
    recoveries: dict[str, tuple[str, ...]] = {}
    counts: dict[tuple[str, str], int] = {}
    steps = demo_plan.steps
    for i, step in enumerate(steps):
        j = i + 1
        while (
            j < len(steps)
            and steps[j].to_pddl() != step.to_pddl()
            and steps[j].target == step.target
            and steps[j].context is None
        ):
            j += 1
        if j == i + 1 or j == len(steps) or steps[j].to_pddl() != step.to_pddl():
            continue
        recovery = recoveries.setdefault(step.skill, tuple(s.skill for s in steps[i + 1 : j]))
        if recovery == tuple(s.skill for s in steps[i + 1 : j]):
            counts[(step.skill, step.target)] = counts.get((step.skill, step.target), 0) + 1
    return {
        skill: RecoveryCycle(skill, recovery, max(n for (k, _), n in counts.items() if k == skill))
        for skill, recovery in recoveries.items()
    }


class Planner(Protocol):
    """Plans a scene and decides after every executed skill."""

    name: str
    domain: Domain

    def problem(self, scene: Scene, state: AbstractState | None = None) -> Problem: ...

    def plan(self, scene: Scene, image: np.ndarray | None = None) -> Plan: ...

    def next_step(
        self, scene: Scene, state: AbstractState, history: Sequence[SkillRecord], remaining: Sequence[PlanStep]
    ) -> StepDecision: ...


class _FromDemonstration:
    """What both planners share: the demonstration task plan, its library and learned domain, problems, grounding."""

    name = "planner"
    settings: dict[str, Any] = {}  # what the plan's provenance records of how this planner plans

    def __init__(self, demo_plan: DemoTaskPlan, library: type[SkillLibrary] | None = None):
        self.demo_plan = demo_plan
        self.library: type[SkillLibrary] = library or library_by_name(demo_plan.library, "demonstration task plan")
        self.domain: Domain = parse_domain(
            demo_plan.domain_pddl, self.library, source="demonstration task plan: domain_pddl"
        )

    def problem(self, scene: Scene, state: AbstractState | None = None) -> Problem:
        problem = problem_from_scene(scene, self.domain, self.library)
        return problem if state is None else problem.with_state(state.facts)

    def _plan(
        self,
        scene: Scene,
        grounded: Sequence[GroundedSkill],
        started: float,
        rejected: list[str],
        params: dict[int, dict[str, Any]] | None = None,
    ) -> Plan:
        problem = self.problem(scene)
        return Plan(
            task=scene.task,
            library=self.demo_plan.library,
            scene_description=scene.description,
            goal=[g.to_pddl() for g in problem.goal],
            domain_pddl=self.domain.to_pddl(),
            steps=ground_steps(self.library, self.demo_plan, scene, grounded, params),
            demonstration=self.demo_plan,
            provenance=PlanProvenance(
                reasoner=self.name,
                **self.settings,
                rounds=len(rejected) + 1,
                rejected=rejected,
                duration_s=round(time.perf_counter() - started, 3),
            ),
        )

    def remaining_invalid(self, scene: Scene, state: AbstractState, remaining: Sequence[PlanStep]) -> str | None:
        """Why the remaining steps no longer reach the goals from `state` (None when they still do)."""
        check = validate_plan(self.domain, self.problem(scene, state), [s.grounded() for s in remaining])
        return None if check.ok else str(check.failure)


class SymbolicPlanner(_FromDemonstration):
    """Plans with the learned domain; after a failure, re-plans from the abstract state (a retry when the new plan
    starts with the failed step). A broken success condition ends the execution: re-planning cannot mend it."""

    name = "symbolic"

    def __init__(self, demo_plan: DemoTaskPlan, engine: str = "auto", library: type[SkillLibrary] | None = None):
        super().__init__(demo_plan, library)
        self.engine = engine
        self.settings = {"engine": engine}
        self.cycles = recovery_cycles(demo_plan)

    def _solve(self, scene: Scene, state: AbstractState | None = None) -> tuple[GroundedSkill, ...]:
        try:
            return solve(self.domain, self.problem(scene, state), self.engine)
        except PlanningError as err:
            raise PlanningFailed(f"no plan for the {scene.task} scene: {err}") from None

    def plan(self, scene: Scene, image: np.ndarray | None = None) -> Plan:
        started = time.perf_counter()
        return self._plan(scene, self._solve(scene), started, [])

    def next_step(
        self, scene: Scene, state: AbstractState, history: Sequence[SkillRecord], remaining: Sequence[PlanStep]
    ) -> StepDecision:
        last = history[-1]
        if last.ok:
            why = self.remaining_invalid(scene, state, remaining)
            if why is None:
                return StepDecision("continue")
            reason = f"the remaining plan no longer holds from the perceived state ({why})"
        elif last.outcome == "condition_error":
            return StepDecision("abort", f"the success condition of {last.step} failed: {last.message}")
        else:
            reason = f"{last.step} returned {last.outcome}" + (f" ({last.diagnosis})" if last.diagnosis else "")
            cycle = self.cycles.get(last.skill) if last.outcome == "condition_never_met" else None
            if cycle is not None:
                return self._cycle(scene, state, history, remaining, cycle, reason)
        if state.done:
            return StepDecision("continue", "every goal holds")
        try:
            grounded = self._solve(scene, state)
        except PlanningFailed as err:
            return StepDecision("abort", f"{reason}; {err}")
        steps = tuple(ground_steps(self.library, self.demo_plan, scene, grounded))
        kind: Decision = "retry" if steps and not last.ok and steps[0].grounded().to_pddl() == last.step else "replan"
        return StepDecision(kind, reason, steps)

    def _cycle(
        self,
        scene: Scene,
        state: AbstractState,
        history: Sequence[SkillRecord],
        remaining: Sequence[PlanStep],
        cycle: RecoveryCycle,
        reason: str,
    ) -> StepDecision:
        """The demonstrated recovery and the failed skill again, then the remaining steps (a retry of the skill);
        an abort once the target has had `cycle.max_cycles` cycles or the cycle does not hold from `state`."""
        last = history[-1]
        done = sum(
            r.skill == last.skill and r.target == last.target and r.outcome == "condition_never_met"
            for r in history[:-1]
        )
        if done >= cycle.max_cycles:
            return StepDecision(
                "abort",
                f"{reason}; {done} demonstrated cycles of {last.skill} on {last.target} "
                f"used up (at most {cycle.max_cycles})",
            )
        steps = (*ground_steps(self.library, self.demo_plan, scene, cycle.steps(last.target, last.context)), *remaining)
        why = self.remaining_invalid(scene, state, steps)
        if why is not None:
            return StepDecision("abort", f"{reason}; the demonstrated cycle does not hold from the state ({why})")
        names = " -> ".join((*cycle.recovery, cycle.skill))
        return StepDecision(
            "retry",
            f"{reason}; cycle {done + 1} of at most {cycle.max_cycles}: {names}, as the demonstration does",
            steps,
            cycle=True,
        )


# ------------------------------------------------------------------------------------------------- the LLM planner


class _Answer(BaseModel):
    model_config = ConfigDict(extra="forbid")


class StepAnswer(_Answer):
    skill: str = Field(description="a skill (PDDL action) of the domain")
    target: str = Field(description="the target object O_t, a scene object name")
    context: str | None = Field(default=None, description="the contextual object O_e, for skills that take one")
    params: dict[str, float] = Field(default_factory=dict, description="parameter overrides, SI units")

    def grounded(self) -> GroundedSkill:
        return GroundedSkill(self.skill, (self.target, *([self.context] if self.context else [])))


class PlanAnswer(_Answer):
    reasoning: str = Field(default="", description="one or two sentences on how the plan follows the example")
    steps: list[StepAnswer]


class MonitorAnswer(_Answer):
    decision: Literal["continue", "retry", "replan", "abort"]
    reason: str
    steps: list[StepAnswer] = Field(default_factory=list, description="for retry/replan: every step from now on")


def _demo_example(demo_plan: DemoTaskPlan) -> str:
    lines = [f"- {s.to_pddl()}" + (f" params {s.params}" if s.params else "") for s in demo_plan.steps]
    conditions = [
        f"- {c.skill}{f' [{c.variant}]' if c.variant else ''}: {c.active.source.strip()}" for c in demo_plan.conditions
    ]
    return "\n".join(["Demonstrated skill sequence:", *lines, "Learned success conditions:", *conditions])


def _scene_text(scene: Scene) -> str:
    rows = []
    for o in scene.objects:
        where = ""
        if hasattr(o, "position"):
            where = f" at ({o.position[0]:.3f}, {o.position[1]:.3f}, {o.position[2]:.3f}) m, yaw {o.yaw_deg:.1f} deg"
        extra = f" kind {o.kind}" if hasattr(o, "kind") else (f" role {o.role}" if hasattr(o, "role") else "")
        rows.append(f"- {o.name}: {o.type}{extra}{where}" + (f" ({o.description})" if o.description else ""))
    return "\n".join(rows)


class LLMPlanner(_FromDemonstration):
    """Plans by asking a chat model; every answer is validated against the domain before it is used."""

    def __init__(
        self,
        demo_plan: DemoTaskPlan,
        client: LLMClient,
        max_rounds: int = DEFAULT_MAX_ROUNDS,
        library: type[SkillLibrary] | None = None,
    ):
        super().__init__(demo_plan, library)
        if max_rounds < 1:
            raise LemmoError(f"max_rounds must be at least 1, got {max_rounds}")
        self.client = client
        self.max_rounds = max_rounds
        self.settings = {"max_rounds": max_rounds}
        self.name = f"llm:{client.config.model}"

    def _check(self, scene: Scene, state: AbstractState | None, answer: Sequence[StepAnswer]) -> str | None:
        """The validator's reason an answer's steps do not reach the goals from `state` (None when they do)."""
        grounded = [s.grounded() for s in answer]
        check = validate_plan(self.domain, self.problem(scene, state), grounded)
        if not check.ok:
            return str(check.failure)
        try:
            ground_steps(self.library, self.demo_plan, scene, grounded, {i: s.params for i, s in enumerate(answer)})
        except LemmoError as err:
            return str(err)
        return None

    def _ask(self, stage: str, messages: list, schema: type, check) -> tuple[Any, list[str]]:
        """Ask up to `max_rounds` times; each answer `check` rejects goes back with the validator's reason."""
        rejected: list[str] = []
        for _ in range(self.max_rounds):
            answer = self.client.ask(stage, messages, schema)
            reason = check(answer)
            if reason is None:
                return answer, rejected
            rejected.append(reason)
            messages = [
                *messages,
                assistant(answer.model_dump_json()),
                user(PROMPTS.render("plan_rejected", reason=reason)),
            ]
        raise PlanningFailed(
            f"the LLM planner ({self.name}) gave no valid plan in {self.max_rounds} round(s); nothing was executed",
            tuple(rejected),
        )

    def plan(self, scene: Scene, image: np.ndarray | None = None) -> Plan:
        started = time.perf_counter()
        problem = self.problem(scene)
        request = PROMPTS.render(
            "plan_request",
            task_description=self.demo_plan.task_description or self.demo_plan.task,
            example=_demo_example(self.demo_plan),
            scene=_scene_text(scene),
            description=scene.description,
            goal=" ".join(g.to_pddl() for g in problem.goal),
            image_note="The image shows the new scene from the third-person camera."
            if image is not None
            else "No camera image of the new scene is available.",
        )
        messages = [
            system(PROMPTS.render("plan_system", domain=self.domain.to_pddl())),
            user(request, *([image] if image is not None else [])),
        ]
        answer, rejected = self._ask("plan", messages, PlanAnswer, lambda a: self._check(scene, None, a.steps))
        grounded = [s.grounded() for s in answer.steps]
        return self._plan(scene, grounded, started, rejected, {i: s.params for i, s in enumerate(answer.steps)})

    def next_step(
        self, scene: Scene, state: AbstractState, history: Sequence[SkillRecord], remaining: Sequence[PlanStep]
    ) -> StepDecision:
        last = history[-1]
        if last.ok and self.remaining_invalid(scene, state, remaining) is None:
            return StepDecision("continue")
        request = PROMPTS.render(
            "monitor_request",
            step=last.step,
            outcome=last.outcome,
            message=last.message or "-",
            diagnosis=last.diagnosis or "-",
            state=" ".join(state.describe()) or "(nothing)",
            remaining="\n".join(f"- {s}" for s in remaining) or "(none)",
            goal=" ".join(g.to_pddl() for g in state.goal),
        )
        messages = [system(PROMPTS.render("plan_system", domain=self.domain.to_pddl())), user(request)]

        def check(answer: MonitorAnswer) -> str | None:
            if answer.decision == "abort":
                return None
            if answer.decision == "continue":
                return self.remaining_invalid(scene, state, remaining)
            return self._check(scene, state, answer.steps)

        try:
            answer, _ = self._ask("monitor", messages, MonitorAnswer, check)
        except (PlanningFailed, LLMError) as err:  # the robot stops where it is: no unchecked step runs
            return StepDecision(
                "abort", f"{last.step} returned {last.outcome}; the LLM planner gave no decision: {err}"
            )
        if answer.decision in ("continue", "abort"):
            return StepDecision(answer.decision, answer.reason)
        steps = tuple(
            ground_steps(
                self.library,
                self.demo_plan,
                scene,
                [s.grounded() for s in answer.steps],
                {i: s.params for i, s in enumerate(answer.steps)},
            )
        )
        return StepDecision(answer.decision, answer.reason, steps)


def make_planner(
    spec: str,
    demo_plan: DemoTaskPlan,
    *,
    engine: str = "auto",
    llm: LLMConfig | None = None,
    max_rounds: int = DEFAULT_MAX_ROUNDS,
    library: type[SkillLibrary] | None = None,
) -> Planner:
    """The registered planner `spec` names, for `demo_plan`.

    Args:
        spec: `NAME` or `NAME:ARGUMENT` of a registered planner: `symbolic` (a `SymbolicPlanner`), `llm:MODEL` (an
            `LLMPlanner`), or another registered one (`lemmo.planning.registry`).
        demo_plan: the demonstration task plan the planner plans from.
        engine: the symbolic planner's engine.
        llm: the LLM planner's endpoint and model; None: from the model in `spec` and the environment.
        max_rounds: the LLM planner's answers checked before it gives up.
        library: the skill library the command line chose (`--library PATH`); None: the one `demo_plan` names,
            found by name only (`library_by_name`).

    Returns:
        The planner.

    Raises:
        PlannerError: `spec` names no registered planner, or its argument is missing or unexpected.
    """
    registered, argument = parse_planner(spec)
    return registered.load()(argument, demo_plan, PlannerOptions(engine, llm, max_rounds, library))


def symbolic_planner(argument: str, demo_plan: DemoTaskPlan, options: PlannerOptions) -> SymbolicPlanner:
    """The registered `symbolic` planner (it takes no argument) on `options.engine`."""
    return SymbolicPlanner(demo_plan, options.engine, options.library)


def llm_planner(model: str, demo_plan: DemoTaskPlan, options: PlannerOptions) -> LLMPlanner:
    """The registered `llm:MODEL` planner: on `options.llm`, else on `model` and the environment."""
    config = options.llm if options.llm is not None else LLMConfig.from_environment(model=model)
    return LLMPlanner(demo_plan, LLMClient(config), options.max_rounds, options.library)


def planner_for(
    plan: Plan, spec: str | None = None, *, llm: LLMConfig | None = None, library: type[SkillLibrary] | None = None
) -> Planner:
    """The planner that made `plan`, from the demonstration task plan and settings the plan carries; `spec` monitors
    with another reasoner instead (its settings then take their defaults); `library` is the command line's
    (`--library PATH`), else the demonstration task plan's by name."""
    same = spec is None or spec == plan.provenance.reasoner
    settings = plan.provenance if same else PlanProvenance(reasoner=spec)
    return make_planner(
        spec or plan.provenance.reasoner,
        plan.demonstration,
        llm=llm,
        engine=settings.engine or "auto",
        max_rounds=settings.max_rounds or DEFAULT_MAX_ROUNDS,
        library=library,
    )
