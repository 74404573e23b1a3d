"""The scene file (YAML): which objects stand where on the table, what the task is, and optional physics.

Field names are fixed (tools outside lemmo read them); see docs/formats.md. `task` is any registered task; the
task (`lemmo.task.Task`, found through `lemmo.registry`) declares the object types its scenes take, the rules
beyond them and the physical parameters a scene's `physics:` block may fix. Nothing here names a task.
"""

from __future__ import annotations

import math
import reprlib
from collections.abc import Mapping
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

from lemmo.registry import TaskError, get_task
from lemmo.scene.objects import PlacedObject, Position, SceneObject, object_type_name
from lemmo.scene.physics import Range

__all__ = ["PhysicsSpec", "PlacedObject", "Position", "Scene", "SceneObject", "object_type_name"]


class PhysicsSpec(BaseModel):
    """Seed for the physical parameters the simulator draws, and any of them fixed by name (lemmo.scene.physics)."""

    model_config = ConfigDict(extra="allow")

    seed: int = 0

    @model_validator(mode="after")
    def _numbers(self) -> PhysicsSpec:
        for name, value in (self.model_extra or {}).items():
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"physics parameter '{name}' must be a finite number, got {reprlib.repr(value)}")
        return self

    def check_ranges(self, task: str, ranges: Mapping[str, Range]) -> None:
        """Every fixed parameter is one `task`'s world draws, within its documented range.

        Args:
            task: the scene's task, named in errors.
            ranges: the task's physics ranges (`Task.physics_ranges`).

        Raises:
            ValueError: a parameter the task does not know (the message names the ones it does), or one outside
                its range.
        """
        for name, value in (self.model_extra or {}).items():
            if name not in ranges:
                known = ", ".join(sorted(ranges)) or "none (its world draws no parameter)"
                raise ValueError(f"unknown physics parameter '{name}' for a {task} scene; known: {known}")
            rng = ranges[name]
            if not rng.low <= value <= rng.high:
                raise ValueError(
                    f"physics parameter '{name}' is {value:g} {rng.unit}; its documented range is "
                    f"{rng.low:g} to {rng.high:g} {rng.unit}"
                )

    @property
    def overrides(self) -> dict[str, float]:
        """The parameters the scene fixes, name -> value."""
        return {k: float(v) for k, v in (self.model_extra or {}).items()}


@cache
def _objects_of(types: tuple[type[SceneObject], ...]) -> TypeAdapter:
    """The validator of a list of objects of `types` (kept per tuple of types: a task registered anew with other
    types gets its own)."""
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
        types = get_task(task).object_types
        allowed = sorted(object_type_name(t) for t in types)
        for i, obj in enumerate(value):
            kind = obj.get("type") if isinstance(obj, dict) else getattr(obj, "type", None)
            if isinstance(kind, str) and kind not in allowed:
                raise ValueError(f"objects[{i}] ('{_name_of(obj)}') has type '{kind}', a {task} scene takes {allowed}")
        return _objects_of(types).validate_python(value)

    @field_validator("physics")
    @classmethod
    def _task_physics(cls, value: PhysicsSpec, info: ValidationInfo) -> PhysicsSpec:
        task = info.data.get("task")
        if task is not None:  # an unregistered task is said once, for `task`
            value.check_ranges(task, get_task(task).physics_ranges)
        return value

    @model_validator(mode="after")
    def _consistent(self) -> Scene:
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
        """The objects of one type, in file order.

        Args:
            type_: the object type's name (`clip`, `cap`, ...).

        Returns:
            The scene's objects of that type (empty if none).
        """
        return [o for o in self.objects if o.type == type_]

    def object(self, name: str) -> SceneObject:
        """The object called `name`.

        Args:
            name: the object's name in the scene.

        Returns:
            The object.

        Raises:
            KeyError: no object is called `name` (the message names the scene's objects).
        """
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(f"no object '{name}' in the scene; objects: {[o.name for o in self.objects]}")

    @property
    def goal_order(self) -> list[str]:
        """Goal object names in order: `goal` if given, else the task's goal type in file order."""
        if self.goal is not None:
            return list(self.goal)
        return [o.name for o in self.of_type(get_task(self.task).goal_type)]
