"""The paper's Table I: success of skills under their learned success conditions, before and after the F/T update.

Rows: stretch + insert at a U clip, stretch + insert at a C clip (stretch cannot be judged alone, so it is judged
with the insert that follows, as in the paper), and tighten. "before" is each condition as first written (group C
keeps it), "after" the one updated on the demonstrated F/T signal. Each trial is a single clip (one cap) at a
random position (tighten: one cap, 30-180 deg from its thread start, grasped, set on the bottle and tightened
stroke by stroke), started as the simulator's insertion trials start (`lemmo.sim.cable_world.over_clip` with the
trials' hover and grip offsets: both hands hold the cable over the clip); the cable library's `stretch` then
`insert` run with the condition under test. A trial succeeds when both skills return success and the simulator
says the cable is seated: "met too early" (success returned, clip empty) and "force limit" (an error) both fail.
"""

from __future__ import annotations

import math
import time

import numpy as np
from pydantic import BaseModel, Field

from lemmo.errors import LemmoError
from lemmo.eval.world import check_task
from lemmo.reasoning.demo_plan import DemoTaskPlan
from lemmo.scene import random_cable_scene, random_cap_scene
from lemmo.scene.workspace import CAP_YAW_DEG

ROWS: dict[str, tuple[str, tuple[tuple[str, str], ...]]] = {  # row -> (task, (skill, variant) in order)
    "insert_U": ("cable", (("stretch", ""), ("insert", "U"))),
    "insert_C": ("cable", (("stretch", ""), ("insert", "C"))),
    "tighten": ("cap", (("tighten", ""),)),
}
VERSIONS = ("before", "after")


class ConditionSpec(BaseModel):
    """One condition trial: the row, the version, its index and seed, and the conditions' sources and thresholds."""

    row: str
    version: str
    index: int
    seed: int
    conditions: dict[str, str] = Field(description="'skill' or 'skill/variant' -> sandbox source")
    params: dict[str, dict] = Field(default_factory=dict, description="per skill, the demonstrated parameters")


class ConditionTrial(BaseModel):
    """How one condition trial ended."""

    row: str
    version: str
    index: int
    success: bool
    returns: list[str] = Field(default_factory=list, description="'skill: outcome' in order")
    seated: bool | None = None
    error: str | None = None
    wall_s: float = 0.0


def _key(skill: str, variant: str) -> str:
    return f"{skill}/{variant}" if variant else skill


def condition_text(demo_plan: DemoTaskPlan, row: str, version: str) -> tuple[str, dict[str, str]] | None:
    """The row's conditions in a version, as (display text, key -> source); None when the plan lacks one."""
    texts, sources = [], {}
    for skill, variant in ROWS[row][1]:
        learned = demo_plan.condition(skill, variant)
        chosen = None if learned is None else (learned.initial if version == "before" else learned.updated)
        if chosen is None:
            return None
        values = ", ".join(f"{k} = {v:.3g}" for k, v in chosen.thresholds.items())
        texts.append(f"{_key(skill, variant)}: {learned.signal} ({values})")
        sources[_key(skill, variant)] = chosen.source
    return "; ".join(texts), sources


def specs(demo_plan: DemoTaskPlan, rows: tuple[str, ...], trials: int, seed: int) -> list[ConditionSpec]:
    """The condition trials of each row and version; the same positions (seeds) before and after."""
    out = []
    for row in rows:
        if row not in ROWS:
            raise LemmoError(f"conditions: row '{row}' is unknown; expected one of {', '.join(ROWS)}")
        params = {s.skill: dict(s.params) for s in reversed(demo_plan.steps) if s.params}
        for version in VERSIONS:
            found = condition_text(demo_plan, row, version)
            if found is None:
                continue
            for i in range(trials):
                trial_seed = int(np.random.SeedSequence([seed, 7, list(ROWS).index(row), i]).generate_state(1)[0] % 2**31)
                out.append(ConditionSpec(row=row, version=version, index=i, seed=trial_seed, conditions=found[1], params=params))
    return out


