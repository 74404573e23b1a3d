"""The peg task's ground truth, for evaluation only: which holes hold their peg at the bottom, and the reference
model.

Reference model, per goal hole in goal order: its peg grasped, moved over that hole, searched for there where the
hole is tight, inserted, released; the hand holds one peg at a time.
"""

from __future__ import annotations

from collections.abc import Sequence

from lemmo.eval.reference import Step, Unreasonable, need
from lemmo.scene.model import Scene
from lemmo.sim.outcome import TaskOutcome


def outcome(world, scene: Scene) -> TaskOutcome:
    """Per goal hole, whether its peg is in it and bottomed, and how deep its peg's tip is below the board top (m)."""
    seated = world.seated()
    states = world.peg_states()
    return TaskOutcome(
        scene.task,
        {hole: bool(seated[hole]) for hole in scene.goal_order},
        {"depth_m": {h: float(states[scene.object(h).peg]["depth_m"]) for h in scene.goal_order}},
    )


def reference(scene: Scene, steps: Sequence[Step]) -> None:
    goals = scene.goal_order
    held: str | None = None
    over: tuple[str, str] | None = None
    searched: set[tuple[str, str]] = set()
    done: list[str] = []
    for s in steps:
        if s.skill == "grasp":
            need(held is None, f"grasp '{s.target}' while holding '{held}'")
            held = s.target
        elif s.skill == "release":
            need(held == s.target, f"release '{s.target}', which the hand does not hold")
            held, over = None, None
        elif s.skill == "move_object":
            need(held == s.target, f"move '{s.target}' without holding it")
            expected = goals[len(done)] if len(done) < len(goals) else None
            need(s.context == expected, f"'{s.target}' is carried to '{s.context}' where '{expected}' is next")
            need(scene.object(s.context).peg == s.target, f"'{s.target}' is not the peg of '{s.context}'")
            over = (s.target, s.context)
        elif s.skill == "search":
            need(over is not None and over[0] == s.target, f"search with '{s.target}', which is over no hole")
            searched.add(over)
        elif s.skill == "insert":
            need(over == (s.target, s.context), f"insert '{s.target}' into '{s.context}' without carrying it there")
            if scene.object(s.context).kind == "tight":
                need(over in searched, f"'{s.target}' pushed straight into the tight '{s.context}' without a search")
            done.append(s.context)
            over = None
        else:
            raise Unreasonable(f"'{s.skill}' is no skill of the peg task")
    missing = [h for h in goals if h not in done]
    need(not missing, f"the plan ends with {', '.join(missing)} without its peg")
