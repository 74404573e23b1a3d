"""The export read by lerobot's own LeRobotDataset, in a separate environment (lerobot pins a torch older than
lemmo's): LEMMO_LEROBOT_PYTHON names its interpreter. Slow; skipped where it is unset or cannot import lerobot."""

from __future__ import annotations

import json
import os
import subprocess

import pytest

pytestmark = pytest.mark.slow

READ = """
import json, sys
from lerobot.datasets.lerobot_dataset import LeRobotDataset
dataset = LeRobotDataset("lemmo/tiny", root=sys.argv[1], video_backend="pyav")
frame = dataset[3]
print(json.dumps({"frames": len(dataset), "fps": dataset.fps, "task": frame["task"],
                  "camera": list(frame["observation.images.top"].shape),
                  "wrench": frame["observation.wrench.leader"].tolist(), "timestamp": float(frame["timestamp"])}))
"""


def _lerobot_python() -> str:
    python = os.environ.get("LEMMO_LEROBOT_PYTHON")
    if not python:
        pytest.skip("LEMMO_LEROBOT_PYTHON is not set (an interpreter with lerobot installed)")
    probe = subprocess.run([python, "-c", "import lerobot.datasets.lerobot_dataset"], capture_output=True, text=True)
    if probe.returncode:
        pytest.skip(f"{python} cannot import lerobot: {probe.stderr.strip().splitlines()[-1:]}")
    return python


def test_lerobot_reads_the_export(tiny):
    python = _lerobot_python()
    demo, _, root = tiny
    ran = subprocess.run([python, "-c", READ, str(root)], capture_output=True, text=True, timeout=600)
    assert ran.returncode == 0, ran.stderr
    got = json.loads(ran.stdout.strip().splitlines()[-1])
    assert got["frames"] == len(demo.cameras["top"]) and got["fps"] == 20
    assert got["task"] == "mount the cable"
    assert got["camera"] == [3, 32, 48]  # lerobot hands out channel-first images
    assert got["timestamp"] == pytest.approx(3 / 20)
    assert got["wrench"] == pytest.approx(demo.wrench["leader"].wrench[3].tolist(), rel=1e-6)
