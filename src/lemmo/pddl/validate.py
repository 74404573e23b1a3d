"""Plan validation by stepping through the domain: the check that keeps an unchecked plan from reaching a robot.

Each step must name an action of the domain with objects of the right types, and its precondition must hold in
the state the earlier steps left; effects then apply (deletes first, then adds, as PDDL has it). At the end every
goal must hold, and goals must first be reached in the problem's order (the scene's goal order: clips in turn,
the inner cap before the outer). A failure names the step (1-based index and grounded skill) and what is unmet.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from lemmo.errors import LemmoError
from lemmo.pddl.domain import Action, Atom, Domain, Literal
from lemmo.pddl.grounded import GroundedSkill
from lemmo.pddl.problem import Problem


@dataclass(frozen=True)
class StepFailure:
    """Why the plan fails: at step `index` (1-based; None once all steps ran), with the literals that are unmet."""

    index: int | None
    step: GroundedSkill | None
    reason: str
    unmet: tuple[Literal, ...] = ()

    def __str__(self) -> str:
        where = f"step {self.index} {self.step}" if self.index is not None else "after the last step"
        return f"{where}: {self.reason}"


@dataclass(frozen=True)
class PlanCheck:
    """The result of validating a plan: `failure` is None when it is valid; `states[i]` holds after step i."""

    failure: StepFailure | None
    states: tuple[frozenset[Atom], ...] = field(repr=False, default=())

    @property
    def ok(self) -> bool:
        return self.failure is None

    def raise_if_failed(self) -> None:
        if self.failure is not None:
            raise PlanRejected(self.failure)


class PlanRejected(LemmoError):
    """A plan that does not run in its domain from its problem's state."""

    def __init__(self, failure: StepFailure):
        self.failure = failure
        super().__init__(f"plan rejected: {failure}")


def bind(domain: Domain, problem: Problem, step: GroundedSkill) -> tuple[Action, dict[str, str]] | str:
    """The action and variable binding for a step, or the reason it names no applicable action."""
    action = domain.action(step.name)
    if action is None:
        return f"the domain has no action '{step.name}' (actions: {', '.join(a.name for a in domain.actions)})"
    if len(step.args) != len(action.parameters):
        return f"'{action.name}' takes {len(action.parameters)} argument(s), the step gives {len(step.args)}"
    binding = {}
    for arg, param in zip(step.args, action.parameters):
        type_ = problem.object_type(arg)
        if type_ is None:
            return f"'{arg}' is not an object of the problem"
        if not domain.is_subtype(type_, param.type):
            return f"'{arg}' is a {type_}, but ?{param.name} of '{action.name}' takes a {param.type}"
        binding[param.name] = arg
    return action, binding


def unmet_preconditions(action: Action, binding: dict[str, str], state: frozenset[Atom]) -> tuple[Literal, ...]:
    """The grounded precondition literals that do not hold in `state` (a variant's only where its guard holds)."""
    unmet = []
    guarded = [v.literal for v in action.variant_preconditions if v.guard.ground(binding) in state]
    for lit in (*action.precondition, *guarded):
        ground = lit.ground(binding)
        if (ground.atom in state) != ground.positive:
            unmet.append(ground)
    return tuple(unmet)


def apply(action: Action, binding: dict[str, str], state: frozenset[Atom]) -> frozenset[Atom]:
    """The state after the action: its delete effects removed, then its add effects added."""
    grounded = [lit.ground(binding) for lit in action.effect]
    deleted = {lit.atom for lit in grounded if not lit.positive}
    added = {lit.atom for lit in grounded if lit.positive}
    return frozenset((state - deleted) | added)


def validate_plan(
    domain: Domain, problem: Problem, plan: Sequence[GroundedSkill], ordered_goals: bool = True
) -> PlanCheck:
    """Step the plan through the domain from the problem's state (see the module docstring)."""
    state = problem.init
    states = [state]
    first_reached: dict[Atom, int] = {g: 0 for g in problem.goal if g in state}
    for index, step in enumerate(plan, start=1):
        bound = bind(domain, problem, step)
        if isinstance(bound, str):
            return PlanCheck(StepFailure(index, step, bound), tuple(states))
        action, binding = bound
        unmet = unmet_preconditions(action, binding, state)
        if unmet:
            listed = " ".join(lit.to_pddl() for lit in unmet)
            return PlanCheck(StepFailure(index, step, f"precondition unmet: {listed}", unmet), tuple(states))
        state = apply(action, binding, state)
        states.append(state)
        for goal in problem.goal:
            if goal in state:
                first_reached.setdefault(goal, index)
        if ordered_goals:
            failure = _order_failure(problem.goal, first_reached, index, step)
            if failure is not None:
                return PlanCheck(failure, tuple(states))
    missing = tuple(Literal(g) for g in problem.goal if g not in state)
    if missing:
        listed = " ".join(lit.to_pddl() for lit in missing)
        return PlanCheck(StepFailure(None, None, f"goal unmet: {listed}", missing), tuple(states))
    return PlanCheck(None, tuple(states))


def _order_failure(
    goals: Iterable[Atom], first_reached: dict[Atom, int], index: int, step: GroundedSkill
) -> StepFailure | None:
    pending: Atom | None = None
    for goal in goals:
        if goal not in first_reached:
            pending = pending or goal
        elif pending is not None and first_reached[goal] == index:
            return StepFailure(
                index,
                step,
                f"reaches goal {goal} before {pending}, which the problem orders first",
                (Literal(pending),),
            )
    return None
