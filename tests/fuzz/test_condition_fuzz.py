"""Generated success conditions: any expression built from the sandbox's grammar (and beyond it) is rejected at
compile time or, once compiled, returns a bool or raises ConditionError on a sample: never another exception."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzz.conftest import EXAMPLES
from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.geometry import Pose

LEAVES = st.sampled_from(
    [
        "p.time_s()",
        "p.resistance_force_n()",
        "p.ee_pose()[2]",
        "(p.time_s() > 0)",
        's.peak("f", p.resistance_force_n())',
        's.rate("f", p.resistance_force_n(), p.time_s())',
        "True",
        "0",
        "2",
        "10",
        "1e308",
        "-1.5",
        "x",
        "__import__",
        "p.__class__",
        "'text'",
        "[1]",
    ]
)
BINARY = st.sampled_from(["+", "-", "*", "/", "//", "%", "**", "and", "or", "<", ">=", "==", "<<", "@"])
UNARY = st.sampled_from(["not ", "-", "+", "~"])


def _expressions():
    return st.recursive(
        LEAVES,
        lambda inner: (
            st.tuples(inner, BINARY, inner).map(lambda t: f"({t[0]} {t[1]} {t[2]})")
            | st.tuples(UNARY, inner).map("".join)
            | st.tuples(st.sampled_from(["abs", "min", "max", "math.sqrt", "math.exp", "math.log"]), inner).map(
                lambda t: f"{t[0]}({t[1]})"
            )
        ),
        max_leaves=40,
    )


class Sample:
    """One F/T sample as the executor's perception gives it."""

    def time_s(self):
        return 0.25

    def resistance_force_n(self, robot=None):
        return 3.0

    def resistance_torque_nm(self, robot=None):
        return 0.1

    def is_grasped(self, robot=None):
        return True

    def gripper_width_m(self, robot=None):
        return 0.01

    def ee_pose(self, robot=None):
        return Pose(np.array([0.5, 0.0, 0.2]))


def _compile_and_run(source: str) -> None:
    condition = compile_condition(source, name="fuzzed")
    for _ in range(3):  # stateful helpers see more than one sample
        assert condition(Sample()) in (True, False)


@pytest.mark.parametrize("examples", EXAMPLES)
def test_generated_expressions_are_rejected_or_run_to_a_bool_or_a_named_error(tally, examples):
    @settings(max_examples=examples * 4, deadline=None, suppress_health_check=list(HealthCheck))
    @given(_expressions(), st.sampled_from(["{}", "def f(p, s):\n    x = {}\n    return x > 0", "{} > 0"]))
    def check(expression, template):
        tally.attempt("condition", lambda: _compile_and_run(template.replace("{}", expression)))

    check()
