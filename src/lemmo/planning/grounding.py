"""From grounded skills to plan steps: object poses from the scene, parameters and conditions from the
demonstration task plan.

Parameters P of a step are the ones the demonstration task plan recorded for the first demonstrated step of the
same skill (the demonstrated way of doing it), with the planner's overrides, checked against the skill's declaration
(each value's type and range, `SkillLibrary.param_problems`). The condition variant
of a step is its contextual object's `kind` (a clip's U or C) where the skill has conditions per variant.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable
from typing import Any

from lemmo.errors import field_part, join_problems
from lemmo.pddl.grounded import GroundedSkill
from lemmo.planning.errors import PlanError
from lemmo.planning.plan import ObjectPose, PlanStep, StepCondition
from lemmo.reasoning.demo_plan import DemoTaskPlan
from lemmo.scene.model import Scene
from lemmo.skills.library import SkillError, SkillLibrary


def object_pose(scene: Scene, name: str) -> ObjectPose | None:
    """The pose of a placed object; None for one without a position (the cable: the leader holds it)."""
    obj = scene.object(name)
    if not hasattr(obj, "position"):
        return None
    return ObjectPose(position_m=[float(v) for v in obj.position], yaw_rad=math.radians(obj.yaw_deg))


def variant_of(
    library: type[SkillLibrary], demo_plan: DemoTaskPlan, scene: Scene, skill: str, context: str | None
) -> str:
    """The condition variant a step uses: its contextual object's kind where the skill has per-kind conditions."""
    kind = getattr(scene.object(context), "kind", None) if context else None
    if kind is None:
        return ""
    variants = set(library.spec(skill).success) | {c.variant for c in demo_plan.conditions if c.skill == skill}
    return kind if kind in variants else ""


def demonstrated_params(library: type[SkillLibrary], demo_plan: DemoTaskPlan, skill: str) -> dict[str, Any]:
    """Parameters of the first demonstrated step of `skill`; PlanError for a name the skill does not take."""
    step = next((s for s in demo_plan.steps if s.skill == skill), None)
    if step is None:
        return {}
    known = {f.name for f in dataclasses.fields(library.spec(skill).params_type)}
    unknown = sorted(set(step.params) - known)
    if unknown:
        raise PlanError(
            f"demonstration task plan: steps of '{skill}' set parameter(s) {unknown}, which the skill "
            f"does not take (parameters: {sorted(known)})"
        )
    return dict(step.params)


def attached_condition(demo_plan: DemoTaskPlan, skill: str, variant: str) -> StepCondition | None:
    """The learned condition for the step (its active version), or None where the library's default stays."""
    learned = demo_plan.condition(skill, variant)
    if learned is None:
        return None
    active = learned.active
    return StepCondition(
        skill=skill,
        variant=learned.variant,
        signal=learned.signal,
        source=active.source,
        thresholds=dict(active.thresholds),
        version="updated" if learned.updated else "initial",
        arming=learned.arming,
    )


def ground_steps(
    library: type[SkillLibrary],
    demo_plan: DemoTaskPlan,
    scene: Scene,
    plan: Iterable[GroundedSkill],
    params: dict[int, dict[str, Any]] | None = None,
) -> list[PlanStep]:
    """Plan steps for grounded skills (already validated against the domain); `params` adds per-step overrides."""
    steps = []
    for i, grounded in enumerate(plan):
        target, context = grounded.args[0], (grounded.args[1] if len(grounded.args) > 1 else None)
        variant = variant_of(library, demo_plan, scene, grounded.name, context)
        merged = {**demonstrated_params(library, demo_plan, grounded.name), **(params or {}).get(i, {})}
        _check_params(library, i, grounded.name, merged)
        steps.append(
            PlanStep(
                skill=grounded.name,
                target=target,
                context=context,
                variant=variant,
                params=merged,
                target_pose=object_pose(scene, target),
                context_pose=object_pose(scene, context) if context else None,
                condition=attached_condition(demo_plan, grounded.name, variant),
            )
        )
    return steps


def _check_params(library: type[SkillLibrary], index: int, skill: str, values: dict[str, Any]) -> None:
    try:
        problems = library.param_problems(skill, values)
    except SkillError as err:  # a name the skill does not take
        raise PlanError(f"steps.{index} ({skill}): {err}") from None
    if problems:
        raise PlanError(join_problems(problems, lambda p: f"steps.{index}.params.{field_part(p[0])} ({skill}): {p[1]}"))