def run_condition_trial(spec: ConditionSpec) -> ConditionTrial:
    """Run one condition trial (top-level, for worker processes and Ray). A failure is recorded, never raised."""
    task, chain = ROWS[spec.row]
    started = time.perf_counter()
    try:
        check_task(task)
        trial = _cap_trial(spec) if task == "cap" else _cable_trial(spec, chain)
    except Exception as err:  # noqa: BLE001 - recorded as this trial's failure
        trial = ConditionTrial(row=spec.row, version=spec.version, index=spec.index, success=False,
                               error=str(err) if isinstance(err, LemmoError) else f"{type(err).__name__}: {err}")
    return trial.model_copy(update={"wall_s": time.perf_counter() - started})


def _condition(spec: ConditionSpec, skill: str, variant: str = ""):
    from lemmo.reasoning.sandbox import compile_condition

    return compile_condition(spec.conditions[_key(skill, variant)], f"{skill}{'_' + variant if variant else ''}")


def max_strokes(max_angle_rad: float) -> int:
    """Tighten strokes a cap trial may make: enough for the farthest cap of the range (CAP_YAW_DEG back to its
    thread start, then the thread's run to the seat: 2 pi) at `max_angle_rad` a stroke, and one more for the angle
    the wrist's compliance loses (a 1.5 rad stroke turns the cap about 1.44 rad). 1.5 rad strokes: 6; a cap 176 deg
    from its thread start takes 5."""
    from lemmo.sim.threads import ThreadSpec

    farthest_rad = math.radians(CAP_YAW_DEG[1]) + ThreadSpec.run_rad
    return math.ceil(farthest_rad / max_angle_rad) + 1


def _cap_trial(spec: ConditionSpec) -> ConditionTrial:
    """One cap at a random position and 30-180 deg from its thread start: grasp, onto the bottle, then tighten
    strokes (release, grasp, tighten again after a stroke that ends unseated) up to `max_strokes`, so a trial
    judges the condition, not the number of strokes."""
    from lemmo.eval.world import sim_world
    from lemmo.sim.sim_robot import SimRobot
    from lemmo.skills.cap import CapSkillLibrary, TightenParams

    scene = random_cap_scene(spec.seed, roles=("inner",))
    cap, bottle = scene.goal_order[0], scene.of_type("bottle")[0].name
    world = sim_world(scene, spec.seed)
    library = CapSkillLibrary(SimRobot(world), scene)
    condition = _condition(spec, "tighten")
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
    return ConditionTrial(row=spec.row, version=spec.version, index=spec.index, success=bool(stroke and stroke.ok) and seated,
                          returns=returns, seated=seated)


def _cable_trial(spec: ConditionSpec, chain) -> ConditionTrial:
    from lemmo.sim.cable_world import CableWorld, over_clip, world_spec
    from lemmo.sim.sim_robot import SimRobot
    from lemmo.sim.trials import GRIP_OFFSET_M, HOVER_M
    from lemmo.skills.cable import CableSkillLibrary

    kind = chain[-1][1]
    scene = random_cable_scene(spec.seed, 1, kinds=[kind])
    clip = scene.goal_order[0]
    world = CableWorld(over_clip(world_spec(scene), clip, HOVER_M, GRIP_OFFSET_M, stretched=True), seed=spec.seed)
    library = CableSkillLibrary(SimRobot(world), scene)
    returns = []
    ok = True
    for skill, variant in chain:
        condition = _condition(spec, skill, variant)
        library.set_condition(skill, condition, variant)
        condition.reset()
        result = library.run(skill, "cable", clip if skill == "insert" else None, **spec.params.get(skill, {}))
        returns.append(f"{skill}: {result.outcome.value}")
        if not result.ok:
            ok = False
            break
    seated = bool(world.seated()[clip])
    return ConditionTrial(row=spec.row, version=spec.version, index=spec.index, success=ok and seated, returns=returns, seated=seated)
