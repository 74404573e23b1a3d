"""Plan recognition: the skill sequence of a demonstration from its abstract states, and the preconditions it
teaches.

1. Observations. Between consecutive abstract states a hand that starts to hold something shows a grasp, one that
   lets go a release (held: by its tactile status where there is one, by its gripper otherwise); a hand under linear force or torque (tactile status) shows a force or torque skill; a
   holding hand that arrives at another scene object shows a move to it. Only *acting* hands (those whose grasp
   changes during the demonstration) give grasps, releases and forces: a hand that holds throughout (the cable's
   leader) is part of the set-up and moves only. A force that holds across two motions of the hand is two force
   skills: a push down onto an object (towards a contextual object), and a pull across the table. An acting hand
   that turns while it holds (its track's orientation) shows a torque skill per turn, whether or not the tactile
   status shows the twist (a cap running down its thread twists the pads faintly); a tactile torque status within
   such a turn is the same skill. A hand that holds something when the demonstration starts is not acting, even
   where it lets go and takes hold again further along (the cable's leader when the cable in hand runs short). An
   observation lasts until that hand's own state changes, not until the other hand's next event. A holding hand's
   move spans its carry (its motion since it left the old object), not the key timestamp where its arrival shows.
   Where no skill of the library shows torque, a torque status is a force's: the pads twist under a load that acts
   off their centre (a peg swept across a board by its tip). Such a twist is one force skill, named (down or
   across) by the motion it began with, and its resistance is read along that motion. A force the hand holds still
   under is the start of the load status that follows it where one does (a peg pressed on, then swept); else the
   push down that brought the hand there, from where that motion began (a peg pushed home until it bottoms).
2. Skills. Each skill's signature comes from its declarations: an effect that adds the library's held predicate
   (`SkillLibrary.HELD_PREDICATE`, e.g. (grasped ?target)) is a grasp,
   one that deletes it a release, a default success condition on the resistance force (torque) a force (torque)
   skill, a contextual object without any of these a move.
3. Gaps. Skills whose target is at the object the hand is at come first, then those whose target it is. For each observation, breadth-first search over the domain's grounded actions finds the shortest sequence
   that makes a matching skill applicable from the state so far; the skills on the way are inferred (not seen).
   An observation that the last observed skill fits, by the same hand, where no fitting skill can start, is that
   skill carrying on (a peg slides down a chamfer, then bottoms: one push). After the last observation the scene's
   goal is reached the same way.
4. Learned preconditions. When every occurrence of a skill is immediately preceded by the same skill, that skill's
   positive effects over the follower's parameters become the follower's preconditions, unless the precondition
   already has them or implies them (added and deleted by exactly the same actions as one of its atoms). When the
   occurrences follow different skills but are of several variants (their contextual objects' kinds, where the
   skill declares conditions per kind), the rule applies to each variant's occurrences: a search before the insert
   into a tight hole, none before a loose one, gives the insert a precondition for tight holes only.
"""

from __future__ import annotations

import itertools
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace
from typing import Literal as TypingLiteral

import numpy as np
from scipy.spatial.transform import Rotation

from lemmo.conditions.builtin import FORCE_SIGNAL, TORQUE_SIGNAL, ThresholdCondition
from lemmo.pddl.domain import Action, Atom, Domain, Literal
from lemmo.pddl.grounded import GroundedSkill
from lemmo.pddl.problem import Problem
from lemmo.pddl.validate import apply, bind, unmet_preconditions
from lemmo.reasoning.demo_plan import LearnedPrecondition
from lemmo.reasoning.observed_state import HandState, ObservedState, nearest_object
from lemmo.reasoning.signals import Track, motion_direction
from lemmo.scene.model import Scene
from lemmo.skills.library import SkillLibrary

Kind = TypingLiteral["grasp", "release", "force", "torque", "move"]
MAX_GAP = 4  # at most this many inferred skills before an observed one
MAX_GOAL_STEPS = 12
MIN_PIECE_M = 0.001  # a motion piece of a force skill moves the hand at least this far
MIN_STEP_M = 0.0003  # a step of the hand shorter than this is jitter: it neither makes nor breaks a piece
MIN_SPEED_M_S = 0.001
MIN_TURN_RAD = 0.2  # a held hand turning less than this in one go shows no torque skill
MIN_TURN_SPEED_RAD_S = 0.1
TURN_GAP_S = 0.2  # turns closer than this are one turn


@dataclass(frozen=True)
class Observation:
    """Evidence of one skill: when, which hand, what kind, and the object it went to or pushed onto."""

    t_s: float
    end_s: float
    robot: str
    kind: Kind
    near: str | None = None
    toward_context: bool | None = None  # force skills: the hand pushed down onto `near`
    along: tuple[float, float, float] | None = None  # force skills: read the resistance along this (None: the motion)


