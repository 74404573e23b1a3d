"""The perception as a condition sees it: readings as plain numbers, a pose that unpacks and indexes but does not
grow, the robot argument passed through."""

from __future__ import annotations

import pytest

from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.conditions.sandbox.errors import ConditionError
from lemmo.skills.controller import Perception
from support.scripted_perception import ScriptedPerception


def test_the_scripted_perception_is_a_perception():
    assert isinstance(ScriptedPerception(), Perception)


def test_the_pose_unpacks_and_the_robot_argument_reaches_the_perception():
    source = """
def near(p, s):
    x, y, z, qw, qx, qy, qz = p.ee_pose("follower")
    return hypot(x - 0.5, y) < 0.01 and math.fabs(z - 0.2) < 0.01 and qw > 0.99 and p.is_grasped(robot="leader")
"""
    perception = ScriptedPerception()
    assert compile_condition(source)(perception) is True
    assert perception.robots_asked == ["follower", "leader"]


def test_a_pose_does_not_grow_under_arithmetic():
    with pytest.raises(ConditionError, match="TypeError"):
        compile_condition("def f(p, s):\n    t = p.ee_pose() + p.ee_pose()\n    return True")(ScriptedPerception())
