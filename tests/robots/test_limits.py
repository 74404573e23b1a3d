"""The one check of every robot command against the robot's declared limits: refusals name the command, the field,
the value and the limit; a push whose distance budget leaves the reach box is UNREACHABLE; valid commands pass."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lemmo.geometry import Pose
from lemmo.robots.limits import CommandRefused, RobotLimits, check_motion
from lemmo.robots.remote.protocol import pose_from_lists
from lemmo.scene.workspace import Box
from lemmo.skills.motion import MotionLimits, MotionSpec

LIMITS = RobotLimits(
    reach=Box(x_m=(0.15, 0.90), y_m=(-0.70, 0.70), z_m=(0.0, 0.50)),
    max_speed_m_s=1.0,
    max_turn_rad_s=2.5,
    max_force_n=100.0,
    max_torque_nm=10.0,
    max_grasp_force_n=70.0,
    max_width_m=0.08,
    max_timeout_s=300.0,
)
HERE = np.array([0.5, 0.0, 0.2])
UP = np.array([0.0, 0.0, 1.0])


def _push(max_distance_m=0.05, direction=UP, robots=("a",), **limits) -> MotionSpec:
    numbers = {"force_limit_n": 20.0, "speed_m_s": 0.01, "max_distance_m": max_distance_m, **limits}
    kind = "push" if len(robots) == 1 else "push_together"
    return MotionSpec(kind, robots, np.asarray(direction, dtype=float), lambda p: False, MotionLimits(10.0, **numbers))


def _twist(**limits) -> MotionSpec:
    numbers = {"torque_limit_nm": 3.0, "speed_rad_s": 0.5, "max_angle_rad": 1.5, **limits}
    return MotionSpec("twist", ("a",), UP, lambda p: False, MotionLimits(10.0, **numbers))


def test_commands_within_the_limits_pass():
    assert LIMITS.check_move_to("a", Pose(HERE), 0.1, 10.0) is None
    LIMITS.check_grasp("a", 40.0, 3.0)
    LIMITS.check_release("a", 0.06, 3.0)
    assert check_motion(_push(), {"a": (LIMITS, HERE)}) is None
    assert check_motion(_twist(), {"a": (LIMITS, HERE)}) is None


def test_a_push_whose_budget_leaves_the_reach_box_is_unreachable_naming_where_it_would_end():
    message = check_motion(_push(max_distance_m=0.5), {"a": (LIMITS, HERE)})
    assert message is not None
    assert "max_distance_m = 0.5" in message and "[0.5, 0.0, 0.7]" in message and "z in [0.0, 0.5]" in message


def test_a_push_onto_a_surface_at_the_box_edge_may_end_its_set_point_within_the_press_margin():
    """A force-limited push onto the table commands its set-point under it (the compliant hand lags)."""
    pressing = RobotLimits(**{**vars(LIMITS), "press_margin_m": 0.05})
    low = np.array([0.5, 0.0, 0.03])
    down = -UP
    assert check_motion(_push(max_distance_m=0.06, direction=down), {"a": (pressing, low)}) is None
    message = check_motion(_push(max_distance_m=0.09, direction=down), {"a": (pressing, low)})
    assert message is not None and "more than press_margin_m = 0.05 outside" in message
    assert check_motion(_push(max_distance_m=0.06, direction=down), {"a": (LIMITS, low)}) is not None


def test_a_push_together_is_checked_for_every_robot_against_its_own_reach():
    narrow = RobotLimits(**{**vars(LIMITS), "reach": Box(x_m=(0.25, 0.70), y_m=(-0.4, 0.4), z_m=(0.0, 0.25))})
    spec = _push(max_distance_m=0.1, robots=("a", "b"))
    assert check_motion(spec, {"a": (LIMITS, HERE), "b": (LIMITS, HERE)}) is None
    message = check_motion(spec, {"a": (LIMITS, HERE), "b": (narrow, HERE)})
    assert message is not None and message.startswith("b:")


@pytest.mark.parametrize(
    ("field", "value", "named"),
    [
        ("force_limit_n", math.nan, "force_limit_n = nan"),
        ("force_limit_n", 1e9, "in [0.0, 100.0]"),
        ("speed_m_s", math.inf, "speed_m_s = inf"),
        ("speed_m_s", 5.0, "at most the robot's limit 1.0"),
        ("speed_m_s", 0.0, "expected > 0"),
        ("max_distance_m", -0.01, "max_distance_m = -0.01"),
        ("timeout_s", 1e300, "timeout_s = 1e+300"),
    ],
)
def test_a_push_number_out_of_range_is_refused_naming_the_command_field_value_and_limit(field, value, named):
    spec = _push(**{field: value}) if field != "timeout_s" else _push()
    if field == "timeout_s":
        spec = MotionSpec(spec.kind, spec.robots, spec.direction, spec.until, MotionLimits(value, 20.0, 0.01, 0.05))
    with pytest.raises(CommandRefused, match="^push a: ") as refused:
        check_motion(spec, {"a": (LIMITS, HERE)})
    assert named in str(refused.value)


@pytest.mark.parametrize(
    "direction", [[0.0, 0.0, 0.0], [math.nan, 0.0, 1.0], [0.0, 1.0], [[0.0, 0.0, 1.0]] * 3, "up", None]
)
def test_a_zero_non_finite_or_misshapen_direction_is_refused(direction):
    spec = MotionSpec("push", ("a",), direction, lambda p: False, MotionLimits(10.0, 20.0, 0.01, 0.05))
    with pytest.raises(CommandRefused, match="direction = "):
        check_motion(spec, {"a": (LIMITS, HERE)})


@pytest.mark.parametrize(
    ("field", "value"), [("torque_limit_nm", 50.0), ("speed_rad_s", math.nan), ("max_angle_rad", math.inf)]
)
def test_a_twist_number_out_of_range_is_refused(field, value):
    with pytest.raises(CommandRefused, match=f"^twist a: {field} = "):
        check_motion(_twist(**{field: value}), {"a": (LIMITS, HERE)})


@pytest.mark.parametrize(
    ("quat", "named"),
    [
        ([0.0, 0.0, 0.0, 0.0], "norm 0.0"),
        ([2.0, 0.0, 0.0, 0.0], "norm 2.0"),
        ([math.nan, 0.0, 0.0, 0.0], "expected 4 finite numbers"),
    ],
)
def test_a_target_quaternion_that_is_not_unit_is_refused(quat, named):
    with pytest.raises(CommandRefused, match="^move_to a: quat_wxyz = ") as refused:
        LIMITS.check_move_to("a", pose_from_lists(HERE.tolist(), quat), 0.1, 10.0)
    assert named in str(refused.value)


def test_a_move_target_outside_the_reach_box_is_unreachable_and_a_non_finite_one_refused():
    assert "outside x in [0.15, 0.9]" in LIMITS.check_move_to("a", Pose(np.array([2.0, 0.0, 0.1])), 0.1, 10.0)
    with pytest.raises(CommandRefused, match="position_m = "):
        LIMITS.check_move_to("a", pose_from_lists([math.inf, 0.0, 0.1], [1.0, 0.0, 0.0, 0.0]), 0.1, 10.0)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: LIMITS.check_grasp("a", math.nan, 3.0), "grasp a: force_n = nan"),
        (lambda: LIMITS.check_grasp("a", 500.0, 3.0), "at most the robot's limit 70.0"),
        (lambda: LIMITS.check_grasp("a", "40", 3.0), "force_n = '40', expected a number"),
        (lambda: LIMITS.check_release("a", 1.0, 3.0), "release a: width_m = 1.0, expected in [0.0, 0.08]"),
        (lambda: LIMITS.check_release("a", 0.04, -1.0), "release a: timeout_s = -1.0"),
    ],
)
def test_gripper_numbers_out_of_range_are_refused(call, message):
    with pytest.raises(CommandRefused) as refused:
        call()
    assert message in str(refused.value)


def test_a_refusal_is_a_value_error_too():
    """Callers that caught the ValueError of a zero speed still catch the refusal."""
    with pytest.raises(ValueError):
        LIMITS.check_move_to("a", Pose(HERE), 0.0, 10.0)
