"""Tactile clips from video files: the frame size a header claims is checked before a frame is decoded."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.interop.lerobot.mp4 import Mp4Writer
from lemmo.tactile.errors import TactileError
from lemmo.tactile.video import read_video


def _video(path, width_px: int, height_px: int, frames: int = 2):
    writer = Mp4Writer(path, 25.0, width_px, height_px)
    for _ in range(frames):
        writer.append(np.full((height_px, width_px, 3), 128, np.uint8))
    writer.close()
    return path


def test_a_video_of_frames_over_the_frame_limits_is_refused_from_its_header(tmp_path, monkeypatch):
    path = _video(tmp_path / "wide.mp4", 8200, 16)
    monkeypatch.setattr("lemmo.tactile.video._count", lambda decode, path: pytest.fail("frames were decoded"))
    with pytest.raises(
        TactileError, match=r"wide.mp4: its header claims frames of 16x8200 px; a frame side has at most 8192"
    ):
        read_video(path)


def test_a_video_within_the_limits_reads_as_before(tmp_path):
    clip = read_video(_video(tmp_path / "small.mp4", 48, 32, frames=3))
    assert len(clip.frames) == 3 and clip.size_px == (48, 32) and clip.fps == 25.0
    assert clip.frames[0:3].shape == (3, 32, 48, 3)
