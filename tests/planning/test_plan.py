"""The Plan file: a round trip, named errors for bad files, and the check that a plan fits the scene it runs in."""

from __future__ import annotations

import json

import pytest
from planning.fixtures import cable_demo_plan

from lemmo.planning import PlanError, SymbolicPlanner, load_plan
from lemmo.scene import random_cable_scene


@pytest.fixture(scope="module")
def plan_and_scene():
    scene = random_cable_scene(5, 3)
    return SymbolicPlanner(cable_demo_plan()).plan(scene), scene


def test_a_plan_survives_a_round_trip(tmp_path, plan_and_scene):
    plan, _ = plan_and_scene
    assert load_plan(plan.save(tmp_path / "plan.json")) == plan


def test_bad_plan_files_are_named(tmp_path, plan_and_scene):
    path = tmp_path / "plan.json"
    with pytest.raises(PlanError, match="no such file"):
        load_plan(path)
    path.write_text("[")
    with pytest.raises(PlanError, match="not valid JSON"):
        load_plan(path)
    data = json.loads(plan_and_scene[0].model_dump_json())
    data["steps"][0]["skill"] = None
    data["steps"][1]["context_pose"] = {"position_m": [0.0], "yaw_rad": 0.0}
    path.write_text(json.dumps(data))
    with pytest.raises(PlanError, match=r"steps\.0\.skill: Input should be a valid string.*steps\.1\.context_pose\.position_m"):
        load_plan(path)


def test_a_plan_runs_only_in_the_scene_it_was_made_for(plan_and_scene):
    plan, scene = plan_and_scene
    plan.check_scene(scene)
    other = random_cable_scene(6, 3)
    with pytest.raises(PlanError, match=r"steps\.0\.context_pose: 'clip1' stands at .* the plan was made for another scene"):
        plan.check_scene(other, "plan.json")
    fewer = scene.model_validate({**scene.model_dump(), "objects": [o.model_dump() for o in scene.objects if o.name != "clip3"]})
    with pytest.raises(PlanError, match=r"'clip3' is not an object of the scene"):
        plan.check_scene(fewer)


def test_a_plan_carries_what_re_planning_needs(plan_and_scene):
    from lemmo.planning.grounding import knowledge_of

    plan, scene = plan_and_scene
    again = SymbolicPlanner(knowledge_of(plan)).plan(scene)
    assert again.steps == plan.steps and again.domain_pddl == plan.domain_pddl
