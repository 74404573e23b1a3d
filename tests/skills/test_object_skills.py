"""Object-agnostic skills with one robot: grasp an object where the scene has it, carry it, let it go."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.geometry import Pose
from lemmo.scene import default_scene_path, load_scene
from lemmo.skills import ObjectSkillLibrary, SkillError
from lemmo.skills.controller import Outcome
from lemmo.skills.object_skills import top_down, yaw_of
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.scene import random_cap_scene


@pytest.fixture
def scene():
    return random_cap_scene(3)


@pytest.mark.parametrize(
    ("yaw", "along"), [(0.0, [0, 1, 0]), (np.pi / 2, [-1, 0, 0]), (0.3, [-np.sin(0.3), np.cos(0.3), 0])]
)
def test_top_down_points_the_hand_down_with_its_x_axis_along_the_slot(yaw, along):
    w, x, y, z = top_down([0.5, 0.0, 0.1], yaw).quat_wxyz
    hand = np.array(
        [  # the rotation matrix of the quaternion; columns are the hand's axes in the table frame
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    assert np.allclose(hand[:, 0], along)
    assert np.allclose(hand[:, 2], [0, 0, -1])
    assert np.allclose(hand[:, 1], np.cross(hand[:, 2], hand[:, 0]))  # a right-handed frame: fingers across the slot


def test_grasp_comes_down_on_the_object_where_the_scene_puts_it(one_robot, scene):
    cap = scene.object("inner_cap")
    result = ObjectSkillLibrary(one_robot, scene).grasp("inner_cap")
    assert result.ok
    assert [c.action for c in one_robot.calls] == ["move_to", "move_to", "grasp"]
    above, at = one_robot.calls[0].args["pose"], one_robot.calls[1].args["pose"]
    assert np.allclose(at.position_m, np.array(cap.position) + [0, 0, 0.01])
    assert np.allclose(above.position_m, at.position_m + [0, 0, 0.08])
    assert np.allclose(at.quat_wxyz, top_down(at.position_m, np.deg2rad(cap.yaw_deg)).quat_wxyz)
    # the empty hand travels at 0.1 m/s, and comes down onto the object at half that
    assert [c.args["speed_m_s"] for c in one_robot.calls[:2]] == [0.1, 0.05]


def test_yaw_of_reads_back_the_yaw_of_a_scene_pose():
    assert yaw_of(Pose.from_xyz_yaw([0.5, 0, 0], 0.7)) == pytest.approx(0.7)


def test_a_grasp_that_closes_on_nothing_is_a_lost_grasp(one_robot, scene):
    one_robot.grasp_holds = False
    result = ObjectSkillLibrary(one_robot, scene).grasp("inner_cap")
    assert result.outcome is Outcome.GRASP_LOST
    assert "holds nothing" in result.message


def test_move_object_carries_what_the_hand_holds_over_the_contextual_object(one_robot, scene):
    lib = ObjectSkillLibrary(one_robot, scene)
    assert lib.grasp("inner_cap").ok
    result = lib.move_object("inner_cap", "bottle")
    assert result.ok
    bottle = np.array(scene.object("bottle").position)
    lift, over, down = (c.args["pose"].position_m for c in one_robot.calls[3:])
    assert lift[2] == over[2] == pytest.approx(bottle[2] + 0.12)
    assert np.allclose(over[:2], bottle[:2])
    assert np.allclose(down, bottle + [0, 0, 0.05])


def test_move_object_with_an_empty_hand_fails_its_precondition(one_robot, scene):
    result = ObjectSkillLibrary(one_robot, scene).move_object("inner_cap", "bottle")
    assert result.outcome is Outcome.PRECONDITION_FAILED
    assert one_robot.calls == []


def test_grasping_again_goes_where_the_object_was_set_down(one_robot, scene):
    lib = ObjectSkillLibrary(one_robot, scene)
    lib.grasp("inner_cap")
    lib.move_object("inner_cap", "bottle")
    lib.release("inner_cap")
    set_down = one_robot.calls[-2]  # release, then the retreat
    assert set_down.action == "release"
    one_robot.calls.clear()
    lib.grasp("inner_cap")
    bottle = np.array(scene.object("bottle").position)
    assert np.allclose(one_robot.calls[1].args["pose"].position_m, bottle + [0, 0, 0.05])


def test_release_opens_the_hand_and_backs_off(one_robot, scene):
    lib = ObjectSkillLibrary(one_robot, scene)
    lib.grasp("inner_cap")
    before = one_robot.perception.ee_pose("robot").position_m
    assert lib.release("inner_cap", width_m=0.06).ok
    release, retreat = one_robot.calls[-2:]
    assert release.args["width_m"] == 0.06
    assert np.allclose(retreat.args["pose"].position_m, before + [0, 0, 0.05])


def test_observed_facts_report_the_grasp_perception_confirms(one_robot, scene):
    lib = ObjectSkillLibrary(one_robot, scene)
    assert lib.observed_facts() == ()
    lib.grasp("inner_cap")
    assert lib.observed_facts() == ("(grasped inner_cap)", "(holding)")
    one_robot.perception.grasped["robot"] = False  # it slipped
    assert lib.observed_facts() == ()


def test_a_library_needs_the_robots_it_acts_with(one_robot):
    with pytest.raises(SkillError, match=r"acts with robot 'leader'; the controller has \['robot'\]"):
        CableSkillLibrary(one_robot, load_scene(default_scene_path("cable")))


def test_an_unreachable_pose_ends_the_skill_with_that_reason(one_robot, scene):
    one_robot.fail_next["move_to"] = Outcome.UNREACHABLE
    result = ObjectSkillLibrary(one_robot, scene).grasp("inner_cap")
    assert result.outcome is Outcome.UNREACHABLE
    assert [c.action for c in one_robot.calls] == ["move_to"]
    assert len(result.actions) == 1
