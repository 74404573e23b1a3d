"""`lemmo pddl domain|check|plan|validate` print what the library calls return, and name what is wrong."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from lemmo.cli.pddl import app
from lemmo.pddl.errors import PddlError
from lemmo.pddl.validate import PlanRejected
from lemmo.scene import default_scene_path

runner = CliRunner()
CABLE_SCENE = str(default_scene_path("cable"))


@pytest.fixture
def learned_domain(tmp_path):
    path = tmp_path / "cable.pddl"
    result = runner.invoke(app, ["domain", "cable", "--precondition", "insert:(stretched ?target)", "-o", str(path)])
    assert result.exit_code == 0, result.output
    return path


def test_domain_prints_the_librarys_domain():
    result = runner.invoke(app, ["domain", "cap"])
    assert result.exit_code == 0
    assert result.output.startswith("(define (domain cap)")
    assert "(:action tighten" in result.output


def test_domain_adds_preconditions_given_on_the_command_line(learned_domain):
    assert "(and (at ?target ?context) (grasped ?target) (stretched ?target))" in learned_domain.read_text()
    result = runner.invoke(app, ["domain", "cable", "-p", "insert (stretched ?target)"])
    assert isinstance(result.exception, PddlError) and "expected ACTION:LITERAL" in str(result.exception)


def test_plan_prints_one_grounded_skill_per_line(learned_domain, tmp_path):
    problem = tmp_path / "problem.pddl"
    result = runner.invoke(app, ["plan", str(learned_domain), CABLE_SCENE, "--problem-out", str(problem)])
    assert result.exit_code == 0, result.output
    assert result.output.splitlines()[:5] == [
        "(move_object cable clip1)",
        "(grasp cable)",
        "(stretch cable)",
        "(insert cable clip1)",
        "(release cable)",
    ]
    assert len(result.output.splitlines()) == 9
    assert "(:goal (and (inserted cable clip1) (inserted cable clip2)))" in problem.read_text()


def test_plan_starts_from_facts_given_on_the_command_line(learned_domain):
    result = runner.invoke(
        app, ["plan", str(learned_domain), CABLE_SCENE, "--fact", "(inserted cable clip1)", "-e", "pyperplan"]
    )
    assert result.exit_code == 0, result.output
    assert result.output.splitlines()[0] == "(move_object cable clip2)"


def test_validate_accepts_a_good_plan_and_names_the_step_of_a_bad_one(learned_domain, tmp_path):
    good = tmp_path / "good.plan"
    assert runner.invoke(app, ["plan", str(learned_domain), CABLE_SCENE, "-o", str(good)]).exit_code == 0
    result = runner.invoke(app, ["validate", str(learned_domain), CABLE_SCENE, str(good)])
    assert result.exit_code == 0 and "valid (9 steps)" in result.output
    bad = tmp_path / "bad.plan"
    bad.write_text("(move_object cable clip1)\n(grasp cable)\n(insert cable clip1)\n")
    result = runner.invoke(app, ["validate", str(learned_domain), CABLE_SCENE, str(bad)])
    assert isinstance(result.exception, PlanRejected)
    assert str(result.exception) == "plan rejected: step 3 (insert cable clip1): precondition unmet: (stretched cable)"


def test_check_names_actions_that_are_no_skill_of_the_library(learned_domain):
    assert (
        "matches library 'cable' (5 actions)"
        in runner.invoke(app, ["check", str(learned_domain), "-l", "cable"]).output
    )
    result = runner.invoke(app, ["check", str(learned_domain), "-l", "cap"])
    assert isinstance(result.exception, PddlError)
    assert "action 'stretch': names no skill of library 'cap'" in str(result.exception)


def test_domain_adds_a_precondition_for_one_variant_and_plans_with_it(tmp_path):
    path = tmp_path / "cable.pddl"
    result = runner.invoke(app, ["domain", "cable", "-p", "insert[C]:(stretched ?target)", "-o", str(path)])
    assert result.exit_code == 0, result.output
    assert "(imply (kind-C ?context) (stretched ?target))" in path.read_text()
    # clip1 is a U clip, clip2 a C clip; pyperplan's plan is the shortest here (lama-first may stretch at a U clip too)
    plan = runner.invoke(app, ["plan", str(path), CABLE_SCENE, "--engine", "pyperplan"])
    assert plan.exit_code == 0, plan.output
    steps = plan.output.split("\n")
    assert steps.index("(stretch cable)") == steps.index("(insert cable clip2)") - 1
    assert steps.count("(stretch cable)") == 1


def test_a_malformed_variant_precondition_is_named():
    result = runner.invoke(app, ["domain", "cable", "-p", "insert[C:(stretched ?target)"])
    assert isinstance(result.exception, PddlError) and "ACTION[VARIANT]:LITERAL" in str(result.exception)
