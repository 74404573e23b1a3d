"""Load limits: a file that claims more than a demonstration can hold (stored sparse, a few KB on disk) is refused
by name before anything of that size is read, and a damaged frame is a named error when it is read."""

from __future__ import annotations

import re
import resource

import h5py
import numpy as np
import pytest

from lemmo.demonstration import load
from lemmo.demonstration.limits import (
    MAX_ABS_TIME_S,
    MAX_CHUNKS_PER_READ,
    MAX_DURATION_S,
    MAX_FRAME_SIDE_PX,
    MAX_RATE_HZ,
    MAX_SAMPLES,
)
from lemmo.errors import DemonstrationError


def _damage(path, action):
    with h5py.File(path, "r+") as h5:
        action(h5)
    return path


def _replace_sparse(h5, name, shape, dtype, chunks):
    """A dataset of `shape` with no chunk written: it costs nothing on disk, whatever it claims."""
    del h5[name]
    h5.create_dataset(name, shape=shape, dtype=dtype, chunks=chunks)


def _claims(h5, group, n):
    """Every dataset of `group` claims `n` samples."""
    for key in list(h5[group]):
        ds = h5[f"{group}/{key}"]
        if key == "reference":
            continue
        chunks = (min(n, 4096), *ds.shape[1:]) if n else None
        _replace_sparse(h5, f"{group}/{key}", (n, *ds.shape[1:]), ds.dtype, chunks)


def _frames_of(h5, group, height, width):
    n = h5[f"{group}/t_s"].shape[0]
    chunks = (1, min(height, 64), min(width, 64), 3) if height and width else None
    _replace_sparse(h5, f"{group}/frames", (n, height, width, 3), np.uint8, chunks)


def _set_meta(h5, **changes):
    import json

    meta = json.loads(h5["meta"][()])
    meta.update(changes)
    del h5["meta"]
    h5["meta"] = json.dumps(meta)


def _set_times(h5, group, times):
    del h5[f"{group}/t_s"]
    h5[f"{group}/t_s"] = times


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


@pytest.mark.parametrize(
    ("damage", "where", "problem"),
    [
        (lambda h5: _claims(h5, "wrench/leader", 3_000_000_000), "/wrench/leader/t_s", f"at most {MAX_SAMPLES}"),
        (lambda h5: _claims(h5, "camera/top", 3_000_000_000), "/camera/top/t_s", "claims 3000000000 samples"),
        (lambda h5: _frames_of(h5, "camera/top", 100_000, 100_000), "/camera/top/frames", f"{MAX_FRAME_SIDE_PX} px"),
        (lambda h5: _frames_of(h5, "camera/top", 0, 32), "/camera/top/frames", "zero-size frames"),
        (lambda h5: _claims(h5, "gripper/leader", 0), "/gripper/leader/t_s", "at least one sample"),
        (
            lambda h5: _replace_sparse(h5, "wrench/leader/t_s", (2000, 10**6), np.float64, (1, 1024)),
            "/wrench/leader/t_s",
            "values a sample",
        ),
        (
            lambda h5: _set_times(h5, "wrench/leader", np.arange(2000.0) * 1e6),
            "/wrench/leader/t_s",
            f"at most {MAX_DURATION_S:g} s",
        ),
        (
            lambda h5: _set_times(h5, "wrench/leader", 1e300 + np.arange(2000.0) * 1e290),
            "/wrench/leader/t_s",
            re.escape(f"within ±{MAX_ABS_TIME_S:g} s"),
        ),
        (
            lambda h5: _set_meta(h5, rates_hz={"wrench/leader": 1e12}),
            "rates_hz['wrench/leader']",
            f"in \\(0, {MAX_RATE_HZ:g}\\] Hz",
        ),
    ],
)
def test_claims_beyond_the_limits_are_refused_before_they_are_read(demo_file, damage, where, problem):
    _damage(demo_file, damage)
    assert demo_file.stat().st_size < 10 * 2**20  # the claim is sparse: nothing of that size is on disk
    before = _peak_rss_mb()
    with pytest.raises(DemonstrationError, match=problem) as err:
        load(demo_file)
    assert where in err.value.where and err.value.path == str(demo_file)
    assert _peak_rss_mb() - before < 200


def test_epoch_timestamps_within_an_hour_are_accepted(demo_file):
    _damage(demo_file, lambda h5: _set_times(h5, "wrench/leader", 1.7e9 + np.arange(2000.0) * 1e-3))
    with load(demo_file) as demo:
        assert demo.wrench["leader"].t_s[0] == 1.7e9


def _corrupt_first_chunk(path, dataset):
    with h5py.File(path, "r") as h5:
        info = h5[dataset].id.get_chunk_info(0)
    with open(path, "r+b") as fh:
        fh.seek(info.byte_offset)
        fh.write(b"\xe0\xff" * (info.size // 2))  # an lzf back reference before the start of the output


def test_a_damaged_compressed_frame_is_named_when_it_is_read(tmp_path):
    from lemmo.demonstration import DemonstrationMeta, DemonstrationWriter

    path = tmp_path / "demo.h5"
    smooth = np.tile(np.arange(64, dtype=np.uint8)[None, :, None], (48, 1, 3))  # compresses, so lzf is used
    with DemonstrationWriter(path, DemonstrationMeta(task="cable")) as writer:
        for i in range(3):
            writer.append("camera/top", i / 30, frames=smooth)
    _corrupt_first_chunk(path, "camera/top/frames")
    with load(path) as demo:
        frames = demo.cameras["top"].frames
        with pytest.raises(DemonstrationError, match=r"frame\(s\) 0 cannot be decoded") as err:
            frames[0]
        assert err.value.where == "/camera/top/frames"
        assert frames[2].shape == (48, 64, 3)


def test_an_all_zero_quaternion_is_refused_on_load_naming_the_sample(demo_file):
    def zero(h5):
        h5["ee_pose/leader/pose"][5, 3:] = 0.0

    _damage(demo_file, zero)
    with pytest.raises(DemonstrationError, match=r"sample 5: quaternion \[0.0, 0.0, 0.0, 0.0\] has norm 0") as err:
        load(demo_file)
    assert err.value.where == "/ee_pose/leader/pose"


def test_the_writer_refuses_an_all_zero_quaternion(tmp_path):
    from lemmo.demonstration import DemonstrationMeta, DemonstrationWriter

    with pytest.raises(DemonstrationError, match="expected a unit quaternion"):
        with DemonstrationWriter(tmp_path / "d.h5", DemonstrationMeta(task="cable")) as writer:
            writer.append("ee_pose/leader", 0.0, pose=np.zeros(7))
    assert list(tmp_path.iterdir()) == []


def test_a_dataset_split_into_more_chunks_than_a_read_may_touch_is_refused(demo_file):
    # found by the fuzzing round: 600000 one-element chunks took 2.2 GB to read
    _damage(demo_file, lambda h5: _replace_sparse(h5, "wrench/leader/t_s", (600_000,), np.float64, (1,)))
    before = _peak_rss_mb()
    with pytest.raises(DemonstrationError, match=f"into 600000 chunks; at most {MAX_CHUNKS_PER_READ}"):
        load(demo_file)
    assert _peak_rss_mb() - before < 200


def test_frames_split_into_more_chunks_than_a_read_may_touch_are_refused(demo_file):
    _damage(demo_file, lambda h5: _replace_sparse(h5, "camera/top/frames", (20, 2000, 2000, 3), np.uint8, (1, 4, 4, 3)))
    with pytest.raises(DemonstrationError, match="split a read of"):
        load(demo_file)
