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
    CLIP_ALIGN_DEG,
    CLIP_MIN_SPACING_M,
    CLIP_YAW_DEG,
    MAX_RANDOM_CLIPS,
    ROUTE_TURN_DEG,
)

FIXTURE_BEFORE_FIRST_CLIP_M = 0.20  # the cable's fixture stands this far before the first clip, in line with its slot
FIXTURE_HEIGHT_M = 0.04  # it holds the cable's end at about the height of a clip's lips
CABLE_SPARE_M = 0.35  # cable beyond the route over the clips: the leader's hold and a free end
MAX_CABLE_LENGTH_M = 2.0
CABLE_DESCRIPTION = "Two robots mount a cable onto several clips in order: the leader holds the cable, the follower joins at each clip."
CAP_DESCRIPTION = "One robot tightens the inner cap onto the bottle, then the outer cap over it."


def random_cable_scene(
    seed: int, n_clips: int = 4, kinds: Sequence[str] | None = None, physics_seed: int | None = None
) -> Scene:
    """Clips along a random smooth route in the clip region, as a harness board lays them out: a row along y with
    random spacing, the route's heading turning by at most ROUTE_TURN_DEG at each clip (within CLIP_YAW_DEG of y)
    and each clip's slot within CLIP_ALIGN_DEG of the route through it; kinds mixed unless given; the cable's
    fixture before the first clip and a cable long enough for the route."""
    if not 1 <= n_clips <= MAX_RANDOM_CLIPS:
        raise ValueError(f"n_clips must be between 1 and {MAX_RANDOM_CLIPS} (clips {CLIP_MIN_SPACING_M} m apart in the clip region), got {n_clips}")
    if kinds is not None and len(kinds) != n_clips:
        raise ValueError(f"kinds has {len(kinds)} entries for {n_clips} clips")
    rng = np.random.default_rng(seed)
    y_lo, y_hi = CABLE_CLIP_REGION.y_m
    span = CLIP_MIN_SPACING_M * (n_clips - 1)
    slack = (y_hi - y_lo) - span
    # Spread the free room between the gaps at random, so spacing is never below the minimum.
    gaps = rng.dirichlet(np.ones(n_clips + 1)) * slack
    ys = y_lo + gaps[0] + np.arange(n_clips) * CLIP_MIN_SPACING_M + np.cumsum(np.r_[0.0, gaps[1:-1]])
    xs, yaws = _route(rng, ys)
    if kinds is None:
        kinds = list(rng.choice(["U", "C"], size=n_clips))
        if n_clips >= 2 and len(set(kinds)) == 1:
            kinds[int(rng.integers(n_clips))] = "C" if kinds[0] == "U" else "U"
    clips: list[dict] = []
    for i, (x, y, yaw, kind) in enumerate(zip(xs, ys, yaws, kinds), start=1):
        clips.append(
            {"name": f"clip{i}", "type": "clip", "kind": str(kind), "position": [round(float(x), 4), round(float(y), 4), 0.0], "yaw_deg": round(float(yaw), 2)}
        )
    objects: list[dict] = [_cable(clips)] + clips
    return Scene.model_validate(
        {
            "task": "cable",
            "description": CABLE_DESCRIPTION,
            "objects": objects,
            "physics": {"seed": seed if physics_seed is None else physics_seed},
        }
    )


def _route(rng: np.random.Generator, ys: np.ndarray, tries: int = 1000) -> tuple[np.ndarray, np.ndarray]:
    """x of each clip and its yaw (deg): a random walk of the route's heading through the clips at `ys`, redrawn
    until every clip lies in the clip region (the heading keeps within CLIP_YAW_DEG less the slot's alignment)."""
    x_lo, x_hi = CABLE_CLIP_REGION.x_m
    limit = CLIP_YAW_DEG[1] - CLIP_ALIGN_DEG
    for _ in range(tries):
        headings = [rng.uniform(-limit, limit)]  # segment i runs from clip i to clip i+1
        for _ in range(len(ys) - 2):
            headings.append(float(np.clip(headings[-1] + rng.uniform(-ROUTE_TURN_DEG, ROUTE_TURN_DEG), -limit, limit)))
        xs = [rng.uniform(x_lo, x_hi)]
        for dy, heading in zip(np.diff(ys), headings):
            xs.append(xs[-1] - np.tan(np.radians(heading)) * dy)  # yaw 0 runs along +y; positive yaw turns towards -x
        if all(x_lo <= x <= x_hi for x in xs):
            through = [headings[0]] + [(a + b) / 2 for a, b in zip(headings, headings[1:])] + [headings[-1]]
            yaws = np.array(through[: len(ys)]) + rng.uniform(-CLIP_ALIGN_DEG, CLIP_ALIGN_DEG, size=len(ys))
            return np.array(xs), yaws
    raise RuntimeError(f"no route through {len(ys)} clips fits the clip region in {tries} draws")


def _cable(clips: list[dict]) -> dict:
    """The cable: fixed FIXTURE_BEFORE_FIRST_CLIP_M before the first clip along its slot, long enough for the route."""
    first = np.array(clips[0]["position"])
    yaw = np.radians(clips[0]["yaw_deg"])
    fixture = first - FIXTURE_BEFORE_FIRST_CLIP_M * np.array([-np.sin(yaw), np.cos(yaw), 0.0])
    points = np.array([fixture[:2]] + [c["position"][:2] for c in clips])
    route = float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())
    length = min(np.ceil((route + CABLE_SPARE_M) * 10.0) / 10.0, MAX_CABLE_LENGTH_M)
    position = [round(float(fixture[0]), 4), round(float(fixture[1]), 4), FIXTURE_HEIGHT_M]
    return {"name": "cable", "type": "cable", "length_m": float(length), "fixture_position": position}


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
