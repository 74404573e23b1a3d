"""Plan validation names the failing step and the unmet precondition, so no unchecked plan reaches a robot."""

from __future__ import annotations

import pytest

from lemmo.pddl.domain import Atom, Literal
from lemmo.pddl.grounded import parse_plan
from lemmo.pddl.problem import problem_from_scene
from lemmo.pddl.skill_domain import domain_from_library
from lemmo.pddl.validate import PlanRejected, validate_plan
from lemmo.scene import default_scene_path, load_scene
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.scene import random_cap_scene
from lemmo.tasks.cap.skills import CapSkillLibrary

DEMO_PLAN = """
(move_object cable clip1)
(grasp cable)
(stretch cable)
(insert cable clip1)
(release cable)
(move_object cable clip2)
(grasp cable)
(stretch cable)
(insert cable clip2)
(release cable)
"""
INSERT_UNSTRETCHED = "(move_object cable clip1)\n(grasp cable)\n(insert cable clip1)\n"


@pytest.fixture
def cable():
    domain = domain_from_library(CableSkillLibrary)
    return domain, problem_from_scene(load_scene(default_scene_path("cable")), domain)


@pytest.fixture
def learned(cable):
    domain, problem = cable
    return domain.with_precondition("insert", "(stretched ?target)"), problem


def test_the_demonstrated_sequence_is_valid(learned):
    check = validate_plan(*learned, parse_plan(DEMO_PLAN))
    assert check.ok and check.failure is None
    assert len(check.states) == 11
    assert {Atom("inserted", ("cable", "clip1")), Atom("inserted", ("cable", "clip2"))} <= check.states[-1]


def test_inserting_before_stretching_is_rejected_once_the_domain_has_that_precondition(cable, learned):
    plan = parse_plan(INSERT_UNSTRETCHED)
    first_clip_only = cable[1].with_state((), cable[1].goal[:1])
    assert validate_plan(cable[0], first_clip_only, plan).ok  # the author's domain lets it through ...
    check = validate_plan(*learned, plan)  # ... the learned one does not
    assert not check.ok
    assert check.failure.index == 3
    assert str(check.failure.step) == "(insert cable clip1)"
    assert check.failure.unmet == (Literal(Atom("stretched", ("cable",))),)
    assert str(check.failure) == "step 3 (insert cable clip1): precondition unmet: (stretched cable)"


def test_a_rejected_plan_raises_with_the_step_on_request(learned):
    with pytest.raises(
        PlanRejected, match=r"plan rejected: step 3 \(insert cable clip1\): precondition unmet: \(stretched cable\)"
    ):
        validate_plan(*learned, parse_plan(INSERT_UNSTRETCHED)).raise_if_failed()


def test_a_step_with_an_unknown_skill_a_wrong_object_or_wrong_arity_is_named(cable):
    failures = {
        "(push cable clip1)": "the domain has no action 'push'",
        "(grasp clip9)": "'clip9' is not an object of the problem",
        "(grasp cable clip1)": "'grasp' takes 1 argument(s), the step gives 2",
        "(insert clip1 cable)": "'clip1' is a clip, but ?target of 'insert' takes a cable",
    }
    for step, reason in failures.items():
        check = validate_plan(*cable, parse_plan(f"(move_object cable clip1)\n{step}\n"))
        assert (check.failure.index, check.failure.reason.split(" (actions")[0]) == (2, reason)


def test_every_unmet_precondition_of_the_step_is_listed(learned):
    check = validate_plan(*learned, parse_plan("(insert cable clip1)"))
    assert [str(lit) for lit in check.failure.unmet] == ["(at cable clip1)", "(grasped cable)", "(stretched cable)"]


def test_a_plan_that_stops_short_of_the_goal_is_rejected_after_its_last_step(learned):
    check = validate_plan(*learned, parse_plan(DEMO_PLAN)[:5])
    assert check.failure.index is None
    assert str(check.failure) == "after the last step: goal unmet: (inserted cable clip2)"


