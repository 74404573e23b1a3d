"""Peg scenes: every hole names a peg of its shape, random boards fall inside their documented ranges."""

from __future__ import annotations

import pytest

from lemmo.errors import LemmoError
from lemmo.scene.model import Scene
from lemmo.tasks.peg.physics import PEG_PHYSICS_RANGES
from lemmo.tasks.peg.scene import HOLE_COUNTS, HOLE_REGION, PEG_LENGTH_M, random_peg_scene


def _scene(physics: dict | None = None, **hole):
    objects = [
        {"name": "hole1", "type": "hole", "kind": "tight", "shape": "round", "peg": "peg1", "position": [0.59, 0, 0]},
        {"name": "peg1", "type": "peg", "shape": "round", "position": [0.42, 0, 0]},
    ]
    objects[0].update(hole)
    return Scene.model_validate({"task": "peg", "objects": objects, "physics": {"seed": 0, **(physics or {})}})


@pytest.mark.parametrize(
    ("change", "said"),
    [
        ({"peg": "peg9"}, "peg 'peg9' is not a peg of this scene"),
        ({"shape": "square"}, "hole 'hole1' is square, its peg 'peg1' is round"),
        ({"yaw_deg": 30.0}, "the board and the tray stand at yaw 0"),
        ({"kind": "snug"}, "kind"),
    ],
)
def test_a_hole_that_does_not_fit_its_peg_is_named(change, said):
    with pytest.raises((ValueError, LemmoError), match=said):
        _scene(**change)


def test_random_boards_hold_2_to_5_holes_of_both_kinds_and_shapes_inside_their_ranges():
    scenes = [random_peg_scene(seed) for seed in range(30)]
    counts = {len(s.of_type("hole")) for s in scenes}
    assert min(counts) == HOLE_COUNTS[0] and max(counts) == HOLE_COUNTS[1]
    holes = [h for s in scenes for h in s.of_type("hole")]
    assert {h.kind for h in holes} == {"tight", "loose"} and {h.shape for h in holes} == {"round", "square"}
    assert all(HOLE_REGION.x_m[0] <= h.position[0] <= HOLE_REGION.x_m[1] for h in holes)
    pegs = [p for s in scenes for p in s.of_type("peg")]
    assert all(PEG_LENGTH_M[0] <= p.length_m <= PEG_LENGTH_M[1] for p in pegs)
    assert random_peg_scene(4) == random_peg_scene(4)


def test_a_board_of_given_kinds_has_them_in_order():
    scene = random_peg_scene(7, kinds=["loose", "tight", "tight"])
    assert [scene.object(h).kind for h in scene.goal_order] == ["loose", "tight", "tight"]


def test_a_peg_scene_fixes_the_pegs_own_physics():
    assert _scene({"tight_clearance_m": 0.0002}).physics.overrides == {"tight_clearance_m": 0.0002}
    with pytest.raises(ValueError, match="'tight_clearance_m' is 0.001 m; its documented range is 0.0001 to 0.0003 m"):
        _scene({"tight_clearance_m": 0.001})


def test_a_peg_scene_refuses_another_tasks_physics_naming_its_own():
    with pytest.raises(ValueError) as refused:
        _scene({"cable_diameter_m": 0.006})
    said = str(refused.value)
    assert "unknown physics parameter 'cable_diameter_m' for a peg scene" in said
    assert all(name in said for name in PEG_PHYSICS_RANGES) and "wrench_force_noise_n" in said


def test_a_fixed_clearance_is_the_one_the_world_is_built_with():
    from lemmo.tasks.peg.world import world_spec

    holes = world_spec(_scene({"tight_clearance_m": 0.00025})).holes
    assert [h.clearance_m for h in holes] == [0.00025]
