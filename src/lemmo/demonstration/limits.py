"""What a demonstration file may claim: sample counts, frame sizes, times and rates, checked on load; and what the
inputs that become or feed demonstrations may claim (imported data sets, videos, the marker tracker's images).

HDF5 stores unwritten chunks sparse, so a file of a few KB can claim 3e9 samples or 100000x100000 frames; each
check here looks at the claim (a dataset's shape and chunking, the timestamps) before anything is read that size,
so every later step works within bounded memory. Limits and their reasons: docs/formats.md ("Load limits") and
docs/bad_input.md.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lemmo.errors import DemonstrationError

MAX_SAMPLES = 4_000_000
"""Samples per stream: one hour of 1 kHz wrench is 3.6 million."""
MAX_DURATION_S = 3600.0
"""Span of a stream's timestamps: a demonstration is one task, minutes long."""
MAX_ABS_TIME_S = 1e10
"""Largest |t_s|: room for Unix-epoch stamps (1.7e9 s), far from where viewers and resampling overflow."""
MAX_RATE_HZ = 100_000.0
"""Highest nominal rate in meta.rates_hz (F/T sensors run at 1-7 kHz)."""
MAX_FRAME_SIDE_PX = 8192
"""Longest side of a camera or tactile frame (an 8K camera is 7680 px wide)."""
MAX_FRAME_BYTES = 64 * 2**20
"""Largest frame (8192 x 2730 RGB), and the largest HDF5 chunk lemmo decompresses at once."""


MAX_VALUES_PER_SAMPLE = 16
"""Values in one sample of a dataset that is read whole (t_s, wrench, pose: at most 7)."""


def check_samples(path: str | Path, where: str, shape: tuple[int, ...], read_whole: bool) -> None:
    """A dataset's sample count (its first dimension) and, for one read whole, its size, before it is read."""
    n = shape[0] if shape else 0
    if n == 0:
        raise DemonstrationError(path, where, "empty: a stream has at least one sample")
    if n > MAX_SAMPLES:
        raise DemonstrationError(path, where, f"claims {n} samples; a stream has at most {MAX_SAMPLES}")
    values = int(np.prod(shape, dtype=np.int64))
    if read_whole and values > MAX_VALUES_PER_SAMPLE * n:
        raise DemonstrationError(
            path, where, f"shape {tuple(shape)}: more than {MAX_VALUES_PER_SAMPLE} values a sample"
        )


MAX_CHUNKS_PER_READ = 65_536
"""HDF5 chunks one read may touch (a dataset read whole, or one frame): HDF5 keeps kilobytes per chunk it reads,
so a 600000-element dataset stored one element per chunk took 2.2 GB to read. lemmo writes 4096 samples per chunk
and one frame per chunk."""


