"""The README's command path (record, analyze, plan, execute) executes a new scene exactly as `lemmo demo`'s library
path does with the same seeds: nothing the demonstration taught is lost between the files."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from lemmo import pipeline
from lemmo.cli.main import app
from lemmo.planning import load_execution_log, load_plan
from lemmo.reasoning.demo_plan import load_demo_plan
from lemmo.scene import load_scene

runner = CliRunner()
EXECUTION_SEED = 3


def _invoke(*args: str) -> str:
    result = runner.invoke(app, list(args))
    assert result.exit_code == 0, f"lemmo {' '.join(args)}: {result.output}{result.exception!r}"
    return result.output


def _command_path(tmp, task: str, record_seed: int, scene_args: tuple[str, ...]):
    """The README's five steps, command by command; each stage reads only the previous stage's file."""
    _invoke("record", "--task", task, "--seed", str(record_seed), "--out", str(tmp / "demo.h5"))
    _invoke("analyze", str(tmp / "demo.h5"), "--out", str(tmp / "demo_plan.json"))
    _invoke("scene", "random", "--task", task, *scene_args, "--out", str(tmp / "scene.yaml"))
    _invoke("plan", str(tmp / "demo_plan.json"), "--scene", str(tmp / "scene.yaml"), "--out", str(tmp / "plan.json"))
    result = runner.invoke(
        app,
        [
            "execute",
            str(tmp / "plan.json"),
            "--scene",
            str(tmp / "scene.yaml"),
            "--seed",
            str(EXECUTION_SEED),
            "--log",
            str(tmp / "log.json"),
        ],
    )
    assert result.exception is None or isinstance(result.exception, SystemExit), result.output
    return load_demo_plan(tmp / "demo_plan.json"), load_plan(tmp / "plan.json"), load_execution_log(tmp / "log.json")


def _library_path(tmp, task: str):
    """What `lemmo demo` does in memory (`lemmo.pipeline`'s stages) with the same demonstration file, scene and seed."""
    demo_file, scene = tmp / "demo.h5", load_scene(tmp / "scene.yaml")
    demo_plan = pipeline.analyze(demo_file, task, segmentation=pipeline.segment(demo_file))
    plan, planner = pipeline.plan_scene(demo_plan, scene)
    return demo_plan, plan, pipeline.execute_in_sim(plan, scene, planner, EXECUTION_SEED).log


def _same_run(tmp, task: str, record_seed: int, scene_args: tuple[str, ...]):
    cli_demo, cli_plan, cli_log = _command_path(tmp, task, record_seed, scene_args)
    lib_demo, lib_plan, lib_log = _library_path(tmp, task)
    assert cli_demo.model_dump(exclude={"provenance"}) == lib_demo.model_dump(exclude={"provenance"})
    assert cli_plan.model_dump(exclude={"provenance", "demonstration"}) == lib_plan.model_dump(
        exclude={"provenance", "demonstration"}
    )
    assert [s.step for s in cli_log.skills] == [s.step for s in lib_log.skills]
    assert cli_log.model_dump(exclude={"wall_s"}) == lib_log.model_dump(exclude={"wall_s"})
    return cli_log


def test_a_cap_scene_that_needs_several_strokes_runs_the_same_from_the_files(tmp_path):
    log = _same_run(tmp_path, "cap", 31337, ("--seed", "77"))
    strokes = [s for s in log.skills if s.skill == "tighten" and s.target == "inner_cap"]
    assert len(strokes) > 1 and [s.outcome for s in strokes[:-1]] == ["condition_never_met"] * (len(strokes) - 1)
    regrasps = [s.skill for s in log.skills[log.skills.index(strokes[0]) + 1 :][:2]]
    assert regrasps == ["release", "grasp"], "the demonstrated recovery cycle follows a stroke that ran out"
    assert log.status == "completed"


@pytest.mark.slow
def test_a_cable_scene_runs_the_same_from_the_files(tmp_path):
    log = _same_run(tmp_path, "cable", 0, ("--seed", "5", "--clips", "2"))
    assert [s.step for s in log.skills if s.skill == "insert"] == ["(insert cable clip1)", "(insert cable clip2)"]


@pytest.mark.slow
def test_a_peg_board_runs_the_same_from_the_files(tmp_path):
    log = _same_run(tmp_path, "peg", 0, ("--seed", "1", "--goals", "2"))
    inserted = {s.context for s in log.skills if s.skill == "insert"}
    assert inserted == set(load_scene(tmp_path / "scene.yaml").goal_order)
