"""The printed marker grid: rows and columns found from the blobs of one frame, and its undeformed lattice.

GelSight markers are printed on a regular grid, so a frame's blobs can be given (row, column) indices by walking
from marker to neighbouring marker along the grid's two directions (estimated from nearest-neighbour offsets,
followed locally so that lens distortion does not accumulate). The grid's size is then what was found, never
assumed (a GelSight Mini's 8 x 10 rows x columns, the simulator's 7 x 9).

The undeformed lattice of a frame taken in contact is a smooth map from (row, column) to the image, fitted robustly
(iteratively reweighted least squares with Tukey's biweight) so that the markers a contact displaces count as
outliers: a polynomial of degree 2 in (row, column) absorbs the lens's barrel distortion but not a contact's local
bump.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from lemmo.tactile.errors import TactileError
from lemmo.tactile.markers import check_marker_count

MIN_GRID_MARKERS = 9  # fewer markers cannot show two grid directions and a lattice


@dataclass(frozen=True)
class Grid:
    """Blobs given grid indices: `index[k]` = (row, column) of blob k (-1, -1 where it is no grid node)."""

    index: np.ndarray  # (K, 2) int
    rows: int
    cols: int
    pitch_px: float  # median neighbour distance
    step_col_px: np.ndarray  # (2,) one column step (u, v), the more horizontal grid direction
    step_row_px: np.ndarray  # (2,) one row step (u, v), pointing down the image

    @property
    def on_grid(self) -> np.ndarray:
        return self.index[:, 0] >= 0


def _directions(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """The two grid steps (column step, row step) and the pitch, from every point's four nearest neighbours."""
    d2 = np.sum((points[:, None] - points[None]) ** 2, axis=2)
    np.fill_diagonal(d2, np.inf)
    nearest = np.argsort(d2, axis=1)[:, :4]
    offsets = (points[nearest] - points[:, None]).reshape(-1, 2)
    pitch = float(np.median(np.sqrt(d2.min(axis=1))))
    offsets = offsets[np.linalg.norm(offsets, axis=1) < 1.5 * pitch]
    # Directions modulo 180 degrees, doubled so that opposite offsets agree; two clusters 90 degrees apart.
    angle = np.arctan2(offsets[:, 1], offsets[:, 0])
    doubled = np.stack([np.cos(2 * angle), np.sin(2 * angle)], 1).astype(np.float32)
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 1e-4)
    _, labels, _ = cv2.kmeans(doubled, 2, None, criteria, 3, cv2.KMEANS_PP_CENTERS)
    steps = []
    for label in (0, 1):
        chosen = offsets[labels.ravel() == label]
        reference = chosen[0]
        signed = np.where((chosen @ reference)[:, None] >= 0, chosen, -chosen)
        steps.append(np.median(signed, axis=0))
    col_step, row_step = sorted(steps, key=lambda s: -abs(s[0]) / max(np.hypot(*s), 1e-9))
    if col_step[0] < 0:
        col_step = -col_step
    if row_step[1] < 0:
        row_step = -row_step
    return col_step, row_step, pitch


def detect_grid(centroids_px: np.ndarray, where: str, tolerance: float = 0.3) -> Grid:
    """Grid indices of the blobs at `centroids_px` (K, 2): a walk from the blob nearest the centroid of all.

    A neighbour is the blob within `tolerance` x pitch of where one grid step predicts it; each step is the one
    measured between the blob and its own already indexed neighbours where there are any (the grid bends with the
    lens and the gel). Blobs the walk does not reach (specks, a detached piece) keep index (-1, -1).
    """
    points = np.asarray(centroids_px, dtype=np.float64)
    if len(points) < MIN_GRID_MARKERS:
        raise TactileError(
            where, f"found {len(points)} markers, expected a grid of at least {MIN_GRID_MARKERS} dark markers"
        )
    check_marker_count(len(points), where)
    col_step, row_step, pitch = _directions(points)
    index = np.zeros((len(points), 2), dtype=np.int64)
    found = np.zeros(len(points), bool)
    start = int(np.argmin(np.sum((points - points.mean(0)) ** 2, axis=1)))
    found[start] = True
    steps = {start: (col_step, row_step)}
    queue = [start]
    gate2 = (tolerance * pitch) ** 2
    while queue:
        k = queue.pop(0)
        cs, rs = steps[k]
        for dr, dc in ((0, 1), (0, -1), (1, 0), (-1, 0)):
            predicted = points[k] + dc * cs + dr * rs
            d2 = np.sum((points - predicted) ** 2, axis=1)
            j = int(np.argmin(d2))
            if d2[j] > gate2 or found[j]:
                continue
            index[j] = index[k] + (dr, dc)
            found[j] = True
            measured = (points[j] - points[k]) * (dc + dr)  # the step actually taken, in its own direction
            steps[j] = (measured, rs) if dc else (cs, measured)
            queue.append(j)
    index[found] -= index[found].min(axis=0)
    rows, cols = (index[found].max(axis=0) + 1).tolist()
    return Grid(
        index=np.where(found[:, None], index, -1),
        rows=int(rows),
        cols=int(cols),
        pitch_px=pitch,
        step_col_px=col_step,
        step_row_px=row_step,
    )


TUKEY_C = 3.0  # Tukey's biweight cut-off, in robust standard deviations of the residual: a hard one, since a
# contact's markers move by a few px, not by many standard deviations
PRINT_TOLERANCE = 0.03  # the least residual scale, as a fraction of the pitch (markers are printed to about 1 px)


def _design(index: np.ndarray) -> np.ndarray:
    """Degree-2 polynomial terms of (row, column)."""
    r, c = index[:, 0].astype(np.float64), index[:, 1].astype(np.float64)
    return np.stack([np.ones_like(r), c, r, c * c, c * r, r * r], 1)


@dataclass(frozen=True)
class Lattice:
    """The undeformed grid: a degree-2 map from (row, column) to (u, v) px, fitted to one frame's markers."""

    coefficients: np.ndarray  # (6, 2)
    residual_px: float  # robust rms distance of the inlying markers from the fitted lattice (printing, distortion)
    inliers: np.ndarray  # (K,) bool: markers the fit kept (the others are taken to be displaced by a contact)

    def positions(self, index: np.ndarray) -> np.ndarray:
        """(K, 2) undeformed (u, v) of the grid nodes at `index` (K, 2) (row, column)."""
        return _design(np.asarray(index)) @ self.coefficients


def fit_lattice(points_px: np.ndarray, index: np.ndarray, pitch_px: float, iterations: int = 20) -> Lattice:
    """Robust fit of the undeformed lattice to markers at `points_px` (K, 2) with grid indices `index` (K, 2).

    Tukey's biweight cut off at TUKEY_C robust standard deviations of the residual (at least PRINT_TOLERANCE x
    pitch), so that markers moved by a contact, which lie off the smooth lattice, get no weight.
    """
    design = _design(index)
    weight = np.ones(len(points_px))
    for _ in range(iterations):
        sw = np.sqrt(weight)[:, None]
        coefficients = np.linalg.lstsq(design * sw, points_px * sw, rcond=None)[0]
        residual = np.linalg.norm(points_px - design @ coefficients, axis=1)
        scale = TUKEY_C * max(1.4826 * float(np.median(residual)), PRINT_TOLERANCE * pitch_px)
        weight = np.clip(1.0 - (residual / scale) ** 2, 0.0, None) ** 2
    inliers = weight > 0
    rms = float(np.sqrt(np.mean(residual[inliers] ** 2))) if inliers.any() else float("nan")
    return Lattice(coefficients=coefficients, residual_px=rms, inliers=inliers)
