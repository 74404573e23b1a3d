"""A guarded motion on the wire (`MotionParams`): the planning side's `MotionSpec` arrives as it was made, every
number and direction exact, its condition rebuilt from its data, sent as the controller call it was."""

from __future__ import annotations

import json

import numpy as np

from lemmo.conditions.builtin import ForceAbove
from lemmo.conditions.wire import from_wire
from lemmo.robots.remote.protocol import MotionParams
from lemmo.skills.motion import MotionSpec


def _sent(spec: MotionSpec) -> MotionParams:
    """`spec` through JSON, as the link carries it."""
    return MotionParams.model_validate(json.loads(json.dumps(MotionParams.of(spec).model_dump())))


def test_a_push_arrives_exactly_as_it_was_made():
    direction = np.array([[0.1, 0.2, 1.0 / 3.0], [0.0, -1e-17, 1.0]])
    spec = MotionSpec("push_together", ("leader", "follower"), direction, ForceAbove(4.5), 7.5, 30.0, 0.0125, 0.04)
    params = _sent(spec)
    arrived = params.spec(from_wire(params.until))
    assert params.request == "push" and arrived.kind == "push_together" and arrived.robots == spec.robots
    assert arrived.direction.tobytes() == direction.tobytes() and arrived.until == spec.until
    numbers = ("timeout_s", "force_limit_n", "speed_m_s", "max_distance_m", "torque_limit_nm", "max_angle_rad")
    assert all(getattr(arrived, n) == getattr(spec, n) for n in numbers)


def test_a_twist_is_sent_as_the_twist_request_with_its_own_numbers():
    spec = MotionSpec(
        "twist",
        ("arm",),
        np.array([0.0, 0.0, 1.0]),
        ForceAbove(1.0),
        5.0,
        torque_limit_nm=2.0,
        speed_rad_s=0.4,
        max_angle_rad=1.2,
    )
    params = _sent(spec)
    assert params.request == "twist" and params.force_limit_n is None
    assert (params.torque_limit_nm, params.speed_rad_s, params.max_angle_rad) == (2.0, 0.4, 1.2)
