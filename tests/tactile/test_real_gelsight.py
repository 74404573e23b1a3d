"""On real GelSight Mini clips (../shared/data/real/gelsight-mini): the grid found, the recording tool's drawn arrows
taken off, every reference marker followed, a press by hand read as loading and unloading only, and a clip of a
release read as a release."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.tactile.agreement import agreement, read_marker_locations
from lemmo.tactile.clip import classify_track, track_clip, tracked_clip
from lemmo.tactile.dropped import Dropped, drop_reasons, found_in_image_share
from lemmo.tactile.patterns import Pattern
from lemmo.tactile.video import TactileClip, read_video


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


def _part(clip: TactileClip, start: int, stop: int) -> TactileClip:
    return TactileClip(f"{clip.source}[{start}:{stop}]", clip.t_s[start:stop], clip.frames[start:stop], clip.fps)


@pytest.fixture(scope="module")
def presses(real_gelsight) -> TactileClip:
    clip = read_video(real_gelsight / "mini_example.avi")
    return TactileClip(clip.source, clip.t_s, np.asarray(list(clip.frames)), clip.fps)


@pytest.mark.parametrize("start", [70, 140, 190], ids=["first", "second", "third"])
def test_a_clip_of_a_release_that_starts_in_contact_reads_as_a_release(presses, start):
    """A clip cut from the pressed gel to after its release (1 s; its first frame, in contact, is the reference):
    the gel going back is a field growing inward, which is sinking, for the clip as one window and in its runs."""
    track = track_clip(_part(presses, start, start + 25))
    assert classify_track(track, window=True).pattern is Pattern.SINKING
    assert Pattern.SINKING in {run.pattern for run in classify_track(track).runs}


def test_a_clip_of_a_press_from_rest_is_still_a_press(presses):
    track = track_clip(_part(presses, 45, 70))
    assert classify_track(track, window=True).pattern is Pattern.SOURCING
    assert Pattern.SINKING not in {run.pattern for run in classify_track(track).runs}


def test_each_marker_missing_from_a_frame_says_why_and_those_in_the_image_are_found(press, real_gelsight):
    """The raw press's top row rests 1.6-2.5 px below the image's edge, half a marker cut off, and the press carries
    it out of the image: every marker missing from a frame has a reason, the top row's the border (cut by it or
    beyond it), and among the markers whose centre is in the image a frame keeps at least 97 %."""
    reasons = drop_reasons(press)
    assert len(reasons) == len(press.field.t_s)
    top = {m for m in range(len(press.index)) if press.index[m][0] == 0}
    for frame, missing in zip(press.field.tracked, reasons):
        assert set(missing) == set(np.flatnonzero(press.seen_first & ~frame))
    border = [why for missing in reasons for m, why in missing.items() if m in top]
    assert border and set(border) <= {Dropped.CUT_BY_BORDER, Dropped.OUTSIDE_IMAGE}
    assert np.nanmin(found_in_image_share(press)) >= 0.97
    frame = tracked_clip(read_video(real_gelsight / "mini_example.avi"), press).frames[80]
    assert frame.dropped and all(len(d) == 5 and d[4] in {w.value for w in Dropped} for d in frame.dropped)