def test_goals_must_be_reached_in_the_scenes_order():
    domain = domain_from_library(CapSkillLibrary)
    problem = problem_from_scene(random_cap_scene(0), domain)
    outer_first = parse_plan(
        "(grasp outer_cap)\n(move_object outer_cap bottle)\n(tighten outer_cap bottle)\n(release outer_cap)\n"
        "(grasp inner_cap)\n(move_object inner_cap bottle)\n(tighten inner_cap bottle)\n"
    )
    check = validate_plan(domain, problem, outer_first)
    assert check.failure.index == 3
    assert check.failure.reason == (
        "reaches goal (tightened outer_cap bottle) before (tightened inner_cap bottle), which the problem orders first"
    )
    assert validate_plan(domain, problem, outer_first, ordered_goals=False).ok


def test_a_cap_cannot_go_on_a_bottle_whose_neck_holds_a_loose_cap():
    domain = domain_from_library(CapSkillLibrary)
    problem = problem_from_scene(random_cap_scene(0), domain)
    plan = parse_plan(
        "(grasp outer_cap)\n(move_object outer_cap bottle)\n(release outer_cap)\n(grasp inner_cap)\n(move_object inner_cap bottle)\n"
    )
    check = validate_plan(domain, problem, plan)
    assert (check.failure.index, [str(u) for u in check.failure.unmet]) == (5, ["(not (occupied bottle))"])


def test_effects_delete_before_they_add(cable):
    domain, problem = cable
    check = validate_plan(
        domain,
        problem.with_state((), problem.goal[:1]),
        parse_plan("(move_object cable clip1)\n(grasp cable)\n(insert cable clip1)"),
    )
    final = check.states[-1]
    assert Atom("inserted", ("cable", "clip1")) in final
    assert Atom("at", ("cable", "clip1")) not in final and Atom("placed", ("cable",)) not in final


def test_unified_plannings_validator_agrees_on_valid_and_invalid_plans(cable, learned):
    from unified_planning.io import PDDLReader
    from unified_planning.plans import ActionInstance, SequentialPlan
    from unified_planning.shortcuts import PlanValidator, get_environment

    env = get_environment()  # UP's grounder works in the global environment only
    saved = env.error_used_name
    env.error_used_name = False  # the object named like its type
    try:
        for (domain, problem), text in ((learned, DEMO_PLAN), (learned, INSERT_UNSTRETCHED), (cable, DEMO_PLAN)):
            with pytest.warns(UserWarning, match="already"):
                up = PDDLReader(env).parse_problem_string(domain.to_pddl(), problem.to_pddl())
            plan = parse_plan(text)
            up_plan = SequentialPlan([ActionInstance(up.action(s.name), [up.object(a) for a in s.args]) for s in plan])
            with PlanValidator(name="sequential_plan_validator") as validator:
                up_valid = validator.validate(up, up_plan).status.name == "VALID"
            assert up_valid == validate_plan(domain, problem, plan, ordered_goals=False).ok
    finally:
        env.error_used_name = saved


def test_a_variant_precondition_holds_only_for_objects_of_that_kind():
    domain = domain_from_library(CableSkillLibrary).with_precondition("insert", "(stretched ?target)", "C")
    scene = load_scene(default_scene_path("cable"))  # clip1 is a U clip, clip2 a C clip
    assert [scene.object(c).kind for c in ("clip1", "clip2")] == ["U", "C"]
    problem = problem_from_scene(scene, domain)
    unstretched = DEMO_PLAN.replace("(stretch cable)\n", "")
    check = validate_plan(domain, problem, parse_plan(unstretched))
    assert check.failure.index == 7 and check.failure.unmet == (Literal(Atom("stretched", ("cable",))),)
    stretched_at_c_only = DEMO_PLAN.replace("(stretch cable)\n(insert cable clip1)", "(insert cable clip1)")
    assert validate_plan(domain, problem, parse_plan(stretched_at_c_only)).ok
