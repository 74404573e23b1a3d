"""The Plan (JSON): a new scene's grounded skills with their parameters, object poses and learned conditions.

A planner writes it from a demonstration task plan and a scene; the executor runs it. Every plan in a file was
validated against its domain from the scene's initial state before it was written. A plan carries the whole
demonstration task plan it was made from, and the planner's settings, so that executing it from the file re-plans
exactly as the planner that made it would (recovery cycles, demonstrated parameters, both condition versions).
"""

from __future__ import annotations

import math
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from lemmo import __version__
from lemmo.errors import LemmoError, field_part, join_problems
from lemmo.pddl.grounded import GroundedSkill
from lemmo.planning.errors import PlanError
from lemmo.reasoning.demo_plan import ConditionArming, DemoTaskPlan
from lemmo.scene.model import Scene
from lemmo.utils.atomic import write_text_atomic
from lemmo.utils.jsonio import read_json_model

if TYPE_CHECKING:
    from lemmo.skills.library import SkillLibrary

PLAN_VERSION = 2
POSE_TOLERANCE_M = 0.001  # a plan's object poses must match the scene it runs in to within this


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid")


class ObjectPose(_Model):
    """Where a placed scene object stands (table frame)."""

    position_m: list[float] = Field(min_length=3, max_length=3)
    yaw_rad: float


class StepCondition(_Model):
    """The learned success condition attached to a step: sandbox source and the thresholds it uses."""

    skill: str
    variant: str = ""
    signal: str
    source: str
    thresholds: dict[str, float] = Field(default_factory=dict)
    version: Literal["updated", "initial"] = Field(description="'initial' when the F/T update gave none (group C)")
    arming: ConditionArming | None = Field(default=None, description="the learned arming; None: the default")


class PlanStep(_Model):
    """One grounded skill: target, contextual object, their poses, parameters P and success condition C_s."""

    skill: str
    target: str
    context: str | None = None
    variant: str = Field(default="", description="the condition variant, e.g. the clip kind")
    params: dict[str, Any] = Field(default_factory=dict, description="overrides of the skill's parameter defaults")
    target_pose: ObjectPose | None = None
    context_pose: ObjectPose | None = None
    condition: StepCondition | None = None

    def grounded(self) -> GroundedSkill:
        return GroundedSkill(self.skill, (self.target, *([self.context] if self.context else [])))

    def __str__(self) -> str:
        return self.grounded().to_pddl()


class PlanProvenance(_Model):
    reasoner: str = Field(description="'symbolic' or 'llm:MODEL'")
    engine: str | None = Field(default=None, description="the symbolic planner's engine (it re-plans with it too)")
    max_rounds: int | None = Field(default=None, ge=1, description="the LLM planner's answers checked per request")
    rounds: int = Field(default=1, description="planning rounds: 1 plus one per rejected answer")
    rejected: list[str] = Field(default_factory=list, description="the validator's reason for each rejected plan")
    duration_s: float = 0.0
    created_utc: str = Field(default_factory=lambda: datetime.now(UTC).isoformat(timespec="seconds"))
    lemmo_version: str = __version__


class Plan(_Model):
    """A validated plan for one scene."""

    version: Literal[2] = PLAN_VERSION
    task: str
    library: str
    scene_description: str = ""
    goal: list[str] = Field(description="goal atoms in the scene's order")
    domain_pddl: str
    steps: list[PlanStep]
    demonstration: DemoTaskPlan = Field(description="the demonstration task plan the plan was made from")
    provenance: PlanProvenance

    @model_validator(mode="after")
    def _made_from_its_demonstration(self) -> Plan:
        for field in ("task", "library"):
            ours, theirs = getattr(self, field), getattr(self.demonstration, field)
            if ours != theirs:
                raise ValueError(
                    f"demonstration.{field}: the plan is for '{ours}', its demonstration task plan for '{theirs}'"
                )
        return self

    def grounded(self) -> tuple[GroundedSkill, ...]:
        return tuple(step.grounded() for step in self.steps)

    def save(self, path: str | Path) -> Path:
        """Write the plan as indented JSON, atomically."""
        return write_text_atomic(path, self.model_dump_json(indent=2) + "\n")

    def check_scene(self, scene: Scene, source: str | Path | None = None) -> None:
        """PlanError unless `scene` is the scene this plan was made for: same task, objects and poses."""
        where = f"{source}: " if source else ""
        if scene.task != self.task:
            raise PlanError(f"{where}task: the plan is for a '{self.task}' task, the scene is a '{scene.task}' scene")
        for i, step in enumerate(self.steps):
            for role in ("target", "context"):
                name, pose = getattr(step, role), getattr(step, f"{role}_pose")
                if name is None:
                    continue
                try:
                    obj = scene.object(name)
                except KeyError:
                    raise PlanError(f"{where}steps.{i}.{role}: '{name}' is not an object of the scene") from None
                if pose is None:
                    continue
                moved = math.dist(pose.position_m, obj.position)
                turned = abs(math.remainder(pose.yaw_rad - math.radians(obj.yaw_deg), math.tau))
                if moved > POSE_TOLERANCE_M or turned > 1e-3:
                    raise PlanError(
                        f"{where}steps.{i}.{role}_pose: '{name}' stands at {obj.position} (yaw {obj.yaw_deg} deg) in "
                        f"the scene, the plan expected {pose.position_m} (yaw {math.degrees(pose.yaw_rad):.2f} deg): "
                        f"the plan was made for another scene"
                    )

    def check_params(self, library: type[SkillLibrary], source: str | Path | None = None) -> None:
        """PlanError unless every step's parameters are ones its skill declares, of their type and in their range
        (`SkillLibrary.param_problems`): checked before anything moves.

        Args:
            library: the library the plan runs with.
            source: the plan's file, named in the error (None: none).

        Raises:
            PlanError: naming the file, each bad step's parameter, its value and what was expected (the first
                `MAX_PROBLEMS`, the rest counted).
        """
        problems: list[str] = []
        for i, step in enumerate(self.steps):
            try:
                found = library.param_problems(step.skill, step.params)
            except LemmoError as err:  # a skill the library lacks, or a parameter its skill does not take
                problems.append(f"steps.{i}.params: {err}")
                continue
            problems += [f"steps.{i}.params.{field_part(name)} ({step.skill}): {problem}" for name, problem in found]
        if problems:
            raise PlanError(f"{source}: {join_problems(problems)}" if source else join_problems(problems))


def load_plan(path: str | Path) -> Plan:
    """Read a plan file; PlanError names the file and each bad field."""
    return read_json_model(path, Plan, PlanError, "a plan")
