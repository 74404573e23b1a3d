"""Training episodes for the learned tactile classifier from the demonstrator's own recordings.

A simulated recording keeps the load each gel pad carried at every tactile frame (`/ground_truth/tactile_loads`).
Rendering those loads again, with a fresh, randomised sensor and randomised physics, gives episodes whose event
structure is the demonstrations' own (a gripper that lets go within a frame, a cable held near the pad's edge, a
cap's faint thread torque under a firm grip), unlike random load scripts. Labels are the patterns of the statuses
the tactile evaluation's truth says the object is in (`lemmo.eval.tactile.event_patterns`), computed on the
perturbed loads. Image augmentations model what real gels and their cameras add: an illumination gradient, colour
gains, blur, markers lost for a frame, compression artefacts.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from lemmo.demonstration.ground_truth import LOAD_COLUMNS, PadLoadTrack, read_ground_truth
from lemmo.errors import LemmoError
from lemmo.eval.tactile import event_patterns
from lemmo.sim.tactile import PadLoad, TactileImageSynth, random_pad_config
from lemmo.tactile.markers import MarkerField, marker_field


@dataclass(frozen=True)
class PhysicsRanges:
    """How far the loads of a recording are perturbed (one draw per recording copy; centre shifts per pad)."""

    normal_scale: tuple[float, float] = (0.8, 1.25)
    shear_scale: tuple[float, float] = (0.75, 1.33)
    torsion_scale: tuple[float, float] = (0.75, 1.33)
    centre_shift_m: float = 0.0007


@dataclass(frozen=True)
class AugmentRanges:
    """Image augmentations of an episode (drawn once per episode, marker dropout per frame)."""

    gradient: float = 0.15  # brightness ramp across the image, +- this fraction
    colour_gain: tuple[float, float] = (0.85, 1.15)  # per channel
    blur_sigma_px: tuple[float, float] = (0.0, 1.0)  # added blur
    jpeg_quality: tuple[int, int] = (35, 95)
    dropout_frame_fraction: float = 0.1  # frames in which a few markers are painted over
    dropout_markers: tuple[int, int] = (1, 4)


def perturbed_loads(
    loads: dict[str, PadLoadTrack], rng: np.random.Generator, ranges: PhysicsRanges
) -> dict[str, PadLoadTrack]:
    """The loads with the normal force, shear and torsion scaled (the same for every pad: the object's physics) and
    each pad's contact centre shifted."""
    normal, shear, torsion = (
        float(rng.uniform(*r)) for r in (ranges.normal_scale, ranges.shear_scale, ranges.torsion_scale)
    )
    out = {}
    for name, track in loads.items():
        a = track.array().copy()
        a[:, 1] *= normal
        a[:, 2:4] *= shear
        a[:, 4] *= torsion
        a[:, 5:7] += rng.uniform(-ranges.centre_shift_m, ranges.centre_shift_m, 2)
        out[name] = PadLoadTrack.from_array(a)
    return out


class _Augment:
    """One episode's draw of the image augmentations, applied to its reference and each frame alike."""

    def __init__(self, shape: tuple[int, int, int], rng: np.random.Generator, ranges: AugmentRanges):
        height, width = shape[:2]
        angle = rng.uniform(0.0, 2.0 * np.pi)
        uu, vv = np.meshgrid(np.linspace(-1, 1, width), np.linspace(-1, 1, height))
        ramp = 1.0 + rng.uniform(-ranges.gradient, ranges.gradient) * (np.cos(angle) * uu + np.sin(angle) * vv)
        self.gain = (ramp[..., None] * rng.uniform(*ranges.colour_gain, 3)).astype(np.float32)  # (H, W, 3)
        self.blur = float(rng.uniform(*ranges.blur_sigma_px))
        self.quality = int(rng.integers(ranges.jpeg_quality[0], ranges.jpeg_quality[1] + 1))
        self.rng, self.ranges = rng, ranges

    def __call__(self, image: np.ndarray, dropout: np.ndarray | None = None) -> np.ndarray:
        out = cv2.multiply(image, self.gain, dtype=cv2.CV_8U)
        if dropout is not None:  # markers lost for a frame: painted over with the gel's colour beside them
            height, width = out.shape[:2]
            for x, y in dropout.astype(int):
                colour = out[min(max(y, 0), height - 1), min(max(x + 9, 0), width - 1)]
                cv2.circle(out, (int(x), int(y)), 7, tuple(int(c) for c in colour), -1)
        if self.blur > 0.05:
            out = cv2.GaussianBlur(out, (0, 0), self.blur)
        ok, encoded = cv2.imencode(".jpg", out, [cv2.IMWRITE_JPEG_QUALITY, self.quality])
        return cv2.imdecode(encoded, cv2.IMREAD_UNCHANGED) if ok else out


def render_episode(
    track: PadLoadTrack, labels: list, rng: np.random.Generator, augment: AugmentRanges = AugmentRanges()
) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[str]]:
    """(t_s, frames, reference image, label per frame) of one pad's loads seen by a fresh randomised sensor."""
    synth = TactileImageSynth(random_pad_config(rng), seed=int(rng.integers(2**31)))
    reference = synth.reference_image()
    aug = _Augment(reference.shape, rng, augment)
    a = track.array()
    frames = np.empty((len(a), *reference.shape), np.uint8)
    rest = synth.marker_rest_px
    for k, row in enumerate(a):
        load = PadLoad(
            max(float(row[1]), 0.0), (float(row[2]), float(row[3])), float(row[4]), (float(row[5]), float(row[6]))
        )
        image = synth.render(load, float(row[0]))
        dropout = None
        if rng.random() < augment.dropout_frame_fraction:
            picked = rng.choice(
                len(rest), int(rng.integers(augment.dropout_markers[0], augment.dropout_markers[1] + 1))
            )
            dropout = rest[picked] + synth.marker_displacement_px(load)[picked]
        frames[k] = aug(image, dropout)
    return a[:, 0], frames, aug(reference), [p.value for p in labels]


