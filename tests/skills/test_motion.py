"""The guarded-motion engine: `run_motion` on a scripted `MotionDriver` checks its guards on every sample, in order
(grasp, condition, limit, budget, time), writes each outcome's message, and reads the result before it ends the
motion; `GuardedMotions` turns the controller's calls into `MotionSpec`s."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.skills.controller import Outcome, PushesTogether
from lemmo.skills.motion import GuardedMotions, GuardedMotionsTogether, MotionLimits, MotionSpec, run_motion


class ScriptedDriver:
    """A robot whose clock steps `dt_s` per control step, with an F/T sample every `sample_every` steps and the
    resistance force (torque) `resistance(t_s)`; it is its own perception and records what it was told."""

    def __init__(self, resistance=lambda t: 0.0, dt_s=0.002, sample_every=1, margin_s=0.0, lost_at_s=None):
        self.resistance, self.dt_s, self.sample_every = resistance, dt_s, sample_every
        self.timeout_margin_s, self.lost_at_s = margin_s, lost_at_s
        self.perception = self
        self.t_s, self.steps, self.advanced, self.ended, self.events = 0.0, 0, [], None, []

    def begin(self, spec, directions):
        self.directions = directions
        return self.t_s

    def clock_s(self):
        return self.t_s

    def advance(self, progress):
        self.advanced.append(progress)

    def next_sample(self):
        self.steps += 1
        self.t_s = self.steps * self.dt_s
        return self.steps % self.sample_every == 0

    def grasp_lost(self):
        return "arm" if self.lost_at_s is not None and self.t_s >= self.lost_at_s else None

    def end(self, outcome):
        self.ended = outcome
        self.events.append("end")

    def time_s(self):
        return self.t_s

    def resistance_force_n(self, robot=None):
        self.events.append("read")
        return self.resistance(self.t_s)

    def resistance_torque_nm(self, robot=None):
        return self.resistance(self.t_s)


def _push(until=lambda p: False, **numbers):
    numbers = {"force_limit_n": 10.0, "speed_m_s": 0.01, "max_distance_m": 0.05, "timeout_s": 10.0, **numbers}
    return MotionSpec("push", ("arm",), np.array([0.0, 0.0, 2.0]), until, MotionLimits(**numbers))


def test_a_push_stops_on_the_first_sample_its_condition_holds_with_the_distance_travelled():
    driver = ScriptedDriver(sample_every=2)
    result = run_motion(_push(until=lambda p: p.time_s() >= 0.1), driver)
    assert result.outcome is Outcome.SUCCESS and result.message == ""
    assert result.duration_s == pytest.approx(0.1) and result.extra == {"distance_m": driver.advanced[-1]}
    assert driver.ended is Outcome.SUCCESS and np.array_equal(driver.directions, [[0.0, 0.0, 1.0]])


def test_the_guards_are_checked_in_order_grasp_condition_limit_budget_time():
    lost = run_motion(_push(until=lambda p: True), ScriptedDriver(lost_at_s=0.0))
    assert (lost.outcome, lost.message, lost.extra) == (
        Outcome.GRASP_LOST,
        "arm: the object slipped out of the hand",
        {},
    )
    held = run_motion(_push(until=lambda p: True), ScriptedDriver(resistance=lambda t: 99.0))
    assert held.outcome is Outcome.SUCCESS
    limited = run_motion(_push(), ScriptedDriver(resistance=lambda t: 12.5 if t > 0.01 else 0.0))
    assert limited.outcome is Outcome.FORCE_LIMIT
    assert limited.message == "arm: resistance 12.5 N reached the limit 10.0 N"
    spent = run_motion(_push(max_distance_m=0.001), ScriptedDriver())
    assert (spent.outcome, spent.message) == (Outcome.CONDITION_NEVER_MET, "moved 1 mm without the condition")
    late = run_motion(_push(timeout_s=0.05), ScriptedDriver())
    assert (late.outcome, late.message) == (Outcome.TIMEOUT, "condition not met in 0.05 s")


def test_the_timeout_margin_counts_the_step_just_taken_against_the_time_budget():
    on_time = ScriptedDriver(dt_s=0.25)
    run_motion(_push(timeout_s=1.0), on_time)
    early = ScriptedDriver(dt_s=0.25, margin_s=0.25)
    run_motion(_push(timeout_s=1.0), early)
    assert (on_time.t_s, early.t_s) == (1.5, 1.25)  # the elapsed time is read before each step


def test_the_result_is_read_before_the_driver_ends_the_motion():
    driver = ScriptedDriver(resistance=lambda t: 20.0)
    run_motion(_push(), driver)
    assert driver.events[-2:] == ["read", "end"] and driver.ended is Outcome.FORCE_LIMIT


def test_a_twist_turns_at_its_rate_and_stops_at_its_torque_limit():
    limits = MotionLimits(10.0, torque_limit_nm=1.0, speed_rad_s=0.5, max_angle_rad=1.5)
    spec = MotionSpec("twist", ("arm",), np.array([0.0, 0.0, -3.0]), lambda p: False, limits)
    driver = ScriptedDriver(resistance=lambda t: 1.25 if t >= 0.2 else 0.0)
    result = run_motion(spec, driver)
    assert result.outcome is Outcome.TORQUE_LIMIT
    assert result.message == "arm: resistance torque 1.25 N*m reached the limit 1.0 N*m"
    assert result.extra == {"angle_rad": driver.advanced[-1]} and driver.advanced[-1] == pytest.approx(0.099)
    assert np.array_equal(driver.directions, [[0.0, 0.0, -1.0]])


def test_a_zero_direction_is_refused_before_anything_moves():
    driver = ScriptedDriver()
    with pytest.raises(ValueError, match="direction must be non-zero"):
        run_motion(MotionSpec("push", ("a", "b"), np.array([[1.0, 0, 0], [0, 0, 0]]), bool, MotionLimits(1.0)), driver)
    assert driver.advanced == []


class Recorder(GuardedMotionsTogether):
    def guarded(self, spec):
        self.spec = spec
        return spec


def test_the_controller_calls_become_motion_specs_with_every_number_as_given():
    robot = Recorder()
    robot.push("arm", [0, 0, 1], bool, 20, 0.02)
    assert robot.spec.kind == "push" and robot.spec.robots == ("arm",) and robot.spec.limits.force_limit_n == 20
    assert (robot.spec.limits.speed_m_s, robot.spec.limits.max_distance_m, robot.spec.limits.timeout_s) == (
        0.02,
        0.05,
        10.0,
    )
    robot.twist("arm", [0, 0, 1], bool, 2.0, max_angle_rad=0.2)
    assert (robot.spec.kind, robot.spec.limits.torque_limit_nm, robot.spec.limits.speed_rad_s) == ("twist", 2.0, 0.5)
    robot.push_together(["a", "b"], [[0, 0, 1], [0, 0, 1]], bool, 5.0)
    assert robot.spec.robots == ("a", "b") and robot.spec.direction.shape == (2, 3)
    assert isinstance(robot, PushesTogether) and not isinstance(GuardedMotions(), PushesTogether)


def test_a_spec_is_performed_as_the_controllers_own_call():
    class Plain:
        def push(self, *args):
            return ("push", args)

        def push_together(self, *args):
            return ("push_together", args)

        def twist(self, *args):
            return ("twist", args)

    spec = _push()
    assert spec.perform(Plain()) == ("push", ("arm", spec.direction, spec.until, 10.0, 0.01, 0.05, 10.0))
    together = MotionSpec("push_together", ("a", "b"), spec.direction, bool, MotionLimits(1.0, 5.0, 0.01, 0.02))
    assert together.perform(Plain())[0] == "push_together"
