"""The scene file (YAML): which objects stand where on the table, what the task is, and optional physics.

Field names are fixed (tools outside lemmo read them); see docs/formats.md.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from lemmo.scene.physics import PHYSICS_RANGES
from lemmo.scene.workspace import REACHABLE

Position = Annotated[list[float], Field(min_length=3, max_length=3, description="metres, table frame")]


class _Object(BaseModel):
    model_config = ConfigDict(extra="forbid")

    name: str = Field(pattern=r"^[A-Za-z][A-Za-z0-9_]*$", description="unique; a PDDL object name")
    description: str | None = Field(default=None, description="free text for the planner, e.g. 'the blue cable'")


class _Placed(_Object):
    position: Position
    yaw_deg: float = 0.0

    @field_validator("position")
    @classmethod
    def _finite_and_reachable(cls, value: list[float]) -> list[float]:
        if not all(math.isfinite(v) for v in value):
            raise ValueError(f"position must be finite, got {value}")
        if not REACHABLE.contains(value):
            raise ValueError(f"position {value} is outside the reachable workspace ({REACHABLE.describe()})")
        return value


class CableObject(_Object):
    type: Literal["cable"]
    length_m: float = Field(default=1.0, gt=0.2, le=2.0)
    fixture_position: Position | None = Field(
        default=None, description="where the cable's fixed end is clamped (metres, table frame), as a harness is fixed"
    )

    @field_validator("fixture_position")
    @classmethod
    def _finite_fixture(cls, value: list[float] | None) -> list[float] | None:
        if value is not None and not all(math.isfinite(v) for v in value):
            raise ValueError(f"fixture_position must be finite, got {value}")
        return value


class ClipObject(_Placed):
    type: Literal["clip"]
    kind: Literal["U", "C"]


class BottleObject(_Placed):
    type: Literal["bottle"]


class CapObject(_Placed):
    type: Literal["cap"]
    role: Literal["inner", "outer"]


SceneObject = Annotated[Union[CableObject, ClipObject, BottleObject, CapObject], Field(discriminator="type")]

_TASK_OBJECTS = {"cable": {"cable", "clip"}, "cap": {"bottle", "cap"}}
_GOAL_TYPE = {"cable": "clip", "cap": "cap"}


class PhysicsSpec(BaseModel):
    """Seed for the physical parameters the simulator draws, and any of them fixed by name (lemmo.scene.physics)."""

    model_config = ConfigDict(extra="allow")

    seed: int = 0

    @model_validator(mode="after")
    def _known_parameters(self) -> PhysicsSpec:
        for name, value in (self.model_extra or {}).items():
            if name not in PHYSICS_RANGES:
                raise ValueError(f"unknown physics parameter '{name}'; known: {', '.join(sorted(PHYSICS_RANGES))}")
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"physics parameter '{name}' must be a finite number, got {value!r}")
        return self

    @property
    def overrides(self) -> dict[str, float]:
        return {k: float(v) for k, v in (self.model_extra or {}).items()}


class Scene(BaseModel):
    """A task configuration: the objects on the table and the order in which the goal objects are to be done."""

    model_config = ConfigDict(extra="forbid")

    version: Literal[1] = 1
    task: Literal["cable", "cap"]
    description: str = ""
    objects: list[SceneObject] = Field(min_length=1)
    goal: list[str] | None = Field(default=None, description="goal objects in order; default: clips (caps) in file order")
    physics: PhysicsSpec = Field(default_factory=PhysicsSpec)

    @model_validator(mode="after")
    def _consistent(self) -> Scene:
        names = [o.name for o in self.objects]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise ValueError(f"object names must be unique; repeated: {duplicates}")
        allowed = _TASK_OBJECTS[self.task]
        for i, obj in enumerate(self.objects):
            if obj.type not in allowed:
                raise ValueError(f"objects[{i}] ('{obj.name}') has type '{obj.type}', a {self.task} scene takes {sorted(allowed)}")
        if self.task == "cable":
            if len(self.of_type("cable")) != 1:
                raise ValueError("a cable scene needs exactly one object of type 'cable'")
            if not self.of_type("clip"):
                raise ValueError("a cable scene needs at least one object of type 'clip'")
        else:
            if len(self.of_type("bottle")) != 1:
                raise ValueError("a cap scene needs exactly one object of type 'bottle'")
            caps = self.of_type("cap")
            if not caps:
                raise ValueError("a cap scene needs at least one object of type 'cap'")
            roles = [c.role for c in caps]
            if len(set(roles)) != len(roles):
                raise ValueError(f"each cap role may appear once per bottle, got {roles}")
        if self.goal is not None:
            goal_type = _GOAL_TYPE[self.task]
            by_name = {o.name: o for o in self.objects}
            for i, name in enumerate(self.goal):
                if name not in by_name:
                    raise ValueError(f"goal[{i}] names '{name}', which is not an object of this scene")
                if by_name[name].type != goal_type:
                    raise ValueError(f"goal[{i}] names '{name}' of type '{by_name[name].type}'; goals are {goal_type}s")
            if len(set(self.goal)) != len(self.goal):
                raise ValueError(f"goal lists an object twice: {self.goal}")
        if self.task == "cap":
            roles = [self.object(n).role for n in self.goal_order]
            if "inner" in roles and "outer" in roles and roles.index("outer") < roles.index("inner"):
                raise ValueError("the outer cap comes before the inner cap in the goal order; the inner cap goes on first")
        return self

    def of_type(self, type_: str) -> list:
        """The objects of one type, in file order."""
        return [o for o in self.objects if o.type == type_]

    def object(self, name: str):
        """The object called `name`; KeyError naming the known ones otherwise."""
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(f"no object '{name}' in the scene; objects: {[o.name for o in self.objects]}")

    @property
    def goal_order(self) -> list[str]:
        """Goal object names in order: `goal` if given, else clips (cable) or caps (cap) in file order."""
        if self.goal is not None:
            return list(self.goal)
        return [o.name for o in self.of_type(_GOAL_TYPE[self.task])]