def demonstration_episodes(
    path: str | Path,
    rng: np.random.Generator,
    copies: int = 1,
    physics: PhysicsRanges = PhysicsRanges(),
    augment: AugmentRanges = AugmentRanges(),
):
    """Yield (name, (t_s, frames, reference, labels)) for every pad of the recording at `path`, `copies` times, each
    copy with its own physics and sensors."""
    truth = read_ground_truth(path)
    if truth is None or not truth.tactile_loads:
        raise LemmoError(
            f"{path}: ground_truth/tactile_loads: missing; expected the pad loads of a simulated "
            f"recording ({', '.join(LOAD_COLUMNS)})"
        )
    for _ in range(copies):
        loads = perturbed_loads(truth.tactile_loads, rng, physics)
        labels = event_patterns(loads)
        for name in sorted(loads):
            yield name, render_episode(loads[name], labels[name], rng, augment)


def _recording_fields(item: tuple[str, int, int]) -> list[tuple[MarkerField, list[str]]]:
    path, seed, copies = item
    rng = np.random.default_rng(seed)
    return [
        (marker_field(t_s, frames, reference, where=f"{path}: {name} (re-rendered)"), labels)
        for name, (t_s, frames, reference, labels) in demonstration_episodes(path, rng, copies)
    ]


def demonstration_fields(
    paths: list[str | Path], seed: int = 0, copies: int = 1, workers: int = 1
) -> list[tuple[MarkerField, list[str]]]:
    """Marker fields and labels of every pad of every recording, `copies` times each (`workers` processes)."""
    seeds = np.random.SeedSequence(seed).generate_state(len(paths))
    items = [(str(p), int(s), copies) for p, s in zip(paths, seeds)]
    if workers > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=workers) as pool:
            return [episode for fields in pool.map(_recording_fields, items) for episode in fields]
    return [episode for item in items for episode in _recording_fields(item)]
