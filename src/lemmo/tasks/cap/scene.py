"""The cap task's scenes: a bottle and its caps, the rules of a cap scene, and random scenes (caps at random
positions and angles from their thread start)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np

from lemmo.scene.model import PlacedObject, Scene
from lemmo.scene.workspace import Box

# Where random scenes put the bottle and caps: a margin inside the reachable workspace.
CAP_REGION = Box(x_m=(0.40, 0.70), y_m=(-0.30, 0.30), z_m=(0.0, 0.0))
CAP_YAW_DEG = (30.0, 180.0)  # cap's initial angle from its thread start (the paper's evaluation range)
CAP_MIN_SPACING_M = 0.12  # centre to centre between any two of bottle and caps
CAP_DESCRIPTION = "One robot tightens the inner cap onto the bottle, then the outer cap over it."


class BottleObject(PlacedObject):
    type: Literal["bottle"]


class CapObject(PlacedObject):
    type: Literal["cap"]
    role: Literal["inner", "outer"]

    def summary(self) -> str:
        return self.role


def check_cap_scene(scene: Scene) -> None:
    """One bottle, at least one cap, each role once, the inner cap before the outer one in the goal order."""
    if len(scene.of_type("bottle")) != 1:
        raise ValueError("a cap scene needs exactly one object of type 'bottle'")
    caps = scene.of_type("cap")
    if not caps:
        raise ValueError("a cap scene needs at least one object of type 'cap'")
    roles = [c.role for c in caps]
    if len(set(roles)) != len(roles):
        raise ValueError(f"each cap role may appear once per bottle, got {roles}")
    roles = [scene.object(n).role for n in scene.goal_order]
    if "inner" in roles and "outer" in roles and roles.index("outer") < roles.index("inner"):
        raise ValueError("the outer cap comes before the inner cap in the goal order; the inner cap goes on first")


def random_cap_scene(seed: int, roles: Sequence[str] = ("inner", "outer"), physics_seed: int | None = None) -> Scene:
    """A bottle and its caps at random, well-separated positions; caps at 30-180 deg from their thread start."""
    rng = np.random.default_rng(seed)
    positions: list[np.ndarray] = []
    while len(positions) < 1 + len(roles):
        p = np.array([rng.uniform(*CAP_REGION.x_m), rng.uniform(*CAP_REGION.y_m)])
        if all(np.linalg.norm(p - q) >= CAP_MIN_SPACING_M for q in positions):
            positions.append(p)
    objects: list[dict] = [
        {
            "name": "bottle",
            "type": "bottle",
            "position": [round(float(positions[0][0]), 4), round(float(positions[0][1]), 4), 0.0],
        }
    ]
    for role, p in zip(roles, positions[1:]):
        objects.append(
            {
                "name": f"{role}_cap",
                "type": "cap",
                "role": role,
                "position": [round(float(p[0]), 4), round(float(p[1]), 4), 0.0],
                "yaw_deg": round(float(rng.uniform(*CAP_YAW_DEG)), 2),
            }
        )
    return Scene.model_validate(
        {
            "task": "cap",
            "description": CAP_DESCRIPTION,
            "objects": objects,
            "physics": {"seed": seed if physics_seed is None else physics_seed},
        }
    )
