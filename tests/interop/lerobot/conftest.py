"""The tiny synthetic demonstration of support.lerobot_demo, saved, and its LeRobot export."""

from __future__ import annotations

import pytest

from lemmo.demonstration import save
from lemmo.interop.lerobot import export_lerobot
from support.lerobot_demo import tiny_demonstration


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """(demonstration, its file, its LeRobot export)."""
    folder = tmp_path_factory.mktemp("lerobot")
    demo = tiny_demonstration()
    path = save(demo, folder / "demo.h5")
    export_lerobot(path, folder / "dataset")
    return demo, path, folder / "dataset"
