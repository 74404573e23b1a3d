"""Composite success conditions of any width and depth, built in Python or arriving as data: each is built (and
then evaluates to a bool) or is refused with one of lemmo's errors naming the bound, never a RecursionError."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzz.conftest import EXAMPLES
from fuzz.test_condition_fuzz import Sample
from lemmo.conditions.builtin import AllOf, AnyOf, Engaged, ForceAbove, ForceBelow, TorqueAbove, Travelled
from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.conditions.wire import CombinedWire, EngagedWire, SandboxWire, ThresholdWire, TravelledWire, from_wire

SANDBOXED = compile_condition(" + ".join(["p.resistance_force_n()"] * 12) + " > 1.0", "largest")
LEAVES = st.sampled_from([ForceAbove(1.0), ForceBelow(5.0), TorqueAbove(0.1), Travelled(0.01), SANDBOXED])


def _conditions():
    """Trees of composites, some very wide (a leaf repeated) or very deep (a chain of one-member composites)."""
    shapes = st.one_of(
        st.tuples(st.sampled_from([AnyOf, AllOf]), st.lists(st.deferred(lambda: trees), min_size=1, max_size=4)).map(
            lambda t: ("combined", t[0], t[1])
        ),
        st.deferred(lambda: trees).map(lambda inner: ("engaged", inner)),
        st.tuples(LEAVES, st.integers(1, 50_000)).map(lambda t: ("wide", *t)),
        st.tuples(LEAVES, st.integers(1, 3_000)).map(lambda t: ("deep", *t)),
    )
    trees = st.one_of(LEAVES.map(lambda leaf: ("leaf", leaf)), shapes)
    return trees


def _built(tree):
    """The condition `tree` describes, built bottom-up without recursion past the tree's own (the composites'
    bounds refuse a deep one on the way)."""
    kind = tree[0]
    if kind == "leaf":
        return tree[1]
    if kind == "combined":
        return tree[1](tuple(_built(t) for t in tree[2]))
    if kind == "engaged":
        return Engaged(_built(tree[1]), 0.5)
    if kind == "wide":
        return AnyOf((tree[1],) * tree[2])
    condition = tree[1]
    for _ in range(tree[2]):
        condition = AllOf((condition,))
    return condition


def _wire(condition):
    """Leaves as data."""
    if condition is SANDBOXED:
        return SandboxWire(name="largest", source=SANDBOXED.source, constants=[c.value for c in SANDBOXED.constants])
    if isinstance(condition, Travelled):
        return TravelledWire(distance_m=condition.distance_m)
    kind = {ForceAbove: "force_above", ForceBelow: "force_below", TorqueAbove: "torque_above"}[type(condition)]
    return ThresholdWire(kind=kind, threshold=condition.threshold)


def _wired(tree):
    """`tree` as the data a robot server receives (no bound applies to building the data)."""
    kind = tree[0]
    if kind == "leaf":
        return _wire(tree[1])
    if kind == "combined":
        return CombinedWire(kind="any_of" if tree[1] is AnyOf else "all_of", conditions=[_wired(t) for t in tree[2]])
    if kind == "engaged":
        return EngagedWire(condition=_wired(tree[1]), engage_n=0.5, bump_m=0.0)
    if kind == "wide":
        return CombinedWire(kind="any_of", conditions=[_wire(tree[1])] * tree[2])
    wire = _wire(tree[1])
    for _ in range(tree[2]):
        wire = CombinedWire.model_construct(kind="all_of", conditions=[wire])
    return wire


def _evaluated(build):
    condition = build()
    assert condition(Sample()) in (True, False)


@pytest.mark.parametrize("examples", EXAMPLES)
def test_any_composite_is_built_and_evaluates_or_is_refused_naming_the_bound(tally, examples):
    @settings(max_examples=examples * 2, deadline=None, suppress_health_check=list(HealthCheck))
    @given(_conditions())
    def check(tree):
        tally.attempt("composite condition", lambda: _evaluated(lambda: _built(tree)), "MAX_COMPOSITE_")
        wire = _wired(tree)
        tally.attempt("composite condition: wire", lambda: _evaluated(lambda: from_wire(wire)), "MAX_COMPOSITE_")

    check()
