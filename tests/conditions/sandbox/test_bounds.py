"""The bounds: a source too long, a syntax tree too large or too deep, or too many calls is rejected before it is
compiled, naming the limit."""

from __future__ import annotations

import pytest

from lemmo.conditions.sandbox.bounds import MAX_CALLS, MAX_SYNTAX_DEPTH, MAX_SYNTAX_NODES
from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.conditions.sandbox.errors import ConditionRejected


def test_an_over_long_source_is_rejected():
    with pytest.raises(ConditionRejected, match="characters"):
        compile_condition("p.time_s() > 1" + " + 0" * 3000)


@pytest.mark.parametrize(
    "source",
    ["not " * 1900 + "True", "-" * 3000 + "1.0 > 0", "def f(p, s):\n    return " + "not " * 1900 + "True"],
)
def test_deep_nesting_is_rejected_at_compile_time_not_a_recursion_error(source):
    with pytest.raises(ConditionRejected):
        compile_condition(source, name="deep")


def test_nesting_beyond_the_depth_limit_is_named_with_its_level():
    source = "not " * (MAX_SYNTAX_DEPTH + 2) + "True"
    with pytest.raises(ConditionRejected, match=f"levels deep, more than the {MAX_SYNTAX_DEPTH} allowed"):
        compile_condition(source)


def test_a_tree_beyond_the_node_limit_is_rejected():
    source = " + ".join(["p.time_s()"] * 100) + " > 0"
    with pytest.raises(ConditionRejected, match=f"syntax nodes, more than the {MAX_SYNTAX_NODES} allowed"):
        compile_condition(source)


def test_more_calls_than_the_limit_are_rejected():
    at_limit = " + ".join(["p.time_s()"] * MAX_CALLS) + " > 0"
    compile_condition(at_limit)
    with pytest.raises(ConditionRejected, match=f"{MAX_CALLS + 1} calls, more than the {MAX_CALLS}"):
        compile_condition(at_limit + " and p.time_s() > 0")
