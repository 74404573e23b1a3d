"""`lemmo plan`, `lemmo execute` and `lemmo demo` from the command line."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.planning import load_plan
from lemmo.reasoning.demo_plan import ConditionVersion
from lemmo.scene import save_scene
from lemmo.tasks.cable.scene import random_cable_scene
from lemmo.tasks.cap.scene import random_cap_scene
from planning.fixtures import cable_demo_plan, cap_demo_plan

runner = CliRunner()


@pytest.fixture
def files(tmp_path):
    demo = cable_demo_plan().save(tmp_path / "demo_plan.json")
    scene = save_scene(random_cable_scene(41, 1), tmp_path / "scene.yaml")
    return tmp_path, demo, scene


def test_plan_writes_a_validated_plan_and_lists_its_steps(files):
    tmp, demo, scene = files
    result = runner.invoke(app, ["plan", str(demo), "--scene", str(scene), "--out", str(tmp / "plan.json")])
    assert result.exit_code == 0, result.output
    plan = load_plan(tmp / "plan.json")
    assert [str(s) for s in plan.steps] == [
        "(move_object cable clip1)",
        "(grasp cable)",
        "(stretch cable)",
        "(insert cable clip1)",
    ]
    assert "1 round(s) with symbolic" in result.output and "(insert cable clip1)" in result.output


def test_bad_inputs_are_named(files):
    tmp, demo, scene = files
    (tmp / "broken.json").write_text("{}")
    result = runner.invoke(app, ["plan", str(tmp / "broken.json"), "--scene", str(scene), "--out", str(tmp / "p.json")])
    assert result.exit_code != 0 and "broken.json" in str(result.exception)
    runner.invoke(app, ["plan", str(demo), "--scene", str(scene), "--out", str(tmp / "plan.json")])
    other = save_scene(random_cable_scene(42, 1), tmp / "other.yaml")
    result = runner.invoke(app, ["execute", str(tmp / "plan.json"), "--scene", str(other)])
    assert result.exit_code != 0 and "the plan was made for another scene" in str(result.exception)


def test_execute_json_on_a_cap_scene_seats_the_cap_stroke_by_stroke(tmp_path):
    seated_at = ConditionVersion(source="p.resistance_torque_nm() > 0.25")
    demo = cap_demo_plan()
    demo = demo.model_copy(update={"conditions": [demo.conditions[0].model_copy(update={"updated": seated_at})]})
    demo.save(tmp_path / "demo_plan.json")
    scene = save_scene(random_cap_scene(3, roles=("inner",)), tmp_path / "scene.yaml")
    result = runner.invoke(
        app, ["plan", str(tmp_path / "demo_plan.json"), "--scene", str(scene), "--out", str(tmp_path / "plan.json")]
    )
    assert result.exit_code == 0, result.output
    result = runner.invoke(app, ["execute", str(tmp_path / "plan.json"), "--scene", str(scene), "--json"])
    report = json.loads(result.output)
    strokes = [s for s in report["skills"] if s["step"] == "(tighten inner_cap bottle)"]
    assert [s["outcome"] for s in strokes[:-1]] == ["condition_never_met"] * (len(strokes) - 1)
    assert len(strokes) >= 2 and strokes[-1]["outcome"] == "success"
    assert report["status"] == "completed" and report["goals_believed_reached"] == ["(tightened inner_cap bottle)"]
    assert report["outcome"]["done"] == {"inner_cap": True}
    assert 0.25 <= report["outcome"]["final_torque_nm"]["inner_cap"] < 0.45


def test_demo_refuses_an_unknown_task():
    result = runner.invoke(app, ["demo", "--task", "knot"])
    assert result.exit_code != 0 and "task 'knot' is not registered; registered tasks: cable, cap, peg" in str(
        result.exception
    )


def test_execute_json_reports_every_skill_and_the_simulators_ground_truth(files):
    tmp, demo, scene = files
    runner.invoke(app, ["plan", str(demo), "--scene", str(scene), "--out", str(tmp / "plan.json")])
    result = runner.invoke(
        app, ["execute", str(tmp / "plan.json"), "--scene", str(scene), "--json", "--log", str(tmp / "log.json")]
    )
    report = json.loads(result.output)
    assert report["outcome"]["task"] == "cable" and list(report["outcome"]["done"]) == ["clip1"]
    assert report["skills"][0]["step"] == "(move_object cable clip1)"
    assert all(
        set(s) == {"step", "attempt", "outcome", "message", "diagnosis", "decision", "recovery"}
        for s in report["skills"]
    )
    assert report["status"] in ("completed", "aborted")
    assert (report["status"] == "completed") == (report["goals_believed_reached"] == ["(inserted cable clip1)"])


@pytest.mark.slow
def test_demo_runs_end_to_end_into_a_run_folder(tmp_path):
    result = runner.invoke(app, ["demo", "--runs", str(tmp_path), "--clips", "4"])
    assert result.exit_code == 0, result.output
    (run,) = list(tmp_path.iterdir())
    names = {p.relative_to(run).as_posix() for p in run.rglob("*") if p.is_file()}
    assert {
        "demonstration.h5",
        "segmentation.json",
        "demo_plan.json",
        "scene.yaml",
        "plan.json",
        "execution_log.json",
        "execution.mp4",
        "report.html",
        "plots/segmentation.png",
    } <= names
    assert "new scene: per clip" in result.output and "stages" in result.output


@pytest.mark.slow
def test_the_cap_demo_seats_both_caps_of_a_new_scene(tmp_path):
    result = runner.invoke(app, ["demo", "--task", "cap", "--runs", str(tmp_path), "--no-video"])
    assert result.exit_code == 0, result.output
    (run,) = list(tmp_path.iterdir())
    summary = json.loads((run / "run.json").read_text())
    assert summary["demonstration"]["seated"] == {"cap": True}
    assert summary["outcome"]["done"] == {"inner_cap": True, "outer_cap": True}
    assert "new scene: per cap" in result.output
