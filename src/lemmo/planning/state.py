"""The abstract state during execution: what the executed skills achieved, corrected by what perception reports.

It starts from the scene's initial facts (closed world). A skill that returned success applies its effects
through the domain; a failed one applies none. Then perception has the last word on what it can see — the grasp
state (`lemmo.skills` libraries' `observed_facts`): a `(grasped o)` the plan assumed but no hand confirms is
taken back with the effects of the domain's `release` of o (a hand that let go has released). Re-planning with
`lemmo.pddl` starts from this state.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from lemmo.pddl.domain import Atom, Domain
from lemmo.pddl.grounded import GroundedSkill
from lemmo.pddl.problem import Problem
from lemmo.pddl.validate import apply, bind

PERCEIVED = ("grasped", "holding")
"""Predicates the perception interface confirms or denies (the grasp state); others come from skill effects."""


@dataclass(frozen=True)
class AbstractState:
    """Facts that hold now, and the goal atoms of the problem that hold among them."""

    facts: frozenset[Atom]
    goal: tuple[Atom, ...]

    @property
    def goals_reached(self) -> tuple[Atom, ...]:
        return tuple(g for g in self.goal if g in self.facts)

    @property
    def done(self) -> bool:
        return all(g in self.facts for g in self.goal)

    def describe(self) -> list[str]:
        return [a.to_pddl() for a in sorted(self.facts, key=lambda a: (a.predicate, a.args))]


def initial_state(problem: Problem) -> AbstractState:
    return AbstractState(problem.init, problem.goal)


def after_skill(state: AbstractState, domain: Domain, problem: Problem, step: GroundedSkill) -> AbstractState:
    """The state once `step` returned success: its effects applied (unchanged when it names no action)."""
    bound = bind(domain, problem.with_state(state.facts), step)
    if isinstance(bound, str):
        return state
    action, binding = bound
    return AbstractState(apply(action, binding, state.facts), state.goal)


def perceived(state: AbstractState, domain: Domain, problem: Problem, observed: Iterable[str]) -> AbstractState:
    """The state with the grasp facts as perception reports them (`observed`: ground atoms like '(grasped cable)')."""
    seen = {Atom.parse(a) for a in observed}
    facts = set(state.facts)
    for atom in sorted(a for a in state.facts if a.predicate == "grasped" and a not in seen):
        released = after_skill(
            AbstractState(frozenset(facts), state.goal), domain, problem, GroundedSkill("release", atom.args)
        )
        facts = set(released.facts)
    facts = {a for a in facts if a.predicate not in PERCEIVED} | {a for a in seen if a.predicate in PERCEIVED}
    return AbstractState(frozenset(facts), state.goal)
