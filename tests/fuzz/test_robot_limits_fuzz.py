"""Robot commands with any numbers: every one is accepted, answered UNREACHABLE or refused with a one-line
`CommandRefused` naming the command and the field (`lemmo.robots.limits`, which every robot runs before it acts);
ros2 configurations with any numbers load or are refused naming the file."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzz.conftest import EXAMPLES
from lemmo.robots.limits import check_motion
from lemmo.robots.remote.protocol import pose_from_lists
from lemmo.robots.ros2.config import FR3_EXAMPLE, load_config
from lemmo.sim.sim_robot import LIMITS
from lemmo.skills.motion import MotionLimits, MotionSpec

NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, 1e300, -1.0, 0.01, 0.5, 20.0, 1e9]),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.sampled_from([True, None, "20", [1.0]]),
)
VECTORS = st.one_of(
    st.just([0.0, 0.0, 1.0]),
    st.lists(st.floats(min_value=-1.0, max_value=1.0), min_size=3, max_size=3),
    st.lists(NUMBERS, min_size=0, max_size=5),
    st.lists(st.lists(st.floats(allow_nan=True), min_size=3, max_size=3), min_size=1, max_size=3),
    st.sampled_from(["up", None, 3.0]),
)
HERE = np.array([0.5, 0.0, 0.2])
VALID = (10.0, 2.0, 0.1, 0.05)  # a timeout, a limit, a speed and a budget any robot takes


def _numbers():
    """Four numbers, each a valid one or any number at all."""
    return st.tuples(*(st.one_of(st.just(v), NUMBERS) for v in VALID)).map(list)


def _motion(kind: str, direction, numbers: list) -> MotionSpec:
    robots = ("a", "b") if kind == "push_together" else ("a",)
    if kind == "twist":
        limits = MotionLimits(numbers[0], torque_limit_nm=numbers[1], speed_rad_s=numbers[2], max_angle_rad=numbers[3])
    else:
        limits = MotionLimits(numbers[0], numbers[1], numbers[2], numbers[3])
    return MotionSpec(kind, robots, direction, lambda p: False, limits)


@pytest.mark.parametrize("examples", EXAMPLES)
def test_any_motion_is_accepted_unreachable_or_refused_naming_its_field(tally, examples):
    @settings(max_examples=examples * 3, deadline=None, suppress_health_check=list(HealthCheck))
    @given(st.sampled_from(["push", "push_together", "twist"]), VECTORS, _numbers())
    def check(kind, direction, numbers):
        spec = _motion(kind, direction, numbers)
        arms = {"a": (LIMITS, HERE), "b": (LIMITS, HERE)}
        tally.attempt("robot command: motion", lambda: check_motion(spec, arms), source=f"{kind} a")

    check()


@pytest.mark.parametrize("examples", EXAMPLES)
def test_any_move_or_gripper_command_is_accepted_unreachable_or_refused_naming_its_field(tally, examples):
    @settings(max_examples=examples * 3, deadline=None, suppress_health_check=list(HealthCheck))
    @given(
        st.one_of(st.just([0.5, 0.0, 0.2]), st.lists(st.floats(allow_nan=True), min_size=3, max_size=3)),
        st.one_of(
            st.just([1.0, 0.0, 0.0, 0.0]),
            st.lists(st.one_of(st.floats(-2, 2), st.sampled_from([math.nan, math.inf])), min_size=4, max_size=4),
        ),
        st.one_of(st.just(0.05), NUMBERS),
        st.one_of(st.just(3.0), NUMBERS),
    )
    def check(position, quat, first, timeout):
        pose = pose_from_lists(position, quat)
        tally.attempt("robot command: move_to", lambda: LIMITS.check_move_to("a", pose, first, timeout), "move_to a")
        tally.attempt("robot command: grasp", lambda: LIMITS.check_grasp("a", first, timeout), "grasp a")
        tally.attempt("robot command: release", lambda: LIMITS.check_release("a", first, timeout), "release a")

    check()


def test_a_refusal_names_the_value_and_the_limit(tally):
    refused = tally.attempt("robot command: grasp", lambda: LIMITS.check_grasp("a", 1e9, 3.0), "grasp a")
    assert refused is not None and "force_n = 1000000000.0" in str(refused) and "70.0" in str(refused)
    assert tally.attempt("robot command: grasp", lambda: LIMITS.check_grasp("a", math.nan, 3.0), "nan") is not None


FIELDS = [
    ("rosbridge", "connect_timeout_s"),
    (None, "link_timeout_s"),
    (None, "filter_samples"),
    ("limits", "max_force_n"),
    ("limits", "max_timeout_s"),
    ("limits", "press_margin_m"),
    ("gripper", "speed_m_s"),
    ("reach", "z_m"),
]


@pytest.mark.parametrize("examples", EXAMPLES)
def test_any_number_in_a_ros2_configuration_loads_or_is_refused_naming_the_file(tally, tmp_path, examples):
    base = yaml.safe_load(FR3_EXAMPLE.read_text())

    @settings(max_examples=examples * 2, deadline=None, suppress_health_check=list(HealthCheck))
    @given(st.sampled_from(FIELDS), st.one_of(NUMBERS, st.lists(NUMBERS, min_size=2, max_size=2)))
    def check(where, value):
        data = yaml.safe_load(yaml.safe_dump(base))
        section, key = where
        holder = {
            None: data,
            "rosbridge": data["rosbridge"],
            "limits": data.setdefault("limits", {}),
            "gripper": data["arms"][0]["gripper"],
            "reach": data["arms"][0]["reach"],
        }[section]
        holder[key] = value
        path = tmp_path / "fuzzed.yaml"
        path.write_text(yaml.safe_dump(data))
        tally.attempt("ros2 configuration", lambda: load_config(path), str(path))

    check()
