"""A guarded motion on the wire (`MotionParams`): the planning side's `MotionSpec` arrives as it was made, every
number and direction exact, its condition rebuilt from its data, sent as the controller call it was."""

from __future__ import annotations

import json

import numpy as np

from lemmo.conditions.builtin import ForceAbove
from lemmo.conditions.wire import from_wire
from lemmo.robots.remote.protocol import MotionParams
from lemmo.skills.motion import MotionLimits, MotionSpec


def _sent(spec: MotionSpec) -> MotionParams:
    """`spec` through JSON, as the link carries it."""
    return MotionParams.model_validate(json.loads(json.dumps(MotionParams.of(spec).model_dump())))


def test_a_push_arrives_exactly_as_it_was_made():
    direction = np.array([[0.1, 0.2, 1.0 / 3.0], [0.0, -1e-17, 1.0]])
    limits = MotionLimits(7.5, 30.0, 0.0125, 0.04)
    spec = MotionSpec("push_together", ("leader", "follower"), direction, ForceAbove(4.5), limits)
    params = _sent(spec)
    arrived = params.spec(from_wire(params.until))
    assert params.request == "push" and arrived.kind == "push_together" and arrived.robots == spec.robots
    assert arrived.direction.tobytes() == direction.tobytes() and arrived.until == spec.until
    assert arrived.limits == limits and isinstance(arrived.limits, MotionLimits)


def test_a_twist_is_sent_as_the_twist_request_with_its_own_numbers():
    limits = MotionLimits(5.0, torque_limit_nm=2.0, speed_rad_s=0.4, max_angle_rad=1.2)
    params = _sent(MotionSpec("twist", ("arm",), np.array([0.0, 0.0, 1.0]), ForceAbove(1.0), limits))
    assert params.request == "twist" and params.limits == limits and params.limits.force_limit_n is None


def test_whole_numbers_arrive_as_floats_as_the_robot_side_writes_them():
    params = _sent(MotionSpec("push", ("arm",), np.array([0, 0, 1]), ForceAbove(1.0), MotionLimits(10, 20)))
    assert repr(params.limits.force_limit_n) == "20.0" and repr(params.limits.timeout_s) == "10.0"
