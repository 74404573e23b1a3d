"""Marker field: where each marker of the no-contact reference has moved to in every tactile frame.

Markers are found as dark blobs (adaptive threshold, which follows slow illumination changes and contact shading,
then outer contours). Each reference marker is matched to the blob nearest its predicted position (its
position in the previous good frame, shifted by its last velocity) when the match is mutual and close. A marker is
*lost* when no blob answers (occluded, pushed off the image) and *merged* when its blob is much larger than a marker
(two markers run together, so the centroid belongs to neither): both leave NaN in the field. Frames that are blank,
saturated or keep too few markers are flagged, not guessed at.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from lemmo.demonstration.limits import FRAME_BLOCK_BYTES, MAX_BLOBS_PER_FRAME, MAX_FIELD_VALUES, MAX_MARKERS
from lemmo.tactile.errors import TactileError


@dataclass(frozen=True)
class MarkerParams:
    """Detection and matching settings; the defaults suit GelSight Mini-like images (markers ~9 px across)."""

    block_px: int = 21  # adaptive-threshold neighbourhood, odd, about twice a marker's diameter
    offset_gray: float = 12.0  # a marker pixel is this much darker than its neighbourhood's mean
    min_area_px: float = 8.0  # smaller dark specks are noise (polygon area of the blob's boundary)
    merge_area_factor: float = 1.8  # a blob this many times the reference marker area holds merged markers
    gate_fraction: float = 0.45  # a match may be at most this fraction of the marker pitch from its prediction
    min_tracked_fraction: float = 0.5  # a frame keeping fewer of its markers is flagged 'markers lost'
    blank_std_gray: float = 4.0  # a frame whose grey levels vary less than this is blank
    saturated_fraction: float = 0.5  # a frame with more pixels at 250+ than this is saturated


@dataclass(frozen=True)
class Blobs:
    """Dark blobs of one image: centroids (K, 2) as (u, v) px and areas (K,) px."""

    centroids_px: np.ndarray
    areas_px: np.ndarray


@dataclass
class MarkerField:
    """Per-frame marker displacement relative to the reference, for one sensor.

    `displacement_px[k, i]` is (u, v) of marker i in frame k minus its reference position; NaN where the marker is
    lost or merged, and for the whole frame where `frame_issue[k]` is not ''.
    """

    t_s: np.ndarray  # (N,) float64
    reference_px: np.ndarray  # (M, 2) reference marker positions (u, v)
    pitch_px: float  # median distance between neighbouring reference markers
    displacement_px: np.ndarray  # (N, M, 2) float32
    frame_issue: list[str]  # '' (good), 'blank', 'saturated' or 'markers lost'
    image_size_px: tuple[int, int]  # (W, H) of the images

    @property
    def frame_ok(self) -> np.ndarray:
        return np.array([issue == "" for issue in self.frame_issue], dtype=bool)

    @property
    def tracked(self) -> np.ndarray:
        """(N, M) bool: marker found in that frame."""
        return np.isfinite(self.displacement_px[..., 0])


def to_gray(image: np.ndarray, where: str) -> np.ndarray:
    """(H, W) uint8 grey image from an (H, W) or (H, W, 3) uint8 tactile image."""
    image = np.asarray(image)
    if image.dtype != np.uint8:
        raise TactileError(where, f"dtype {image.dtype}, expected uint8")
    if image.ndim == 2:
        return image
    if image.ndim == 3 and image.shape[2] == 3:
        return cv2.cvtColor(image, cv2.COLOR_RGB2GRAY)
    raise TactileError(where, f"shape {image.shape}, expected (H, W) or (H, W, 3)")


def _contours(gray: np.ndarray, params: MarkerParams) -> Sequence[np.ndarray]:
    """Outer contours of the dark-blob mask (adaptive threshold)."""
    binary = cv2.adaptiveThreshold(
        gray, 255, cv2.ADAPTIVE_THRESH_MEAN_C, cv2.THRESH_BINARY_INV, params.block_px, params.offset_gray
    )
    # SIMPLE drops only points inside straight runs, which changes neither a polygon's area nor its centroid.
    return cv2.findContours(binary, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)[0]


def _blobs_from_contours(per_image: list[Sequence[np.ndarray]], params: MarkerParams) -> list[Blobs]:
    """Polygon area and centroid (shoelace) of every contour of several images at once, as Blobs per image."""
    counts = [len(contours) for contours in per_image]
    flat = [c for contours in per_image for c in contours]
    if not flat:
        return [Blobs(np.zeros((0, 2)), np.zeros(0)) for _ in per_image]
    lengths = np.fromiter(map(len, flat), np.int64, len(flat))
    points = np.concatenate(flat).reshape(-1, 2).astype(np.float64)
    starts = np.concatenate([[0], np.cumsum(lengths)[:-1]])
    following = np.arange(1, len(points) + 1)
    following[starts + lengths - 1] = starts  # each polygon closes on its first point
    x, y = points[:, 0], points[:, 1]
    xn, yn = x[following], y[following]
    cross = x * yn - xn * y
    area2 = np.add.reduceat(cross, starts)  # twice the signed area
    with np.errstate(divide="ignore", invalid="ignore"):
        cu = np.add.reduceat((x + xn) * cross, starts) / (3.0 * area2)
        cv = np.add.reduceat((y + yn) * cross, starts) / (3.0 * area2)
    keep = np.abs(area2) >= 2.0 * params.min_area_px
    out, first = [], 0
    for n in counts:
        k = slice(first, first + n)
        out.append(Blobs(np.stack([cu[k][keep[k]], cv[k][keep[k]]], 1), np.abs(area2[k][keep[k]]) / 2.0))
        first += n
    return out


def detect_blobs(gray: np.ndarray, params: MarkerParams = MarkerParams()) -> Blobs:
    """Dark blobs of a grey image: outer contours of the adaptive-threshold mask, with polygon area and centroid.

    Contours are cheaper than connected-component statistics on these images, and the polygon centroid of a blob's
    boundary is as precise as its pixel centroid (about 0.1 px on GelSight Mini-like markers).
    """
    return _blobs_from_contours([_contours(gray, params)], params)[0]


def _frame_issue(gray: np.ndarray, params: MarkerParams) -> str:
    mean, std = cv2.meanStdDev(gray)
    bright = float(mean[0, 0]) > 250 * params.saturated_fraction  # only then can the saturated pixels be many
    if bright and np.count_nonzero(gray >= 250) > params.saturated_fraction * gray.size:
        return "saturated"
    if float(std[0, 0]) < params.blank_std_gray:
        return "blank"
    return ""


def _match(predicted: np.ndarray, blobs: Blobs, gate_px: float, merged_area_px: float) -> np.ndarray:
    """(M, 2) positions of the blobs mutually nearest to each prediction within the gate; NaN otherwise."""
    out = np.full(predicted.shape, np.nan)
    if len(blobs.centroids_px) == 0:
        return out
    blob = blobs.centroids_px
    d2 = np.sum(predicted**2, 1)[:, None] + np.sum(blob**2, 1)[None, :] - 2.0 * predicted @ blob.T
    nearest_blob = np.argmin(d2, axis=1)
    nearest_marker = np.argmin(d2, axis=0)
    markers = np.arange(len(predicted))
    ok = (nearest_marker[nearest_blob] == markers) & (d2[markers, nearest_blob] <= gate_px**2)
    ok &= blobs.areas_px[nearest_blob] <= merged_area_px
    out[ok] = blobs.centroids_px[nearest_blob[ok]]
    return out


class MarkerTracker:
    """Follows the reference markers through a sequence of frames of one sensor (call `track` in time order)."""

    def __init__(self, reference: np.ndarray, params: MarkerParams = MarkerParams(), where: str = "reference"):
        gray = to_gray(reference, f"{where}: reference")
        issue = _frame_issue(gray, params)
        if issue:
            raise TactileError(f"{where}: reference", f"the no-contact image is {issue}; expected a marker image")
        blobs = detect_blobs(gray, params)
        if len(blobs.centroids_px) < 4:
            raise TactileError(
                f"{where}: reference", f"found {len(blobs.centroids_px)} markers, expected a grid of dark markers"
            )
        area = float(np.median(blobs.areas_px))
        marker = (blobs.areas_px >= 0.3 * area) & (blobs.areas_px <= params.merge_area_factor * area)
        reference_px = blobs.centroids_px[marker]
        self._setup(gray.shape, reference_px, reference_px, float(np.median(blobs.areas_px[marker])), params, where)

    @classmethod
    def from_positions(
        cls,
        shape: tuple[int, int],
        reference_px: np.ndarray,
        start_px: np.ndarray,
        marker_area_px: float,
        params: MarkerParams = MarkerParams(),
        where: str = "reference",
        counted: np.ndarray | None = None,
    ) -> MarkerTracker:
        """A tracker of markers whose reference positions are given (e.g. an undeformed lattice estimated from a
        frame in contact) rather than measured on a no-contact image. `start_px` (NaN: unseen) is where they are
        in the frame before the first tracked one; `counted` (default all) are the markers whose share found
        decides whether a frame has lost its markers (markers expected just outside the image are not)."""
        tracker = cls.__new__(cls)
        tracker._setup(shape, reference_px, start_px, marker_area_px, params, where, counted)
        return tracker

    def _setup(self, shape, reference_px, start_px, marker_area_px, params, where, counted=None) -> None:
        self.params = params
        self.where = where
        self.shape = tuple(shape)
        self.reference_px = np.asarray(reference_px, dtype=np.float64)
        self.marker_area_px = marker_area_px
        self.counted = np.ones(len(self.reference_px), bool) if counted is None else np.asarray(counted, bool)
        check_marker_count(len(self.reference_px), f"{where}: reference")
        d2 = np.sum((self.reference_px[:, None] - self.reference_px[None]) ** 2, axis=2)
        np.fill_diagonal(d2, np.inf)
        self.pitch_px = float(np.median(np.sqrt(d2.min(axis=1))))
        start = np.asarray(start_px, dtype=np.float64)
        self._last = np.where(np.isfinite(start), start, self.reference_px)
        self._velocity = np.zeros_like(self.reference_px)

    def track(self, frame: np.ndarray, where: str = "frame") -> tuple[np.ndarray, str]:
        """(M, 2) marker positions in `frame` (NaN where lost or merged) and the frame's issue ('' when good)."""
        positions, issues = self.track_many([frame], [where])
        return positions[0], issues[0]

    def track_many(self, frames: Sequence[np.ndarray], wheres: Sequence[str]) -> tuple[np.ndarray, list[str]]:
        """`track` over consecutive frames: (n, M, 2) positions and n issues. Blob geometry is computed in one go."""
        issues, contours, grays = [], [], []
        for frame, where in zip(frames, wheres):
            gray = to_gray(frame, where)
            if gray.shape != self.shape:
                raise TactileError(
                    where,
                    f"image size {gray.shape[1]}x{gray.shape[0]}, expected the reference's "
                    f"{self.shape[1]}x{self.shape[0]}",
                )
            issue = _frame_issue(gray, self.params)
            issues.append(issue)
            contours.append(() if issue else _contours(gray, self.params))
            grays.append(gray)
        positions = np.full((len(issues), len(self.reference_px), 2), np.nan)
        for k, blobs in enumerate(_blobs_from_contours(contours, self.params)):
            if len(blobs.areas_px) > MAX_BLOBS_PER_FRAME:
                raise TactileError(
                    wheres[k],
                    f"{len(blobs.areas_px)} dark blobs; the tracker matches at most {MAX_BLOBS_PER_FRAME} a frame "
                    "(expected an image of a marker grid)",
                )
            if not issues[k]:
                positions[k], issues[k] = self._follow(blobs, grays[k])
        return positions, issues

    def _follow(self, blobs: Blobs, gray: np.ndarray) -> tuple[np.ndarray, str]:
        """Match the blobs of the next good frame (`gray`) to the markers and update the motion model."""
        gate = self.params.gate_fraction * self.pitch_px
        merged = self.params.merge_area_factor * self.marker_area_px
        positions = _match(self._predict(gray), blobs, gate, merged)
        found = np.isfinite(positions[:, 0])
        n_found, n_counted = int(found[self.counted].sum()), int(self.counted.sum())
        if n_found < 0.9 * n_counted:  # after a jump or a gap the markers may be nearer to where they rest
            at_rest = _match(self.reference_px, blobs, gate, merged)
            if np.isfinite(at_rest[self.counted, 0]).sum() > n_found:
                positions, found = at_rest, np.isfinite(at_rest[:, 0])
                n_found = int(found[self.counted].sum())
        if n_found < self.params.min_tracked_fraction * n_counted:
            return np.full_like(positions, np.nan), "markers lost"
        if found.all():
            self._velocity = positions - self._last
            self._last = positions.copy()
        else:
            self._velocity[found] = positions[found] - self._last[found]
            self._velocity[~found] = 0.0
            self._last[found] = positions[found]
            common_shift = np.median(positions[found] - self.reference_px[found], axis=0)
            self._last[~found] = self.reference_px[~found] + common_shift  # unseen markers follow the others
        return positions, ""

    def _predict(self, gray: np.ndarray) -> np.ndarray:
        """Where each marker should be in the next frame (`gray`): last position plus last velocity."""
        return self._last + self._velocity


