"""`lemmo tactile track` and `lemmo tactile classify`: the JSON layouts, the sources they read, one-line errors."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys

import cv2
import numpy as np
import pytest
from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.demonstration import Demonstration, DemonstrationMeta, TactileStream, save
from lemmo.tactile.clip import open_clip, track_clip
from lemmo.tactile.errors import TactileError
from lemmo.tactile.patterns import Pattern
from lemmo.tactile.video import read_video

runner = CliRunner()
PATTERN_NAMES = {p.value for p in Pattern}


def _write_video(path, frames: np.ndarray, fps: float = 25.0) -> None:
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), fps, frames.shape[2:0:-1])
    for frame in frames:
        writer.write(cv2.cvtColor(frame, cv2.COLOR_RGB2BGR))
    writer.release()


@pytest.fixture(scope="module")
def cap_h5(cap_pair, tmp_path_factory):
    demo = Demonstration(meta=DemonstrationMeta(task="cap", robots=["leader"], source="test"))
    for name, rec in cap_pair.items():
        demo.add(TactileStream(name, rec.t_s, frames=rec.frames, reference=rec.reference))
    return save(demo, tmp_path_factory.mktemp("clip") / "cap.h5")


def test_track_a_demonstrations_stream_writes_the_markers_of_every_frame(cap_h5, cap_pair, tmp_path):
    out = tmp_path / "track.json"
    result = runner.invoke(app, ["tactile", "track", f"{cap_h5}:tactile/leader/left", "--json", str(out)])
    assert result.exit_code == 0, result.output
    assert "grid 7 x 9" in result.output  # the simulator's pad, found
    data = json.loads(out.read_text())
    assert set(data) == {"fps", "width_px", "height_px", "frames"}
    assert (data["width_px"], data["height_px"]) == (320, 240) and data["fps"] == pytest.approx(30.0)
    rec = cap_pair["leader/left"]
    assert len(data["frames"]) == len(rec.t_s)
    frame = data["frames"][0]
    assert set(frame) == {"t_s", "markers", "dropped"} and len(frame["markers"]) == 63 and frame["dropped"] == []
    assert all(len(m) == 4 for m in frame["markers"])
    x0, y0, x, y = np.array(frame["markers"]).T
    assert np.allclose(x0, x, atol=0.5) and np.allclose(y0, y, atol=0.5)  # the start is at rest (image noise)


def test_classify_a_video_writes_runs_and_the_dominant_pattern(cap_pair, tmp_path):
    video = tmp_path / "cap_left.avi"
    _write_video(video, cap_pair["leader/left"].frames)
    out = tmp_path / "classify.json"
    result = runner.invoke(app, ["tactile", "classify", str(video), "--json", str(out)])
    assert result.exit_code == 0, result.output
    data = json.loads(out.read_text())
    assert set(data) == {"runs", "pattern"} and data["pattern"] in PATTERN_NAMES
    assert all(set(r) == {"pattern", "start_s", "end_s"} and r["pattern"] in PATTERN_NAMES for r in data["runs"])
    patterns = [r["pattern"] for r in data["runs"]]
    assert patterns[0] == "no_contact" and "sourcing" in patterns and "sinking" in patterns
    window = runner.invoke(app, ["tactile", "classify", str(video), "--window", "--json", str(out)])
    assert window.exit_code == 0, window.output
    data = json.loads(out.read_text())
    assert len(data["runs"]) == 1 and data["runs"][0]["pattern"] == data["pattern"]


def _cli(*args: str) -> tuple[int, str]:
    """Exit code and stderr, unwrapped (the console wraps long lines at its width)."""
    proc = subprocess.run(
        [sys.executable, "-c", "from lemmo.cli.main import run; run()", *args],
        capture_output=True,
        text=True,
        env={**os.environ, "COLUMNS": "400"},
    )
    return proc.returncode, proc.stderr


def test_a_file_opencv_cannot_decode_is_a_one_line_error(tmp_path):
    bad = tmp_path / "broken.avi"
    bad.write_bytes(b"not a video at all" * 100)
    code, err = _cli("tactile", "track", str(bad))
    assert code == 1 and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert f"{bad}: OpenCV (and PyAV) cannot decode" in err


def test_a_clip_with_no_markers_is_a_one_line_error(tmp_path):
    video = tmp_path / "plain.avi"
    rng = np.random.default_rng(0)
    _write_video(video, rng.integers(90, 150, (4, 240, 320, 3)).astype(np.uint8))
    with pytest.raises(TactileError, match=rf"^{re.escape(str(video))}: frame 0: found \d+ markers, expected a grid"):
        with open_clip(str(video)) as clip:
            track_clip(clip)


def test_an_unknown_stream_names_the_ones_there(cap_h5):
    with pytest.raises(TactileError, match="no such tactile stream; expected one of tactile/leader/left, tactile/"):
        with open_clip(f"{cap_h5}:tactile/leader/middle"):
            pass


def test_pyav_reads_a_video_where_opencv_cannot(cap_pair, tmp_path, monkeypatch):
    pytest.importorskip("av")
    from lemmo.tactile import video as video_module

    path = tmp_path / "clip.avi"
    frames = cap_pair["leader/left"].frames[:12]
    _write_video(path, frames)
    monkeypatch.setattr(video_module, "_opencv_frames", lambda path: iter(()))
    clip = video_module.read_video(path)
    decoded = clip.frames[:]
    assert clip.fps == pytest.approx(25.0) and decoded.shape == frames.shape
    assert np.abs(decoded.astype(int) - frames).mean() < 6  # the same frames, through a lossy codec


def test_a_video_is_decoded_as_its_frames_are_read(cap_pair, tmp_path):
    path = tmp_path / "clip.avi"
    frames = cap_pair["leader/left"].frames[:20]
    _write_video(path, frames)
    clip = read_video(path)
    assert len(clip.frames) == 20 and clip.size_px == (320, 240)
    chunks = np.concatenate([clip.frames[0:8], clip.frames[8:20]])
    assert np.array_equal(chunks, clip.frames[:]) and np.array_equal(clip.frames[-1], chunks[-1])
    assert np.array_equal(clip.frames[3], chunks[3])  # going back decodes from the start again
