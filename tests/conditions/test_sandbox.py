"""The condition sandbox: hostile sources are rejected with their reason; legitimate conditions, stateful ones
included, behave right on a scripted perception; thresholds can be rewritten."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.conditions.sandbox.bounds import MAX_CALLS, MAX_SYNTAX_DEPTH, MAX_SYNTAX_NODES
from lemmo.conditions.sandbox.compiled import CompiledCondition, compile_condition
from lemmo.conditions.sandbox.errors import ConditionError, ConditionRejected, SandboxError
from lemmo.conditions.sandbox.interface import BARE_FUNCTIONS, PERCEPTION_METHODS, STATE_HELPERS, allowed_interface
from lemmo.errors import LemmoError
from lemmo.geometry import Pose
from lemmo.skills.controller import Perception


class ScriptedPerception:
    """A test double of the perception interface: one sample per `step()`, every robot argument recorded."""

    def __init__(
        self, force_n=(), torque_nm=(), rate_hz: float = 1000.0, grasped: bool = True, position_m=(0.5, 0.0, 0.2)
    ):
        n = max(len(force_n), len(torque_nm), 1)
        self.force_n = np.resize(np.asarray(force_n if len(force_n) else [0.0], float), n)
        self.torque_nm = np.resize(np.asarray(torque_nm if len(torque_nm) else [0.0], float), n)
        self.t = np.arange(n) / rate_hz
        self.i = 0
        self.grasped = grasped
        self.pose = Pose(np.asarray(position_m, float))
        self.robots_asked: list[str | None] = []

    def __len__(self) -> int:
        return len(self.t)

    def step(self, i: int) -> ScriptedPerception:
        self.i = i
        return self

    def time_s(self) -> float:
        return float(self.t[self.i])

    def resistance_force_n(self, robot=None) -> float:
        self.robots_asked.append(robot)
        return self.force_n[self.i]  # a numpy float, as a real sensor stack gives

    def resistance_torque_nm(self, robot=None) -> float:
        self.robots_asked.append(robot)
        return self.torque_nm[self.i]

    def is_grasped(self, robot=None) -> bool:
        self.robots_asked.append(robot)
        return np.bool_(self.grasped)

    def gripper_width_m(self, robot=None) -> float:
        return 0.012

    def ee_pose(self, robot=None) -> Pose:
        self.robots_asked.append(robot)
        return self.pose


def first_true(cond: CompiledCondition, perception: ScriptedPerception) -> int | None:
    """Index of the first sample at which the condition holds (the action would stop there), None if never."""
    cond.reset()
    for i in range(len(perception)):
        if cond(perception.step(i)):
            return i
    return None


def test_the_scripted_perception_is_a_perception():
    assert isinstance(ScriptedPerception(), Perception)


# --- rejection -------------------------------------------------------------------------------------------------

HOSTILE = [
    ("import os", "import", "cannot import"),
    ("def f(p, s):\n    from os import system\n    return True", "import", "cannot import"),
    ("__import__('os').system('true')", "dunder name __import__", "double underscores"),
    ("().__class__.__bases__", "dunder name __bases__", "double underscores"),
    ("p.__dict__", "dunder name __dict__", "double underscores"),
    ("open('/etc/passwd')", "call to open", "not an allowed function"),
    ("eval('1 + 1')", "call to eval", "not an allowed function"),
    ("exec('x = 1')", "call to exec", "not an allowed function"),
    ("getattr(p, 'robot')", "call to getattr", "not an allowed function"),
    ("def f(p, s):\n    while True:\n        pass\n    return True", "while loop", "no loops"),
    ("def f(p, s):\n    for i in range(3):\n        pass\n    return True", "for loop", "no loops"),
    ("(lambda: True)()", "lambda", "not allowed"),
    ("max([p.time_s() for _ in range(9)]) > 1", "list comprehension", "not allowed"),
    ("any(x > 1 for x in p.ee_pose())", "call to any", "not an allowed function"),
    ("'%s' % p.time_s() == '1'", "string", "strings are only allowed"),
    ("'{}'.format(p.time_s()) == '1'", "attribute .format", "attributes are only allowed"),
    ("f'{p.time_s()}' == '1'", "f-string", "not allowed"),
    ("p.robot.controller.stop()", "attribute .stop", "attributes are only allowed"),
    ("p.robot.controller", "attribute .controller", "attributes are only allowed"),
    ("p.time_s", "attribute .time_s", "attributes are only allowed"),
    ("p.teleport() > 0", "p.teleport", "no such method"),
    ("s.history() > 0", "s.history", "no such method"),
    ("math.pow(2, 3) > 1", "math.pow", "not allowed"),
    ("p._p.time_s() > 0", "private name _p", "underscore"),
    ("def f(p, s):\n    global x\n    return True", "global", "not allowed"),
    ("def f(p, s):\n    def g():\n        return 1\n    return True", "nested function", "not allowed"),
    ("def f(p, s):\n    p = 3\n    return True", "assignment to p", "cannot be rebound"),
    ("def f(p, s):\n    abs = 3\n    return True", "assignment to abs", "cannot be rebound"),
    ("def f(p, s):\n    try:\n        return True\n    except Exception:\n        return False", "try", "not allowed"),
    ("(x := p.time_s()) > 1", "walrus", "not allowed"),
    ("p.time_s() in (1, 2)", "comparison In", "only =="),
    ("p.time_s() is None", "comparison Is", "only =="),
    ("int(p.time_s()) << 40", "operator LShift", "only + -"),
    ("p.ee_pose()[0:2]", "subscript", "integer constant"),
    ("p.resistance_force_n(robot_name) > 1", "argument robot", "string literal"),
    ("s.peak(p.time_s(), 1) > 1", "argument name", "string literal"),
    ("s.rate('f', p.resistance_force_n()) > 1", "s.rate", "bad arguments"),
    ("p.time_s(1, 2) > 1", "p.time_s", "bad arguments"),
    ("max(*p.ee_pose()) > 1", "starred argument", "not allowed"),
    ("unknown_name > 1", "name unknown_name", "unknown name"),
    ("def f(p, s):\n    p.time_s() > 1\n    return True", "expression statement", "no effect"),
    ("def f(p, s):\n    return", "return", "must return a bool"),
    ("def f(p, s, extra):\n    return True", "def f", "takes exactly"),
    ("def f(p: object, s):\n    return True", "annotation", "not allowed"),
    ("x = 1\ny = 2", "source", "one function definition or one expression"),
    ("def f(p, s):\n    return (", "syntax error", ""),
    ("b'x' == b'x'", "bytes constant", "only numbers"),
]


@pytest.mark.parametrize("source,construct,reason", HOSTILE, ids=[h[0][:40] for h in HOSTILE])
def test_hostile_sources_are_rejected_with_their_reason(source, construct, reason):
    with pytest.raises(ConditionRejected) as info:
        compile_condition(source)
    problems = info.value.problems
    assert any(construct in p.construct and reason in p.reason for p in problems), problems
    assert isinstance(info.value, LemmoError)


def test_a_rejection_names_the_condition_line_and_column_of_every_violation():
    source = "def is_inserted(p, s):\n    f = p.resistance_force_n()\n    return f > 3 and open('x') and eval('1')\n"
    with pytest.raises(ConditionRejected) as info:
        compile_condition(source)
    err = info.value
    assert err.name == "is_inserted"
    assert [(p.line, p.column, p.construct) for p in err.problems] == [(3, 21, "call to open"), (3, 35, "call to eval")]
    assert "is_inserted" in str(err) and "line 3, column 21: call to open" in str(err)


def test_an_over_long_source_is_rejected():
    with pytest.raises(ConditionRejected, match="characters"):
        compile_condition("p.time_s() > 1" + " + 0" * 3000)


def test_a_source_that_is_not_text_is_rejected():
    with pytest.raises(ConditionRejected, match="expected the condition as text"):
        compile_condition(b"p.time_s() > 1")


# --- evaluation ------------------------------------------------------------------------------------------------


def test_a_threshold_expression_holds_from_the_first_sample_over_the_threshold():
    cond = compile_condition("p.resistance_force_n() > 10", name="is_stretched")
    perception = ScriptedPerception(force_n=[0, 4, 9, 11, 12])
    assert cond.name == "is_stretched" and cond.source == "p.resistance_force_n() > 10"
    assert first_true(cond, perception) == 3
    assert cond(perception.step(3)) is True and cond(perception.step(0)) is False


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


def test_the_pose_unpacks_and_the_robot_argument_reaches_the_perception():
    source = """
