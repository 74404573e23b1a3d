"""The printed grid: its size found from the blobs (never assumed), and the undeformed lattice of a frame in contact."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.sim.tactile import GelPadConfig, TactileImageSynth
from lemmo.tactile.errors import TactileError
from lemmo.tactile.lattice import detect_grid, fit_lattice
from lemmo.tactile.markers import detect_blobs, to_gray


def _grid_points(rows: int, cols: int, pitch: float = 30.0, angle_rad: float = 0.03, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    r, c = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    uv = np.stack([c.ravel() * pitch, r.ravel() * pitch], 1)
    rot = np.array([[np.cos(angle_rad), -np.sin(angle_rad)], [np.sin(angle_rad), np.cos(angle_rad)]])
    centre = uv.mean(0)
    barrel = 1.0 + 2e-7 * np.sum((uv - centre) ** 2, 1, keepdims=True)  # a lens's barrel distortion
    return (uv - centre) * barrel @ rot.T + centre + 15.0 + rng.normal(0, 0.7, uv.shape)


@pytest.mark.parametrize("rows, cols", [(7, 9), (8, 10), (14, 10)])
def test_the_grid_size_is_found_whatever_it_is(rows, cols):
    points = _grid_points(rows, cols)
    order = np.random.default_rng(1).permutation(len(points))
    grid = detect_grid(points[order], "test")
    assert (grid.rows, grid.cols) == (rows, cols)
    assert grid.on_grid.all()
    assert grid.pitch_px == pytest.approx(30.0, rel=0.05)


@pytest.mark.parametrize("rows, cols", [(7, 9), (10, 14)])
def test_the_simulators_pad_is_seen_as_its_configured_grid(rows, cols):
    synth = TactileImageSynth(GelPadConfig(marker_rows=rows, marker_cols=cols), seed=2)
    blobs = detect_blobs(to_gray(synth.reference_image(), "ref"))
    grid = detect_grid(blobs.centroids_px, "ref")
    assert (grid.rows, grid.cols) == (rows, cols)


def test_a_speck_off_the_grid_gets_no_index():
    points = np.vstack([_grid_points(6, 8), [[15.0 + 0.5 * 30, 15.0 + 0.5 * 30]]])
    grid = detect_grid(points, "test")
    assert not grid.on_grid[-1] and grid.on_grid[:-1].all()


def test_too_few_markers_is_a_one_line_error():
    with pytest.raises(TactileError, match="clip.avi: frame 0: found 3 markers, expected a grid"):
        detect_grid(np.array([[0.0, 0.0], [30.0, 0.0], [0.0, 30.0]]), "clip.avi: frame 0")


def test_the_lattice_of_a_frame_in_contact_ignores_the_markers_the_contact_moved():
    rest = _grid_points(8, 10)
    grid = detect_grid(rest, "rest")
    pressed = rest.copy()
    centre = rest.mean(0)
    offset = rest - centre
    distance = np.linalg.norm(offset, axis=1, keepdims=True)
    inside = distance[:, 0] < 50.0
    pressed[inside] += 6.0 * offset[inside] / np.maximum(distance[inside], 1.0)  # markers pushed outward
    lattice = fit_lattice(pressed, grid.index, grid.pitch_px)
    assert not lattice.inliers[inside].any()
    error = np.linalg.norm(lattice.positions(grid.index) - rest, axis=1)
    assert np.median(error[inside]) < 1.5  # the contact's nodes as printed (the points jitter by 0.7 px)


def test_more_blobs_than_a_grid_may_have_are_refused_before_they_are_paired():
    from lemmo.demonstration.limits import MAX_MARKERS

    points = _grid_points(50, 50, pitch=10.0)  # the pairwise offsets of 14 904 blobs took 5 GB
    with pytest.raises(TactileError, match=rf"^test: 2500 markers; the tracker follows at most {MAX_MARKERS}"):
        detect_grid(points, "test")
