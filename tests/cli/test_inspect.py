"""`lemmo inspect`: prints what was written, as a table or one JSON object; bad files get a coloured, named error."""

from __future__ import annotations

import json
import subprocess
import sys

from typer.testing import CliRunner

from lemmo.cli.main import app

runner = CliRunner()


def test_json_is_one_object_with_every_stream(demo_file):
    result = runner.invoke(app, ["inspect", str(demo_file), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert {s["path"]: s["samples"] for s in data["streams"]}["wrench/leader"] == 2000
    assert data["task"] == "cable"


def test_table_lists_streams_and_rates(demo_file):
    result = runner.invoke(app, ["inspect", str(demo_file)])
    assert result.exit_code == 0, result.output
    for text in ("camera/top", "tactile/leader/left", "wrench/leader", "1000.0", "frames 24x32x3 uint8"):
        assert text in result.output


def test_scene_files_are_validated_and_printed(tmp_path):
    from lemmo.scene import default_scene_path

    result = runner.invoke(app, ["inspect", str(default_scene_path("cap")), "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.output)["task"] == "cap"


def test_console_script_prints_named_error_and_exits_nonzero(tmp_path):
    bad = tmp_path / "bad.h5"
    bad.write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 64)
    proc = subprocess.run(
        [sys.executable, "-c", "from lemmo.cli.main import run; run()", "inspect", str(bad)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 1
    assert "error:" in proc.stderr and str(bad) in proc.stderr and "Traceback" not in proc.stderr
