"""Unexplained spans: what the demonstration shows that no step of the task plan explains (rule 5 of the package
docstring), with why no skill of the library fitted it."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from lemmo.pddl.domain import Atom, Domain
from lemmo.pddl.problem import Problem
from lemmo.pddl.validate import unmet_preconditions
from lemmo.reasoning import observed_state
from lemmo.reasoning.demo_plan import DemoStep, UnexplainedSpan
from lemmo.reasoning.observed_state import ObservedState, nearest_object
from lemmo.reasoning.recognition.kinds import candidates, skill_kinds
from lemmo.reasoning.recognition.observing import Observation, acting_hands, held_spans
from lemmo.reasoning.recognition.search import MAX_GAP, Stepper
from lemmo.reasoning.signals import Track
from lemmo.scene.model import Scene
from lemmo.skills.library import SkillLibrary

MIN_CARRY_M = 0.02  # a held object the hand takes this far from where it took hold shows a skill
EPS_S = 1e-6
SHOWN_OPTIONS = 3  # grounded skills whose unmet preconditions a reason names

_SIGNATURE = {
    "grasp": f"an effect that adds the held predicate, e.g. ({SkillLibrary.HELD_PREDICATE} ?target)",
    "release": f"an effect that deletes the held predicate, e.g. (not ({SkillLibrary.HELD_PREDICATE} ?target))",
    "force": "a default success condition on the resistance force",
    "torque": "a default success condition on the resistance torque",
    "move": "a contextual object and no grasp, release, force or torque signature",
}


def explains(step: DemoStep, observation: Observation, kinds: dict[str, set[str]]) -> bool:
    """Whether an observed step of the plan explains the observation: its robot (where it names one), a skill of the
    observation's kind, and a time span that overlaps the observation's (or holds its instant). An observation of a
    kind no skill of the library shows is part of the step of any kind it overlaps (a cap set down on the bottle
    shows a linear force as its move ends, in a library without force skills)."""
    if not step.observed or step.start_s is None or (step.robot is not None and step.robot != observation.robot):
        return False
    shown = any(observation.kind in k for k in kinds.values())
    if shown and observation.kind not in kinds.get(step.skill, set()):
        return False
    s0, s1 = step.start_s, step.end_s if step.end_s is not None else step.start_s
    o0, o1 = observation.t_s, observation.end_s
    overlap = min(s1, o1) - max(s0, o0) > EPS_S
    same = abs(s0 - o0) <= EPS_S and abs(s1 - o1) <= EPS_S
    instant_in = (o1 - o0 <= EPS_S and s0 - EPS_S <= o0 <= s1 + EPS_S) or (
        s1 - s0 <= EPS_S and o0 - EPS_S <= s0 <= o1 + EPS_S
    )
    return overlap or same or instant_in


def unexplained_spans(
    observed: list[Observation],
    steps: list[DemoStep],
    library: type[SkillLibrary],
    domain: Domain,
    problem: Problem,
    states: list[ObservedState],
    end_s: float,
    tracks: Callable[[str, float, float], Track],
    scene: Scene | None,
) -> list[UnexplainedSpan]:
    """Every observation no observed step explains, and every held object an acting hand carried MIN_CARRY_M or more
    where no move, force or torque was observed; each with why no skill fitted.

    Args:
        observed: the demonstration's observations (`observations`).
        steps: the task plan's steps, in order.
        library: the skill library.
        domain: its PDDL domain.
        problem: the demonstration scene's problem.
        states: the abstract states the observations came from (the start first).
        end_s: the end of the demonstration.
        tracks: a robot's hand track over a time span.
        scene: the demonstration scene.

    Returns:
        The unexplained spans, by start time.
    """
    kinds = skill_kinds(library)
    stepper = Stepper(domain, problem)
    found = [
        UnexplainedSpan(
            robot=o.robot,
            t_start_s=round(o.t_s, 4),
            t_end_s=round(o.end_s, 4),
            kind=o.kind,
            observed=_said(o),
            reason=_why(o, kinds, domain, problem, steps, stepper),
        )
        for o in observed
        if not any(explains(s, o, kinds) for s in steps)
    ]
    found += _unseen_carries(observed, states, end_s, tracks, scene)
    return sorted(found, key=lambda u: (u.t_start_s, u.robot))


def _said(o: Observation) -> str:
    at = f" at '{o.near}'" if o.near else ""
    if o.kind == "force":
        how = "pushing down" if o.toward_context else "across the table"
        return f"a force ({how}){at}"
    return {"move": f"a move of the held object to '{o.near}'", "torque": f"a torque (a turn){at}"}.get(
        o.kind, f"a {o.kind}{at}"
    )


def _state_before(steps: list[DemoStep], t_s: float, problem: Problem, stepper: Stepper) -> frozenset[Atom]:
    """The abstract state the plan's steps lead to before `t_s` (inferred steps where they stand in the order)."""
    state = problem.init
    for step in steps:
        if step.observed and step.start_s is not None and step.start_s > t_s + EPS_S:
            break
        grounded = step.grounded()
        if grounded in stepper.bound and stepper.applicable(grounded, state):
            state = stepper.apply(grounded, state)
    return state


