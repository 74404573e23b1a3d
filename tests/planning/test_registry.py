"""The planner registry: `symbolic` and `llm:MODEL` are found by name and say what they need; `make_planner` builds
the one a name gives."""

from __future__ import annotations

import pytest

from lemmo.planning import LLMPlanner, SymbolicPlanner, make_planner
from lemmo.planning.registry import PlannerError, get_planner, parse_planner, planner_names
from lemmo.reasoning.demo_plan import DemoTaskPlan


def test_the_shipped_planners_say_what_they_need():
    assert {"symbolic", "llm"} <= set(planner_names())
    symbolic, llm = get_planner("symbolic"), get_planner("llm")
    assert (symbolic.needs_network, symbolic.reads_images, symbolic.deterministic) == (False, False, True)
    assert (llm.needs_network, llm.reads_images, llm.deterministic, llm.argument) == (True, True, False, "MODEL")


def test_make_planner_builds_the_planner_a_name_gives(monkeypatch, demo_plan: DemoTaskPlan):
    monkeypatch.delenv("LEMMO_LLM_MODEL", raising=False)
    symbolic = make_planner("symbolic", demo_plan, engine="pyperplan")
    assert isinstance(symbolic, SymbolicPlanner) and symbolic.engine == "pyperplan"
    llm = make_planner("llm:llava:13b", demo_plan, max_rounds=2)
    assert isinstance(llm, LLMPlanner) and llm.max_rounds == 2 and llm.client.config.model == "llava:13b"


@pytest.mark.parametrize(
    "text,message",
    [
        ("pddl", "planner 'pddl' is not registered; registered planners: .*llm, symbolic"),
        ("llm", r"bad planner 'llm': expected 'llm:MODEL' \(e.g. llm:gpt-4o"),
        ("symbolic:fast", "'symbolic' takes no argument"),
    ],
)
def test_a_bad_planner_names_what_is_expected(text, message):
    with pytest.raises(PlannerError, match=message):
        parse_planner(text)
