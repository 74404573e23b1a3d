"""Videos: mutated video-coded streams of a demonstration file load and decode or are a DemonstrationError naming the
file; a damaged tactile video, and images of any number of dots, are tracked or are a TactileError naming the
clip; never memory the claim asks for (the tally's bound), never another exception."""

from __future__ import annotations

import shutil

import cv2
import h5py
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzz.conftest import EXAMPLES, damaged_copy
from lemmo.demonstration import CameraStream, Demonstration, DemonstrationMeta, load, save
from lemmo.interop.lerobot.mp4 import Mp4Writer
from lemmo.tactile.clip import track_clip
from lemmo.tactile.realclip import track_real
from lemmo.tactile.video import read_video
from support.lerobot_demo import smooth_frames
from support.video import h264_packets

FRAMES = 30
ATTRS = ["width_px", "height_px", "channels", "codec", "lossless", "pix_fmt"]
# Sizes within the frame limits stay small: FFV1 takes the frame size from the attributes and decodes a damaged
# stream at that size (about a second a 16-Mpx frame), bounded in memory but not in time (docs/bad_input.md).
ATTR_VALUES = st.integers(-3, 1024) | st.sampled_from([0, 1, 2, 3, 8193, 100_000, 10**9]) | st.text(max_size=5)


@pytest.fixture(scope="module")
def pristine(tmp_path_factory):
    """Demonstration files with a video-coded camera ('video' and 'lossless'), and H.264 packets of other sizes."""
    folder = tmp_path_factory.mktemp("fuzz-video")
    demo = Demonstration(meta=DemonstrationMeta(task="cable", rates_hz={"camera/top": 20.0}))
    demo.add(CameraStream("top", 1.0 + np.arange(FRAMES) / 20.0, frames=smooth_frames(FRAMES)))
    files = {images: save(demo, folder / f"{images}.h5", images=images) for images in ("video", "lossless")}
    return files, {side: h264_packets(side, FRAMES) for side in (2, 16, 96)}


MUTATIONS = st.one_of(
    st.tuples(st.just("attr"), st.sampled_from(ATTRS), ATTR_VALUES),
    st.tuples(st.just("keyframe"), st.integers(0, FRAMES - 1), st.booleans()),
    st.tuples(st.just("one group"), st.just(None)),
    st.tuples(st.just("packet"), st.integers(0, FRAMES - 1), st.binary(max_size=64)),
    st.tuples(st.just("resized"), st.sampled_from([2, 16, 96]), st.integers(0, FRAMES - 1)),
)


def _apply(grp, mutation, packets) -> None:
    kind = mutation[0]
    if kind == "attr":
        grp.attrs[mutation[1]] = mutation[2]
    elif kind == "keyframe":
        grp["keyframe"][mutation[1]] = mutation[2]
    elif kind == "one group":
        grp["keyframe"][1:] = False
    elif kind == "packet":
        grp["packets"][mutation[1]] = np.frombuffer(mutation[2], np.uint8)
    else:  # the stream from frame k on re-encoded at another size
        for i in range(mutation[2], FRAMES):
            grp["packets"][i] = packets[mutation[1]][i]


def _decode_all(path) -> None:
    with load(path) as demo:
        np.asarray(demo.cameras["top"].frames[:])


@pytest.mark.parametrize("examples", EXAMPLES)
def test_mutated_video_streams_decode_or_are_named(pristine, tmp_path_factory, tally, examples):
    files, packets = pristine

    @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
    @given(st.sampled_from(["video", "lossless"]), st.lists(MUTATIONS, min_size=1, max_size=3))
    def check(images, mutations):
        path = tmp_path_factory.mktemp("video-mutant") / "demo.h5"
        shutil.copyfile(files[images], path)
        with h5py.File(path, "r+") as h5:
            for mutation in mutations:
                _apply(h5["camera/top/frames"], mutation, packets)
        tally.attempt("video stream", lambda: _decode_all(path), source=str(path))

    check()


def _dot_sheet(rows: int, cols: int, pitch_px: int) -> np.ndarray:
    sheet = np.full((rows * pitch_px, cols * pitch_px, 3), 180, np.uint8)
    for r in range(rows):
        for c in range(cols):
            centre = (pitch_px // 2 + c * pitch_px, pitch_px // 2 + r * pitch_px)
            cv2.circle(sheet, centre, max(2, pitch_px // 3), (30, 30, 30), -1)
    return sheet


@pytest.fixture(scope="module")
def clip(tmp_path_factory):
    """A short H.264 clip of a 8 x 10 marker grid moving right."""
    path = tmp_path_factory.mktemp("fuzz-clip") / "clip.mp4"
    sheet = _dot_sheet(10, 12, 30)
    writer = Mp4Writer(path, 25.0, 320, 240)
    for k in range(6):
        writer.append(np.ascontiguousarray(sheet[20:260, 20 + k : 340 + k]))
    writer.close()
    return path


@pytest.mark.parametrize("examples", EXAMPLES)
def test_damaged_tactile_videos_are_tracked_or_named(clip, tmp_path_factory, tally, examples):
    size = clip.stat().st_size

    @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
    @given(st.lists(st.tuples(st.integers(0, size - 1), st.binary(min_size=1, max_size=32)), min_size=1, max_size=6))
    def check(patches):
        path = damaged_copy(clip, patches, tmp_path_factory.mktemp("clip-damaged"))
        tally.attempt("tactile video", lambda: track_clip(read_video(path)), source=str(path))

    check()


@pytest.mark.parametrize("examples", EXAMPLES)
def test_images_of_any_number_of_dots_are_tracked_or_named(tally, examples):
    @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
    @given(
        st.sampled_from([(3, 3), (8, 10), (46, 46), (108, 138), (20, 500)]),  # 108 x 138: 14 904 dots
        st.sampled_from([6, 8, 12]),
    )
    def check(grid, pitch_px):
        frames = _dot_sheet(*grid, pitch_px)[None]
        tally.attempt("tracker dots", lambda: track_real(np.zeros(1), frames, where="dots"), source="dots")

    check()
