"""`lemmo tactile track` and `lemmo tactile classify` as library calls: a real clip in, its markers or patterns out.

Positions in the JSON are pixels of the video's own resolution with the origin at the top-left *corner* of the
image (the centre of the top-left pixel is (0.5, 0.5)), as the recording tools that publish marker positions use
it; inside lemmo (OpenCV) the centre of the top-left pixel is (0, 0).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import replace

import numpy as np
from pydantic import BaseModel, ConfigDict

from lemmo.tactile.dropped import drop_reasons, expected_positions
from lemmo.tactile.errors import TactileError
from lemmo.tactile.field import field_stats
from lemmo.tactile.markers import MarkerField
from lemmo.tactile.patterns import Pattern, PatternStream
from lemmo.tactile.realclip import RealTrack, Reference, track_real
from lemmo.tactile.realpatterns import RealPatternParams, classify_real, window_pattern
from lemmo.tactile.segment import STATUS_OF_PATTERN, ObjectStatus, segment
from lemmo.tactile.video import TactileClip, read_h5_stream, read_video, split_source

PIXEL_CORNER_ORIGIN_PX = 0.5  # added to OpenCV's pixel-centre coordinates for an origin at the image's corner
CLIP_SENSOR = "clip/sensor"  # the one sensor of a clip, as the segmentation names sensors '<robot>/<finger>'
PATTERN_OF_STATUS = {status: pattern for pattern, status in STATUS_OF_PATTERN.items()}


class TrackedFrame(BaseModel):
    model_config = ConfigDict(extra="forbid")

    t_s: float
    markers: list[list[float]]  # [x0, y0, x, y] of each marker found: rest and current position, px
    dropped: list[list[float | str | None]] = []  # [x0, y0, x, y, why] of each grid marker not found: rest and expected
    # position (null in a frame with no marker found), px, and why it has none (`lemmo.tactile.dropped.Dropped`)


class TrackedClip(BaseModel):
    """`lemmo tactile track --json`: every frame's markers."""

    model_config = ConfigDict(extra="forbid")

    fps: float
    width_px: int
    height_px: int
    frames: list[TrackedFrame]


class ClipRun(BaseModel):
    model_config = ConfigDict(extra="forbid")

    pattern: Pattern
    start_s: float
    end_s: float


class ClipPatterns(BaseModel):
    """`lemmo tactile classify --json`: the clip's pattern runs and its dominant pattern."""

    model_config = ConfigDict(extra="forbid")

    runs: list[ClipRun]
    pattern: Pattern


@contextmanager
def open_clip(spec: str) -> Iterator[TactileClip]:
    """A video file, or 'FILE.h5:tactile/<robot>/<finger>' (the file stays open while the clip is used)."""
    path, stream = split_source(spec)
    if stream is None:
        yield read_video(path)
        return
    from lemmo.demonstration import load

    with load(path) as demo:
        yield read_h5_stream(path, stream, demo)


def track_clip(clip: TactileClip, reference: Reference = Reference.AT_REST) -> RealTrack:
    """The clip's marker field (see `lemmo.tactile.realclip`)."""
    return track_real(clip.t_s, clip.frames, reference, where=clip.source, reference_image=clip.reference)


def tracked_clip(clip: TactileClip, track: RealTrack) -> TrackedClip:
    """The JSON layout of a tracked clip: per frame, [x0, y0, x, y] of each marker found, and [x0, y0, x, y, why]
    of each marker of the grid not found (its expected position, `lemmo.tactile.dropped`)."""
    field = track.field
    expected = expected_positions(track)
    frames = []
    for k, (t, reasons) in enumerate(zip(field.t_s, drop_reasons(track, expected))):
        found = field.tracked[k] & field.frame_ok[k]
        rest = field.reference_px[found] + PIXEL_CORNER_ORIGIN_PX
        now = rest + field.displacement_px[k, found]
        dropped = [
            [
                *_px(field.reference_px[m] + PIXEL_CORNER_ORIGIN_PX),
                *_px(expected[k, m] + PIXEL_CORNER_ORIGIN_PX),
                why.value,
            ]
            for m, why in sorted(reasons.items())
        ]
        frames.append(
            TrackedFrame(t_s=float(t), markers=np.concatenate([rest, now], 1).round(3).tolist(), dropped=dropped)
        )
    width, height = field.image_size_px
    return TrackedClip(fps=clip.fps, width_px=width, height_px=height, frames=frames)


def _px(position: np.ndarray) -> list[float | None]:
    return [None if not np.isfinite(v) else round(float(v), 3) for v in position]


def classify_track(
    track: RealTrack,
    window: bool = False,
    params: RealPatternParams = RealPatternParams(),
    classifier: Callable[[MarkerField], PatternStream] | None = None,
) -> ClipPatterns:
    """Pattern runs of a tracked clip (debounced as a demonstration's statuses are) and its dominant pattern.

    The dominant pattern is the contact pattern the runs spend the most time in (no contact only for a clip
    without contact); `window` classifies the whole clip as one window instead (`window_pattern`). Against an
    estimated lattice, the contact level is raised by the lattice's own residual: the printed grid is regular only
    to about 1.5 px (GelSight Mini), which the field then shows at rest. `classifier` (e.g. the TimeSformer) takes
    the place of the real-clip rules for the runs.
    """
    if classifier is not None:
        if window:
            raise TactileError("classify --window", "is the real-clip rules' own; a learned classifier gives runs")
        return _runs_and_pattern(classifier(track.seen_field()))
    if track.reference is Reference.LATTICE:
        params = replace(params, contact_px=params.contact_px + track.lattice.residual_px)
    stats = field_stats(track.seen_field())
    t0, t1 = float(stats.t_s[0]), float(stats.t_s[-1])
    if window:
        pattern = window_pattern(stats, params)
        return ClipPatterns(runs=[ClipRun(pattern=pattern, start_s=t0, end_s=t1)], pattern=pattern)
    return _runs_and_pattern(classify_real(stats, params))


def _runs_and_pattern(stream: PatternStream) -> ClipPatterns:
    seg = segment({CLIP_SENSOR: stream}, "real")
    runs = [
        ClipRun(pattern=PATTERN_OF_STATUS[i.status], start_s=i.start_s, end_s=i.end_s)
        for i in seg.timeline
        if i.status is not ObjectStatus.GAP
    ]
    time: dict[Pattern, float] = {}
    for run in runs:
        if run.pattern is not Pattern.NO_CONTACT:
            time[run.pattern] = time.get(run.pattern, 0.0) + run.end_s - run.start_s
    return ClipPatterns(runs=runs, pattern=max(time, key=time.get) if time else Pattern.NO_CONTACT)
