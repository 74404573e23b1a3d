"""Success conditions as data: every sandboxed and built-in kind survives the trip as the same condition, and
anything else is refused by name."""

from __future__ import annotations

import pytest
from pydantic import TypeAdapter

from lemmo.conditions import AllOf, AnyOf, ForceAbove, ForceBelow, TorqueAbove, Travelled, compile_condition
from lemmo.conditions.builtin import Engaged
from lemmo.conditions.wire import ConditionWire, ConditionWireError, SandboxWire, from_wire, to_wire

WIRE = TypeAdapter(ConditionWire)
LEARNED = compile_condition("def is_inserted(p, s):\n    peak_n = 0.869\n    return p.resistance_force_n() < peak_n")


def _trip(condition):
    return from_wire(WIRE.validate_json(WIRE.dump_json(to_wire(condition))))


@pytest.mark.parametrize(
    "condition",
    [
        ForceAbove(10.0),
        ForceBelow(5.0, "leader"),
        TorqueAbove(0.02),
        Travelled(0.003, "leader"),
        AllOf((Travelled(0.003, "leader"), ForceAbove(1.5))),
        AnyOf((Travelled(0.0035), ForceAbove(6.0))),
        Engaged(ForceBelow(5.0), engage_n=0.8, bump_m=0.0005),
    ],
)
def test_a_built_in_condition_comes_back_equal(condition):
    assert _trip(condition) == condition


def test_a_sandboxed_condition_comes_back_compiled_again_with_its_constants():
    back = _trip(Engaged(LEARNED, engage_n=0.8))
    assert back.condition is not LEARNED and back.condition.source == LEARNED.source
    assert [c.value for c in back.condition.constants] == [0.869] and str(back) == str(Engaged(LEARNED, 0.8))


def test_a_python_callable_cannot_travel():
    with pytest.raises(ConditionWireError, match="cannot be sent to a robot"):
        to_wire(AnyOf((ForceAbove(1.0), lambda p: True)))


def test_a_source_whose_constants_differ_from_the_ones_sent_is_refused():
    wire = SandboxWire(name="c", source="p.resistance_force_n() > 2.0", constants=[3.0])
    with pytest.raises(ConditionWireError, match=r"compiled with the constants \[2.0\], but \[3.0\] were sent"):
        from_wire(wire)


def test_generated_code_outside_the_allow_list_is_rejected_on_arrival():
    from lemmo.conditions import ConditionRejected

    with pytest.raises(ConditionRejected):
        from_wire(SandboxWire(name="c", source="__import__('os').system('true')", constants=[]))


def test_a_composite_over_the_bounds_is_refused_on_arrival_before_anything_in_it_is_compiled():
    from lemmo.conditions.sandbox.bounds import MAX_COMPOSITE_DEPTH, MAX_COMPOSITE_NODES
    from lemmo.conditions.sandbox.errors import ConditionTooLarge
    from lemmo.conditions.wire import CombinedWire, ThresholdWire

    wide = CombinedWire(kind="any_of", conditions=[ThresholdWire(kind="force_above", threshold=1.0)] * 20_000)
    with pytest.raises(ConditionTooLarge, match=f"MAX_COMPOSITE_NODES = {MAX_COMPOSITE_NODES}"):
        from_wire(wide)
    deep = ThresholdWire(kind="force_above", threshold=1.0)
    for _ in range(5_000):  # deeper than Python's recursion limit: refused without recursing
        deep = CombinedWire(kind="all_of", conditions=[deep])
    with pytest.raises(ConditionTooLarge, match=f"MAX_COMPOSITE_DEPTH = {MAX_COMPOSITE_DEPTH}"):
        from_wire(deep)
    few = CombinedWire(kind="any_of", conditions=[ThresholdWire(kind="force_above", threshold=1.0)] * 100)
    with pytest.raises(ConditionTooLarge, match="any_of of 100 conditions: 101 calls"):
        from_wire(few)
