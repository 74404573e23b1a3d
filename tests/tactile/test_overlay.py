"""Arrows and dots another tool drew over the markers are taken off before the markers are found."""

from __future__ import annotations

import cv2
import numpy as np

from lemmo.sim.tactile import TactileImageSynth
from lemmo.tactile.markers import detect_blobs, to_gray
from lemmo.tactile.overlay import gray_without_overlay, overlay_mask


def _nearest_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.min(np.linalg.norm(a[:, None] - b[None], axis=2), axis=1)


def test_red_arrows_and_dots_over_the_markers_leave_them_where_they_are():
    clean = TactileImageSynth(seed=4).reference_image()
    markers = detect_blobs(to_gray(clean, "clean")).centroids_px
    drawn = clean.copy()
    for u, v in markers:  # the way gsrobotics marks its tracker's result: a dot on the marker, an arrow from it
        start = (int(round(u)), int(round(v)))
        cv2.circle(drawn, start, 2, (255, 0, 0), -1)
        cv2.arrowedLine(drawn, start, (start[0] + 14, start[1] + 6), (255, 0, 0), 2, tipLength=0.3)
    gray, share = gray_without_overlay(drawn)
    assert share > 0.01
    found = detect_blobs(gray).centroids_px
    error = _nearest_distance(markers, found)
    assert np.median(error) < 0.5 and np.mean(error < 1.5) > 0.95
    raw = detect_blobs(to_gray(drawn, "drawn")).centroids_px  # without: the arrows are dark blobs too
    assert len(raw) != len(markers) or np.median(_nearest_distance(markers, raw)) > np.median(error)


def test_gel_colours_are_no_overlay():
    frame = TactileImageSynth(seed=5).reference_image()
    assert not overlay_mask(frame).any()
    gray, share = gray_without_overlay(frame)
    assert share == 0.0 and np.array_equal(gray, cv2.cvtColor(frame, cv2.COLOR_RGB2GRAY))
