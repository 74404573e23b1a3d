"""An H.264 image stream in an MP4 for Rerun: the stored packets, not re-encoded, each frame at its own time."""

from __future__ import annotations

import io

import av
import numpy as np
import pytest

from lemmo.demonstration import load, save
from lemmo.viz.video import is_h264, mp4_of


def _rgb(packets: list[bytes]) -> list[np.ndarray]:
    codec = av.CodecContext.create("h264", "r")
    frames = [f for p in packets for f in codec.decode(av.Packet(p))] + list(codec.decode(None))
    return [f.to_ndarray(format="rgb24") for f in frames]


@pytest.fixture
def video_file(tmp_path, make_demonstration):
    return save(make_demonstration(seconds=6.0), tmp_path / "demo.h5", images="video")


def test_the_mp4_holds_the_stored_frames_at_their_times(video_file):
    with load(video_file) as demo:
        camera = demo.cameras["top"]
        stored = _rgb([row.tobytes() for row in camera.frames.packets[()]])
        with av.open(io.BytesIO(mp4_of(camera.frames, camera.t_s))) as container:
            video = container.streams.video[0]
            decoded = [(f.pts * video.time_base, f.to_ndarray(format="rgb24")) for f in container.decode(video)]
        t_s = np.asarray(camera.t_s)
    assert len(decoded) == len(stored) == len(t_s) == 60
    assert all(np.array_equal(a, b) for (_, a), b in zip(decoded, stored)), "the frames are the stored ones"
    assert np.allclose([float(t) for t, _ in decoded], t_s - t_s[0], atol=1e-6)


def test_only_h264_streams_are_taken_as_video(tmp_path, make_demonstration, video_file):
    lossless = save(make_demonstration(seconds=1.0), tmp_path / "lossless.h5", images="lossless")
    raw = save(make_demonstration(seconds=1.0), tmp_path / "raw.h5")
    with load(video_file) as v, load(lossless) as ll, load(raw) as r:
        assert is_h264(v.cameras["top"]) and is_h264(v.tactile["leader/left"])
        assert not is_h264(ll.cameras["top"]) and not is_h264(r.cameras["top"])
