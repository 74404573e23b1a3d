"""The evaluator's reference model: would a planned skill sequence accomplish the task if every skill succeeded?

It encodes the physical needs of each task that no reasoner sees (the reasoners only see the library's declared
domain and the demonstration), and judges the PLANNED sequence, not the reasoner's domain:

- cable, per goal clip in goal order: carried over by the leader (`move_object`), grasped by the follower
  (`grasp`), stretched (`stretch`), inserted (`insert`), released (`release`); the leader can carry the cable only
  while the follower has let go, and a slack cable does not seat (after the last clip the task state is reached
  whether or not the follower lets go, so a final release is not required);
- cap, per goal cap in goal order (inner before outer): grasped, moved onto the bottle (a neck takes one loose cap
  at a time, the outer cap goes over a seated inner cap), tightened, over as many strokes as the plan gives
  (release, grasp, tighten again); the hand holds one cap at a time.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from lemmo.errors import LemmoError
from lemmo.scene.model import Scene


@dataclass(frozen=True)
class Step:
    """One planned skill, as the reference model reads it."""

    skill: str
    target: str
    context: str | None = None

    def __str__(self) -> str:
        return f"({' '.join([self.skill, self.target] + ([self.context] if self.context else []))})"


@dataclass(frozen=True)
class Judgement:
    """Whether the plan is reasonable and, if not, the first step that breaks it (index and why)."""

    reasonable: bool
    reason: str = ""
    step: int | None = None


class _Unreasonable(Exception):
    pass


def _need(ok: bool, why: str) -> None:
    if not ok:
        raise _Unreasonable(why)


def _cable(scene: Scene, steps: Sequence[Step]) -> None:
    goals = scene.goal_order
    over: str | None = None  # the clip the cable was carried over and not yet inserted in
    grasped = stretched = False
    inserted: list[str] = []
    for s in steps:
        if s.skill == "move_object":
            _need(s.context in goals, f"the cable is carried to '{s.context}', not a goal clip")
            _need(not grasped, "the leader carries the cable on while the follower still holds it")
            over, stretched = s.context, False
        elif s.skill == "grasp":
            _need(over is not None, "the follower grasps the cable before it was carried over a clip")
            _need(not grasped, "the follower grasps the cable it already holds")
            grasped = True
        elif s.skill == "stretch":
            _need(grasped, "stretch without the follower holding the cable")
            stretched = True
        elif s.skill == "insert":
            _need(s.context == over, f"insert at '{s.context}', but the cable was carried over '{over}'")
            _need(grasped, f"insert at '{s.context}' without the follower holding the cable")
            _need(stretched, f"insert at '{s.context}' without a stretch: a slack cable does not seat")
            expected = goals[len(inserted)] if len(inserted) < len(goals) else None
            _need(s.context == expected, f"insert at '{s.context}' where the goal order needs '{expected}' next")
            inserted.append(s.context)
            over = None
        elif s.skill == "release":
            _need(grasped, "release while the follower holds nothing")
            grasped = stretched = False
        else:
            raise _Unreasonable(f"'{s.skill}' is no skill of the cable task")
    missing = [c for c in goals if c not in inserted]
    _need(not missing, f"the plan ends with {', '.join(missing)} not inserted")


def _cap(scene: Scene, steps: Sequence[Step]) -> None:
    goals = scene.goal_order
    bottles = {b.name for b in scene.of_type("bottle")}
    held: str | None = None
    loose_on_neck: str | None = None
    tight: list[str] = []
    for s in steps:
        if s.skill == "grasp":
            _need(held is None, f"grasp '{s.target}' while holding '{held}'")
            held = s.target
        elif s.skill == "release":
            _need(held == s.target, f"release '{s.target}', which the hand does not hold")
            held = None
        elif s.skill == "move_object":
            _need(s.context in bottles, f"'{s.target}' is moved to '{s.context}', not the bottle")
            _need(held == s.target, f"move '{s.target}' without holding it")
            _need(s.target not in tight and s.target != loose_on_neck, f"'{s.target}' is already on the bottle")
            _need(loose_on_neck is None, f"'{s.target}' onto a neck that still carries the loose '{loose_on_neck}'")
            expected = goals[len(tight)] if len(tight) < len(goals) else None
            _need(s.target == expected, f"'{s.target}' goes onto the bottle where '{expected}' must be seated next")
            loose_on_neck = s.target
        elif s.skill == "tighten":
            _need(held == s.target, f"tighten '{s.target}' without holding it")
            if s.target in tight:
                continue  # a further stroke on a seated cap changes nothing
            _need(s.target == loose_on_neck, f"tighten '{s.target}', which is not on the bottle")
            tight.append(s.target)
            loose_on_neck = None
        else:
            raise _Unreasonable(f"'{s.skill}' is no skill of the cap task")
    missing = [c for c in goals if c not in tight]
    _need(not missing, f"the plan ends with {', '.join(missing)} not tightened")


_TASKS = {"cable": _cable, "cap": _cap}

# Returns that a task's plan expects while it runs, so they are no error: a cap stroke that ends before the cap
# seats ("condition never met"), after which the plan goes on with release, grasp and another stroke.
EXPECTED_RETURNS: dict[str, frozenset[tuple[str, str]]] = {
    "cable": frozenset(),
    "cap": frozenset({("tighten", "condition_never_met")}),
}


def judge(scene: Scene, steps: Sequence[Step]) -> Judgement:
    """Judge a planned sequence against the task's physical needs, assuming every skill succeeds."""
    check = _TASKS.get(scene.task)
    if check is None:
        raise LemmoError(f"task: '{scene.task}' has no reference model; expected one of {', '.join(_TASKS)}")
    if not steps:
        return Judgement(False, "the plan is empty")
    counted = _Counted(steps)
    try:
        check(scene, counted)
    except _Unreasonable as why:
        return Judgement(False, str(why), counted.at)
    return Judgement(True)


class _Counted(list):
    """The steps, remembering which one is being judged (for the Judgement's `step`)."""

    def __init__(self, steps: Sequence[Step]):
        super().__init__(steps)
        self.at: int | None = None

    def __iter__(self):
        for i, step in enumerate(super().__iter__()):
            self.at = i
            yield step
        self.at = None
