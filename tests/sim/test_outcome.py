"""The ground-truth outcome read from a simulated cap world: seated per cap in goal order, and the final torque."""

from __future__ import annotations

from lemmo.sim.outcome import task_outcome
from lemmo.sim.sim_robot import SimRobot
from lemmo.skills import TorqueAbove
from lemmo.skills.controller import Outcome
from lemmo.tasks.cap.scene import random_cap_scene
from lemmo.tasks.cap.skills import CapSkillLibrary
from lemmo.tasks.cap.world import CapWorld, world_spec


def test_a_cap_is_done_once_seated_and_its_final_torque_is_reported():
    scene = random_cap_scene(4)
    robot = SimRobot(CapWorld(world_spec(scene), seed=4))
    before = task_outcome(robot, scene)
    assert list(before.done) == list(scene.goal_order) == ["inner_cap", "outer_cap"]
    assert before.done == {"inner_cap": False, "outer_cap": False} and not before.success
    lib = CapSkillLibrary(robot, scene)
    lib.set_condition("tighten", TorqueAbove(0.2))
    assert lib.grasp("inner_cap").ok and lib.move_object("inner_cap", "bottle").ok
    assert task_outcome(robot, scene).done["inner_cap"] is False  # on the thread, not yet turned down
    for _ in range(8):
        result = lib.tighten("inner_cap", "bottle")
        if result.outcome is not Outcome.CONDITION_NEVER_MET:
            break
    assert result.ok, result.message
    after = task_outcome(robot, scene)
    assert after.done == {"inner_cap": True, "outer_cap": False} and not after.success
    torque = after.measures["final_torque_nm"]
    assert 0.2 <= torque["inner_cap"] < 0.45 and torque["outer_cap"] == 0.0
    assert after.to_dict()["final_torque_nm"] == torque
