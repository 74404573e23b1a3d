"""The scene file (YAML): which objects stand where on the table, what the task is, and optional physics.

Field names are fixed (tools outside lemmo read them); see docs/formats.md. `task` is any registered task
(`lemmo.tasks`); the task declares the object types its scenes take and any rules beyond them.
"""

from __future__ import annotations

import math
import reprlib
from functools import cache
from typing import Annotated, Any, Literal, Union

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    SerializeAsAny,
    TypeAdapter,
    ValidationInfo,
    field_validator,
    model_validator,
)

from lemmo.scene.physics import PHYSICS_RANGES
from lemmo.scene.workspace import REACHABLE

Position = Annotated[list[float], Field(min_length=3, max_length=3, description="metres, table frame")]


class SceneObject(BaseModel):
    """Base of every scene object type; a task's types set `type` to a Literal of their name and add fields."""

    model_config = ConfigDict(extra="forbid")

    name: str = Field(pattern=r"^[A-Za-z][A-Za-z0-9_]*$", description="unique; a PDDL object name")
    type: str
    description: str | None = Field(default=None, description="free text for the planner, e.g. 'the blue cable'")

    def summary(self) -> str:
        """The object in a word, for tables (a clip's kind, a cap's role); its name unless a type says more."""
        return self.name


class PlacedObject(SceneObject):
    """An object standing on the table at `position` (metres, table frame), turned by `yaw_deg` about z."""

    position: Position
    yaw_deg: float = Field(0.0, allow_inf_nan=False)

    @field_validator("position")
    @classmethod
    def _finite_and_reachable(cls, value: list[float]) -> list[float]:
        if not all(math.isfinite(v) for v in value):
            raise ValueError(f"position must be finite, got {value}")
        if not REACHABLE.contains(value):
            raise ValueError(f"position {value} is outside the reachable workspace ({REACHABLE.describe()})")
        return value


class PhysicsSpec(BaseModel):
    """Seed for the physical parameters the simulator draws, and any of them fixed by name (lemmo.scene.physics)."""

    model_config = ConfigDict(extra="allow")

    seed: int = 0

    @model_validator(mode="after")
    def _known_parameters(self) -> PhysicsSpec:
        for name, value in (self.model_extra or {}).items():
            if name not in PHYSICS_RANGES:
                raise ValueError(f"unknown physics parameter '{name}'; known: {', '.join(sorted(PHYSICS_RANGES))}")
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"physics parameter '{name}' must be a finite number, got {reprlib.repr(value)}")
            rng = PHYSICS_RANGES[name]
            if not rng.low <= value <= rng.high:
                raise ValueError(
                    f"physics parameter '{name}' is {value:g} {rng.unit}; its documented range is "
                    f"{rng.low:g} to {rng.high:g} {rng.unit}"
                )
        return self

    @property
    def overrides(self) -> dict[str, float]:
        return {k: float(v) for k, v in (self.model_extra or {}).items()}


def object_type_name(object_type: type[SceneObject]) -> str:
    """The `type:` value a scene object type takes (its `type: Literal["..."]`)."""
    return object_type.model_fields["type"].annotation.__args__[0]


@cache
def _objects_of(task: str) -> TypeAdapter:
    from lemmo.tasks import get_task

    types = get_task(task).object_types
    union = types[0] if len(types) == 1 else Annotated[Union[types], Field(discriminator="type")]  # noqa: UP007
    return TypeAdapter(list[union])


def _name_of(obj: Any) -> str:
    return str(obj.get("name") if isinstance(obj, dict) else getattr(obj, "name", "?"))


class Scene(BaseModel):
    """A task configuration: the objects on the table and the order in which the goal objects are to be done."""

    model_config = ConfigDict(extra="forbid")

    version: Literal[1] = 1
    task: str = Field(description="a registered task (lemmo task list)")
    description: str = ""
    objects: list[SerializeAsAny[SceneObject]] = Field(min_length=1)
    goal: list[str] | None = Field(
        default=None, description="goal objects in order; default: the task's goal type in file order"
    )
    physics: PhysicsSpec = Field(default_factory=PhysicsSpec)

    @field_validator("task")
    @classmethod
    def _registered(cls, value: str) -> str:
        from lemmo.tasks import TaskError, get_task

        try:
            get_task(value)
        except TaskError as err:
            raise ValueError(str(err)) from None
        return value

    @field_validator("objects", mode="before")
    @classmethod
    def _task_types(cls, value: Any, info: ValidationInfo) -> Any:
        task = info.data.get("task")
        if not isinstance(value, list):
            return value
        if task is None:  # the task is not registered (said once, for `task`): the objects cannot be judged
            return [SceneObject.model_construct(**o) if isinstance(o, dict) else o for o in value]
        from lemmo.tasks import get_task

        allowed = sorted(object_type_name(t) for t in get_task(task).object_types)
        for i, obj in enumerate(value):
            kind = obj.get("type") if isinstance(obj, dict) else getattr(obj, "type", None)
            if isinstance(kind, str) and kind not in allowed:
                raise ValueError(f"objects[{i}] ('{_name_of(obj)}') has type '{kind}', a {task} scene takes {allowed}")
        return _objects_of(task).validate_python(value)

    @model_validator(mode="after")
    def _consistent(self) -> Scene:
        from lemmo.tasks import get_task

        spec = get_task(self.task)
        folded = [o.name.lower() for o in self.objects]  # PDDL names ignore case: clip1 and Clip1 are one object
        duplicates = sorted({o.name for o in self.objects if folded.count(o.name.lower()) > 1})
        if duplicates:
            raise ValueError(f"object names must be unique, ignoring case (PDDL does); repeated: {duplicates}")
        if self.goal is not None:
            by_name = {o.name: o for o in self.objects}
            for i, name in enumerate(self.goal):
                if name not in by_name:
                    raise ValueError(f"goal[{i}] names '{name}', which is not an object of this scene")
                if by_name[name].type != spec.goal_type:
                    raise ValueError(
                        f"goal[{i}] names '{name}' of type '{by_name[name].type}'; goals are {spec.goal_type}s"
                    )
            if len(set(self.goal)) != len(self.goal):
                raise ValueError(f"goal lists an object twice: {self.goal}")
        if spec.check_scene is not None:
            spec.check_scene(self)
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
        """Goal object names in order: `goal` if given, else the task's goal type in file order."""
        if self.goal is not None:
            return list(self.goal)
        from lemmo.tasks import get_task

        return [o.name for o in self.of_type(get_task(self.task).goal_type)]
