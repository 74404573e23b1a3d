"""The goal order compiled into the planning task: goal k can be reached only after goal k-1."""

from __future__ import annotations

from lemmo.pddl.domain import Atom
from lemmo.pddl.goal_order import compile_goal_order, original_action
from lemmo.pddl.grounded import GroundedSkill, parse_plan
from lemmo.pddl.problem import problem_from_scene
from lemmo.pddl.skill_domain import domain_from_library
from lemmo.pddl.validate import validate_plan
from lemmo.tasks.cable.scene import random_cable_scene
from lemmo.tasks.cable.skills import CableSkillLibrary


def _compiled(n_clips=3):
    domain = domain_from_library(CableSkillLibrary)
    problem = problem_from_scene(random_cable_scene(0, n_clips=n_clips), domain)
    return domain, problem, compile_goal_order(domain, problem)


def test_the_action_reaching_goals_is_split_per_goal_and_other_actions_stay():
    domain, problem, (compiled, compiled_problem) = _compiled(3)
    names = [a.name for a in compiled.actions]
    assert names == [
        "grasp",
        "move_object",
        "release",
        "stretch",
        "insert__lemmo_other",
        "insert__lemmo_1",
        "insert__lemmo_2",
        "insert__lemmo_3",
    ]
    assert {original_action(n) for n in names} == {a.name for a in domain.actions}
    second = compiled.action("insert__lemmo_2")
    assert [str(lit) for lit in second.precondition[-2:]] == ["(lemmo-goal-2 ?target ?context)", "(lemmo-open-2)"]
    assert str(second.effect[-1]) == "(lemmo-open-3)"
    assert Atom("lemmo-open-1") in compiled_problem.init and Atom("lemmo-open-2") not in compiled_problem.init
    assert Atom("lemmo-goal-2", ("cable", "clip2")) in compiled_problem.init


def test_in_the_compiled_task_a_later_goal_first_is_impossible():
    _, _, (compiled, problem) = _compiled(2)
    out_of_order = [
        GroundedSkill("move_object", ("cable", "clip2")),
        GroundedSkill("grasp", ("cable",)),
        GroundedSkill("insert__lemmo_2", ("cable", "clip2")),
    ]
    check = validate_plan(compiled, problem, out_of_order, ordered_goals=False)
    assert check.failure.index == 3 and [str(u) for u in check.failure.unmet] == ["(lemmo-open-2)"]
    in_order = parse_plan(
        "(move_object cable clip1)\n(grasp cable)\n(insert__lemmo_1 cable clip1)\n(release cable)\n"
        "(move_object cable clip2)\n(grasp cable)\n(insert__lemmo_2 cable clip2)"
    )
    assert validate_plan(compiled, problem, in_order).ok


def test_a_single_goal_needs_no_compiling():
    _, _, compiled = _compiled(1)
    assert compiled is None
