"""The state helpers: running peak and drop from it, rate of change through noise, held for a duration, the first
value; fresh after every reset."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.conditions.sandbox.errors import ConditionError
from lemmo.geometry import Pose
from support.scripted_perception import ScriptedPerception, first_true

PEAK_THEN_DROP = '''
def is_inserted(p, s):
    """The force rises while the cable is pressed into the clip and drops once it snaps in."""
    f = p.resistance_force_n()
    seated = s.peak("f", f) > 8.0  # a real press, not noise
    return seated and s.dropped_from_peak("f", f, 0.5)
'''


def test_peak_then_drop_holds_only_after_the_drop_that_follows_a_real_peak():
    cond = compile_condition(PEAK_THEN_DROP)
    press = ScriptedPerception(force_n=[0, 3, 6, 9, 12, 12, 10, 7, 5, 2])
    assert cond.name == "is_inserted"
    assert first_true(cond, press) == 8  # 5 N is the first reading at or below half the 12 N peak
    never_pressed = ScriptedPerception(force_n=[0, 3, 6, 3, 1, 0])
    assert first_true(cond, never_pressed) is None  # it dropped, but from a peak under 8 N


def test_reset_forgets_the_previous_execution():
    cond = compile_condition(PEAK_THEN_DROP)
    press = ScriptedPerception(force_n=[0, 12, 5])
    for i in range(3):
        cond(press.step(i))
    assert cond(press.step(2)) is True
    cond.reset()
    assert cond(press.step(2)) is False  # 5 N alone is a new peak, not a drop


RATE_BASED = """
def is_tightened(p, s):
    tau = p.resistance_torque_nm()
    return s.rate("tau", tau, p.time_s(), 0.05) > 2.0
"""


def test_a_rate_condition_reads_the_slope_through_sensor_noise():
    rng = np.random.default_rng(3)
    t = np.arange(1000) / 1000.0
    slow = 1.0 * t + rng.normal(0, 0.005, t.size)  # 1 N*m/s: the thread turns freely
    seating = np.where(t < 0.5, 1.0 * t, 0.5 + 6.0 * (t - 0.5)) + rng.normal(0, 0.005, t.size)  # 6 N*m/s
    cond = compile_condition(RATE_BASED)
    assert first_true(cond, ScriptedPerception(torque_nm=slow)) is None
    hit = first_true(cond, ScriptedPerception(torque_nm=seating))
    assert hit is not None and 500 < hit <= 560  # the slope change is seen within about one window


def test_rate_is_zero_until_the_samples_span_the_window_and_time_going_back_is_an_error():
    cond = compile_condition("s.rate('f', p.resistance_force_n(), p.time_s(), 0.002) == 0.0", name="flat")
    perception = ScriptedPerception(force_n=[1.0, 5.0, 9.0])
    assert cond(perception.step(0)) is True and cond(perception.step(0)) is True
    assert cond(perception.step(1)) is True  # 1 ms of a 2 ms window
    assert cond(perception.step(2)) is False  # 8 N in 2 ms
    with pytest.raises(ConditionError, match="time went backwards"):
        cond(perception.step(0))


HELD = """
def is_stretched(p, s):
    t = p.time_s()
    return s.held("taut", p.resistance_force_n() > 5, 0.1, t)
"""


def test_held_needs_the_condition_true_without_a_break_for_the_duration():
    cond = compile_condition(HELD)
    blip = [0.0] * 10 + [8.0] * 50 + [0.0] * 10 + [8.0] * 150  # 50 ms over 5 N, a break, then 150 ms
    hit = first_true(cond, ScriptedPerception(force_n=blip))
    assert hit == 70 + 100  # 100 ms after the second rise, the first blip does not count


def test_first_gives_a_baseline_and_stateless_helpers_can_stand_alone():
    source = """
def moved_up(p, s):
    z = p.ee_pose()[2]
    s.peak("z", z)
    return z - s.first("z", z) > 0.01
"""
    cond = compile_condition(source)
    perception = ScriptedPerception(position_m=(0.5, 0.0, 0.2))
    assert cond(perception) is False
    perception.pose = Pose(np.array([0.5, 0.0, 0.25]))
    assert cond(perception) is True
    assert cond.state.peak("z", 0.0) == pytest.approx(0.25)
