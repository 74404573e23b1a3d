"""Table I's cap row: one cap grasped, set on the bottle and tightened stroke by stroke under the condition judged."""

from __future__ import annotations

import math

from lemmo.eval.benchmark import ConditionRow
from lemmo.eval.table1 import ConditionSpec, ConditionTrial, row_condition
from lemmo.sim.sim_robot import SimRobot
from lemmo.tasks.cap.scene import CAP_YAW_DEG, random_cap_scene
from lemmo.tasks.cap.skills import CapSkillLibrary, TightenParams
from lemmo.tasks.cap.threads import ThreadSpec
from lemmo.tasks.cap.world import build_world


def max_strokes(max_angle_rad: float) -> int:
    """Tighten strokes a cap trial may make: enough for the farthest cap of the range (CAP_YAW_DEG back to its
    thread start, then the thread's run to the seat: 2 pi) at `max_angle_rad` a stroke, and one more for the angle
    the wrist's compliance loses (a 1.5 rad stroke turns the cap about 1.44 rad). 1.5 rad strokes: 6; a cap 176 deg
    from its thread start takes 5."""
    farthest_rad = math.radians(CAP_YAW_DEG[1]) + ThreadSpec.run_rad
    return math.ceil(farthest_rad / max_angle_rad) + 1


def cap_trial(spec: ConditionSpec, row: ConditionRow) -> ConditionTrial:
    """One cap at a random position and 30-180 deg from its thread start: grasp, onto the bottle, then tighten
    strokes (release, grasp, tighten again after a stroke that ends unseated) up to `max_strokes`, so a trial
    judges the condition, not the number of strokes."""
    scene = random_cap_scene(spec.seed, roles=("inner",))
    cap, bottle = scene.goal_order[0], scene.of_type("bottle")[0].name
    world = build_world(scene, spec.seed)
    library = CapSkillLibrary(SimRobot(world), scene)
    condition = row_condition(spec, "tighten")
    library.set_condition("tighten", condition)
    returns: list[str] = []

    def run(skill: str, *args: str):
        if skill == "tighten":
            condition.reset()
        result = library.run(skill, *args, **spec.params.get(skill, {}))
        returns.append(f"{skill}: {result.outcome.value}")
        return result

    ok = run("grasp", cap).ok and run("move_object", cap, bottle).ok
    stroke = run("tighten", cap, bottle) if ok else None
    strokes = max_strokes(spec.params.get("tighten", {}).get("max_angle_rad", TightenParams.max_angle_rad))
    for _ in range(strokes - 1):
        if stroke is None or stroke.outcome.value != "condition_never_met":
            break
        if not (run("release", cap).ok and run("grasp", cap).ok):
            stroke = None
            break
        stroke = run("tighten", cap, bottle)
    seated = bool(world.seated()[cap])
    return ConditionTrial(
        row=spec.row,
        version=spec.version,
        index=spec.index,
        success=bool(stroke and stroke.ok) and seated,
        returns=returns,
        seated=seated,
    )