def check_marker_count(markers: int, where: str) -> None:
    """Markers (or blobs taken for markers) before a step pairs every one with every other: at most MAX_MARKERS."""
    if markers > MAX_MARKERS:
        raise TactileError(
            where, f"{markers} markers; the tracker follows at most {MAX_MARKERS} (expected an image of a marker grid)"
        )


def check_field_size(frames: int, markers: int, where: str) -> None:
    """A marker field's frames x markers, before its displacements are allocated: at most MAX_FIELD_VALUES."""
    if frames * markers > MAX_FIELD_VALUES:
        raise TactileError(
            where,
            f"{frames} frames of {markers} markers; a marker field holds at most {MAX_FIELD_VALUES} (a shorter clip)",
        )


def frames_per_block(sample_shape: tuple[int, ...], frames: int) -> int:
    """Frames read at a time from a lazily stored stream: `frames`, fewer where they would pass FRAME_BLOCK_BYTES."""
    return max(1, min(frames, FRAME_BLOCK_BYTES // max(1, int(np.prod(sample_shape, dtype=np.int64)))))


def marker_field(
    t_s: np.ndarray,
    frames: Sequence[np.ndarray] | np.ndarray,
    reference: np.ndarray | None,
    params: MarkerParams = MarkerParams(),
    where: str = "tactile",
) -> MarkerField:
    """The marker field of a frame sequence (an array or a lazily read h5py dataset) against its reference image."""
    t_s = np.asarray(t_s, dtype=np.float64)
    if reference is None:
        raise TactileError(f"{where}: reference", "missing; the marker field needs the sensor's no-contact image")
    if len(t_s) != len(frames):
        raise TactileError(f"{where}: t_s", f"{len(t_s)} times for {len(frames)} frames, expected one per frame")
    if len(t_s) > 1 and not np.all(np.diff(t_s) > 0):
        raise TactileError(f"{where}: t_s", "times must be strictly increasing")
    tracker = MarkerTracker(reference, params, where)
    ref_shape = np.asarray(reference).shape
    check_field_size(len(t_s), len(tracker.reference_px), where)
    displacement = np.full((len(t_s), len(tracker.reference_px), 2), np.nan, dtype=np.float32)
    issues: list[str] = []
    chunk = frames_per_block(ref_shape, 64)  # read a lazily stored stream a chunk at a time
    for start in range(0, len(t_s), chunk):
        block = np.asarray(frames[start : start + chunk])
        if block.shape[1:] != ref_shape:
            raise TactileError(
                f"{where}: frames", f"frame shape {block.shape[1:]}, expected the reference's {ref_shape}"
            )
        positions, block_issues = tracker.track_many(
            block, [f"{where}: frame {k}" for k in range(start, start + len(block))]
        )
        issues += block_issues
        displacement[start : start + len(block)] = positions - tracker.reference_px
    height, width = tracker.shape
    return MarkerField(t_s, tracker.reference_px, tracker.pitch_px, displacement, issues, (width, height))
