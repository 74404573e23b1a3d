"""Threshold success conditions read the perception interface and print as what they test."""

from __future__ import annotations

import numpy as np

from lemmo.conditions.builtin import AllOf, AnyOf, Travelled
from lemmo.geometry import Pose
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
    assert [str(ForceAbove(10.0)), str(ForceBelow(2.5)), str(TorqueAbove(0.02))] == [
        "f_r > 10 N",
        "f_r < 2.5 N",
        "tau_r > 0.02 N*m",
    ]


class _Moving(_Sensed):
    def __init__(self):
        super().__init__()
        self.z_m = 0.0

    def ee_pose(self, robot=None):
        return Pose(np.array([0.0, 0.0, self.z_m]), np.array([1.0, 0.0, 0.0, 0.0]))


def test_any_of_holds_once_one_holds_and_keeps_every_stateful_one_up_to_date():
    sensed = _Moving()
    home = AnyOf((Travelled(0.0035), ForceAbove(6.0)))
    assert not home(sensed)  # the push on starts here: Travelled takes its start even though nothing holds
    sensed.z_m, sensed.force_n = -0.002, 7.0
    assert home(sensed)  # pressed home after 2 mm
    sensed.force_n = 0.0
    assert not home(sensed)
    sensed.z_m = -0.004
    assert home(sensed)  # or pushed on far enough
    home.reset()
    assert not home(sensed)  # a new action: a new start
    assert str(home) == "moved > 3.5 mm or f_r > 6 N"


def test_all_of_holds_once_every_one_holds_on_the_same_sample_and_keeps_every_stateful_one_up_to_date():
    sensed = _Moving()
    taut = AllOf((Travelled(0.003), ForceAbove(1.5)))
    sensed.force_n = 2.0
    assert not taut(sensed)  # the draw's start-up pulls, but the hand has not moved: Travelled takes its start here
    sensed.z_m, sensed.force_n = 0.004, 0.5
    assert not taut(sensed)  # far enough, but slack
    sensed.force_n = 1.6
    assert taut(sensed)
    taut.reset()
    assert not taut(sensed)  # a new action: a new start
    assert str(taut) == "moved > 3 mm and f_r > 1.5 N"


def _largest_sandboxed():
    """A sandboxed condition at the call limit, with as many nodes as those calls take."""
    from lemmo.conditions.sandbox.bounds import MAX_CALLS
    from lemmo.conditions.sandbox.compiled import compile_condition

    return compile_condition(" + ".join(["p.resistance_force_n()"] * MAX_CALLS) + " > 1.0", "largest")


def test_a_composite_over_the_summed_call_bound_is_refused_when_built_naming_the_bound():
    """The hostile round's any_of of 20 000 thresholds took 210 ms per sample."""
    import pytest

    from lemmo.conditions.sandbox.bounds import MAX_COMPOSITE_CALLS
    from lemmo.conditions.sandbox.errors import ConditionTooLarge

    with pytest.raises(
        ConditionTooLarge, match=f"any_of of 20000 conditions: .* MAX_COMPOSITE_CALLS = {MAX_COMPOSITE_CALLS}"
    ):
        AnyOf(tuple(ForceAbove(float(i)) for i in range(20_000)))
    with pytest.raises(ConditionTooLarge, match="all_of of 2 conditions: .* calls"):
        AllOf((_largest_sandboxed(),) * 2)


def test_composites_nested_deeper_than_the_bound_are_refused():
    import pytest

    from lemmo.conditions.builtin import Engaged
    from lemmo.conditions.sandbox.bounds import MAX_COMPOSITE_DEPTH
    from lemmo.conditions.sandbox.errors import ConditionTooLarge

    condition = ForceAbove(1.0)
    for _ in range(MAX_COMPOSITE_DEPTH - 1):
        condition = AllOf((condition,))
    condition = Engaged(condition, 0.5)
    assert condition.size.depth == MAX_COMPOSITE_DEPTH
    with pytest.raises(ConditionTooLarge, match=f"nested {MAX_COMPOSITE_DEPTH + 1} deep"):
        AnyOf((condition,))


def test_the_libraries_composites_over_the_largest_sandboxed_condition_stay_within_the_bounds():
    """The shipped skills wrap a learned condition in `engaged`, in an `all_of` with a travel, and combine built-in
    ones (peg, cable): each stays within the bounds with the largest condition the sandbox lets through."""
    from lemmo.conditions.builtin import Engaged

    largest = _largest_sandboxed()
    for composite in (
        Engaged(largest, 0.8, 0.0005),
        AllOf((Travelled(0.003, "leader"), largest)),
        Engaged(AllOf((Travelled(0.003), largest)), 0.8),
        AnyOf((Travelled(0.0035), ForceAbove(6.0))),
        AllOf((Travelled(0.01, "leader"), ForceAbove(1.5))),
        AnyOf((largest, Engaged(ForceBelow(1.0), 0.5))),
    ):
        assert composite.size.calls > 0
