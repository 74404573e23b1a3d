"""Random new-task scenes inside the workspace, as the paper's evaluation draws them."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from lemmo.scene.model import Scene
from lemmo.scene.workspace import (
    CABLE_CLIP_REGION,
    CAP_MIN_SPACING_M,
    CAP_REGION,
    CAP_YAW_DEG,
    CLIP_MIN_SPACING_M,
    CLIP_YAW_DEG,
)

CABLE_DESCRIPTION = "Two robots mount a cable onto several clips in order: the leader holds the cable, the follower joins at each clip."
CAP_DESCRIPTION = "One robot tightens the inner cap onto the bottle, then the outer cap over it."


def random_cable_scene(
    seed: int, n_clips: int = 4, kinds: Sequence[str] | None = None, physics_seed: int | None = None
) -> Scene:
    """Clips in a row along y (the cable's run) with random spacing, x offset and yaw; kinds mixed unless given."""
    if not 1 <= n_clips <= 8:
        raise ValueError(f"n_clips must be between 1 and 8, got {n_clips}")
    if kinds is not None and len(kinds) != n_clips:
        raise ValueError(f"kinds has {len(kinds)} entries for {n_clips} clips")
    rng = np.random.default_rng(seed)
    y_lo, y_hi = CABLE_CLIP_REGION.y_m
    span = CLIP_MIN_SPACING_M * (n_clips - 1)
    slack = (y_hi - y_lo) - span
    # Spread the free room between the gaps at random, so spacing is never below the minimum.
    gaps = rng.dirichlet(np.ones(n_clips + 1)) * slack
    ys = y_lo + gaps[0] + np.arange(n_clips) * CLIP_MIN_SPACING_M + np.cumsum(np.r_[0.0, gaps[1:-1]])
    if kinds is None:
        kinds = list(rng.choice(["U", "C"], size=n_clips))
        if n_clips >= 2 and len(set(kinds)) == 1:
            kinds[int(rng.integers(n_clips))] = "C" if kinds[0] == "U" else "U"
    objects: list[dict] = [{"name": "cable", "type": "cable"}]
    for i, (y, kind) in enumerate(zip(ys, kinds), start=1):
        objects.append(
            {
                "name": f"clip{i}",
                "type": "clip",
                "kind": str(kind),
                "position": [round(float(rng.uniform(*CABLE_CLIP_REGION.x_m)), 4), round(float(y), 4), 0.0],
                "yaw_deg": round(float(rng.uniform(*CLIP_YAW_DEG)), 2),
            }
        )
    return Scene.model_validate(
        {
            "task": "cable",
            "description": CABLE_DESCRIPTION,
            "objects": objects,
            "physics": {"seed": seed if physics_seed is None else physics_seed},
        }
    )


def random_cap_scene(seed: int, roles: Sequence[str] = ("inner", "outer"), physics_seed: int | None = None) -> Scene:
    """A bottle and its caps at random, well-separated positions; caps at 30-180 deg from their thread start."""
    rng = np.random.default_rng(seed)
    positions: list[np.ndarray] = []
    while len(positions) < 1 + len(roles):
        p = np.array([rng.uniform(*CAP_REGION.x_m), rng.uniform(*CAP_REGION.y_m)])
        if all(np.linalg.norm(p - q) >= CAP_MIN_SPACING_M for q in positions):
            positions.append(p)
    objects: list[dict] = [
        {"name": "bottle", "type": "bottle", "position": [round(float(positions[0][0]), 4), round(float(positions[0][1]), 4), 0.0]}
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
