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
