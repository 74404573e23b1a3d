"""The compiled condition: it holds where its source says, on float arithmetic only; its failures name it and the
line; its numbers are listed and can be rewritten."""

from __future__ import annotations

import pytest

from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.conditions.sandbox.errors import ConditionError, SandboxError
from support.scripted_perception import ScriptedPerception, first_true


def test_a_threshold_expression_holds_from_the_first_sample_over_the_threshold():
    cond = compile_condition("p.resistance_force_n() > 10", name="is_stretched")
    perception = ScriptedPerception(force_n=[0, 4, 9, 11, 12])
    assert cond.name == "is_stretched" and cond.source == "p.resistance_force_n() > 10"
    assert first_true(cond, perception) == 3
    assert cond(perception.step(3)) is True and cond(perception.step(0)) is False


def test_integer_arithmetic_cannot_run_away():
    squaring = "def f(p, s):\n    a = 1000000\n" + "".join("    a = a * a\n" for _ in range(20)) + "    return a > 0"
    assert compile_condition(squaring)(ScriptedPerception()) is True  # floats: inf after a few lines, not 2**20 digits
    with pytest.raises(ConditionError, match="OverflowError"):
        compile_condition("10 ** 10 ** 10 > 1", name="power")(ScriptedPerception())


def test_arithmetic_on_booleans_is_float_arithmetic():
    two = "((p.time_s() >= 0) + (p.time_s() >= 0))"
    tower = " ** ".join([two] * 6)  # as integers: 2 ** 2 ** 2 ** 2 ** 2 ** 2, millions of digits
    with pytest.raises(ConditionError, match="OverflowError"):
        compile_condition(f"{tower} > 0", name="tower")(ScriptedPerception())
    counted = compile_condition("def f(p, s):\n    n = p.time_s() >= 0\n    n **= n + n\n    return n == 1.0")
    assert counted(ScriptedPerception()) is True


def test_a_non_bool_result_is_an_error_naming_the_condition():
    cond = compile_condition("def force(p, s):\n    return p.resistance_force_n()")
    with pytest.raises(ConditionError, match=r"condition 'force' failed: returned 3\.0 .* expected True or False"):
        cond(ScriptedPerception(force_n=[3.0]))


def test_an_exception_inside_a_condition_is_reported_with_the_condition_and_line():
    cond = compile_condition("def ratio(p, s):\n    f = p.resistance_force_n()\n    return 1 / f > 2")
    with pytest.raises(ConditionError) as info:
        cond(ScriptedPerception(force_n=[0.0]))
    assert info.value.name == "ratio" and info.value.line == 3 and "ZeroDivisionError" in str(info.value)
    with pytest.raises(ConditionError, match="fraction must lie strictly between 0 and 1"):
        compile_condition("s.dropped_from_peak('f', p.resistance_force_n(), 1.5)")(ScriptedPerception())


THRESHOLDS = """
def is_inserted(p, s):
    limit_n = 8  # the press must exceed this
    f = p.resistance_force_n()
    return s.peak("f", f) > limit_n and s.dropped_from_peak("f", f, 0.5) and p.ee_pose()[2] > -0.1
"""


def test_the_numbers_a_condition_uses_are_listed_in_source_order_with_their_names():
    cond = compile_condition(THRESHOLDS)
    assert [(c.position, c.value, c.name) for c in cond.constants] == [
        (0, 8.0, "limit_n"),
        (1, 0.5, None),
        (2, -0.1, None),
    ]
    assert (cond.constants[0].line, cond.constants[0].column) == (3, 14)


def test_with_constants_rewrites_thresholds_by_name_or_position_and_keeps_the_source_layout():
    cond = compile_condition(THRESHOLDS)
    tuned = cond.with_constants({"limit_n": 13.5, 1: 0.25, 2: -0.3})
    assert [c.value for c in tuned.constants] == [13.5, 0.25, -0.3]
    assert "limit_n = 13.5  # the press must exceed this" in tuned.source
    assert "p.ee_pose()[2] > (-0.3)" in tuned.source
    assert [c.value for c in cond.constants] == [8.0, 0.5, -0.1]  # the original is unchanged
    press = ScriptedPerception(force_n=[0, 10, 9, 7, 4])
    assert first_true(cond, press) == 4
    assert first_true(tuned, press) is None  # a 10 N peak no longer counts as a press


@pytest.mark.parametrize(
    "values,message",
    [
        ({"limit": 1.0}, "no constant named 'limit'"),
        ({7: 1.0}, "no 7"),
        ({0: float("nan")}, "finite number"),
        ({0: "8"}, "finite number"),
    ],
)
def test_a_bad_substitution_is_an_error_naming_what_exists(values, message):
    with pytest.raises(SandboxError, match=message):
        compile_condition(THRESHOLDS).with_constants(values)


def test_a_condition_prints_as_its_name_with_its_named_constants():
    named = compile_condition(
        "def insert_U(p, s):\n    peak_n = 0.869\n    drop_fraction = 0.5\n"
        "    return p.resistance_force_n() > peak_n * drop_fraction\n"
    )
    assert str(named) == "insert_U(peak_n=0.869, drop_fraction=0.5)"
    assert str(compile_condition("p.resistance_force_n() > 5.0", "stretch")) == "stretch"  # no named constant
