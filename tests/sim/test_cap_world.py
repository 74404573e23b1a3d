"""The cap world run by the cap skill library through SimRobot: inner cap, then outer cap; what the pads see."""

from __future__ import annotations

from lemmo.scene import random_cap_scene
from lemmo.sim.cap_world import ROBOT, CapWorld, world_spec
from lemmo.sim.sim_robot import SimRobot
from lemmo.skills import CapSkillLibrary, TorqueAbove
from lemmo.skills.controller import Outcome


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
