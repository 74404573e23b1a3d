"""The cable task's scenes: the cable and its clips, the rules of a cable scene, and random scenes as the paper's
evaluation draws them (clips along a smooth route in the clip region, U and C mixed)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np
from pydantic import Field, field_validator

from lemmo.scene.model import PlacedObject, Position, Scene, SceneObject
from lemmo.scene.workspace import Box

# Where random scenes put the clips: a margin inside the reachable workspace.
CABLE_CLIP_REGION = Box(x_m=(0.45, 0.65), y_m=(-0.40, 0.40), z_m=(0.0, 0.0))
CLIP_YAW_DEG = (-20.0, 20.0)  # yaw 0: the clip's slot runs along the table's y axis
ROUTE_TURN_DEG = 15.0  # a random route turns by at most this much at each clip (harness boards route smoothly)
CLIP_ALIGN_DEG = 5.0  # a clip's slot lies within this of the route's direction through it
CLIP_MIN_SPACING_M = 0.14  # centre to centre, along y: the leader's hand fits between two clips
MAX_RANDOM_CLIPS = 1 + int((CABLE_CLIP_REGION.y_m[1] - CABLE_CLIP_REGION.y_m[0]) / CLIP_MIN_SPACING_M + 1e-9)
FIXTURE_BEFORE_FIRST_CLIP_M = 0.20  # the cable's fixture stands this far before the first clip, in line with its slot
FIXTURE_HEIGHT_M = 0.04  # it holds the cable's end at about the height of a clip's lips
HOLD_MARGIN_M = 0.06  # the leader holds the cable this far beyond the last clip (along the route)
ROUTE_SPARE_M = 0.05  # cable the simulated world keeps beyond the route and the hold
CABLE_SPARE_M = 0.35  # cable beyond the route over the clips: the leader's hold and a free end
MAX_CABLE_LENGTH_M = 2.0
CABLE_DESCRIPTION = (
    "Two robots mount a cable onto several clips in order: the leader holds the cable, the follower joins at each clip."
)


class CableObject(SceneObject):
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


class ClipObject(PlacedObject):
    type: Literal["clip"]
    kind: Literal["U", "C"]

    def summary(self) -> str:
        return self.kind


def check_cable_scene(scene: Scene) -> None:
    """Exactly one cable, at least one clip, and a cable long enough for the route over the goal clips (what the
    simulated world needs, checked here so `lemmo scene check` refuses what `lemmo execute` could not build).

    A cable without a `fixture_position` gets the default one written into the scene (`default_fixture`): the
    fixture the length check measures the route from is then the one the skills lay the cable from and the world
    clamps it at, and a saved scene states it."""
    if len(scene.of_type("cable")) != 1:
        raise ValueError("a cable scene needs exactly one object of type 'cable'")
    if not scene.of_type("clip"):
        raise ValueError("a cable scene needs at least one object of type 'clip'")
    cable = scene.of_type("cable")[0]
    if cable.fixture_position is None:
        first = (scene.goal_order or [c.name for c in scene.of_type("clip")])[0]
        cable.fixture_position = default_fixture(scene.object(first))
    needed = route_needed_m(scene)
    if needed > cable.length_m - ROUTE_SPARE_M:
        raise ValueError(
            f"the cable ({cable.length_m} m) is too short for the clips' route ({needed:.2f} m needed, "
            f"and {ROUTE_SPARE_M} m to spare)"
        )


def default_fixture(first: ClipObject) -> list[float]:
    """Where a cable scene's fixture stands when the scene gives none: FIXTURE_BEFORE_FIRST_CLIP_M before the first
    goal clip along its slot, FIXTURE_HEIGHT_M high (as random scenes place it).

    Args:
        first: the first goal clip.

    Returns:
        The fixture's position [x, y, z], metres, table frame.
    """
    yaw = math.radians(first.yaw_deg)
    x, y = np.array(first.position[:2]) - FIXTURE_BEFORE_FIRST_CLIP_M * np.array([-math.sin(yaw), math.cos(yaw)])
    return [round(float(x), 4), round(float(y), 4), FIXTURE_HEIGHT_M]


def route_needed_m(scene: Scene) -> float:
    """Cable length the route takes in the table plane: from the fixture over each goal clip in order, plus the
    leader's hold beyond the last."""
    cable = scene.of_type("cable")[0]
    goals = scene.goal_order
    if not goals:  # nothing to route over
        return 0.0
    anchor_xy = np.array(cable.fixture_position[:2], dtype=float)
    route = np.array([anchor_xy] + [scene.object(n).position[:2] for n in goals])
    return float(np.linalg.norm(np.diff(route, axis=0), axis=1).sum()) + HOLD_MARGIN_M


def random_cable_scene(
    seed: int, n_clips: int = 4, kinds: Sequence[str] | None = None, physics_seed: int | None = None
) -> Scene:
    """Clips along a random smooth route in the clip region, as a harness board lays them out: a row along y with
    random spacing, the route's heading turning by at most ROUTE_TURN_DEG at each clip (within CLIP_YAW_DEG of y)
    and each clip's slot within CLIP_ALIGN_DEG of the route through it; kinds mixed unless given; the cable's
    fixture before the first clip and a cable long enough for the route."""
    if not 1 <= n_clips <= MAX_RANDOM_CLIPS:
        raise ValueError(
            f"n_clips must be between 1 and {MAX_RANDOM_CLIPS} (clips {CLIP_MIN_SPACING_M} m apart in the clip region), got {n_clips}"
        )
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
            {
                "name": f"clip{i}",
                "type": "clip",
                "kind": str(kind),
                "position": [round(float(x), 4), round(float(y), 4), 0.0],
                "yaw_deg": round(float(yaw), 2),
            }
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
