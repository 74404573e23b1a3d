"""Gap filling: the skill sequence that explains the observations in order, each gap filled by the shortest sequence
of grounded actions that makes a fitting skill applicable, the scene's goal reached the same way (rule 3)."""

from __future__ import annotations

import itertools
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, replace

from lemmo.pddl.domain import Action, Atom, Domain
from lemmo.pddl.grounded import GroundedSkill
from lemmo.pddl.problem import Problem
from lemmo.pddl.validate import apply, bind, unmet_preconditions
from lemmo.reasoning.recognition.kinds import at_hand, candidates, skill_kinds
from lemmo.reasoning.recognition.observing import Observation
from lemmo.skills.library import SkillLibrary

MAX_GAP = 4  # at most this many inferred skills before an observed one
MAX_GOAL_STEPS = 12


@dataclass(frozen=True)
class RecognizedStep:
    skill: GroundedSkill
    observation: Observation | None  # None: inferred to fill a gap


def grounded_actions(domain: Domain, problem: Problem) -> list[GroundedSkill]:
    """Every grounding of every action with the problem's objects, type-checked."""
    out = []
    for action in domain.actions:
        choices = [[n for n, t in problem.objects if domain.is_subtype(t, p.type)] for p in action.parameters]
        for args in itertools.product(*choices):
            out.append(GroundedSkill(action.name, tuple(args)))
    return out


class Stepper:
    """Applies grounded skills to states, with the bindings cached."""

    def __init__(self, domain: Domain, problem: Problem):
        self.bound: dict[GroundedSkill, tuple[Action, dict[str, str]]] = {}
        for step in grounded_actions(domain, problem):
            result = bind(domain, problem, step)
            if not isinstance(result, str):
                self.bound[step] = result

    def applicable(self, step: GroundedSkill, state: frozenset[Atom]) -> bool:
        action, binding = self.bound[step]
        return not unmet_preconditions(action, binding, state)

    def apply(self, step: GroundedSkill, state: frozenset[Atom]) -> frozenset[Atom]:
        action, binding = self.bound[step]
        return apply(action, binding, state)

    def shortest(
        self, state: frozenset[Atom], done: Callable[[frozenset[Atom]], GroundedSkill | bool | None], depth: int
    ) -> list[GroundedSkill] | None:
        """Breadth-first: the fewest steps after which `done(state)` is truthy (a final skill, or True)."""
        queue: deque[tuple[frozenset[Atom], list[GroundedSkill]]] = deque([(state, [])])
        seen = {state}
        while queue:
            current, path = queue.popleft()
            final = done(current)
            if isinstance(final, GroundedSkill):
                return [*path, final]
            if final:
                return path
            if len(path) >= depth:
                continue
            for step in self.bound:
                if self.applicable(step, current):
                    nxt = self.apply(step, current)
                    if nxt not in seen:
                        seen.add(nxt)
                        queue.append((nxt, [*path, step]))
        return None


def recognize(
    domain: Domain, problem: Problem, library: type[SkillLibrary], observed: list[Observation]
) -> list[RecognizedStep]:
    """The skill sequence that explains the observations in order, gaps filled by the shortest skill sequences."""
    stepper = Stepper(domain, problem)
    kinds = skill_kinds(library)
    state = problem.init
    steps: list[RecognizedStep] = []
    for obs in observed:
        options = sorted(candidates(obs, kinds, domain, stepper.bound), key=lambda c: at_hand(c, obs, state))
        last = steps[-1] if steps else None
        if last is not None and _continues(last, obs, options, lambda c: stepper.applicable(c, state)):  # noqa: B023
            steps[-1] = RecognizedStep(last.skill, replace(last.observation, end_s=obs.end_s))
            continue
        path = stepper.shortest(state, lambda s: next((c for c in options if stepper.applicable(c, s)), None), MAX_GAP)  # noqa: B023 - used within this iteration
        if path is None:
            continue  # nothing in the domain explains it from here: a spurious observation
        for step in path[:-1]:
            steps.append(RecognizedStep(step, None))
            state = stepper.apply(step, state)
        steps.append(RecognizedStep(path[-1], obs))
        state = stepper.apply(path[-1], state)
    goal = set(problem.goal)
    rest = stepper.shortest(state, lambda s: goal <= s, MAX_GOAL_STEPS)
    steps += [RecognizedStep(step, None) for step in rest or []]
    return steps


def _continues(
    last: RecognizedStep,
    observation: Observation,
    options: list[GroundedSkill],
    applicable: Callable[[GroundedSkill], bool],
) -> bool:
    """Whether the observation is the last observed skill carrying on: that skill fits it, by the same hand, and no
    skill that fits it can start now (a peg that slid down a chamfer, then bottoms: one push, not two)."""
    return (
        last.observation is not None
        and last.observation.robot == observation.robot
        and last.skill in options
        and not any(applicable(c) for c in options)
    )