def check_chunks(path: str | Path, where: str, shape: tuple[int, ...], chunks: tuple[int, ...] | None) -> None:
    """A dataset's chunking, before it is read: `shape` is what one read takes (the dataset, or one frame)."""
    if chunks is None:
        return
    count = 1
    for size, chunk in zip(shape, chunks, strict=False):
        count *= -(-size // max(chunk, 1))
    if count > MAX_CHUNKS_PER_READ:
        raise DemonstrationError(
            path,
            where,
            f"HDF5 chunks {tuple(chunks)} split a read of {tuple(shape)} into {count} chunks; at most "
            f"{MAX_CHUNKS_PER_READ} (rewrite it with larger chunks)",
        )


def check_frames(path: str | Path, where: str, shape: tuple[int, ...], chunks: tuple[int, ...] | None) -> None:
    """An image dataset's frame size and chunking, before a frame is read."""
    problem = frame_size_problem(tuple(shape[1:]))
    if problem is not None:
        raise DemonstrationError(path, where, problem)
    if chunks is not None and int(np.prod(chunks, dtype=np.int64)) > MAX_FRAME_BYTES:
        raise DemonstrationError(
            path, where, f"HDF5 chunks {chunks} of more than {MAX_FRAME_BYTES} bytes; store one frame per chunk"
        )
    check_chunks(path, where, (1, *shape[1:]), chunks)


def check_times(path: str | Path, where: str, t_s: np.ndarray) -> None:
    """Finite, strictly increasing timestamps have been checked; here: their magnitude and span."""
    if np.abs(t_s).max() > MAX_ABS_TIME_S:
        i = int(np.argmax(np.abs(t_s)))
        raise DemonstrationError(path, where, f"t_s[{i}] = {t_s[i]:g} s; timestamps lie within ±{MAX_ABS_TIME_S:g} s")
    span = float(t_s[-1] - t_s[0])
    if span > MAX_DURATION_S:
        raise DemonstrationError(
            path, where, f"timestamps span {span:g} s; a stream lasts at most {MAX_DURATION_S:g} s"
        )


def check_rates(path: str | Path, rates_hz: dict[str, float]) -> None:
    """meta.rates_hz: each nominal rate positive, finite and at most MAX_RATE_HZ."""
    for stream, rate in rates_hz.items():
        if not (np.isfinite(rate) and 0 < rate <= MAX_RATE_HZ):
            raise DemonstrationError(
                path, f"/meta (rates_hz['{stream}'])", f"{rate!r} Hz; a rate is in (0, {MAX_RATE_HZ:g}] Hz"
            )


QUATERNION_NORM_TOLERANCE = 0.01
"""How far from 1 the norm of a stored orientation (w, x, y, z) may be (float32 round trips stay within 1e-6)."""


def check_quaternions(path: str | Path, where: str, pose: np.ndarray) -> None:
    """(N, 7) poses: each orientation a unit quaternion (an all-zero one has no rotation to normalise to)."""
    with np.errstate(over="ignore"):  # a norm that overflows is inf, and refused
        norms = np.linalg.norm(np.asarray(pose)[:, 3:7], axis=1)
    bad = np.flatnonzero(np.abs(norms - 1.0) > QUATERNION_NORM_TOLERANCE)
    if bad.size:
        i = int(bad[0])
        raise DemonstrationError(
            path,
            where,
            f"sample {i}: quaternion {np.asarray(pose)[i, 3:7].tolist()} has norm {norms[i]:.3g}; "
            f"expected a unit quaternion (w, x, y, z)",
        )


MAX_GROUP_BYTES = 2 * 2**30
"""Decoded size of one group of pictures of a video-coded stream (decoded at once): lemmo writes 25 frames a group,
25 of the largest frames are 1.6 GB."""


def check_video_groups(path: str | Path, where: str, group_starts: np.ndarray, count: int, frame_bytes: int) -> None:
    """A video-coded stream's longest group of pictures (from a keyframe, at `group_starts`, to the next), before one
    is decoded: a group is decoded at once."""
    if not len(group_starts):
        return
    longest = int(np.diff(np.r_[group_starts, count]).max())
    if longest * frame_bytes > MAX_GROUP_BYTES:
        raise DemonstrationError(
            path,
            where,
            f"a group of pictures of {longest} frames ({longest * frame_bytes} bytes decoded); at most "
            f"{MAX_GROUP_BYTES} bytes (a keyframe at least every {max(1, MAX_GROUP_BYTES // frame_bytes)} frames)",
        )


def frame_size_problem(sample_shape: tuple[int, ...]) -> str | None:
    """What is wrong with frames of `sample_shape` ((H, W) or (H, W, C)) by the limits above; None if nothing. For
    frames whose size a header claims before one is decoded, as for an image dataset's shape."""
    height, width = sample_shape[0], sample_shape[1]
    if height <= 0 or width <= 0:
        return f"zero-size frames {tuple(sample_shape)}: a frame has pixels"
    if max(height, width) > MAX_FRAME_SIDE_PX:
        return f"frames of {height}x{width} px; a frame side has at most {MAX_FRAME_SIDE_PX} px"
    frame_bytes = int(np.prod(sample_shape, dtype=np.int64))
    if frame_bytes > MAX_FRAME_BYTES:
        return f"frames of {frame_bytes} bytes; at most {MAX_FRAME_BYTES}"
    return None


# Imported data sets (`lemmo import lerobot`): the claims of a folder lemmo did not write.

MAX_METADATA_BYTES = 16 * 2**20
"""A JSON record read whole (a LeRobot meta/info.json, lemmo's meta record): info.json lists features, kilobytes."""
MAX_TABLE_BYTES = 2**30
"""Uncompressed bytes of the parquet columns one import reads (what the file's footer claims): 4 million rows of a
dozen values are 200 MB."""
FRAME_BLOCK_BYTES = 512 * 2**20
"""Decoded frames held at once while an import writes them (64 frames of 1080p RGB are 400 MB)."""

# The marker tracker (`lemmo tactile track`, the marker field): its pairwise steps take memory quadratic in markers.

MAX_MARKERS = 2048
"""Markers of one gel (a 45 x 45 grid; a GelSight Mini prints 8 x 10): the pairwise distances of this many take
100 MB."""
MAX_BLOBS_PER_FRAME = 4 * MAX_MARKERS
"""Dark blobs of one frame matched against the markers (markers, and specks of noise beside them)."""
MAX_GRID_NODES = 16 * MAX_MARKERS
"""Rows x columns of a marker grid walked from at most MAX_MARKERS markers (a grid fills its rectangle)."""
MAX_FIELD_VALUES = 2**26
"""Frames x markers of one marker field (its displacements take 8 bytes each: 512 MB)."""
