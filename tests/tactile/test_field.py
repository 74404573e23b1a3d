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


def _edge_contact(centre: np.ndarray, twist: float = 0.0) -> np.ndarray:
    """A 40 N-like grip's radial field (peak 10 px at 80 px) about `centre`, turned by `twist` rad about it."""
    r = GRID - centre
    radial = 10.0 * (r / 80.0) * np.exp(0.5 * (1.0 - np.sum(r * r, 1, keepdims=True) / 80.0**2))
    return radial + twist * np.stack([-r[:, 1], r[:, 0]], 1)


def test_the_rotation_about_the_contact_does_not_follow_a_contact_sliding_along_the_edge():
    """A grip 100 px off centre (near the pad's edge) sliding 50 px along it: the grid fit turns by its lever times
    its net displacement, the rotation about the contact's centre stays near zero."""
    centre = GRID.mean(0)
    slid = field_stats(_field([_edge_contact(centre + [u, 100.0]) for u in (-50.0, -25.0, 0.0, 25.0, 50.0)]))
    assert np.ptp(slid.rotation_px) > 0.5
    assert np.abs(slid.contact_rotation_px).max() < 0.05


def test_the_rotation_about_the_contact_measures_a_twist_about_an_off_centre_point():
    """The same grip twisted by 2 mrad about its own centre: 2 mrad x the rms radius about the contact's centre
    within 30 % wherever along the edge it is (the centre estimated from the field sits a little inward)."""
    centre = GRID.mean(0)
    twisted = field_stats(_field([_edge_contact(centre + [u, 100.0], twist=0.002) for u in (-50.0, 0.0, 50.0)]))
    assert twisted.contact_rotation_px == pytest.approx(0.002 * RMS_RADIUS, rel=0.3)
