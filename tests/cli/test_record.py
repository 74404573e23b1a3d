"""`lemmo record` says per goal object whether the demonstration left it done, in the task's own word."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

import lemmo.pipeline
from lemmo.cli.main import app
from lemmo.sim.demonstrator import RecordReport

runner = CliRunner()


@pytest.mark.parametrize(
    ("task", "said"),
    [("cable", "clip1: seated, clip2: not seated"), ("peg", "clip1: done, clip2: not done")],
)
def test_each_goal_is_reported_in_the_tasks_word(monkeypatch, tmp_path, task, said):
    def record(task, out, scene, seed, camera, images, preview):
        return RecordReport(Path(out), 10.0, 1.0, {"clip1": True, "clip2": False})

    monkeypatch.setattr(lemmo.pipeline, "record", record)
    result = runner.invoke(app, ["record", "--task", task, "--out", str(tmp_path / "d.h5")])
    assert result.exit_code == 0, result.output
    assert result.output.strip().endswith(f"(10.0 s simulated in 1.0 s; {said})")
