"""Image streams stored as video: lossless is exact, lossy is close and small, any frame is found exactly by index or
time, a reader that iterates holds only a few frames decoded, and a stream that cannot be decoded is named."""

from __future__ import annotations

import cv2
import h5py
import numpy as np
import pytest

from lemmo.demonstration import CameraStream, Demonstration, DemonstrationMeta, TactileStream, load, save
from lemmo.demonstration.frames import LazyFrames
from lemmo.demonstration.video import GOP_FRAMES, VideoFrames
from lemmo.errors import DemonstrationError
from support.video import h264_packets

FRAMES = 2 * GOP_FRAMES + 7  # three groups of pictures, the last one short


def _scene_frames(n: int, height: int = 48, width: int = 64, grey: bool = False) -> np.ndarray:
    """Smooth moving images (a shaded gradient and a bright dot), like a camera's rather than noise."""
    y, x = np.mgrid[0:height, 0:width]
    frames = []
    for k in range(n):
        image = 60 + 0.8 * x + 0.5 * y + 40 * np.exp(-((x - 10 - k * 0.7) ** 2 + (y - 20) ** 2) / 30.0)
        frames.append(np.clip(image, 0, 255).astype(np.uint8))
    frames = np.stack(frames)
    return frames if grey else np.stack([frames, frames // 2 + 40, 255 - frames], axis=-1)


def _demo() -> Demonstration:
    t_s = np.arange(FRAMES) / 25.0 + 0.5
    demo = Demonstration(meta=DemonstrationMeta(task="cable"))
    demo.add(CameraStream("top", t_s, frames=_scene_frames(FRAMES)))
    grey = _scene_frames(FRAMES, grey=True)
    demo.add(TactileStream("leader/left", t_s, frames=grey, reference=grey[0]))
    return demo


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("video")
    demo = _demo()
    return demo, {images: save(demo, folder / f"{images}.h5", images=images) for images in ("raw", "video", "lossless")}


def test_lossless_video_is_exact(files):
    demo, paths = files
    with load(paths["lossless"]) as back:
        for stream in demo.streams.all():
            frames = back.streams.get(stream.path).frames
            assert isinstance(frames, VideoFrames) and frames.shape == stream.frames.shape
            np.testing.assert_array_equal(frames[:], stream.frames)


def test_lossy_video_is_close_and_much_smaller_than_raw(files):
    demo, paths = files
    with load(paths["video"]) as back:
        for stream in demo.streams.all():
            decoded = back.streams.get(stream.path).frames[:]
            assert decoded.shape == stream.frames.shape
            assert np.abs(decoded.astype(int) - stream.frames).mean() < 3.0  # grey levels of 255
    assert paths["video"].stat().st_size < paths["raw"].stat().st_size / 2


def test_any_frame_is_found_exactly_by_index_or_time(files):
    _, paths = files
    with load(paths["video"]) as back:
        stream = back.cameras["top"]
        in_order = stream.frames[:]
        for i in np.random.default_rng(0).permutation(FRAMES):
            np.testing.assert_array_equal(stream.frames[int(i)], in_order[i])
            np.testing.assert_array_equal(stream.frames[stream.index_at(stream.t_s[i] + 0.01)], in_order[i])
        np.testing.assert_array_equal(stream.frames[[5, -1, 30]], in_order[[5, -1, 30]])
        np.testing.assert_array_equal(stream.frames[40:3:-9], in_order[40:3:-9])


def test_a_colour_stream_read_as_grey_is_opencvs_grey_of_its_colour_frames(files):
    _, paths = files
    for images, most_levels in (("lossless", 0), ("video", 2)):
        with load(paths[images]) as back:
            frames = back.cameras["top"].frames
            colour_to_grey = np.stack([cv2.cvtColor(f, cv2.COLOR_RGB2GRAY) for f in frames[:]])
            grey = frames.as_grey()
            assert grey.shape == colour_to_grey.shape
            assert np.abs(grey[:].astype(int) - colour_to_grey).max() <= most_levels
            np.testing.assert_array_equal(grey[17], grey[:][17])
            tactile = back.tactile["leader/left"].frames
            assert tactile.as_grey() is tactile  # grey already


def test_a_reader_that_iterates_holds_at_most_eight_groups_decoded(tmp_path):
    n = 12 * GOP_FRAMES
    demo = Demonstration(meta=DemonstrationMeta(task="cable"))
    demo.add(CameraStream("top", np.arange(n) / 25.0, frames=_scene_frames(n, 16, 24)))
    with load(save(demo, tmp_path / "long.h5", images="video")) as back:
        frames = back.cameras["top"].frames
        for start in range(0, n, 64):
            frames[start : start + 64]
            assert frames.frames_held <= 8 * GOP_FRAMES < n  # four kept, four decoding ahead


def test_files_with_video_say_version_2_and_raw_files_stay_version_1(files):
    _, paths = files
    versions = {images: int(h5py.File(p, "r").attrs["version"]) for images, p in paths.items()}
    assert versions == {"raw": 1, "video": 2, "lossless": 2}


def test_a_video_saved_raw_is_decoded_and_reads_like_any_older_file(files, tmp_path):
    _, paths = files
    with load(paths["video"]) as video:
        again = save(video, tmp_path / "raw_again.h5", images="raw")
        with load(again) as raw:
            assert isinstance(raw.cameras["top"].frames, LazyFrames)  # raw frames, read from their dataset
            np.testing.assert_array_equal(raw.cameras["top"].frames[:], video.cameras["top"].frames[:])


def _damaged(src, tmp_path, action) -> str:
    path = tmp_path / "damaged.h5"
    path.write_bytes(src.read_bytes())
    with h5py.File(path, "r+") as h5:
        action(h5["camera/top/frames"])
    return path


def _garble_first_packet(grp):
    grp["packets"][0] = np.frombuffer(b"\x00\x00\x00\x01not h264 at all" * 4, dtype=np.uint8)


def _no_packets(grp):
    grp["packets"].resize((0,))
    grp["keyframe"].resize((0,))


def _empty(grp):
    grp["packets"].resize((0,))
    grp["keyframe"].resize((0,))
    del grp.parent["t_s"]
    grp.parent.create_dataset("t_s", data=np.zeros(0))


@pytest.mark.parametrize(
    "damage, problem",
    [
        (
            _garble_first_packet,
            r"/camera/top/frames/packets: frames 0-24 \(a group of pictures\) cannot be decoded as h264",
        ),
        (_no_packets, r"/camera/top/frames/packets: shape mismatch: \(0,\), expected \(\d+,\) like t_s"),
        (_empty, r"/camera/top/t_s: empty: a stream has at least one sample"),  # refused before the video is opened
        (lambda g: g.attrs.__setitem__("codec", "vp9"), r"/camera/top/frames \(attribute 'codec'\): expected one of"),
        (lambda g: g["keyframe"].__setitem__(0, False), r"/camera/top/frames/keyframe: frame 0 is not a keyframe"),
        (lambda g: g.__delitem__("keyframe"), r"/camera/top/frames/keyframe: missing dataset"),
    ],
)
def test_a_video_that_cannot_be_decoded_is_named(files, tmp_path, damage, problem):
    _, paths = files
    path = _damaged(paths["video"], tmp_path, damage)
    with pytest.raises(DemonstrationError, match=rf"damaged\.h5: {problem}"):
        load(path)


def test_a_summary_counts_the_encoded_frames_and_names_the_codec(files):
    from lemmo.demonstration.summary import summarize

    _, paths = files
    stream = next(s for s in summarize(paths["video"]).streams if s.path == "camera/top")
    with h5py.File(paths["video"], "r") as h5:
        encoded = sum(len(p) for p in h5["camera/top/frames/packets"][()])
    assert stream.stored_bytes > encoded > 0
    assert stream.fields["frames"] == {"shape": [48, 64, 3], "dtype": "uint8", "codec": "h264"}


def test_a_bit_stream_of_larger_frames_than_its_attributes_is_refused_at_its_first_frame(files, tmp_path):
    _, paths = files
    big = h264_packets(96, FRAMES)

    def larger(grp):
        for i, packet in enumerate(big):
            grp["packets"][i] = packet
        grp["keyframe"][:] = np.arange(FRAMES) == 0  # one group: the whole stream would be decoded at once

    path = _damaged(paths["video"], tmp_path, larger)
    with pytest.raises(
        DemonstrationError, match=r"frames/packets: frame 0 decodes to 96x96 px, the attributes say 48x64"
    ):
        load(path)


def test_frame_sizes_the_attributes_claim_are_checked_before_a_frame_is_decoded(files, tmp_path, monkeypatch):
    _, paths = files
    path = _damaged(paths["lossless"], tmp_path, lambda g: g.attrs.update(width_px=9000, height_px=9000))
    # FFV1 takes the frame size from the attributes: decoding would make 9000 x 9000 frames (70 s, 320 MB each)
    monkeypatch.setattr(VideoFrames, "_decode", lambda self, start, stop: pytest.fail("a frame was decoded"))
    with pytest.raises(
        DemonstrationError, match=r"/camera/top/frames: frames of 9000x9000 px; a frame side has at most"
    ):
        load(path)


def test_a_group_of_pictures_longer_than_the_limit_is_refused_before_it_is_decoded(files, tmp_path, monkeypatch):
    _, paths = files
    monkeypatch.setattr("lemmo.demonstration.limits.MAX_GROUP_BYTES", 30 * 48 * 64 * 3)
    path = _damaged(paths["video"], tmp_path, lambda g: g["keyframe"].__setitem__(slice(1, None), False))
    with pytest.raises(DemonstrationError, match=rf"frames/keyframe: a group of pictures of {FRAMES} frames"):
        load(path)
    load(paths["video"]).close()  # lemmo's own groups of 25 frames are within it


def test_attributes_claiming_an_odd_side_of_a_4_2_0_stream_give_frames_of_that_size_not_a_decoder_assertion(tmp_path):
    from support.lerobot_demo import smooth_frames

    demo = Demonstration(meta=DemonstrationMeta(task="cable"))
    demo.add(CameraStream("top", np.arange(30) / 20.0, frames=smooth_frames(30)))  # 32 x 48 px
    path = _damaged(save(demo, tmp_path / "video.h5", images="video"), tmp_path, lambda g: g.attrs.update(height_px=17))
    with load(path) as back:  # found by the fuzzing: the decoder crops to the 17 rows it is given
        assert back.cameras["top"].frames[0].shape == (17, 48, 3)
