"""The allow-list checker: hostile sources are rejected with the construct and the reason, every violation named
with its line and column; a function definition or one expression is accepted."""

from __future__ import annotations

import pytest

from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.conditions.sandbox.errors import ConditionRejected
from lemmo.errors import LemmoError
from support.scripted_perception import ScriptedPerception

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


def test_a_source_that_is_not_text_is_rejected():
    with pytest.raises(ConditionRejected, match="expected the condition as text"):
        compile_condition(b"p.time_s() > 1")


def test_an_indented_source_with_a_docstring_is_accepted():
    cond = compile_condition("    def ok(p):\n        'Always.'\n        return True\n")
    assert cond.name == "ok" and cond(ScriptedPerception()) is True
