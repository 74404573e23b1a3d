"""`lemmo plan`, `lemmo execute` and `lemmo demo` from the command line."""

from __future__ import annotations

import json

import pytest
from planning.fixtures import cable_demo_plan
from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.planning import load_plan
from lemmo.scene import random_cable_scene, save_scene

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
    assert [str(s) for s in plan.steps] == ["(move_object cable clip1)", "(grasp cable)", "(stretch cable)",
                                            "(insert cable clip1)"]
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


def test_the_cap_demo_says_the_cap_world_is_missing():
    result = runner.invoke(app, ["demo", "--task", "cap"])
    assert result.exit_code != 0 and "no cap world yet" in str(result.exception)


def test_execute_json_reports_every_skill_and_the_simulators_ground_truth(files):
    tmp, demo, scene = files
    runner.invoke(app, ["plan", str(demo), "--scene", str(scene), "--out", str(tmp / "plan.json")])
    result = runner.invoke(app, ["execute", str(tmp / "plan.json"), "--scene", str(scene), "--json",
                                 "--log", str(tmp / "log.json")])
    report = json.loads(result.output)
    assert report["outcome"]["task"] == "cable" and list(report["outcome"]["done"]) == ["clip1"]
    assert report["skills"][0]["step"] == "(move_object cable clip1)"
    assert all(set(s) == {"step", "attempt", "outcome", "message", "diagnosis", "decision"} for s in report["skills"])
    assert report["status"] in ("completed", "aborted")
    assert (report["status"] == "completed") == (report["goals_believed_reached"] == ["(inserted cable clip1)"])


@pytest.mark.slow
def test_demo_runs_end_to_end_into_a_run_folder(tmp_path):
    result = runner.invoke(app, ["demo", "--runs", str(tmp_path), "--clips", "4"])
    assert result.exit_code == 0, result.output
    (run,) = list(tmp_path.iterdir())
    names = {p.relative_to(run).as_posix() for p in run.rglob("*") if p.is_file()}
    assert {"demonstration.h5", "segmentation.json", "demo_plan.json", "scene.yaml", "plan.json",
            "execution_log.json", "execution.mp4", "report.html", "plots/segmentation.png"} <= names
    assert "new scene: per clip" in result.output and "stages" in result.output