@dataclass(frozen=True)
class RecognizedStep:
    skill: GroundedSkill
    observation: Observation | None  # None: inferred to fill a gap


def acting_hands(states: list[ObservedState]) -> list[str]:
    """Robots whose grasp changes over the states and that hold nothing at the start; a hand that already holds
    something when the demonstration starts holds it as set-up (the cable's leader carries the cable, and takes it
    again further along when it runs short: that regrasp is part of its carry, not a skill of the domain's one
    grasping hand). Failing those, the robots whose grasp changes; failing those, all robots."""
    robots = sorted(states[0].hands) if states else []
    changing = [r for r in robots if len({s.hands[r].holding for s in states}) > 1]
    empty_at_start = [r for r in changing if not states[0].hands[r].holding]
    return empty_at_start or changing or robots


HELD_STATUSES = ("grasped", "under_linear_force", "under_torque")


def _held(hand: HandState) -> bool:
    """Whether the hand holds something: its tactile status says so where there is one, else its gripper."""
    return hand.holding if hand.status is None else hand.status in HELD_STATUSES


def motion_pieces(hand: Track) -> list[tuple[float, float, bool]]:
    """(start_s, end_s, downward) for each stretch of the track moving one way: down, or across the table.

    A hand pressing on something stiff moves in small steps with stops between (a compliant hand pushing a cable
    into a C clip descends about 2 mm in jerks): stops are skipped, steps of the same way are joined, a step of
    under MIN_STEP_M the other way does not interrupt them, and the joined piece counts if it moved MIN_PIECE_M."""
    if len(hand.t_s) < 3:
        return []
    v = np.gradient(hand.position_m, hand.t_s, axis=0)
    speed = np.linalg.norm(v, axis=1)
    labels = np.where(speed < MIN_SPEED_M_S, 0, np.where(-v[:, 2] > 0.7 * speed, 2, 1))  # 0 still, 1 across, 2 down
    groups = [list(g) for label, g in itertools.groupby(range(len(labels)), key=lambda i: labels[i]) if label]
    steps = [(g[0], g[-1], bool(labels[g[0]] == 2)) for g in groups]
    for least in (MIN_STEP_M, MIN_PIECE_M):  # join across jitter, then across short steps the other way
        joined: list[tuple[int, int, bool]] = []
        for i, j, down in steps:
            if float(np.linalg.norm(hand.position_m[j] - hand.position_m[i])) < least:
                continue
            if joined and joined[-1][2] == down:
                joined[-1] = (joined[-1][0], j, down)
            else:
                joined.append((i, j, down))
        steps = joined
    return [(float(hand.t_s[i]), float(hand.t_s[j]), down) for i, j, down in steps]


def turns(hand: Track) -> list[tuple[float, float]]:
    """(start_s, end_s) of each stretch of the track turning faster than MIN_TURN_SPEED_RAD_S, at least
    MIN_TURN_RAD in all (pauses under TURN_GAP_S joined); a turn ends where its speed falls below half its median,
    not where the hand has coasted to rest after the stop."""
    if len(hand.t_s) < 3:
        return []
    rotation = Rotation.from_quat(hand.quat_wxyz, scalar_first=True)
    step = np.linalg.norm((rotation[1:] * rotation[:-1].inv()).as_rotvec(), axis=1)
    speed = step / np.maximum(np.diff(hand.t_s), 1e-9)
    spans: list[list[float]] = []  # [start_s, end_s, angle_rad]
    for on, group in itertools.groupby(range(len(speed)), key=lambda i: bool(speed[i] > MIN_TURN_SPEED_RAD_S)):
        idx = np.array(list(group))
        if not on:
            continue
        last = idx[speed[idx] >= 0.5 * float(np.median(speed[idx]))][-1]
        start, end, angle = float(hand.t_s[idx[0]]), float(hand.t_s[last + 1]), float(step[idx].sum())
        if spans and start - spans[-1][1] < TURN_GAP_S:
            spans[-1][1:] = [end, spans[-1][2] + angle]
        else:
            spans.append([start, end, angle])
    return [(start, end) for start, end, angle in spans if angle >= MIN_TURN_RAD]


def _held_spans(states: list[ObservedState], robot: str, end_s: float) -> list[tuple[float, float]]:
    """(start_s, end_s) of each stretch between consecutive states over which the robot holds something."""
    spans: list[tuple[float, float]] = []
    for k in range(1, len(states)):
        if not _held(states[k].hands[robot]):
            continue
        until = states[k + 1].t_s if k + 1 < len(states) else end_s
        if spans and spans[-1][1] == states[k].t_s:
            spans[-1] = (spans[-1][0], until)
        else:
            spans.append((states[k].t_s, until))
    return spans


