"""The cap task's ground truth, for evaluation only: which caps are seated and how tight, and the reference model.

Reference model, per goal cap in goal order (inner before outer): grasped, moved onto the bottle (a neck takes one
loose cap at a time, the outer cap goes over a seated inner cap), tightened, over as many strokes as the plan gives
(release, grasp, tighten again); the hand holds one cap at a time.
"""

from __future__ import annotations

from collections.abc import Sequence

from lemmo.eval.reference import Step, Unreasonable, need
from lemmo.scene.model import Scene
from lemmo.sim.outcome import TaskOutcome


def outcome(world, scene: Scene) -> TaskOutcome:
    """Per goal cap, whether it is turned down onto its seat, and the torque to turn it on now (N*m)."""
    states = world.cap_states()
    return TaskOutcome(
        scene.task,
        {cap: bool(states[cap]["seated"]) for cap in scene.goal_order},
        {"final_torque_nm": {cap: float(states[cap]["final_torque_nm"]) for cap in scene.goal_order}},
    )


def reference(scene: Scene, steps: Sequence[Step]) -> None:
    goals = scene.goal_order
    bottles = {b.name for b in scene.of_type("bottle")}
    held: str | None = None
    loose_on_neck: str | None = None
    tight: list[str] = []
    for s in steps:
        if s.skill == "grasp":
            need(held is None, f"grasp '{s.target}' while holding '{held}'")
            held = s.target
        elif s.skill == "release":
            need(held == s.target, f"release '{s.target}', which the hand does not hold")
            held = None
        elif s.skill == "move_object":
            need(s.context in bottles, f"'{s.target}' is moved to '{s.context}', not the bottle")
            need(held == s.target, f"move '{s.target}' without holding it")
            need(s.target not in tight and s.target != loose_on_neck, f"'{s.target}' is already on the bottle")
            need(loose_on_neck is None, f"'{s.target}' onto a neck that still carries the loose '{loose_on_neck}'")
            expected = goals[len(tight)] if len(tight) < len(goals) else None
            need(s.target == expected, f"'{s.target}' goes onto the bottle where '{expected}' must be seated next")
            loose_on_neck = s.target
        elif s.skill == "tighten":
            need(held == s.target, f"tighten '{s.target}' without holding it")
            if s.target in tight:
                continue  # a further stroke on a seated cap changes nothing
            need(s.target == loose_on_neck, f"tighten '{s.target}', which is not on the bottle")
            tight.append(s.target)
            loose_on_neck = None
        else:
            raise Unreasonable(f"'{s.skill}' is no skill of the cap task")
    missing = [c for c in goals if c not in tight]
    need(not missing, f"the plan ends with {', '.join(missing)} not tightened")
