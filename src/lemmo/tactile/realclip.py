"""Marker tracking on real tactile clips: no separate no-contact image, drawn overlays, markers at the image's edge.

A real clip (a video from a GelSight Mini or any gel sensor with printed markers) differs from the simulator's
streams in what comes with it: no reference image (the first frame is the reference, or, for a clip that starts in
contact, the undeformed lattice estimated from the first frame: `lemmo.tactile.lattice`), overlays a recording tool
drew (`lemmo.tactile.overlay`), a grid of any size (found, `detect_grid`), and markers that the gel's shear pushes
out of or into the image. The reference holds every grid node of the first frame plus the ring of nodes just
outside it (their positions extrapolated on the lattice), so that a marker entering the image has a reference
position to be matched from; they do not count towards a frame's share of markers found.

The per-frame matching is `MarkerTracker`'s, with its own `MarkerParams` (`REAL_MARKER_PARAMS`); the simulator's
path is not touched by anything here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from enum import Enum

import cv2
import numpy as np

from lemmo.demonstration.limits import MAX_GRID_NODES
from lemmo.tactile.errors import TactileError
from lemmo.tactile.lattice import Grid, Lattice, detect_grid, fit_lattice
from lemmo.tactile.markers import (
    MarkerField,
    MarkerParams,
    MarkerTracker,
    _frame_issue,
    check_field_size,
    check_marker_count,
    detect_blobs,
    frames_per_block,
)
from lemmo.tactile.overlay import gray_without_overlay

REAL_MARKER_PARAMS = MarkerParams()  # the simulator's detection settings suit a real GelSight Mini's 320x240 frames
EDGE_RING = 1  # grid nodes this many steps beyond the first frame's grid are expected to enter the image
FLOW_PYRAMID_LEVELS = 3  # Lucas-Kanade pyramid: follows jumps of several marker pitches between frames
CHUNK_FRAMES = 64  # frames read (and cleaned) at a time from a lazily stored stream


class Reference(str, Enum):
    """Where the markers' rest positions come from."""

    AT_REST = "at_rest"  # the recorded no-contact image, else the first frame (the clip starts without contact)
    LATTICE = "lattice"  # the clip starts in contact: the undeformed lattice estimated from its first frame


@dataclass
class RealTrack:
    """A real clip's marker field, with each marker's grid index and whether the first frame showed it."""

    field: MarkerField
    index: np.ndarray  # (M, 2) (row, column); row 0 / column 0 is the first frame's top / left grid row / column
    seen_first: np.ndarray  # (M,) bool: detected in the first frame (the others are the ring outside the image)
    rows: int  # the grid found in the first frame
    cols: int
    lattice: Lattice
    reference: Reference
    drawn_fraction: float  # mean share of pixels an overlay covered (0 for raw frames)
    marker_area_px: float  # a whole marker's median blob area in the grid's first frame

    @property
    def marker_radius_px(self) -> float:
        """The radius of a disc of a marker's area."""
        return float(np.sqrt(self.marker_area_px / np.pi))

    def seen_field(self) -> MarkerField:
        """The field of the markers the reference showed (the ring outside the image left out): what the patterns
        are measured on, since an entering marker's rest position is extrapolated, not seen."""
        f, seen = self.field, self.seen_first
        return MarkerField(
            f.t_s, f.reference_px[seen], f.pitch_px, f.displacement_px[:, seen], f.frame_issue, f.image_size_px
        )


class FlowMarkerTracker(MarkerTracker):
    """`MarkerTracker` whose prediction of a marker's next position is pyramidal Lucas-Kanade optical flow from the
    previous good frame (OpenCV), not its last velocity: a hand lets go of a gel within a frame, and a marker then
    jumps half a pitch against its velocity. Where the flow fails (a marker outside the image) the velocity is used."""

    _previous: np.ndarray | None = None

    def _follow(self, blobs, gray: np.ndarray) -> tuple[np.ndarray, str]:
        positions, issue = super()._follow(blobs, gray)
        if not issue:  # the flow starts from the frame the last positions were measured in
            self._previous = gray
        return positions, issue

    def _predict(self, gray: np.ndarray) -> np.ndarray:
        guess = super()._predict(gray)
        previous = self._previous
        if previous is None:
            return guess
        window = int(self.pitch_px) | 1
        start = self._last.astype(np.float32).reshape(-1, 1, 2)
        moved, status, _ = cv2.calcOpticalFlowPyrLK(
            previous, gray, start, None, winSize=(window, window), maxLevel=FLOW_PYRAMID_LEVELS
        )
        ok = status.ravel() == 1
        guess[ok] = moved.reshape(-1, 2)[ok]
        return guess


def clean_gray(frame: np.ndarray, where: str) -> tuple[np.ndarray, float]:
    """(H, W) uint8 grey of one real frame ((H, W) grey or (H, W, 3) RGB uint8) with drawn overlays inpainted."""
    frame = np.asarray(frame)
    if frame.dtype != np.uint8:
        raise TactileError(where, f"dtype {frame.dtype}, expected uint8")
    if frame.ndim == 2:
        return frame, 0.0
    if frame.ndim == 3 and frame.shape[2] == 3:
        return gray_without_overlay(frame)
    raise TactileError(where, f"shape {frame.shape}, expected (H, W) or (H, W, 3)")


