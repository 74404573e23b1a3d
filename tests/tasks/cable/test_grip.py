"""The grip constraint: a firm grasp holds the cable; a light one lets it slide through the pads as friction would."""

import numpy as np

from lemmo.geometry import Pose


def _arc_in_hand(world, hand="leader"):
    grip = world.grip
    return grip.held[hand] * grip.link_length_m + grip.along_m[hand]


def test_a_light_grip_lets_the_cable_slide_through_as_the_hand_moves_away_from_the_fixture(robot):
    world = robot.world
    assert robot.grasp("leader", force_n=0.3).ok and world.grip.mode["leader"] == "slide"
    start_arc = _arc_in_hand(world)
    pose = robot.ee_pose("leader")
    fixture = np.array(world.spec.cable.anchor_m)
    away = np.r_[(pose.position_m - fixture)[:2], 0.0]
    away /= np.linalg.norm(away)
    target = pose.position_m + 0.12 * away + np.array([0.0, 0.0, 0.03])
    assert robot.move_to("leader", Pose(target, pose.quat_wxyz), speed_m_s=0.04, timeout_s=10.0).ok
    fed = _arc_in_hand(world) - start_arc
    assert 0.08 < fed < 0.16  # about the hand's way away from the fixture, handed on across link ends
    assert world.grip.held["leader"] is not None  # still between the pads


def test_a_firm_grip_holds_the_cable_where_it_closed(robot):
    world = robot.world
    assert robot.grasp("leader", force_n=40.0).ok and world.grip.mode["leader"] == "weld"
    start_arc = _arc_in_hand(world)
    pose = robot.ee_pose("leader")
    up = pose.position_m + np.array([0.0, 0.0, 0.05])
    assert robot.move_to("leader", Pose(up, pose.quat_wxyz), speed_m_s=0.05, timeout_s=10.0).ok
    assert _arc_in_hand(world) == start_arc
