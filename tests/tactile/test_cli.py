"""`lemmo segment` and `lemmo tactile patterns`: JSON and tables, the preview folder, errors without tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.demonstration import Demonstration, DemonstrationMeta, TactileStream, save

runner = CliRunner()


@pytest.fixture(scope="module")
def cap_file(cap_pair, tmp_path_factory):
    demo = Demonstration(meta=DemonstrationMeta(task="cap", robots=["leader"], source="test"))
    for name, rec in cap_pair.items():
        demo.add(TactileStream(name, rec.t_s, frames=rec.frames, reference=rec.reference))
    return save(demo, tmp_path_factory.mktemp("cli") / "cap.h5")


def test_segment_json_lists_events_and_key_timestamps(cap_file):
    result = runner.invoke(app, ["segment", str(cap_file), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert [e["status"] for e in data["events"]] == ["grasped", "under_torque", "grasped", "released", "contact_ended"]
    assert data["key_timestamps_s"] == sorted(e["t_s"] for e in data["events"])


def test_segment_table_and_preview(cap_file, tmp_path):
    result = runner.invoke(app, ["segment", str(cap_file), "--preview", str(tmp_path / "preview")])
    assert result.exit_code == 0, result.output
    assert "under_torque" in result.output and "object status" in result.output
    assert (tmp_path / "preview" / "timeline.png").stat().st_size > 5000


def test_patterns_shows_each_sensor(cap_file):
    result = runner.invoke(app, ["tactile", "patterns", str(cap_file), "--json"])
    assert result.exit_code == 0, result.output
    runs = json.loads(result.output)
    assert set(runs) == {"leader/left", "leader/right"}
    assert "twisted_flow" in [r["pattern"] for r in runs["leader/left"]]


def test_a_missing_reference_is_a_one_line_error(tmp_path):
    demo = Demonstration(meta=DemonstrationMeta(task="cap", source="test"))
    frames = np.full((3, 24, 32, 3), 100, np.uint8)
    demo.add(TactileStream("leader/left", np.arange(3) / 30.0, frames=frames))
    path = save(demo, tmp_path / "noref.h5")
    proc = subprocess.run(
        [sys.executable, "-c", "from lemmo.cli.main import run; run()", "segment", str(path)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 1
    assert "tactile/leader/left: reference: missing" in proc.stderr and "Traceback" not in proc.stderr


def test_segment_with_the_shipped_timesformer(cap_file):
    pytest.importorskip("transformers")
    result = runner.invoke(app, ["segment", str(cap_file), "--classifier", "timesformer", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output[result.output.index("{") :])
    assert data["classifier"] == "timesformer"
    assert "under_torque" in [e["status"] for e in data["events"]]


def test_dataset_then_train_writes_a_checkpoint(tmp_path):
    pytest.importorskip("transformers")
    result = runner.invoke(app, ["tactile", "dataset", str(tmp_path / "d.npz"), "--episodes", "2", "--seed", "3"])
    assert result.exit_code == 0, result.output
    result = runner.invoke(
        app,
        ["tactile", "train", str(tmp_path / "d.npz"), "--out", str(tmp_path / "ck"), "--epochs", "1", "--threads", "1"],
    )
    assert result.exit_code == 0, result.output
    assert "--episodes 2 --seed 3" in (tmp_path / "ck" / "README.md").read_text()


def test_an_unknown_classifier_is_a_usage_error(cap_file):
    result = runner.invoke(app, ["segment", str(cap_file), "--classifier", "svm"])
    assert result.exit_code != 0 and "svm" in result.output
