"""The monitored controller: each action timed and recorded, stateful conditions reset per action, and a broken
condition stops the motion with CONDITION_ERROR; a gated condition reports when it was first consulted."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.conditions.builtin import ForceAbove, ForceBelow
from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.planning.monitor import MonitoredTogetherController, monitored
from lemmo.skills.controller import Outcome, PushesTogether
from lemmo.tasks.cable.scene import random_cable_scene
from lemmo.tasks.cable.skills import Engaged
from planning.doubles import CableBench

PULL = np.array([0.0, -1.0, 0.0])


def _bench():
    bench = CableBench(random_cable_scene(0, 2))
    bench.closed["follower"] = True
    return bench


def test_every_sample_the_condition_sees_is_recorded_and_state_is_fresh_per_action():
    bench = _bench()
    cond = compile_condition(
        "def taut(p, s):\n    return s.peak('f', p.resistance_force_n()) > 5.0 and p.time_s() > 0.0"
    )
    ctl = monitored(bench, learned=lambda c: c is cond)
    assert isinstance(ctl, MonitoredTogetherController) and isinstance(ctl, PushesTogether)
    first = ctl.push("follower", PULL, cond, force_limit_n=30.0)
    second = ctl.push("follower", PULL, cond, force_limit_n=30.0)
    assert first.ok and second.ok
    a, b = ctl.traces
    assert a.kind == "push" and a.learned and a.value[-1] and not any(a.value[:-1])
    assert len(a.t_s) == len(a.force_n) == len(a.value) > 10
    assert a.force_n[-1] > 5.0 and b.start_s == pytest.approx(a.end_s)
    assert len(b.value) > 1  # the peak from the first push was forgotten: it had to build up again


def test_a_gated_condition_reports_the_first_sample_its_inner_condition_was_consulted_on():
    bench = _bench()
    gated = Engaged(ForceBelow(100.0), engage_n=5.0)  # holds the moment it is consulted
    ctl = monitored(bench)
    assert ctl.push("follower", PULL, gated, force_limit_n=30.0).ok
    (trace,) = ctl.traces
    assert trace.consulted_from_s == trace.t_s[-1] > trace.t_s[0] and trace.force_n[-1] > 5.0 > trace.force_n[-2]
    plain = ctl.push("follower", PULL, ForceAbove(8.0), force_limit_n=30.0)
    assert plain.ok and ctl.traces[1].consulted_from_s == ctl.traces[1].t_s[0]


def test_a_condition_that_breaks_stops_the_motion_with_condition_error():
    bench = _bench()
    broken = compile_condition(
        "def bad(p, s):\n    return 1.0 / (p.resistance_force_n() - p.resistance_force_n()) > 0.0"
    )
    ctl = monitored(bench)
    result = ctl.push("follower", PULL, broken, force_limit_n=30.0)
    assert result.outcome is Outcome.CONDITION_ERROR
    assert "ZeroDivisionError" in result.message and len(ctl.traces[0].t_s) == 1


def test_moves_are_timed_on_the_perception_clock():
    bench = _bench()
    ctl = monitored(bench)
    pose = bench.ee_pose("leader")
    ctl.move_to("leader", type(pose)(pose.position_m + [0.1, 0.0, 0.0]), speed_m_s=0.1)
    (trace,) = ctl.traces
    assert trace.kind == "move_to" and trace.end_s - trace.start_s == pytest.approx(1.0) and trace.t_s == []
