"""From tactile frames to patterns and from a demonstration file to its segmentation: the library entry points."""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from lemmo.tactile.analytic import AnalyticParams, classify_analytic
from lemmo.tactile.errors import TactileError
from lemmo.tactile.field import field_stats
from lemmo.tactile.markers import MarkerField, MarkerParams, marker_field, to_gray
from lemmo.tactile.patterns import PatternStream
from lemmo.tactile.registry import DEFAULT_CLASSIFIER, get_classifier
from lemmo.tactile.segment import Segmentation, SegmentParams, segment

Classifier = Callable[[MarkerField], PatternStream]


def analytic_classifier(params: AnalyticParams = AnalyticParams()) -> Classifier:
    """The training-free classifier: field statistics, then thresholds."""
    return lambda field: classify_analytic(field_stats(field), params)


def classifier_by_name(name: str, checkpoint: str | Path | None = None) -> Classifier:
    """The registered tactile classifier `name` (`lemmo.tactile.registry`), built: one that needs weights loads
    `checkpoint`, or its shipped one.

    Raises:
        ClassifierError: `name` is not registered (the message lists the registered ones).
    """
    return get_classifier(name).build(checkpoint)


def sensor_patterns(
    t_s: np.ndarray,
    frames,
    reference: np.ndarray | None,
    classifier: Classifier | None = None,
    marker_params: MarkerParams = MarkerParams(),
    where: str = "tactile",
) -> PatternStream:
    """Pattern stream of one sensor's frames ((N, H, W[, 3]) uint8 array or h5py dataset) against its reference."""
    field = marker_field(t_s, frames, reference, marker_params, where)
    return (classifier or analytic_classifier())(field)


def tracker_input(stream, reference: np.ndarray, where: str = "tactile"):
    """The frames and the reference image the marker tracker reads for a TactileStream: grey where the storage
    decodes grey cheaply (a video-coded stream's luma), the frames as stored otherwise."""
    frames = stream.grey_frames
    if len(frames.shape) == 3:  # (N, H, W) grey frames: a grey reference
        reference = to_gray(reference, f"{where}: reference")
    return frames, reference


def demonstration_patterns(
    demo,
    classifier: str = DEFAULT_CLASSIFIER,
    checkpoint: str | Path | None = None,
    first_frame_reference: bool = False,
    workers: int = 1,
) -> dict[str, PatternStream]:
    """Pattern stream of each tactile stream of a loaded Demonstration, keyed '<robot>/<finger>'.

    A stream without a reference image is an error unless `first_frame_reference`, which takes its first frame as
    the no-contact reference (right only when the recording starts without contact). `workers` > 1 analyses
    sensors in parallel threads (OpenCV releases the interpreter lock).
    """
    where_file = str(demo.path) if getattr(demo, "path", None) else "(in memory)"
    demo.require("tactile")
    run = classifier_by_name(classifier, checkpoint)

    def one(name: str) -> PatternStream:
        stream = demo.tactile[name]
        where = f"{where_file}: tactile/{name}"
        reference = stream.reference
        if reference is None:
            if not first_frame_reference:
                raise TactileError(
                    f"{where}: reference",
                    "missing; record the no-contact image, or use the first frame as the "
                    "reference (--first-frame-reference) if the recording starts without contact",
                )
            if len(stream) == 0:
                raise TactileError(f"{where}: frames", "empty, so there is no first frame to use as the reference")
            reference = np.asarray(stream.frames[0])
        frames, reference = tracker_input(stream, reference, where)
        return sensor_patterns(np.asarray(stream.t_s), frames, reference, run, where=where)

    names = sorted(demo.tactile)
    if workers > 1:
        with ThreadPoolExecutor(max_workers=workers) as pool:
            return dict(zip(names, pool.map(one, names)))
    return {name: one(name) for name in names}


def segment_demonstration(
    demo,
    classifier: str = DEFAULT_CLASSIFIER,
    checkpoint: str | Path | None = None,
    first_frame_reference: bool = False,
    params: SegmentParams = SegmentParams(),
    workers: int = 1,
) -> Segmentation:
    """Segmentation of a loaded Demonstration's tactile streams (arguments as for `demonstration_patterns`)."""
    patterns = demonstration_patterns(demo, classifier, checkpoint, first_frame_reference, workers)
    return segment(patterns, classifier, params)


def segment_file(path: str | Path, **kwargs) -> Segmentation:
    """Segmentation of the demonstration file at `path` (keyword arguments as for `segment_demonstration`)."""
    from lemmo.demonstration import load

    with load(path) as demo:
        return segment_demonstration(demo, **kwargs)
