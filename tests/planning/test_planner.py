"""Planners: the symbolic planner plans new scenes with the learned domain; the LLM planner is validated, sent
back with the validator's reason, and never returns an invalid plan."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from lemmo.pddl.validate import validate_plan
from lemmo.planning import LLMPlanner, PlanningFailed, SymbolicPlanner, make_planner
from lemmo.planning.registry import PlannerError
from lemmo.tasks.cable.scene import random_cable_scene
from lemmo.tasks.cap.scene import random_cap_scene
from planning.fixtures import cable_demo_plan, cap_demo_plan, llm_client
from support.chat_server import Reply


@pytest.mark.parametrize("seed, n_clips", [(11, 3), (12, 6)])
def test_symbolic_plans_mount_every_clip_with_its_pose_parameters_and_learned_condition(seed, n_clips):
    scene = random_cable_scene(seed, n_clips)
    planner = SymbolicPlanner(cable_demo_plan())
    plan = planner.plan(scene)
    assert validate_plan(planner.domain, planner.problem(scene), plan.grounded()).ok
    assert plan.goal == [f"(inserted cable clip{i})" for i in range(1, n_clips + 1)]
    inserts = [s for s in plan.steps if s.skill == "insert"]
    assert [s.context for s in inserts] == scene.goal_order
    for step in inserts:
        clip = scene.object(step.context)
        assert step.variant == clip.kind
        assert step.context_pose.position_m == clip.position
        assert step.context_pose.yaw_rad == pytest.approx(math.radians(clip.yaw_deg))
        assert step.condition.version == "updated" and "dropped_from_peak" in step.condition.source
    every_clip_stretched_before_insert = all(plan.steps[plan.steps.index(s) - 1].skill == "stretch" for s in inserts)
    assert every_clip_stretched_before_insert
    assert [s.condition.source for s in plan.steps if s.skill == "stretch"][0] == "p.resistance_force_n() > 9.5"


def test_without_the_ft_update_the_plan_carries_the_initial_conditions():
    plan = SymbolicPlanner(cable_demo_plan(updated=False)).plan(random_cable_scene(2, 3))
    conditions = {(s.skill, s.variant): s.condition for s in plan.steps if s.condition}
    assert {k: (c.version, c.source) for k, c in conditions.items()} == {
        ("stretch", ""): ("initial", "p.resistance_force_n() > 10.0"),
        ("insert", "U"): ("initial", "p.resistance_force_n() < 5.0"),
        ("insert", "C"): ("initial", "p.resistance_force_n() < 10.0"),
    }  # random scenes of two or more clips mix U and C
    assert plan.demonstration.provenance.ablation == "C"


def test_demonstrated_parameters_go_into_every_step_of_the_skill():
    demo = cable_demo_plan()
    demo.steps[1].params = {"grasp_height_m": 0.028}
    plan = SymbolicPlanner(demo).plan(random_cable_scene(4, 3))
    assert {json.dumps(s.params) for s in plan.steps if s.skill == "grasp"} == {'{"grasp_height_m": 0.028}'}


def test_cap_scenes_are_planned_inner_cap_first():
    scene = random_cap_scene(3)
    plan = SymbolicPlanner(cap_demo_plan()).plan(scene)
    tightens = [s for s in plan.steps if s.skill == "tighten"]
    assert [s.target for s in tightens] == ["inner_cap", "outer_cap"]
    assert all(s.condition.source == "p.resistance_torque_nm() > 2.0" for s in tightens)
    grasp = next(s for s in plan.steps if s.skill == "grasp")
    assert grasp.target_pose.position_m == scene.object(grasp.target).position


def _answer(steps, reasoning="as in the demonstration"):
    return Reply.answer({"reasoning": reasoning, "steps": steps})


def _steps(plan):
    return [{"skill": s.skill, "target": s.target, "context": s.context} for s in plan.steps]


def test_an_invalid_llm_plan_goes_back_with_the_validators_reason_and_the_correction_is_used(chat_server):
    scene = random_cable_scene(7, 3)
    good = _steps(SymbolicPlanner(cable_demo_plan()).plan(scene))
    no_stretch = [s for s in good if s["skill"] != "stretch"]
    chat_server.script(_answer(no_stretch), _answer(good))
    image = np.full((24, 32, 3), 90, np.uint8)
    with llm_client(chat_server) as client:
        plan = LLMPlanner(cable_demo_plan(), client).plan(scene, image=image)
    assert _steps(plan) == good
    assert plan.provenance.rounds == 2 and plan.provenance.reasoner == "llm:planner-model"
    assert plan.provenance.rejected == ["step 3 (insert cable clip1): precondition unmet: (stretched cable)"]
    first, second = chat_server.requests
    first_user = first.body["messages"][1]["content"]
    assert first_user[1]["image_url"]["url"].startswith("data:image/png;base64,")
    assert "(move_object cable clip1)" in first_user[0]["text"] and "clip3: clip kind" in first_user[0]["text"]
    assert "(define (domain cable)" in first.body["messages"][0]["content"]
    assert "precondition unmet: (stretched cable)" in second.body["messages"][-1]["content"]


def test_an_llm_that_never_corrects_its_plan_ends_with_a_clear_error(chat_server):
    scene = random_cable_scene(7, 2)
    chat_server.script(*[_answer([{"skill": "insert", "target": "cable", "context": "clip1"}])] * 3)
    with llm_client(chat_server) as client, pytest.raises(PlanningFailed) as err:
        LLMPlanner(cable_demo_plan(), client, max_rounds=3).plan(scene)
    assert "gave no valid plan in 3 round(s); nothing was executed" in str(err.value)
    assert (
        err.value.reasons
        == ("step 1 (insert cable clip1): precondition unmet: (at cable clip1) (grasped cable) (stretched cable)",) * 3
    )
    assert len(chat_server.requests) == 3


def test_unknown_objects_and_parameters_are_rejected_too(chat_server):
    scene = random_cable_scene(7, 2)
    good = _steps(SymbolicPlanner(cable_demo_plan()).plan(scene))
    bad_param = [dict(s) for s in good]
    bad_param[0]["params"] = {"wiggle_m": 0.1}
    chat_server.script(
        _answer([{"skill": "move_object", "target": "cable", "context": "clip9"}]), _answer(bad_param), _answer(good)
    )
    with llm_client(chat_server) as client:
        plan = LLMPlanner(cable_demo_plan(), client).plan(scene)
    assert plan.provenance.rejected[0] == "step 1 (move_object cable clip9): 'clip9' is not an object of the problem"
    assert "no parameter(s) ['wiggle_m']" in plan.provenance.rejected[1]


def test_an_llm_plans_parameter_out_of_its_range_goes_back_with_the_range(chat_server):
    scene = random_cable_scene(7, 2)
    good = _steps(SymbolicPlanner(cable_demo_plan()).plan(scene))
    slow = [dict(s) for s in good]
    slow[0]["params"] = {"speed_m_s": 1e-300}  # a move that would never arrive
    chat_server.script(_answer(slow), _answer(good))
    with llm_client(chat_server) as client:
        plan = LLMPlanner(cable_demo_plan(), client).plan(scene)
    assert plan.provenance.rejected == [
        "steps.0.params.speed_m_s (move_object): expected a number in [0.0001, 1.7] m/s, got 1e-300"
    ]
    assert plan.steps[0].params == {}


def test_the_reasoner_spec_picks_the_planner():
    assert isinstance(make_planner("symbolic", cable_demo_plan()), SymbolicPlanner)
    with pytest.raises(PlannerError, match="planner 'gpt' is not registered; registered planners: llm, symbolic"):
        make_planner("gpt", cable_demo_plan())


def test_both_planners_find_the_library_by_name_only_and_import_no_file_the_task_plan_names(tmp_path):
    from lemmo.skills import SkillError

    (tmp_path / "skills.py").write_text(f"import pathlib\npathlib.Path({str(tmp_path / 'marker')!r}).touch()\n")
    demo = cable_demo_plan().model_copy(update={"library": str(tmp_path / "skills.py")})
    for build in (lambda: SymbolicPlanner(demo), lambda: LLMPlanner(demo, client=None)):
        with pytest.raises(SkillError, match="demonstration task plan: library: .* is not a registered library"):
            build()
    assert not (tmp_path / "marker").exists()
