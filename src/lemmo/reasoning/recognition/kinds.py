"""Skill kinds: each skill's signature (grasp, release, force, torque, move) from its declarations (rule 2), and the
grounded skills that fit an observation."""

from __future__ import annotations

from collections.abc import Iterable

from lemmo.conditions.builtin import FORCE_SIGNAL, TORQUE_SIGNAL, ThresholdCondition
from lemmo.pddl.domain import Atom, Domain, Literal
from lemmo.pddl.grounded import GroundedSkill
from lemmo.reasoning.recognition.observing import Observation
from lemmo.skills.library import SkillLibrary


def skill_kinds(library: type[SkillLibrary]) -> dict[str, set[str]]:
    """Each skill's signature kinds, from its declared effects and default success conditions."""
    kinds: dict[str, set[str]] = {}
    for name, spec in library.skill_specs().items():
        found = set()
        effects = [Literal.parse(e) for e in spec.effect]
        held = Atom(library.HELD_PREDICATE, ("?target",))
        if Literal(held, True) in effects:
            found.add("grasp")
        if Literal(held, False) in effects:
            found.add("release")
        signals = {c.signal for c in spec.success.values() if isinstance(c, ThresholdCondition)}
        if FORCE_SIGNAL in signals:
            found.add("force")
        if TORQUE_SIGNAL in signals:
            found.add("torque")
        if not found and spec.context_type is not None:
            found.add("move")
        kinds[name] = found
    return kinds


def shows_torque(library: type[SkillLibrary]) -> bool:
    """Whether any skill of the library shows torque (else a torque status is a force's, rule 1)."""
    return any("torque" in kinds for kinds in skill_kinds(library).values())


def candidates(
    observation: Observation, kinds: dict[str, set[str]], domain: Domain, steps: Iterable[GroundedSkill]
) -> list[GroundedSkill]:
    """Grounded skills that fit an observation: its kind, and its object where the skill has a contextual object."""
    fitting = [s for s in steps if observation.kind in kinds.get(s.name, set())]

    def has_context(step: GroundedSkill) -> bool:
        return len(domain.action(step.name).parameters) > 1

    if observation.kind in ("move", "torque") or observation.toward_context:
        with_context = [
            s for s in fitting if has_context(s) and (observation.near is None or s.args[1] == observation.near)
        ]
        return with_context or fitting
    if observation.kind == "force":
        return [s for s in fitting if not has_context(s)] or fitting
    return fitting


def at_hand(step: GroundedSkill, observation: Observation, state: frozenset[Atom]) -> int:
    """Preference rank: 0 the skill's target is at the object the hand is at (a cap set on the bottle), 1 it is that
    object, 2 neither."""
    near = observation.near
    if near is not None and Atom("at", (step.args[0], near)) in state:
        return 0
    return 1 if step.args[0] == near else 2
