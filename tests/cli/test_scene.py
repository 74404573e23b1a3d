"""`lemmo scene check` and `lemmo scene random`."""

from __future__ import annotations

from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.scene import default_scene_path, load_scene

runner = CliRunner()


def test_check_accepts_the_shipped_scenes():
    for task in ("cable", "cap"):
        result = runner.invoke(app, ["scene", "check", str(default_scene_path(task))])
        assert result.exit_code == 0 and result.output.startswith("ok:"), result.output


def test_random_writes_a_valid_scene(tmp_path):
    out = tmp_path / "s.yaml"
    result = runner.invoke(
        app, ["scene", "random", "--task", "cable", "--clips", "6", "--seed", "4", "--out", str(out)]
    )
    assert result.exit_code == 0, result.output
    assert len(load_scene(out).of_type("clip")) == 6


def test_ranges_lists_every_tasks_physics_and_one_tasks_with_task():
    every = runner.invoke(app, ["scene", "ranges", "--markdown"])
    assert every.exit_code == 0, every.output
    assert all(f"`{name}`" in every.output for name in ("cable_diameter_m", "thread_pitch_m", "tight_clearance_m"))
    assert every.output.count("`wrench_force_noise_n`") == 1  # the wrist sensor's, shared by every task
    peg = runner.invoke(app, ["scene", "ranges", "--task", "peg", "--markdown"])
    assert peg.exit_code == 0, peg.output
    assert "`tight_clearance_m` | 0.0001 | 0.0003 | m |" in peg.output and "`wrench_force_bias_n`" in peg.output
    assert "cable_diameter_m" not in peg.output


def test_ranges_of_an_unknown_task_names_the_registered_ones():
    result = runner.invoke(app, ["scene", "ranges", "--task", "knot"])
    assert result.exit_code != 0 and "--task: task 'knot' is not registered" in str(result.exception)