def near(p, s):
    x, y, z, qw, qx, qy, qz = p.ee_pose("follower")
    return hypot(x - 0.5, y) < 0.01 and math.fabs(z - 0.2) < 0.01 and qw > 0.99 and p.is_grasped(robot="leader")
"""
    perception = ScriptedPerception()
    assert compile_condition(source)(perception) is True
    assert perception.robots_asked == ["follower", "leader"]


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


def test_a_pose_does_not_grow_under_arithmetic():
    with pytest.raises(ConditionError, match="TypeError"):
        compile_condition("def f(p, s):\n    t = p.ee_pose() + p.ee_pose()\n    return True")(ScriptedPerception())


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


def test_an_indented_source_with_a_docstring_is_accepted():
    cond = compile_condition("    def ok(p):\n        'Always.'\n        return True\n")
    assert cond.name == "ok" and cond(ScriptedPerception()) is True


# --- constants ---------------------------------------------------------------------------------------------------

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


# --- documentation of the interface -----------------------------------------------------------------------------


def test_the_interface_description_names_everything_a_condition_may_use():
    text = allowed_interface()
    for name in [*PERCEPTION_METHODS, *STATE_HELPERS, *BARE_FUNCTIONS]:
        assert name in text


def test_a_condition_prints_as_its_name_with_its_named_constants():
    named = compile_condition(
        "def insert_U(p, s):\n    peak_n = 0.869\n    drop_fraction = 0.5\n"
        "    return p.resistance_force_n() > peak_n * drop_fraction\n"
    )
    assert str(named) == "insert_U(peak_n=0.869, drop_fraction=0.5)"
    assert str(compile_condition("p.resistance_force_n() > 5.0", "stretch")) == "stretch"  # no named constant
