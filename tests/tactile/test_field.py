"""Field statistics recover translation, expansion and rotation; lost markers and empty frames are handled."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.tactile.field import dense_field, field_stats
from lemmo.tactile.markers import MarkerField

GRID = np.stack(np.meshgrid(np.arange(9) * 35.0 + 20, np.arange(7) * 34.0 + 17), -1).reshape(-1, 2)
CENTRED = GRID - GRID.mean(0)
RMS_RADIUS = float(np.sqrt(np.mean(np.sum(CENTRED**2, 1))))


def _field(displacements: list[np.ndarray], issues: list[str] | None = None) -> MarkerField:
    d = np.stack(displacements).astype(np.float32)
    return MarkerField(np.arange(len(d)) / 30.0, GRID, 35.0, d, issues or [""] * len(d), (320, 240))


def test_each_elementary_field_shows_in_its_own_statistic():
    t = np.array([2.0, -1.0])
    a, b = 0.02, 0.015
    rot = np.stack([-CENTRED[:, 1], CENTRED[:, 0]], 1)
    stats = field_stats(_field([np.tile(t, (63, 1)), a * CENTRED, b * rot, np.zeros((63, 2))]))
    assert np.allclose(stats.translation_px[0], t) and abs(stats.expansion_px[0]) < 1e-6
    assert stats.expansion_px[1] == pytest.approx(a * RMS_RADIUS) and np.allclose(stats.translation_px[1], 0, atol=1e-6)
    assert stats.rotation_px[2] == pytest.approx(b * RMS_RADIUS) and abs(stats.expansion_px[2]) < 1e-6
    assert stats.magnitude_px[3] == 0 and stats.valid.all()


def test_lost_markers_do_not_bias_the_statistics():
    d = 0.03 * CENTRED + np.array([1.0, 0.5])
    holed = d.copy()
    holed[:20] = np.nan
    full, partial = field_stats(_field([d])), field_stats(_field([holed]))
    assert np.allclose(partial.translation_px, full.translation_px, atol=1e-5)
    assert partial.expansion_px[0] == pytest.approx(full.expansion_px[0], rel=0.05)


def test_unusable_frames_and_too_few_markers_give_no_statistics():
    few = np.full((63, 2), np.nan)
    few[:5] = 1.0
    stats = field_stats(_field([np.zeros((63, 2)), few, np.full((63, 2), np.nan)], ["", "", "blank"]))
    assert stats.valid.tolist() == [True, False, False]
    assert np.isnan(stats.expansion_px[1:]).all() and np.isnan(stats.translation_px[1:]).all()


def test_dense_field_follows_the_markers_and_fills_lost_ones():
    d = np.tile([3.0, -2.0], (63, 1))
    d[5] = np.nan
    ramp = 0.02 * CENTRED
    dense = dense_field(_field([d, ramp, np.full((63, 2), np.nan)], ["", "", "blank"]), (32, 24))
    assert dense.shape == (3, 24, 32, 2)
    assert np.allclose(dense[0, ..., 0], 3.0, atol=1e-4) and np.allclose(dense[0, ..., 1], -2.0, atol=1e-4)
    assert dense[1, 12, 31, 0] > 1.0 > -1.0 > dense[1, 12, 0, 0]  # outward: right side right, left side left
    assert not dense[2].any()
