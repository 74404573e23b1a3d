"""The peg world's physics, driven by the peg library through SimRobot: a tight hole jams a peg that comes straight
down off its axis (a square peg 1 mm off), takes it after a search; a loose hole takes the straight push; bottomed and jammed pegs
both resist, but only the bottomed one has travelled the hole's depth."""

from __future__ import annotations

import pytest

from lemmo.conditions.builtin import ForceAbove
from lemmo.scene.model import Scene
from lemmo.sim.sim_robot import SimRobot
from lemmo.skills.controller import Outcome
from lemmo.tasks.peg.physics import PEG_PHYSICS_RANGES
from lemmo.tasks.peg.skills import InsertParams, PegSkillLibrary
from lemmo.tasks.peg.world import HOLE_DEPTH_M, PegWorld, world_spec

OFF_AXIS_M = 0.001
FIRM_N = 10.0  # an insert condition well above the friction of a peg sliding in its hole


def _carried(kind: str, shape: str, off_axis_m: float = OFF_AXIS_M, seed: int = 0, **physics: float):
    """A peg grasped from the tray, standing `off_axis_m` off its pocket's centre, carried over its hole; `physics`
    fixes drawn parameters by name."""
    scene = Scene.model_validate(
        {
            "task": "peg",
            "physics": {"seed": seed},
            "objects": [
                {
                    "name": "hole1",
                    "type": "hole",
                    "kind": kind,
                    "shape": shape,
                    "peg": "peg1",
                    "position": [0.59, 0.0, 0.0],
                },
                {"name": "peg1", "type": "peg", "shape": shape, "length_m": 0.05, "position": [0.42, 0.0, 0.0]},
            ],
        }
    )
    world = PegWorld(world_spec(scene, {"peg_tray_offset_m": off_axis_m, "peg_tray_side": 1.0, **physics}), seed=seed)
    lib = PegSkillLibrary(SimRobot(world), scene)
    lib.set_condition("insert", ForceAbove(FIRM_N), "tight")
    lib.set_condition("insert", ForceAbove(FIRM_N), "loose")
    assert lib.grasp("peg1").ok and lib.move_object("peg1", "hole1").ok
    return world, lib


# A round peg 1 mm off the widest tight hole seats: the chamfer's arcs either side of where it meets the flat rim
# centre it on the compliant wrist. From the far end of the tray's play it jams as the square one does from 1 mm.
@pytest.mark.parametrize(("shape", "off_axis_m"), [("square", OFF_AXIS_M), ("round", 0.0013)])
def test_a_straight_push_into_a_tight_hole_off_axis_jams_and_the_resistance_rises(shape, off_axis_m):
    widest = {name: PEG_PHYSICS_RANGES[name].high for name in ("tight_clearance_m", "chamfer_m")}
    world, lib = _carried("tight", shape, off_axis_m, **widest)  # the widest tight hole the ranges give
    result = lib.insert("peg1", "hole1")
    assert result.outcome is Outcome.FORCE_LIMIT
    assert result.actions[-1].resistance_force_n >= InsertParams.force_limit_n
    assert world.depth_m("peg1") < 0.002  # caught at the rim
    assert not world.inserted("peg1", "hole1")


def test_the_search_then_the_push_seats_the_peg_in_the_tight_hole():
    world, lib = _carried("tight", "round")
    search = lib.search("peg1")
    assert search.ok, search.message  # the library's default condition: the sliding friction fell away
    assert world.hole_of("peg1") == "hole1" and world.depth_m("peg1") > 0.0  # the peg dropped into the opening
    assert lib.insert("peg1", "hole1").ok
    assert world.inserted("peg1", "hole1")


def test_a_loose_hole_takes_the_straight_push_from_1mm_off_axis():
    narrowest = {name: PEG_PHYSICS_RANGES[name].low for name in ("loose_clearance_m", "chamfer_m")}
    world, lib = _carried("loose", "square", **narrowest)  # the narrowest loose hole the ranges give
    assert lib.insert("peg1", "hole1").ok
    assert world.inserted("peg1", "hole1")


def _push_down_firmly(lib) -> tuple[bool, float, float]:
    """A plain push down until any firm resistance: (ended on it, the resistance, how far the hand went down)."""
    z0 = float(lib.controller.ee_pose().position_m[2])
    result = lib.controller.push("robot", [0, 0, -1], ForceAbove(FIRM_N), InsertParams.force_limit_n, 0.008, 0.04)
    return result.ok, result.resistance_force_n, z0 - float(lib.controller.ee_pose().position_m[2])


def test_bottomed_and_jammed_pegs_both_resist_but_only_the_bottomed_one_travelled_the_depth():
    jammed_world, jammed = _carried("tight", "square")
    bottomed_world, bottomed = _carried("loose", "square")
    held_j, force_j, travel_j = _push_down_firmly(jammed)
    held_b, force_b, travel_b = _push_down_firmly(bottomed)
    assert held_j and held_b and min(force_j, force_b) > FIRM_N  # both resist
    assert travel_b > HOLE_DEPTH_M > 0.005 > travel_j  # the hand came down 3 mm over the board, then its depth
    assert bottomed_world.inserted("peg1", "hole1") and not jammed_world.inserted("peg1", "hole1")
