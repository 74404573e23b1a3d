"""The export read by lerobot's own LeRobotDataset, where lerobot is installed (a separate environment: it pins a
torch older than lemmo's). Slow, and skipped where `lerobot` cannot be imported."""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.slow


def test_lerobot_reads_the_export(tiny):
    lerobot_dataset = pytest.importorskip("lerobot.datasets.lerobot_dataset", reason="lerobot is not installed here")
    demo, _, root = tiny
    dataset = lerobot_dataset.LeRobotDataset("lemmo/tiny", root=root)
    assert len(dataset) == len(demo.cameras["top"])
    frame = dataset[3]
    assert tuple(frame["observation.images.top"].shape) == (3, 32, 48)  # lerobot hands out CHW floats
    assert tuple(frame["observation.wrench.leader"].shape) == (6,)
    assert frame["task"] == "mount the cable"