def _turn_observations(
    states: list[ObservedState],
    acting: list[str],
    end_s: float,
    tracks: Callable[[str, float, float], Track],
    scene: Scene | None,
) -> list[Observation]:
    """A torque observation for each turn of an acting hand while it holds, at the object it turns at."""
    found = []
    for robot in acting:
        for start_s, until_s in _held_spans(states, robot, end_s):
            for t0, t1 in turns(tracks(robot, start_s, until_s)):
                found.append(
                    Observation(t0, t1, robot, "torque", nearest_object(scene, tracks(robot, t0, t1).position_m[-1]))
                )
    return found


def _until(states: list[ObservedState], k: int, robot: str, end_s: float) -> float:
    """When the robot's own state at `states[k]` ends: the next state where its status or grasp differs (a key
    timestamp of the other hand does not end it), else `end_s`."""
    here = states[k].hands[robot]
    for later in states[k + 1 :]:
        hand = later.hands[robot]
        if (hand.status, _held(hand)) != (here.status, _held(here)):
            return later.t_s
    return end_s


def _carry(
    states: list[ObservedState], k: int, robot: str, tracks: Callable[[str, float, float], Track], scene: Scene | None
) -> tuple[float, float]:
    """(start_s, end_s) of the motion that brought a holding hand from the object it was at (or none) to the one it
    is at in `states[k]`: the hand's motion pieces since it last was at the old object (since the run of held
    states at the old place began, when it was at none); the carry happens long before the other hand's next event
    shows where it went."""
    old = states[k - 1].hands[robot].near
    j = k - 1
    while j > 0 and _held(states[j - 1].hands[robot]) and states[j - 1].hands[robot].near == old:
        j -= 1
    hand = tracks(robot, states[j].t_s, states[k].t_s)
    left_s = hand.t_s[0]
    if old is not None:
        there = [i for i, p in enumerate(hand.position_m) if nearest_object(scene, p) == old]
        left_s = hand.t_s[there[-1]] if there else left_s
    pieces = [p for p in motion_pieces(hand) if p[1] > left_s]
    return (pieces[0][0], pieces[-1][1]) if pieces else (states[k].t_s, states[k].t_s)


def _force_follows(states: list[ObservedState], k: int, robot: str, until_s: float, forces: tuple[str, ...]) -> bool:
    """Whether the robot's state that ends at `until_s` gives way to another of its force statuses `forces` (a peg
    pressed onto a board, still, before it is swept across it under a twist)."""
    later = next((s for s in states[k + 1 :] if s.t_s >= until_s), None)
    return later is not None and later.hands[robot].status in forces


def _arrival(
    states: list[ObservedState], k: int, robot: str, until_s: float, tracks: Callable[[str, float, float], Track]
) -> tuple[float, float, bool]:
    """The piece of a force the hand holds still under: a push down that brought the hand there (a peg pushed home
    until it bottoms) is the push, from where that motion began; else the force itself, across the table."""
    pieces = motion_pieces(tracks(robot, states[k - 1].t_s, states[k].t_s))
    if pieces and pieces[-1][2]:
        return (pieces[-1][0], until_s, True)
    return (states[k].t_s, until_s, False)


