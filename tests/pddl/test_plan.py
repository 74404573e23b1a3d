"""Plans as text: one grounded skill per line."""

from __future__ import annotations

import pytest

from lemmo.pddl.errors import PddlError
from lemmo.pddl.grounded import GroundedSkill, parse_plan, plan_to_text, read_plan


def test_a_grounded_skill_renders_as_a_pddl_action_term():
    assert GroundedSkill("insert", ("cable", "clip1")).to_pddl() == "(insert cable clip1)"
    assert str(GroundedSkill("grasp", ("cable",))) == "(grasp cable)"


def test_a_plan_is_one_step_per_line_and_reads_back():
    plan = (GroundedSkill("move_object", ("cable", "clip1")), GroundedSkill("grasp", ("cable",)))
    text = plan_to_text(plan)
    assert text == "(move_object cable clip1)\n(grasp cable)\n"
    assert parse_plan(text) == plan


def test_planner_comments_and_blank_lines_are_skipped():
    assert parse_plan("; cost = 2 (unit cost)\n\n(grasp cable)  ; join\n") == (GroundedSkill("grasp", ("cable",)),)


def test_a_line_that_is_no_grounded_skill_is_named(tmp_path):
    with pytest.raises(PddlError) as err:
        parse_plan("(grasp cable)\ninsert cable clip1\n(stretch ?c)\n", source="llm.plan")
    assert [i.line for i in err.value.issues] == [2, 3]
    assert "llm.plan" in str(err.value)
    with pytest.raises(PddlError, match="no such file"):
        read_plan(tmp_path / "none.plan")
