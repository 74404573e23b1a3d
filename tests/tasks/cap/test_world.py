"""The cap world run by the cap skill library through SimRobot: inner cap, then outer cap; what the pads see."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.sim.sim_robot import SimRobot
from lemmo.skills import TorqueAbove
from lemmo.skills.controller import Outcome
from lemmo.tasks.cap.scene import random_cap_scene
from lemmo.tasks.cap.skills import CapSkillLibrary
from lemmo.tasks.cap.world import ROBOT, CapWorld, world_spec


def _tighten(lib, cap, max_strokes=8) -> int:
    assert lib.grasp(cap).ok and lib.move_object(cap, "bottle").ok
    for stroke in range(1, max_strokes + 1):
        result = lib.tighten(cap, "bottle")
        if result.outcome is not Outcome.CONDITION_NEVER_MET:
            assert result.ok, result.message
            assert lib.release(cap).ok
            return stroke
        assert lib.release(cap).ok and lib.grasp(cap).ok
    raise AssertionError(f"{cap} not tight after {max_strokes} strokes")


def test_the_library_seats_the_inner_then_the_outer_cap_in_several_strokes():
    scene = random_cap_scene(1)
    world = CapWorld(world_spec(scene), seed=1)
    lib = CapSkillLibrary(SimRobot(world), scene)
    lib.set_condition("tighten", TorqueAbove(0.15))
    strokes = [_tighten(lib, cap) for cap in scene.goal_order]
    assert world.seated() == {"inner_cap": True, "outer_cap": True}
    assert min(strokes) >= 2


def test_the_outer_cap_finds_no_thread_before_the_inner_cap_is_seated_and_pads_show_grasp_and_twist():
    scene = random_cap_scene(2)
    world = CapWorld(world_spec(scene), seed=2)
    robot = SimRobot(world)
    lib = CapSkillLibrary(robot, scene)
    hand = world.hands[ROBOT]
    assert lib.grasp("outer_cap").ok
    grip = world.pad_loads(hand)
    assert all(load.normal_force_n > 20.0 for load in grip.values())  # closing on the cap: sourcing
    assert lib.move_object("outer_cap", "bottle").ok
    assert not world.caps["outer_cap"].engaged
    lib.set_condition("tighten", TorqueAbove(0.1))
    assert lib.tighten("outer_cap", "bottle").outcome is Outcome.CONDITION_NEVER_MET  # turns freely: no resistance
    # Held in a twist against a firm resistance, the pads feel torsion, not one-sided shear.
    assert lib.release("outer_cap").ok and lib.grasp("inner_cap").ok
    assert lib.move_object("inner_cap", "bottle").ok
    lib.set_condition("tighten", TorqueAbove(0.25))
    torsion = []
    for _ in range(8):
        result = lib.run("tighten", "inner_cap", "bottle")
        torsion.append(min(abs(load.torsion_nm) for load in world.pad_loads(hand).values()))
        if result.ok:
            break
        assert lib.release("inner_cap").ok and lib.grasp("inner_cap").ok
    assert result.ok and torsion[-1] > 0.08
    loads = world.pad_loads(hand)
    assert all(abs(load.torsion_nm) > 5 * abs(load.shear_force_n[0]) * 0.015 for load in loads.values())
    assert lib.release("inner_cap").ok
    assert max(load.normal_force_n for load in world.pad_loads(hand).values()) < 0.5  # let go: sinking


def _put_on_the_axis(world, cap, z_m):
    """Move a cap's body over the bottle's axis, its base at `z_m` (what a hand setting it down does)."""
    ids = world.caps[cap]
    q = world.data.qpos
    q[ids._qpos["slide_x"]] = world.spec.bottle_xy_m[0] - ids.cap.position_m[0]
    q[ids._qpos["slide_y"]] = world.spec.bottle_xy_m[1] - ids.cap.position_m[1]
    q[ids._qpos["slide_z"]] = z_m


def test_an_outer_cap_set_over_a_loose_inner_cap_sits_on_it_without_threading():
    scene = random_cap_scene(1)
    world = CapWorld(world_spec(scene), seed=1)
    inner, outer = world.caps["inner_cap"], world.caps["outer_cap"]
    thread = world.spec.thread
    _put_on_the_axis(
        world,
        "inner_cap",
        inner.cap.seat_z_m + thread.pitch_m / (2 * np.pi) * thread.angle_to_seat_rad(inner.yaw_rad(world.data)),
    )
    world.run(0.05)
    assert inner.engaged and not inner.seated(world.data)
    above_seat_m = inner.position_m(world.data)[2] - inner.cap.seat_z_m
    _put_on_the_axis(world, "outer_cap", outer.cap.seat_z_m + above_seat_m)
    world.run(0.5)  # nothing holds it: it stays on the loose inner cap, on the axis
    assert outer.resting and not outer.engaged and world.seated() == {"inner_cap": False, "outer_cap": False}
    assert outer.position_m(world.data)[:2] == pytest.approx(world.spec.bottle_xy_m, abs=1e-3)
    assert outer.position_m(world.data)[2] == pytest.approx(outer.cap.seat_z_m + above_seat_m, abs=1e-3)
    assert world.model.dof_frictionloss[outer.hinge_dof] >= thread.friction_nm  # turning it meets the running friction
    assert world.cap_states()["outer_cap"]["resting"]


def test_an_outer_cap_over_the_bare_neck_does_not_rest():
    scene = random_cap_scene(1)
    world = CapWorld(world_spec(scene), seed=1)
    outer = world.caps["outer_cap"]
    _put_on_the_axis(world, "outer_cap", outer.cap.seat_z_m + 0.003)
    world.run(0.5)  # no inner cap on the neck: nothing to sit on (caps do not touch the bottle)
    assert not outer.resting and not outer.engaged and outer.position_m(world.data)[2] < 0.01


@pytest.mark.slow
def test_with_the_naive_condition_the_outer_cap_goes_on_a_loose_inner_cap_and_neither_is_tight():
    scene = random_cap_scene(2)
    world = CapWorld(world_spec(scene), seed=2)
    lib = CapSkillLibrary(SimRobot(world), scene)
    lib.set_condition("tighten", TorqueAbove(0.02))  # the library's default: met long before the seat
    for cap in scene.goal_order:
        assert lib.grasp(cap).ok and lib.move_object(cap, "bottle").ok
        assert lib.tighten(cap, "bottle").ok  # the outer cap turns against the loose inner cap, as on a robot
        assert lib.release(cap).ok
    assert world.caps["outer_cap"].resting and world.seated() == {"inner_cap": False, "outer_cap": False}
    assert lib.grasp("outer_cap").ok and lib.tighten("outer_cap", "bottle").ok  # still there when taken again
    assert world.seated() == {"inner_cap": False, "outer_cap": False}
