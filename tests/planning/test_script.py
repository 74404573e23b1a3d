"""`lemmo plan --format python`: the plan as a script calling the skill library, one line per step, which runs on
a registered robot (here the simulator) and stops at the first skill that fails."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.planning import SymbolicPlanner
from lemmo.planning.script import plan_script
from lemmo.scene import save_scene
from lemmo.tasks.cable.scene import random_cable_scene
from lemmo.tasks.cap.scene import random_cap_scene
from planning.fixtures import cable_demo_plan, cap_demo_plan

REPO = Path(__file__).resolve().parents[2]
ENV = {**os.environ, "MUJOCO_GL": "egl"}


def test_the_script_calls_the_skill_library_once_per_step_as_the_paper_prints_a_plan(tmp_path):
    demo = cable_demo_plan().save(tmp_path / "demo_plan.json")
    scene = save_scene(random_cable_scene(41, 1), tmp_path / "scene.yaml")
    result = CliRunner().invoke(
        app, ["plan", str(demo), "--scene", str(scene), "--out", str(tmp_path / "plan.py"), "--format", "python"]
    )
    assert result.exit_code == 0, result.output
    text = (tmp_path / "plan.py").read_text()
    assert "    cable_skill_library.insert('cable', 'clip1')\n" in text
    assert "    cable_skill_library.move_object('cable', 'clip1')\n" in text
    module = ast.parse(text)
    imports = [n for n in ast.walk(module) if isinstance(n, ast.Import | ast.ImportFrom)]
    assert [(n.module, [a.name for a in n.names]) for n in imports] == [("lemmo.planning.script", ["run_script"])]
    assert f"SCENE = {str(scene.resolve())!r}" in text and "def is_inserted(p, s)" in text


def test_an_unknown_format_is_named(tmp_path):
    demo = cable_demo_plan().save(tmp_path / "demo_plan.json")
    scene = save_scene(random_cable_scene(41, 1), tmp_path / "scene.yaml")
    result = CliRunner().invoke(app, ["plan", str(demo), "--scene", str(scene), "--out", "x", "--format", "yaml"])
    assert result.exit_code == 2 and "expected json or python" in result.output


def _script(tmp_path, plan, scene) -> Path:
    scene_file = save_scene(scene, tmp_path / "scene.yaml")
    script = tmp_path / "plan.py"
    script.write_text(plan_script(plan, scene_file))
    return script


def test_the_generated_script_runs_its_steps_on_the_simulator(tmp_path):
    scene = random_cap_scene(3, roles=("inner",))
    plan = SymbolicPlanner(cap_demo_plan()).plan(scene)
    first = plan.model_copy(update={"steps": plan.steps[:2]})  # grasp the cap, set it on the bottle
    run = subprocess.run(
        [sys.executable, str(_script(tmp_path, first, scene)), "--robot", "sim"],
        cwd=REPO,
        env=ENV,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert "  1 (grasp inner_cap)" in run.stdout and "  2 (move_object inner_cap bottle)" in run.stdout
    assert "ground truth from sim: failure (inner_cap: not done)" in run.stdout  # not tightened: not in the plan


INJECTED = "\"\"\"'\n__import__('os').system('touch marker')\n#\"'"


def test_every_string_the_script_embeds_is_a_literal_so_names_cannot_inject_code(tmp_path):
    scene = random_cable_scene(41, 1)
    plan = SymbolicPlanner(cable_demo_plan()).plan(scene)
    provenance = plan.provenance.model_copy(update={"reasoner": f"llm:model{INJECTED}"})
    hostile = plan.model_copy(update={"provenance": provenance})
    scene_file = save_scene(scene, tmp_path / f"scene{INJECTED}.yaml")
    script = tmp_path / "plan.py"
    script.write_text(plan_script(hostile, scene_file))
    module = ast.parse(script.read_text())
    calls = {ast.unparse(n.func) for n in ast.walk(module) if isinstance(n, ast.Call)}
    steps = {f"cable_skill_library.{step.skill}" for step in plan.steps}
    assert calls == {"run_script", "SystemExit", *steps}
    strings = {n.value for n in ast.walk(module) if isinstance(n, ast.Constant) and isinstance(n.value, str)}
    assert str(scene_file.resolve()) in strings and f"llm:model{INJECTED}" in strings
    env = {**ENV, "PYTHONPATH": str(REPO / "src")}
    run = subprocess.run(
        [sys.executable, str(script), "--help"], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert not (tmp_path / "marker").exists()


def test_a_script_finds_its_library_by_name_only(tmp_path):
    from lemmo.planning.script import run_script
    from lemmo.skills import SkillError

    scene_file = save_scene(random_cap_scene(3, roles=("inner",)), tmp_path / "scene.yaml")
    (tmp_path / "skills.py").write_text(f"import pathlib\npathlib.Path({str(tmp_path / 'marker')!r}).touch()\n")
    with pytest.raises(SkillError, match="LIBRARY: .*skills.py.* is not a registered library"):
        run_script(lambda skills: None, str(scene_file), str(tmp_path / "skills.py"), [], argv=[])
    assert not (tmp_path / "marker").exists()


def test_a_script_stops_at_the_first_skill_that_fails_and_returns_1(tmp_path):
    from lemmo.planning.script import run_script

    scene_file = save_scene(random_cap_scene(3, roles=("inner",)), tmp_path / "scene.yaml")
    said = []

    def carry_before_grasp(cap_skill_library):
        cap_skill_library.move_object("inner_cap", "bottle")  # the cap was never grasped
        cap_skill_library.release("inner_cap")

    status = run_script(carry_before_grasp, str(scene_file), "cap", [], argv=[], say=said.append)
    assert status == 1 and said[0].startswith("  1 (move_object inner_cap bottle) precondition_failed")
    assert said[1].startswith("stopped: (move_object inner_cap bottle) returned precondition_failed")


@pytest.mark.slow
def test_a_one_clip_cable_script_seats_the_clip_on_the_simulator(tmp_path):
    scene = random_cable_scene(7, 1)
    plan = SymbolicPlanner(cable_demo_plan(updated=True)).plan(scene)
    run = subprocess.run(
        [sys.executable, str(_script(tmp_path, plan, scene))],
        cwd=REPO,
        env=ENV,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert "ground truth from sim: success (clip1: done)" in run.stdout