def _grid_nodes(
    gray: np.ndarray, params: MarkerParams, where: str
) -> tuple[np.ndarray, np.ndarray, np.ndarray, Grid, Lattice, float]:
    """Grid nodes of the first frame and the ring around it: (M, 2) indices, (M, 2) positions seen (NaN: unseen),
    (M, 2) lattice positions, the grid, the lattice and the markers' median area."""
    issue = _frame_issue(gray, params)
    if issue:
        raise TactileError(where, f"the image is {issue}; expected an image of the gel's markers")
    blobs = detect_blobs(gray, params)
    if len(blobs.areas_px):
        area = float(np.median(blobs.areas_px))
        marker = (blobs.areas_px >= 0.3 * area) & (blobs.areas_px <= params.merge_area_factor * area)
        blobs_px, areas = blobs.centroids_px[marker], blobs.areas_px[marker]
    else:
        blobs_px, areas = blobs.centroids_px, blobs.areas_px
    grid = detect_grid(blobs_px, where)
    on = grid.on_grid
    lattice = fit_lattice(blobs_px[on], grid.index[on], grid.pitch_px)
    nodes = (grid.rows + 2 * EDGE_RING) * (grid.cols + 2 * EDGE_RING)
    if nodes > MAX_GRID_NODES:
        raise TactileError(
            where, f"a grid of {grid.rows} x {grid.cols} from {int(on.sum())} markers; expected a marker grid"
        )
    rows, cols = np.meshgrid(
        np.arange(-EDGE_RING, grid.rows + EDGE_RING), np.arange(-EDGE_RING, grid.cols + EDGE_RING), indexing="ij"
    )
    index = np.stack([rows.ravel(), cols.ravel()], 1)
    seen = np.full((len(index), 2), np.nan)
    flat = (grid.index[on, 0] + EDGE_RING) * (grid.cols + 2 * EDGE_RING) + grid.index[on, 1] + EDGE_RING
    seen[flat] = blobs_px[on]
    at_rest = lattice.positions(index)
    height, width = gray.shape
    margin = grid.pitch_px
    near_image = (at_rest[:, 0] > -margin) & (at_rest[:, 0] < width + margin)
    near_image &= (at_rest[:, 1] > -margin) & (at_rest[:, 1] < height + margin)
    keep = np.isfinite(seen[:, 0]) | near_image
    check_marker_count(int(keep.sum()), where)
    return index[keep], seen[keep], at_rest[keep], grid, lattice, float(np.median(areas[on]))


def track_real(
    t_s: np.ndarray,
    frames: Sequence[np.ndarray] | np.ndarray,
    reference: Reference = Reference.AT_REST,
    params: MarkerParams = REAL_MARKER_PARAMS,
    where: str = "clip",
    reference_image: np.ndarray | None = None,
) -> RealTrack:
    """The marker field of a real clip (frames (N, H, W[, 3]) uint8, RGB; an array or a lazily read dataset).

    The grid is found in `reference_image` (a recorded no-contact image) where given, else in the first frame; with
    `Reference.LATTICE` the rest positions are the lattice fitted to it instead of its markers' positions.
    """
    t_s = np.asarray(t_s, dtype=np.float64)
    if len(t_s) != len(frames):
        raise TactileError(f"{where}: t_s", f"{len(t_s)} times for {len(frames)} frames, expected one per frame")
    if len(t_s) == 0:
        raise TactileError(where, "no frames, expected a clip of marker images")
    if len(t_s) > 1 and not np.all(np.diff(t_s) > 0):
        raise TactileError(f"{where}: t_s", "times must be strictly increasing")
    origin = "frame 0" if reference_image is None else "reference"
    first, _ = clean_gray(frames[0] if reference_image is None else reference_image, f"{where}: {origin}")
    index, seen, at_rest, grid, lattice, area = _grid_nodes(first, params, f"{where}: {origin}")
    seen_first = np.isfinite(seen[:, 0])
    if reference is Reference.LATTICE:
        reference_px = at_rest
    else:
        # The first frame's markers where seen; elsewhere the lattice, shifted as the nearest seen node is off it.
        reference_px = seen.copy()
        seen_k = np.flatnonzero(seen_first)
        for k in np.flatnonzero(~seen_first):
            nearest = seen_k[np.argmin(np.abs(index[seen_k] - index[k]).sum(1))]
            reference_px[k] = at_rest[k] + seen[nearest] - at_rest[nearest]
    tracker = FlowMarkerTracker.from_positions(first.shape, reference_px, seen, area, params, where, counted=seen_first)
    check_field_size(len(t_s), len(reference_px), where)
    displacement = np.full((len(t_s), len(reference_px), 2), np.nan, dtype=np.float32)
    issues: list[str] = []
    drawn = []
    chunk = frames_per_block((*first.shape, 3), CHUNK_FRAMES)  # frames are grey or RGB, as large as the first
    for start in range(0, len(t_s), chunk):
        block = [clean_gray(f, f"{where}: frame {start + k}") for k, f in enumerate(frames[start : start + chunk])]
        drawn += [d for _, d in block]
        positions, block_issues = tracker.track_many(
            [g for g, _ in block], [f"{where}: frame {k}" for k in range(start, start + len(block))]
        )
        issues += block_issues
        displacement[start : start + len(block)] = positions - reference_px
    height, width = first.shape
    field = MarkerField(t_s, reference_px, tracker.pitch_px, displacement, issues, (width, height))
    return RealTrack(
        field=field,
        index=index,
        seen_first=seen_first,
        rows=grid.rows,
        cols=grid.cols,
        lattice=lattice,
        reference=reference,
        drawn_fraction=float(np.mean(drawn)),
        marker_area_px=area,
    )