def observations(
    states: list[ObservedState],
    end_s: float,
    tracks: Callable[[str, float, float], Track],
    scene: Scene | None,
    torque_skills: bool = True,
) -> list[Observation]:
    """Observations between consecutive abstract states (see the module docstring); `states[0]` is the start. Each
    observation lasts until the hand's own state changes. Without `torque_skills` (a library none of whose skills
    shows torque) a torque status is a linear force's: the pads twist under a force that acts off their centre, as
    on a held peg's tip dragged across a board."""
    acting = acting_hands(states)
    turned = _turn_observations(states, acting, end_s, tracks, scene)
    found: list[Observation] = list(turned)
    forces = ("under_linear_force",) if torque_skills else ("under_linear_force", "under_torque")
    still: set[str] = set()  # robots whose still force the next force status carries on
    for k in range(1, len(states)):
        before, now = states[k - 1], states[k]
        for robot, hand in sorted(now.hands.items()):
            prev = before.hands[robot]
            until = _until(states, k, robot, end_s)
            held, held_before = _held(hand), _held(prev)
            if robot in acting and held != held_before:
                found.append(Observation(now.t_s, until, robot, "grasp" if held else "release", hand.near))
            if held and held_before and hand.near is not None and hand.near != prev.near:
                start, stop = _carry(states, k, robot, tracks, scene) if robot not in acting else (now.t_s, until)
                found.append(Observation(start, stop, robot, "move", hand.near))
            if robot not in acting or not held or hand.status == prev.status:
                continue
            if hand.status == "under_torque" and torque_skills:
                if not any(o.robot == robot and o.t_s - TURN_GAP_S <= now.t_s <= o.end_s for o in turned):
                    found.append(Observation(now.t_s, until, robot, "torque", hand.near))
            elif hand.status in forces:
                along = None
                pieces = motion_pieces(tracks(robot, now.t_s, until))
                if not pieces and _force_follows(states, k, robot, until, forces):
                    still.add(robot)
                    continue
                if not pieces:
                    pieces = [_arrival(states, k, robot, until, tracks)]
                elif hand.status == "under_torque":  # a twist is one skill's load, named by the motion it began with
                    began = motion_direction(tracks(robot, pieces[0][0], pieces[0][1]))  # a piece moved >= 1 mm
                    along = tuple(float(v) for v in began)  # type: ignore[union-attr]
                    pieces = [(now.t_s, until, pieces[0][2])]
                if robot in still:  # the load that began still goes on here: the skill's load changed now
                    still.discard(robot)
                    pieces[0] = (now.t_s, *pieces[0][1:])
                for i, (start, end, down) in enumerate(pieces):
                    near = nearest_object(scene, tracks(robot, start, end).position_m[-1]) if down else None
                    lasts = pieces[i + 1][0] if i + 1 < len(pieces) else until  # the force holds on after the motion
                    found.append(Observation(start, lasts, robot, "force", near, down, along))
    return sorted(found, key=lambda o: o.t_s)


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


def grounded_actions(domain: Domain, problem: Problem) -> list[GroundedSkill]:
    """Every grounding of every action with the problem's objects, type-checked."""
    out = []
    for action in domain.actions:
        choices = [[n for n, t in problem.objects if domain.is_subtype(t, p.type)] for p in action.parameters]
        for args in itertools.product(*choices):
            out.append(GroundedSkill(action.name, tuple(args)))
    return out


class _Stepper:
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


def _at_hand(step: GroundedSkill, observation: Observation, state: frozenset[Atom]) -> int:
    """Preference rank: 0 the skill's target is at the object the hand is at (a cap set on the bottle), 1 it is that
    object, 2 neither."""
    near = observation.near
    if near is not None and Atom("at", (step.args[0], near)) in state:
        return 0
    return 1 if step.args[0] == near else 2


def recognize(
    domain: Domain, problem: Problem, library: type[SkillLibrary], observed: list[Observation]
) -> list[RecognizedStep]:
    """The skill sequence that explains the observations in order, gaps filled by the shortest skill sequences."""
    stepper = _Stepper(domain, problem)
    kinds = skill_kinds(library)
    state = problem.init
    steps: list[RecognizedStep] = []
    for obs in observed:
        options = sorted(candidates(obs, kinds, domain, stepper.bound), key=lambda c: _at_hand(c, obs, state))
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
    """Preconditions taught by the order of skills in the sequence (rule 4 of the module docstring)."""
    stepper = _Stepper(domain, problem)
    learned = []
    for action in domain.actions:
        at = [i for i, s in enumerate(sequence) if s.name == action.name]
        for variant, group in _follower_groups(sequence, at, variant_of):
            previous = sequence[group[0] - 1].name
            for literal in _lifted_effects(domain, sequence, group, action):
                if literal in action.precondition or _implied(stepper, sequence, group, action, literal):
                    continue
                which = f"'{action.name}' into a '{variant}' {action.context.type}" if variant else f"'{action.name}'"  # type: ignore[union-attr]
                learned.append(LearnedPrecondition(
                    action=action.name, literal=literal.to_pddl(), variant=variant,
                    evidence=f"each of the {len(group)} {which} in the demonstration directly follows '{previous}', "
                             f"whose effect {literal.to_pddl()} it then finds",
                ))  # fmt: skip
    return learned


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
    """Positive effects of the preceding skill, written over `action`'s parameters, common to every occurrence."""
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
    return sorted(common or (), key=lambda lit: lit.to_pddl())


def _implied(stepper: _Stepper, sequence: list[GroundedSkill], at: list[int], action: Action, literal: Literal) -> bool:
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


def _touching(stepper: _Stepper, atom: Atom) -> tuple[frozenset, frozenset]:
    adds, deletes = set(), set()
    for step, (action, binding) in stepper.bound.items():
        for lit in action.effect:
            if lit.ground(binding).atom == atom:
                (adds if lit.positive else deletes).add(step)
    return frozenset(adds), frozenset(deletes)