def _why(
    o: Observation,
    kinds: dict[str, set[str]],
    domain: Domain,
    problem: Problem,
    steps: list[DemoStep],
    stepper: Stepper,
) -> str:
    """Why no skill fitted the observation: none of its kind, or none that the state there lets start."""
    of_kind = sorted(name for name, k in kinds.items() if o.kind in k)
    if not of_kind:
        return f"no skill of the library shows a {o.kind} (a {o.kind} skill declares {_SIGNATURE[o.kind]})"
    options = candidates(o, kinds, domain, stepper.bound)
    state = _state_before(steps, o.t_s, problem, stepper)
    unmet = []
    for option in options[:SHOWN_OPTIONS]:
        action, binding = stepper.bound[option]
        missing = " ".join(lit.to_pddl() for lit in unmet_preconditions(action, binding, state))
        unmet.append(f"{option.to_pddl()} needs {missing}" if missing else f"{option.to_pddl()} could start")
    more = f" (and {len(options) - SHOWN_OPTIONS} more)" if len(options) > SHOWN_OPTIONS else ""
    return (
        f"no sequence of at most {MAX_GAP} skills makes a {o.kind} skill ({', '.join(of_kind)}) applicable there: "
        + "; ".join(unmet)
        + more
    )


def _unseen_carries(
    observed: list[Observation],
    states: list[ObservedState],
    end_s: float,
    tracks: Callable[[str, float, float], Track],
    scene: Scene | None,
) -> list[UnexplainedSpan]:
    """The held spans of acting hands that carried what they hold MIN_CARRY_M or more with no move, force or torque
    observed over them: the carry went to no object the matching radius finds, or back where it began."""
    found = []
    for robot in acting_hands(states):
        for start_s, until_s in held_spans(states, robot, end_s):
            if any(
                o.robot == robot and o.kind in ("move", "force", "torque") and o.t_s < until_s and o.end_s > start_s
                for o in observed
            ):
                continue
            hand = tracks(robot, start_s, until_s)
            if len(hand.t_s) < 2:
                continue
            away = np.linalg.norm(hand.position_m - hand.position_m[0], axis=1)
            if float(away.max()) < MIN_CARRY_M:
                continue
            came, went = (nearest_object(scene, hand.position_m[i]) for i in (0, -1))
            radius_m = observed_state.NEAR_RADIUS_M
            where = f"'{went}'" if went else f"no scene object within {radius_m} m"
            reason = (
                f"it ended at {where} (an object is where the hand is when within {radius_m} m of its scene "
                "position in the table plane), so no move was seen"
                if went is None or went == came
                else "no move was seen"
            )
            found.append(
                UnexplainedSpan(
                    robot=robot,
                    t_start_s=round(start_s, 4),
                    t_end_s=round(until_s, 4),
                    kind="carry",
                    observed=f"the held object carried {float(away.max()) * 100:.1f} cm from "
                    f"{repr(came) if came else 'no scene object'}",
                    reason=reason,
                )
            )
    return found
