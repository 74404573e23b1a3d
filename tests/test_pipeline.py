"""A run's record (run.json): what the run was configured with, how long each stage took and how it ended."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import pytest

from lemmo.demonstration import Demonstration, DemonstrationMeta
from lemmo.pipeline import Execution, PipelineConfig, PipelineResult, analyze
from lemmo.reasoning.registry import ConditionStyle
from lemmo.skills import SkillError


def _result(outcome) -> PipelineResult:
    log = SimpleNamespace(status="completed", skills=[1, 2, 3], skill_errors=[], recoveries=[2], duration_s=41.23456)
    return PipelineResult(
        config=PipelineConfig(task="cap", reasoner="symbolic", conditions=ConditionStyle.PLAIN, seed=5, robot="sim"),
        demonstration=Path("demonstration.h5"),
        recorded=SimpleNamespace(duration_s=30.126, seated={"cap": True}),
        segmentation=None,
        demo_plan=None,
        scene=SimpleNamespace(goal_order=["inner_cap", "outer_cap"]),
        scene_image=None,
        plan=None,
        execution=Execution(log, outcome, [], 0.0),
    )


def test_the_summary_records_the_configuration_the_stage_times_and_the_ending():
    outcome = SimpleNamespace(to_dict=lambda: {"success": True, "done": {"inner_cap": True, "outer_cap": True}})
    summary = _result(outcome).summary({"record": 12.3456, "report": 1.0})
    assert summary == {
        "task": "cap",
        "reasoner": "symbolic",
        "robot": "sim",
        "stateful": False,
        "seed": 5,
        "goals": 2,
        "stage_wall_s": {"record": 12.35, "report": 1.0},
        "demonstration": {"simulated_s": 30.13, "seated": {"cap": True}},
        "execution": {
            "status": "completed",
            "skills": 3,
            "skill_errors": 0,
            "demonstrated_recoveries": 1,
            "simulated_s": 41.23,
        },
        "outcome": {"success": True, "done": {"inner_cap": True, "outer_cap": True}},
    }


def test_a_robot_without_ground_truth_has_no_outcome():
    assert _result(None).summary({})["outcome"] is None


def test_a_demonstration_naming_a_library_file_as_its_task_is_refused_without_running_it(tmp_path):
    (tmp_path / "skills.py").write_text(f"import pathlib\npathlib.Path({str(tmp_path / 'marker')!r}).touch()\n")
    meta = DemonstrationMeta(task=str(tmp_path / "skills.py"), task_description="x", robots=["leader"], source="test")
    with pytest.raises(SkillError, match="demonstration: meta.task: .*skills.py.* is not a registered library"):
        analyze(Demonstration(meta=meta))
    assert not (tmp_path / "marker").exists()


def test_a_plan_files_bad_parameter_is_refused_before_the_robot_is_opened(tmp_path, monkeypatch):
    from lemmo import pipeline
    from lemmo.planning import PlanError, SymbolicPlanner
    from lemmo.tasks.cable.scene import random_cable_scene
    from planning.fixtures import cable_demo_plan

    scene = random_cable_scene(21, 2)
    plan = SymbolicPlanner(cable_demo_plan()).plan(scene)
    hand_edited = plan.model_copy(
        update={"steps": [plan.steps[0].model_copy(update={"params": {"speed_m_s": 0.5}}), *plan.steps[1:]]}
    )
    path = tmp_path / "plan.json"
    path.write_text(hand_edited.model_dump_json().replace('"speed_m_s":0.5', '"speed_m_s":NaN'))
    monkeypatch.setattr(pipeline, "open_robot", lambda *a, **k: pytest.fail("the robot was opened"))
    with pytest.raises(PlanError, match=rf"^{path}: steps\.0\.params\.speed_m_s \(move_object\): .* got nan$"):
        pipeline.execute(path, scene)
