"""On real GelSight Mini clips (../shared/data/real/gelsight-mini): the grid found, the recording tool's drawn arrows
taken off, every reference marker followed, and a press by hand read as loading and unloading only."""

from __future__ import annotations

import pytest

from lemmo.tactile.agreement import agreement, read_marker_locations
from lemmo.tactile.clip import classify_track, track_clip
from lemmo.tactile.patterns import Pattern
from lemmo.tactile.video import read_video


@pytest.fixture(scope="module")
def press(real_gelsight):
    return track_clip(read_video(real_gelsight / "mini_example.avi"))


def test_the_real_grid_is_found_as_8_by_10(press):
    assert (press.rows, press.cols) == (8, 10)


def test_every_reference_marker_is_followed_under_drawn_arrows_and_large_shear(real_gelsight):
    clip = read_video(real_gelsight / "video_2.avi")  # up to 24 px of shear, red arrows over the markers
    track = track_clip(clip)
    assert track.drawn_fraction > 0.02
    result = agreement(track, read_marker_locations(real_gelsight / "marker_locations_2.csv"))
    assert result.paired_markers == result.reference_markers == 80
    assert result.min_found_share > 0.9
    assert result.p95_error_px < 2.0  # the reference is another tracker's, good to about a pixel


def test_a_press_by_hand_shows_no_pull_and_no_twist(press):
    patterns = {run.pattern for run in classify_track(press).runs}
    assert patterns <= {Pattern.NO_CONTACT, Pattern.SOURCING, Pattern.SINKING}
    assert {Pattern.SOURCING, Pattern.SINKING} <= patterns
    assert classify_track(press, window=True).pattern is Pattern.SOURCING
