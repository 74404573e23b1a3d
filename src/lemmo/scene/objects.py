"""The base types of scene objects: what every task's object types build on (lemmo.scene.model holds the scene)."""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, field_validator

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


def object_type_name(object_type: type[SceneObject]) -> str:
    """The `type:` value a scene object type takes (its `type: Literal["..."]`)."""
    return object_type.model_fields["type"].annotation.__args__[0]
