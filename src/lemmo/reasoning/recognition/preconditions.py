"""Learned preconditions: what the order of the skills in a recognized sequence teaches (rule 4)."""

from __future__ import annotations

from collections.abc import Callable

from lemmo.pddl.domain import Action, Atom, Domain, Literal
from lemmo.pddl.grounded import GroundedSkill
from lemmo.pddl.problem import Problem
from lemmo.reasoning.demo_plan import LearnedPrecondition
from lemmo.reasoning.recognition.search import Stepper
from lemmo.scene.model import Scene
from lemmo.skills.library import SkillLibrary


def step_variant(library: type[SkillLibrary], scene: Scene, step: GroundedSkill) -> str:
    """The variant of a step: its contextual object's kind where the skill declares conditions per kind, else ''."""
    if len(step.args) < 2 or step.name not in library.skill_specs():
        return ""
    kind = getattr(scene.object(step.args[1]), "kind", "") or ""
    return kind if kind in library.spec(step.name).success else ""


def learned_preconditions(
    domain: Domain,
    problem: Problem,
    sequence: list[GroundedSkill],
    variant_of: Callable[[GroundedSkill], str] = lambda step: "",
) -> list[LearnedPrecondition]:
    """Preconditions taught by the order of skills in the sequence (rule 4 of the package docstring)."""
    stepper = Stepper(domain, problem)
    learned = []
    for action in domain.actions:
        at = [i for i, s in enumerate(sequence) if s.name == action.name]
        for variant, group in _follower_groups(sequence, at, variant_of):
            previous = sequence[group[0] - 1].name
            for literal in _lifted_effects(domain, sequence, group, action):
                if literal in action.precondition or _implied(stepper, sequence, group, action, literal):
                    continue
                evidence = _evidence(action, variant, len(group), previous, literal)
                learned.append(
                    LearnedPrecondition(
                        action=action.name, literal=literal.to_pddl(), variant=variant, evidence=evidence
                    )
                )
    return learned


def _evidence(action: Action, variant: str, count: int, previous: str, literal: Literal) -> str:
    """Why the precondition was learned, in words: every occurrence (of the variant) follows the same skill."""
    which = f"'{action.name}' into a '{variant}' {action.context.type}" if variant else f"'{action.name}'"  # type: ignore[union-attr]
    return (
        f"each of the {count} {which} in the demonstration directly follows '{previous}', "
        f"whose effect {literal.to_pddl()} it then finds"
    )


def _follower_groups(
    sequence: list[GroundedSkill], at: list[int], variant_of: Callable[[GroundedSkill], str]
) -> list[tuple[str, list[int]]]:
    """The occurrences that teach a precondition: all of them ('' variant) when they follow one skill; else, where
    they are of several variants, each variant's whose occurrences follow one skill."""

    def one_before(group: list[int]) -> bool:
        return 0 not in group and len({sequence[i - 1].name for i in group}) == 1

    if not at or one_before(at):
        return [("", at)] if at else []
    by_variant: dict[str, list[int]] = {}
    for i in at:
        by_variant.setdefault(variant_of(sequence[i]), []).append(i)
    if len(by_variant) < 2 or "" in by_variant:
        return []
    return [(v, group) for v, group in sorted(by_variant.items()) if one_before(group)]


def _lifted_effects(domain: Domain, sequence: list[GroundedSkill], at: list[int], action: Action) -> list[Literal]:
    """Positive effects of the preceding skill, written over `action`'s parameters, common to every occurrence; only
    those whose predicate takes the types of `action`'s parameters (a release of any `thing` after every slide of
    a `slider` learns no `(slid ?target)`: the predicate takes a slider, the release's target may be anything)."""
    common: set[Literal] | None = None
    for i in at:
        previous, current = sequence[i - 1], sequence[i]
        variable = {obj: f"?{p.name}" for p, obj in zip(action.parameters, current.args)}
        prev_action = domain.action(previous.name)
        binding = {p.name: obj for p, obj in zip(prev_action.parameters, previous.args)}
        lifted = set()
        for lit in prev_action.effect:
            ground = lit.ground(binding)
            if lit.positive and all(a in variable for a in ground.atom.args):
                lifted.add(Literal(Atom(ground.atom.predicate, tuple(variable[a] for a in ground.atom.args))))
        common = lifted if common is None else common & lifted
    return sorted((lit for lit in common or () if _typed(domain, action, lit)), key=lambda lit: lit.to_pddl())


def _typed(domain: Domain, action: Action, literal: Literal) -> bool:
    """Whether every argument of `literal` (a parameter of `action`) has a type its predicate takes there."""
    predicate = domain.predicate(literal.atom.predicate)
    if predicate is None:
        return True
    types = {f"?{p.name}": p.type for p in action.parameters}
    return all(domain.is_subtype(types[a], p.type) for a, p in zip(literal.atom.args, predicate.parameters))


def _implied(stepper: Stepper, sequence: list[GroundedSkill], at: list[int], action: Action, literal: Literal) -> bool:
    """True when, grounded as in the demonstration, the atom is added and deleted by exactly the same skills as one
    of the action's positive precondition atoms (so requiring it adds nothing)."""
    for i in at:
        binding = {p.name: obj for p, obj in zip(action.parameters, sequence[i].args)}
        atom = literal.ground(binding).atom
        touched = _touching(stepper, atom)
        if not any(
            _touching(stepper, pre.ground(binding).atom) == touched for pre in action.precondition if pre.positive
        ):
            return False
    return True


def _touching(stepper: Stepper, atom: Atom) -> tuple[frozenset, frozenset]:
    adds, deletes = set(), set()
    for step, (action, binding) in stepper.bound.items():
        for lit in action.effect:
            if lit.ground(binding).atom == atom:
                (adds if lit.positive else deletes).add(step)
    return frozenset(adds), frozenset(deletes)
