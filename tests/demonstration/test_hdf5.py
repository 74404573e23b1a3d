"""The demonstration file: what is written is read back, lazily, and every malformed file is named precisely."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from lemmo.demonstration import DemonstrationMeta, DemonstrationWriter, load, save
from lemmo.demonstration.frames import LazyFrames
from lemmo.demonstration.ground_truth import GroundTruth, Segment, read_ground_truth
from lemmo.errors import DemonstrationError


def test_every_stream_round_trips_exactly(tmp_path, make_demonstration):
    original = make_demonstration()
    path = save(original, tmp_path / "d.h5")
    with load(path) as demo:
        assert {s.path for s in demo.streams.all()} == {s.path for s in original.streams.all()}
        for s in original.streams.all():
            back = demo.streams.get(s.path)
            np.testing.assert_array_equal(back.t_s, s.t_s)
            for key, value in s.arrays().items():
                np.testing.assert_array_equal(np.asarray(getattr(back, key)[:]), value)
        assert demo.wrench["leader"].frame == "leader_wrist"
        np.testing.assert_array_equal(demo.tactile["leader/left"].reference, original.tactile["leader/left"].reference)
        assert demo.meta == original.meta


def test_frames_stay_on_disk_until_indexed(demo_file):
    with load(demo_file) as demo:
        frames = demo.cameras["top"].frames
        assert isinstance(frames, LazyFrames) and isinstance(frames.dataset, h5py.Dataset)
        assert frames[3].shape == (24, 32, 3)
        assert isinstance(demo.wrench["leader"].wrench, np.ndarray)  # small streams are read and checked


def test_loading_does_not_expose_ground_truth(tmp_path):
    meta = DemonstrationMeta(task="cable")
    truth = GroundTruth(
        segments=[Segment(skill="grasp", robot="follower", start_s=1.0, end_s=2.0)],
        object_states={"clip1": {"seated": True}},
    )
    with DemonstrationWriter(tmp_path / "d.h5", meta) as w:
        w.append("wrench/leader", 0.0, wrench=np.zeros(6))
        w.set_ground_truth(truth)
    with load(tmp_path / "d.h5") as demo:
        assert not hasattr(demo, "ground_truth")
        assert "ground_truth" not in {s.GROUP for s in demo.streams.all()}
    assert read_ground_truth(tmp_path / "d.h5") == truth


def test_a_failed_write_leaves_the_previous_file_untouched(tmp_path, demo_file):
    before = demo_file.read_bytes()
    with pytest.raises(RuntimeError):
        with DemonstrationWriter(demo_file, DemonstrationMeta(task="cable")) as w:
            w.append("wrench/leader", 0.0, wrench=np.zeros(6))
            raise RuntimeError("recording crashed")
    assert demo_file.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["demo.h5"]


def test_writer_refuses_time_going_backwards(tmp_path):
    with pytest.raises(DemonstrationError, match=r"wrench/leader/t_s.*not monotonic"):
        with DemonstrationWriter(tmp_path / "d.h5", DemonstrationMeta(task="cable")) as w:
            w.append("wrench/leader", 1.0, wrench=np.zeros(6))
            w.append("wrench/leader", 0.5, wrench=np.zeros(6))
    assert not (tmp_path / "d.h5").exists()


def test_writer_refuses_nan_wrench_and_wrong_shapes(tmp_path):
    with pytest.raises(DemonstrationError, match=r"wrench/leader/wrench.*NaN"):
        with DemonstrationWriter(tmp_path / "a.h5", DemonstrationMeta(task="cable")) as w:
            w.append("wrench/leader", 0.0, wrench=[0, 0, np.nan, 0, 0, 0])
    with pytest.raises(DemonstrationError, match=r"camera/top/frames.*expected \(N, \*, \*, 3\)"):
        with DemonstrationWriter(tmp_path / "b.h5", DemonstrationMeta(task="cable")) as w:
            w.append("camera/top", 0.0, frames=np.zeros((4, 4), np.uint8))


# --- malformed files: each names the file, the HDF5 path and what was expected ---------------------------------


def _damage(path, action):
    with h5py.File(path, "r+") as h5:
        action(h5)
    return path


def _replace(h5, name, data):
    del h5[name]
    h5[name] = data


@pytest.mark.parametrize(
    ("damage", "where", "problem"),
    [
        (lambda h5: h5.attrs.__setitem__("version", 99), "attribute 'version'", "unknown schema version 99"),
        (lambda h5: h5.attrs.__setitem__("format", "other"), "attribute 'format'", "not a lemmo demonstration"),
        (lambda h5: h5.__delitem__("meta"), "/meta", "missing dataset"),
        (lambda h5: _replace(h5, "meta", "{not json"), "/meta", "not valid JSON"),
        (lambda h5: h5.__delitem__("gripper"), "/gripper/leader", "missing stream"),
        (lambda h5: h5.__delitem__("wrench/leader/t_s"), "/wrench/leader/t_s", "missing dataset"),
        (lambda h5: h5.__delitem__("ee_pose/leader/pose"), "/ee_pose/leader/pose", "missing dataset"),
        (
            lambda h5: _replace(h5, "wrench/leader/t_s", np.r_[np.arange(2000.0)[:501], 3.0, np.arange(2000.0)[502:]]),
            "/wrench/leader/t_s",
            r"not monotonic: t_s\[501\] = 3.0",
        ),
        (
            lambda h5: _replace(h5, "wrench/leader/t_s", np.arange(2000, dtype=np.float32)),
            "/wrench/leader/t_s",
            "float64",
        ),
        (
            lambda h5: h5["wrench/leader/wrench"].__setitem__((7, 2), np.nan),
            "/wrench/leader/wrench",
            "NaN or inf in sample 7",
        ),
        (
            lambda h5: h5["wrench/leader/wrench"].__setitem__((9, 0), np.inf),
            "/wrench/leader/wrench",
            "NaN or inf in sample 9",
        ),
        (
            lambda h5: _replace(h5, "wrench/leader/wrench", np.zeros((2000, 5))),
            "/wrench/leader/wrench",
            r"expected \(N, 6\), got \(2000, 5\)",
        ),
        (
            lambda h5: _replace(h5, "gripper/leader/width_m", np.zeros(150)),
            "/gripper/leader/width_m",
            "150 samples, t_s has 200",
        ),
        (
            lambda h5: _replace(h5, "camera/top/frames", np.zeros((20, 24, 32, 3), np.float32)),
            "/camera/top/frames",
            "expected uint8, got float32",
        ),
        (
            lambda h5: _replace(h5, "tactile/leader/left/reference", np.zeros((8, 8, 3), np.uint8)),
            "/tactile/leader/left/reference",
            "like one frame",
        ),
        (lambda h5: h5.create_group("lidar"), "/lidar", "unexpected group"),
    ],
)
def test_malformed_files_are_named(demo_file, damage, where, problem):
    _damage(demo_file, damage)
    with pytest.raises(DemonstrationError, match=problem) as err:
        load(demo_file)
    assert str(demo_file) in str(err.value)
    assert where in err.value.where


def test_truncated_file_is_named(demo_file):
    data = demo_file.read_bytes()
    demo_file.write_bytes(data[: len(data) // 2])
    with pytest.raises(DemonstrationError, match="truncated or corrupt") as err:
        load(demo_file)
    assert err.value.path == str(demo_file)


def test_not_hdf5_and_missing_files_are_named(tmp_path):
    (tmp_path / "notes.h5").write_text("hello")
    with pytest.raises(DemonstrationError, match="not a readable HDF5 file"):
        load(tmp_path / "notes.h5")
    with pytest.raises(DemonstrationError, match="no such file"):
        load(tmp_path / "absent.h5")


def test_require_names_the_missing_modality(tmp_path):
    with DemonstrationWriter(tmp_path / "d.h5", DemonstrationMeta(task="cable")) as w:
        w.append("wrench/leader", 0.0, wrench=np.zeros(6))
    with load(tmp_path / "d.h5") as demo:
        demo.require("wrench")
        with pytest.raises(DemonstrationError, match="no tactile stream"):
            demo.require("tactile")


def _write_camera(path, frames, compression):
    with DemonstrationWriter(path, DemonstrationMeta(task="cable"), image_compression=compression) as w:
        for i, frame in enumerate(frames):
            w.append("camera/top", 0.1 * i, frames=frame)
    return path


@pytest.mark.parametrize("compression", ["lzf", "gzip", "none"])
def test_image_compression_is_a_choice_and_lossless(tmp_path, compression):
    smooth = np.broadcast_to(np.linspace(0, 255, 32, dtype=np.uint8)[None, :, None], (4, 24, 32, 3)).copy()
    with load(_write_camera(tmp_path / "d.h5", smooth, compression)) as demo:
        frames = demo.cameras["top"].frames
        assert frames.dataset.compression == (None if compression == "none" else compression)
        assert frames.dataset.chunks == (1, 24, 32, 3)
        np.testing.assert_array_equal(frames[:], smooth)
    with pytest.raises(ValueError, match="image_compression must be"):
        DemonstrationWriter(tmp_path / "x.h5", DemonstrationMeta(task="cable"), image_compression="zstd")


def test_images_that_do_not_compress_are_stored_raw(tmp_path):
    noise = np.random.default_rng(0).integers(0, 256, (4, 24, 32, 3), dtype=np.uint8)
    with load(_write_camera(tmp_path / "d.h5", noise, "lzf")) as demo:
        frames = demo.cameras["top"].frames
        assert frames.dataset.compression is None
        np.testing.assert_array_equal(frames[:], noise)


def test_a_failing_final_flush_leaves_the_previous_file_untouched(tmp_path, demo_file):
    before = demo_file.read_bytes()
    with pytest.raises(DemonstrationError, match="NaN or inf"):
        with DemonstrationWriter(demo_file, DemonstrationMeta(task="cable")) as w:
            w.append("wrench/leader", 0.0, wrench=np.full(6, np.nan))  # buffered: refused only at the final flush
    assert demo_file.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["demo.h5"]
