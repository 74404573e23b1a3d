"""Cap threads: the physics the tighten skill's success condition depends on (inner cap on the default scene)."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.scene import default_scene_path, load_scene
from lemmo.scene.model import Scene
from lemmo.sim.sim_robot import SimRobot
from lemmo.skills import TorqueAbove
from lemmo.skills.controller import Outcome
from lemmo.tasks.cap.skills import CapSkillLibrary
from lemmo.tasks.cap.threads import ThreadSpec
from lemmo.tasks.cap.world import CapWorld, world_spec


def _on_the_neck(physics: dict | None = None):
    data = load_scene(default_scene_path("cap")).model_dump()
    data["physics"].update(physics or {})
    scene = Scene.model_validate(data)
    world = CapWorld(world_spec(scene), seed=2)
    robot = SimRobot(world)
    lib = CapSkillLibrary(robot, scene)
    assert lib.grasp("cap").ok and lib.move_object("cap", "bottle").ok
    assert world.caps["cap"].engaged
    return world, lib


def _tighten_until_done(lib, max_strokes=8):
    for _ in range(max_strokes):
        result = lib.tighten("cap", "bottle")
        if result.outcome is not Outcome.CONDITION_NEVER_MET:
            return result
        assert lib.release("cap").ok and lib.grasp("cap").ok
    return result


def test_the_angle_to_the_seat_is_the_turn_back_to_the_thread_start_plus_the_run():
    thread = ThreadSpec(pitch_m=0.003, seating_stiffness_nm_per_rad=2.0, friction_nm=0.01, run_rad=np.pi)
    assert thread.angle_to_seat_rad(np.radians(90)) == pytest.approx(1.5 * np.pi)
    assert thread.angle_to_seat_rad(np.radians(30) + 2 * np.pi) == pytest.approx(np.radians(30) + np.pi)


def test_turning_runs_the_cap_down_one_pitch_per_turn():
    world, lib = _on_the_neck()
    cap = world.caps["cap"]
    lib.set_condition("tighten", TorqueAbove(5.0))
    lib.tighten("cap", "bottle")
    assert lib.release("cap").ok and lib.grasp("cap").ok
    z0, psi0 = cap.position_m(world.data)[2], cap.yaw_rad(world.data)
    lib.tighten("cap", "bottle")
    turned = psi0 - cap.yaw_rad(world.data)
    assert turned > 1.2  # the stroke turned the cap (not only the fingers)
    assert z0 - cap.position_m(world.data)[2] == pytest.approx(
        world.spec.thread.pitch_m * turned / (2 * np.pi), rel=0.15
    )


def test_the_papers_initial_threshold_stops_with_the_cap_loose():
    world, lib = _on_the_neck()
    result = lib.tighten("cap", "bottle")  # default success condition: tau_r > 0.02 N*m
    assert result.ok
    assert not world.seated()["cap"] and world.caps["cap"].to_seat_rad(world.data) > 1.0


def test_a_threshold_between_running_and_seating_torque_seats_the_cap_and_it_stays_tight():
    world, lib = _on_the_neck()
    lib.set_condition("tighten", TorqueAbove(0.15))
    strokes = []
    for _ in range(8):
        strokes.append(lib.tighten("cap", "bottle"))
        if strokes[-1].ok:
            break
        running = strokes[-1].actions[-1].resistance_torque_nm
        assert running < 0.1  # small while the cap runs down the thread
        assert lib.release("cap").ok and lib.grasp("cap").ok
    assert strokes[-1].ok and len(strokes) >= 3  # several grasp -> tighten -> release cycles
    assert world.seated()["cap"]
    lib.release("cap")
    world.run(0.5)
    state = world.cap_states()["cap"]
    assert state["seated"] and state["final_torque_nm"] > 0.1  # a released cap keeps its preload


def test_turning_on_far_past_the_seat_ends_at_the_torque_limit():
    world, lib = _on_the_neck({"cap_seating_stiffness_nm_per_rad": 3.0})
    lib.set_condition("tighten", TorqueAbove(5.0))
    lib.set_params("tighten", torque_limit_nm=0.35)  # under what a 40 N grasp holds (about 0.45 N*m)
    result = _tighten_until_done(lib)
    assert result.outcome is Outcome.TORQUE_LIMIT, result.message
    assert world.seated()["cap"]
