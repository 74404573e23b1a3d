"""The cable task's ground truth, for evaluation only: which clips the cable is seated in, and the reference model.

Reference model, per goal clip in goal order: carried over by the leader (`move_object`), grasped by the follower
(`grasp`), stretched (`stretch`), inserted (`insert`), released (`release`); the leader can carry the cable only
while the follower has let go, and a slack cable does not seat (after the last clip the task state is reached
whether or not the follower lets go, so a final release is not required).
"""

from __future__ import annotations

from collections.abc import Sequence

from lemmo.eval.reference import Step, Unreasonable, need
from lemmo.scene.model import Scene
from lemmo.sim.outcome import TaskOutcome


def outcome(world, scene: Scene) -> TaskOutcome:
    """Per goal clip, whether the cable is seated in it (`CableWorld.seated`)."""
    seated = world.seated()
    return TaskOutcome(scene.task, {clip: bool(seated[clip]) for clip in scene.goal_order})


def reference(scene: Scene, steps: Sequence[Step]) -> None:
    goals = scene.goal_order
    over: str | None = None  # the clip the cable was carried over and not yet inserted in
    grasped = stretched = False
    inserted: list[str] = []
    for s in steps:
        if s.skill == "move_object":
            need(s.context in goals, f"the cable is carried to '{s.context}', not a goal clip")
            need(not grasped, "the leader carries the cable on while the follower still holds it")
            over, stretched = s.context, False
        elif s.skill == "grasp":
            need(over is not None, "the follower grasps the cable before it was carried over a clip")
            need(not grasped, "the follower grasps the cable it already holds")
            grasped = True
        elif s.skill == "stretch":
            need(grasped, "stretch without the follower holding the cable")
            stretched = True
        elif s.skill == "insert":
            need(s.context == over, f"insert at '{s.context}', but the cable was carried over '{over}'")
            need(grasped, f"insert at '{s.context}' without the follower holding the cable")
            need(stretched, f"insert at '{s.context}' without a stretch: a slack cable does not seat")
            expected = goals[len(inserted)] if len(inserted) < len(goals) else None
            need(s.context == expected, f"insert at '{s.context}' where the goal order needs '{expected}' next")
            inserted.append(s.context)
            over = None
        elif s.skill == "release":
            need(grasped, "release while the follower holds nothing")
            grasped = stretched = False
        else:
            raise Unreasonable(f"'{s.skill}' is no skill of the cable task")
    missing = [c for c in goals if c not in inserted]
    need(not missing, f"the plan ends with {', '.join(missing)} not inserted")
