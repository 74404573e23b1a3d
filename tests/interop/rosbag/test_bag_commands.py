"""`lemmo export bag` and `lemmo import bag`: thin commands over export_bag / import_bag; errors are named, not traced."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.demonstration import load

runner = CliRunner()


def test_export_then_import_on_the_command_line(tmp_path, demo_file):
    bag, back = tmp_path / "bag", tmp_path / "back.h5"
    result = runner.invoke(app, ["export", "bag", str(demo_file), "--out", str(bag)])
    assert result.exit_code == 0, result.output
    assert "lemmo_mapping.yaml" in result.output
    result = runner.invoke(app, ["import", "bag", str(bag), "--out", str(back)])  # the mapping inside the bag
    assert result.exit_code == 0, result.output
    assert "wrench/leader 2000" in result.output
    with load(demo_file) as a, load(back) as b:
        np.testing.assert_array_equal(b.wrench["leader"].wrench, a.wrench["leader"].wrench)


def test_a_bad_bag_prints_a_named_error_without_traceback(tmp_path, demo_file):
    mapping = tmp_path / "map.yaml"
    mapping.write_text("task: cable\nwrench:\n  leader: {topic: /ft}\n")
    proc = subprocess.run(
        [
            sys.executable,
            "-c",
            "from lemmo.cli.main import run; run()",
            "import",
            "bag",
            str(tmp_path / "nothing"),
            "--map",
            str(mapping),
            "--out",
            str(tmp_path / "o.h5"),
            "--on-disorder",
            "drop",
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 1
    stderr = "".join(proc.stderr.split())  # rich wraps long lines
    assert "nothing:(bag):nosuchfileorfolder" in stderr and "Traceback" not in stderr


def test_import_reads_custom_types_from_msg_dir(tmp_path, franka2, write_ros2_bag, without_definitions, franka_msg_dir):
    topic = "/franka_state_controller/franka_states"
    messages = [(topic, franka2.state(t, np.arange(6.0) + t, np.eye(4).flatten(order="F"))) for t in (1.0, 1.001)]
    bag = without_definitions(write_ros2_bag(tmp_path / "bag", messages, storage="sqlite3"))
    mapping = tmp_path / "franka.yaml"
    mapping.write_text(f"task: cable\nwrench:\n  leader: {{topic: {topic}, field: O_F_ext_hat_K}}\n")
    args = ["import", "bag", str(bag), "--map", str(mapping), "--out", str(tmp_path / "o.h5")]
    result = runner.invoke(app, [*args, "--msg-dir", str(franka_msg_dir)])
    assert result.exit_code == 0, result.output
    assert "wrench/leader 2" in result.output
    with load(tmp_path / "o.h5") as demo:
        np.testing.assert_allclose(demo.wrench["leader"].wrench[1], np.arange(6.0) + 1.001)
