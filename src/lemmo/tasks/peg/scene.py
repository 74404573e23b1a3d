"""The peg task's scenes: a board of holes (tight or loose, round or square) and the pegs that go into them, standing
in a tray; the rules of a peg scene, and random scenes.

Every hole names the peg that goes into it (`peg`), of its own shape. The board and the tray are axis-aligned
(yaw 0): a square peg's faces line up with its hole's walls as the hand carries it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np
from pydantic import Field

from lemmo.scene.model import PlacedObject, Scene
from lemmo.scene.workspace import Box

PEG_WIDTH_M = 0.020  # a square peg's side, a round peg's diameter
PEG_LENGTH_M = (0.045, 0.060)  # random pegs' lengths; a scene's peg may be 0.04-0.06 m
HOLE_REGION = Box(x_m=(0.56, 0.62), y_m=(-0.16, 0.16), z_m=(0.0, 0.0))  # where random scenes put the holes
HOLE_SPACING_M = 0.08  # centre to centre along y: two hole blocks (0.06 m) and the fingers between them
TRAY_X_M = 0.42  # the tray's line of pegs, in front of the board
TRAY_SPACING_M = 0.06  # peg to peg along y: the open fingers (0.06 m across x) pass between neighbours
HOLE_COUNTS = (2, 5)
PEG_DESCRIPTION = "One robot picks pegs from a tray and inserts each into its hole in the board, in order."


class HoleObject(PlacedObject):
    type: Literal["hole"]
    kind: Literal["tight", "loose"] = Field(description="tight: 0.1-0.3 mm clearance per side; loose: about 1 mm")
    shape: Literal["round", "square"]
    peg: str = Field(description="the peg that goes into this hole")

    def summary(self) -> str:
        return f"{self.kind} {self.shape}"


class PegObject(PlacedObject):
    type: Literal["peg"]
    shape: Literal["round", "square"]
    length_m: float = Field(default=0.05, ge=0.04, le=0.06, description="metres; standing upright in the tray")

    def summary(self) -> str:
        return self.shape


def check_peg_scene(scene: Scene) -> None:
    """At least one hole; each hole's peg is a peg of the scene, of the hole's shape, and goes into no other hole;
    board and tray are axis-aligned."""
    holes = scene.of_type("hole")
    if not holes:
        raise ValueError("a peg scene needs at least one object of type 'hole'")
    pegs = {p.name: p for p in scene.of_type("peg")}
    taken: dict[str, str] = {}
    for hole in holes:
        peg = pegs.get(hole.peg)
        if peg is None:
            raise ValueError(f"hole '{hole.name}': peg '{hole.peg}' is not a peg of this scene ({sorted(pegs)})")
        if peg.shape != hole.shape:
            raise ValueError(f"hole '{hole.name}' is {hole.shape}, its peg '{peg.name}' is {peg.shape}")
        if hole.peg in taken:
            raise ValueError(f"peg '{hole.peg}' goes into both '{taken[hole.peg]}' and '{hole.name}'")
        taken[hole.peg] = hole.name
    for obj in [*holes, *pegs.values()]:
        if obj.yaw_deg != 0.0:
            raise ValueError(f"'{obj.name}': yaw_deg is {obj.yaw_deg}; the board and the tray stand at yaw 0")


def random_peg_scene(seed: int, holes: int | None = None, kinds: Sequence[str] | None = None) -> Scene:
    """A board of `holes` holes (2-5 drawn when None; as many as `kinds` where given), each tight or loose (or the
    kind `kinds` gives it), round or square at random, in random slots along the board; a peg for each in the tray,
    in random slots, of random length."""
    rng = np.random.default_rng(seed)
    if kinds is not None:
        holes = len(kinds)
    count = int(rng.integers(HOLE_COUNTS[0], HOLE_COUNTS[1] + 1)) if holes is None else holes
    if not 1 <= count <= HOLE_COUNTS[1]:
        raise ValueError(f"holes: {count}; a board has 1 to {HOLE_COUNTS[1]}")
    slots = HOLE_COUNTS[1]
    ys = np.linspace(-(slots - 1) / 2, (slots - 1) / 2, slots) * HOLE_SPACING_M
    hole_y = sorted(rng.choice(ys, size=count, replace=False))
    peg_y = rng.choice(
        np.linspace(-(slots - 1) / 2, (slots - 1) / 2, slots) * TRAY_SPACING_M, size=count, replace=False
    )
    x = round(float(rng.uniform(*HOLE_REGION.x_m)), 4)
    objects: list[dict] = []
    for i, y in enumerate(hole_y):
        shape = str(rng.choice(["round", "square"]))
        kind = str(rng.choice(["tight", "loose"])) if kinds is None else kinds[i]
        objects.append(
            {
                "name": f"hole{i + 1}",
                "type": "hole",
                "kind": kind,
                "shape": shape,
                "peg": f"peg{i + 1}",
                "position": [x, round(float(y), 4), 0.0],
            }
        )
        objects.append(
            {
                "name": f"peg{i + 1}",
                "type": "peg",
                "shape": shape,
                "length_m": round(float(rng.uniform(*PEG_LENGTH_M)), 4),
                "position": [TRAY_X_M, round(float(peg_y[i]), 4), 0.0],
            }
        )
    return Scene.model_validate(
        {"task": "peg", "description": PEG_DESCRIPTION, "objects": objects, "physics": {"seed": seed}}
    )
