"""Threshold success conditions read the perception interface and print as what they test."""

from __future__ import annotations

from lemmo.skills import ForceAbove, ForceBelow, TorqueAbove


class _Sensed:
    def __init__(self, force_n=0.0, torque_nm=0.0):
        self.force_n, self.torque_nm, self.asked = force_n, torque_nm, []

    def resistance_force_n(self, robot=None):
        self.asked.append(robot)
        return self.force_n

    def resistance_torque_nm(self, robot=None):
        self.asked.append(robot)
        return self.torque_nm


def test_force_above_holds_strictly_over_its_threshold():
    assert ForceAbove(10.0)(_Sensed(force_n=10.5))
    assert not ForceAbove(10.0)(_Sensed(force_n=10.0))


def test_force_below_holds_strictly_under_its_threshold():
    assert ForceBelow(5.0)(_Sensed(force_n=4.9))
    assert not ForceBelow(5.0)(_Sensed(force_n=5.0))


def test_torque_above_reads_the_resistance_torque():
    assert TorqueAbove(0.02)(_Sensed(torque_nm=0.03))
    assert not TorqueAbove(0.02)(_Sensed(torque_nm=0.01, force_n=99.0))


def test_a_condition_asks_about_its_robot_or_the_acting_one():
    sensed = _Sensed(force_n=1.0)
    ForceAbove(0.5)(sensed)
    ForceAbove(0.5, robot="leader")(sensed)
    assert sensed.asked == [None, "leader"]


def test_conditions_print_as_the_paper_writes_them():
    assert [str(ForceAbove(10.0)), str(ForceBelow(2.5)), str(TorqueAbove(0.02))] == ["f_r > 10 N", "f_r < 2.5 N", "tau_r > 0.02 N*m"]
