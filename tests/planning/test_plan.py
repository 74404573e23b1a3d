"""The Plan file: a round trip, named errors for bad files, the check that a plan fits the scene it runs in, and the
check of its steps' parameters against their skills' declarations."""

from __future__ import annotations

import json
import re

import pytest

from lemmo.errors import MAX_PROBLEMS
from lemmo.planning import PlanError, SymbolicPlanner, load_plan, planner_for
from lemmo.planning.planner import recovery_cycles
from lemmo.reasoning.demo_plan import DemoStep
from lemmo.tasks.cable.scene import random_cable_scene
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.scene import random_cap_scene
from planning.fixtures import cable_demo_plan, cap_demo_plan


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
    with pytest.raises(
        PlanError, match=r"steps\.0\.skill: Input should be a valid string.*steps\.1\.context_pose\.position_m"
    ):
        load_plan(path)


def test_a_plan_runs_only_in_the_scene_it_was_made_for(plan_and_scene):
    plan, scene = plan_and_scene
    plan.check_scene(scene)
    other = random_cable_scene(6, 3)
    with pytest.raises(
        PlanError, match=r"steps\.0\.context_pose: 'clip1' stands at .* the plan was made for another scene"
    ):
        plan.check_scene(other, "plan.json")
    fewer = scene.model_validate(
        {**scene.model_dump(), "objects": [o.model_dump() for o in scene.objects if o.name != "clip3"]}
    )
    with pytest.raises(PlanError, match=r"'clip3' is not an object of the scene"):
        plan.check_scene(fewer)


def test_a_plan_carries_what_re_planning_needs(tmp_path, plan_and_scene):
    plan, scene = plan_and_scene
    loaded = load_plan(plan.save(tmp_path / "plan.json"))
    assert loaded.demonstration.model_dump(exclude={"provenance"}) == cable_demo_plan().model_dump(
        exclude={"provenance"}
    )
    again = planner_for(loaded)
    assert isinstance(again, SymbolicPlanner) and again.engine == plan.provenance.engine == "auto"
    assert again.plan(scene).steps == plan.steps


def test_a_plan_remembers_its_planner_settings(plan_and_scene):
    _, scene = plan_and_scene
    plan = SymbolicPlanner(cable_demo_plan(), engine="pyperplan").plan(scene)
    assert plan.provenance.engine == "pyperplan" and plan.provenance.max_rounds is None
    assert planner_for(plan).engine == "pyperplan"
    assert planner_for(plan, "symbolic").engine == "pyperplan"


def test_the_recovery_cycles_travel_with_the_plan(tmp_path):
    """The cap demonstration's release-grasp-tighten cycle reaches `lemmo execute` through the plan file alone."""
    demo = cap_demo_plan()
    again = [
        DemoStep(skill="grasp", target="cap"),
        DemoStep(skill="tighten", target="cap", context="bottle"),
        DemoStep(skill="release", target="cap"),
    ]
    demo.steps += again + again  # two strokes more, each after a regrasp
    plan = SymbolicPlanner(demo).plan(random_cap_scene(3))
    rebuilt = planner_for(load_plan(plan.save(tmp_path / "plan.json")))
    assert rebuilt.cycles == recovery_cycles(demo)
    assert rebuilt.cycles["tighten"].recovery == ("release", "grasp") and rebuilt.cycles["tighten"].demonstrated == 2


def test_a_plan_and_its_demonstration_are_for_one_task(tmp_path, plan_and_scene):
    data = json.loads(plan_and_scene[0].model_dump_json())
    data["demonstration"]["library"] = "cap"
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(data))
    with pytest.raises(
        PlanError, match=r"demonstration\.library: the plan is for 'cable', its demonstration task plan for 'cap'"
    ):
        load_plan(path)


def test_a_plan_of_the_first_format_is_refused_by_name(tmp_path, plan_and_scene):
    data = json.loads(plan_and_scene[0].model_dump_json())
    data["version"] = 1
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(data))
    with pytest.raises(PlanError, match=r"plan\.json: not a plan: version: Input should be 2"):
        load_plan(path)


@pytest.mark.parametrize(
    ("raw", "expected"),
    [
        ('"fast"', r"expected a number in \[0.0001, 1.7\] m/s, got str 'fast'"),
        ("[0.1, 0.2]", r"got list \[0.1, 0.2\]"),
        ("NaN", r"got nan"),
        ("1" + "0" * 4000, r"got an integer of about 4001 digits"),
        ("1e-300", r"expected a number in \[0.0001, 1.7\] m/s, got 1e-300"),
    ],
)
def test_a_plan_files_bad_parameter_is_named_with_its_step_value_and_range(tmp_path, plan_and_scene, raw, expected):
    plan, _ = plan_and_scene
    text = plan.model_dump_json(indent=2)
    step = next(i for i, s in enumerate(plan.steps) if s.skill == "stretch")
    data = json.loads(text)
    data["steps"][step]["params"] = {"speed_m_s": "PLACEHOLDER"}
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(data).replace('"PLACEHOLDER"', raw))
    with pytest.raises(PlanError) as err:
        load_plan(path).check_params(CableSkillLibrary, path)
    message = str(err.value)
    assert message.startswith(f"{path}: steps.{step}.params.speed_m_s (stretch): ")
    assert re.search(expected, message) and "\n" not in message and len(message) < 300


def test_a_plan_with_thousands_of_bad_parameters_names_the_first_and_counts_the_rest(plan_and_scene):
    plan, _ = plan_and_scene
    bad = plan.model_copy(
        update={"steps": [s.model_copy(update={"params": {"timeout_s": -1.0}}) for s in plan.steps * 1000]}
    )
    with pytest.raises(PlanError, match=rf"\.\.\. and {len(bad.steps) - MAX_PROBLEMS} more$"):
        bad.check_params(CableSkillLibrary)


def test_a_plan_naming_a_parameter_its_skill_lacks_is_named(plan_and_scene):
    plan, _ = plan_and_scene
    bad = plan.model_copy(update={"steps": [plan.steps[0].model_copy(update={"params": {"speed": 0.1}})]})
    with pytest.raises(
        PlanError, match=r"plan.json: steps.0.params: skill 'move_object' has no parameter\(s\) \['speed'\]"
    ):
        bad.check_params(CableSkillLibrary, "plan.json")


def test_the_shipped_plans_parameters_pass(plan_and_scene):
    plan_and_scene[0].check_params(CableSkillLibrary)
