"""Marker field: markers found and followed in raw images, lost and merged markers and bad frames flagged."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from lemmo.sim.tactile import PadLoad, TactileImageSynth
from lemmo.tactile.errors import TactileError
from lemmo.tactile.markers import MarkerTracker, detect_blobs, marker_field, to_gray


@pytest.fixture(scope="module")
def synth() -> TactileImageSynth:
    return TactileImageSynth(seed=4)


def _pairing(tracker: MarkerTracker, synth: TactileImageSynth) -> np.ndarray:
    """Index of the synthesiser marker each detected reference marker is."""
    d2 = np.sum((tracker.reference_px[:, None] - synth.marker_rest_px[None]) ** 2, axis=2)
    return np.argmin(d2, axis=1)


def test_every_reference_marker_is_found_to_a_fraction_of_a_pixel(synth):
    tracker = MarkerTracker(synth.reference_image())
    assert len(tracker.reference_px) == 63
    pair = _pairing(tracker, synth)
    assert len(set(pair.tolist())) == 63
    assert np.linalg.norm(tracker.reference_px - synth.marker_rest_px[pair], axis=1).max() < 0.5
    assert tracker.pitch_px == pytest.approx(240 / 7, rel=0.05)


def test_tracked_displacement_matches_the_true_one(synth):
    tracker = MarkerTracker(synth.reference_image())
    pair = _pairing(tracker, synth)
    errors = []
    for k in range(30):  # grasp, then a growing pull and twist
        load = PadLoad(normal_force_n=min(k, 15) * 1.2, shear_force_n=(0.2 * k, -0.1 * k), torsion_nm=0.003 * k)
        positions, issue = tracker.track(synth.render(load, k / 30))
        assert issue == ""
        truth = synth.marker_rest_px[pair] + synth.marker_displacement_px(load)[pair]
        errors.append(np.linalg.norm(positions - truth, axis=1))
    errors = np.array(errors)
    assert np.isfinite(errors).mean() > 0.97
    assert np.nanmean(errors) < 0.25 and np.nanmax(errors) < 1.0


def test_markers_are_followed_beyond_half_a_pitch(synth):
    """A pull that moves markers 25 px (more than half the 34 px pitch) is followed frame by frame."""
    rec = [PadLoad(normal_force_n=20.0, shear_force_n=(0.45 * k, 0.0)) for k in range(40)]
    frames = np.stack([synth.render(load, k / 30) for k, load in enumerate(rec)])
    field = marker_field(np.arange(40) / 30, frames, synth.reference_image())
    tracker = MarkerTracker(synth.reference_image())
    truth = synth.marker_displacement_px(rec[-1])[_pairing(tracker, synth)]
    assert truth[:, 0].max() > 20
    ok = field.tracked[-1]
    assert ok.mean() > 0.8
    error = np.linalg.norm(field.displacement_px[-1][ok] - truth[ok], axis=1)
    assert np.median(error) < 0.2 and error.max() < 1.5  # markers cut by the image edge are the worst


def test_a_hidden_marker_is_lost_and_the_rest_still_tracked(synth):
    tracker = MarkerTracker(synth.reference_image())
    image = synth.render(PadLoad(normal_force_n=5.0), 0.0)
    u, v = tracker.reference_px[10]
    cv2.circle(image, (int(round(u)), int(round(v))), 9, (120, 120, 120), -1)  # something covers the marker
    positions, issue = tracker.track(image)
    assert issue == ""
    assert np.isnan(positions[10]).all()
    assert np.isfinite(positions[:, 0]).sum() == 62


def test_merged_markers_are_dropped_not_averaged(synth):
    tracker = MarkerTracker(synth.reference_image())
    image = synth.render(PadLoad(), 0.0)
    ref = tracker.reference_px
    i = int(np.argmin(np.linalg.norm(ref - (160, 120), axis=1)))  # a marker in the middle and its nearest neighbour
    j = int(np.argsort(np.linalg.norm(ref - ref[i], axis=1))[1])
    cv2.line(image, tuple(np.rint(ref[i]).astype(int)), tuple(np.rint(ref[j]).astype(int)), (20, 20, 20), 7)
    positions, issue = tracker.track(image)
    assert issue == ""
    assert np.isnan(positions[[i, j]]).all()
    assert np.isfinite(positions[:, 0]).sum() == 61


def test_blank_saturated_and_markerless_frames_are_flagged(synth):
    tracker = MarkerTracker(synth.reference_image())
    cases = {
        "blank": np.zeros((240, 320, 3), np.uint8),
        "saturated": np.full((240, 320, 3), 255, np.uint8),
        "markers lost": cv2.GaussianBlur(synth.render(PadLoad(), 0.0), (0, 0), 12),
    }
    for expected, image in cases.items():
        positions, issue = tracker.track(image)
        assert issue == expected
        assert np.isnan(positions).all()
    positions, issue = tracker.track(synth.render(PadLoad(), 0.1))  # and it recovers on the next good frame
    assert issue == "" and np.isfinite(positions[:, 0]).all()


def test_grey_images_work_like_colour_ones(synth):
    ref, frame = synth.reference_image(), synth.render(PadLoad(normal_force_n=10.0), 0.0)
    gray = marker_field([0.0], [to_gray(frame, "f")], to_gray(ref, "r"))
    colour = marker_field([0.0], [frame], ref)
    assert np.allclose(gray.displacement_px, colour.displacement_px, equal_nan=True)


def test_bad_input_is_an_error_naming_what_was_expected(synth):
    ref = synth.reference_image()
    frames = np.stack([synth.render(PadLoad(), 0.0)] * 2)
    with pytest.raises(TactileError, match=r"leader/left: reference.*missing"):
        marker_field([0.0, 0.1], frames, None, where="leader/left")
    with pytest.raises(TactileError, match=r"frame shape \(120, 160, 3\), expected the reference's \(240, 320, 3\)"):
        marker_field([0.0, 0.1], frames[:, ::2, ::2], ref)
    with pytest.raises(TactileError, match="2 times for 1 frames"):
        marker_field([0.0, 0.1], frames[:1], ref)
    with pytest.raises(TactileError, match="strictly increasing"):
        marker_field([0.1, 0.1], frames, ref)
    with pytest.raises(TactileError, match="reference.*blank"):
        marker_field([0.0, 0.1], frames, np.zeros_like(ref))
    with pytest.raises(TactileError, match="found 0 markers"):
        MarkerTracker(np.tile(np.linspace(0, 255, 320).astype(np.uint8), (240, 1)))
    with pytest.raises(TactileError, match="dtype float64, expected uint8"):
        marker_field([0.0], frames[:1].astype(float), ref)
    tracker = MarkerTracker(ref)
    with pytest.raises(TactileError, match="image size 160x120, expected the reference's 320x240"):
        tracker.track(frames[0, ::2, ::2])


def test_blob_detection_ignores_specks():
    gray = np.full((60, 80), 200, np.uint8)
    cv2.circle(gray, (20, 30), 5, 40, -1)
    gray[10, 60] = 0  # a one-pixel speck
    blobs = detect_blobs(gray)
    assert len(blobs.centroids_px) == 1
    assert np.allclose(blobs.centroids_px[0], (20, 30), atol=0.3)


def _dots(rows: int, cols: int, pitch_px: int = 10) -> np.ndarray:
    """A grey image of rows x cols dark dots on a lit gel."""
    gray = np.full((rows * pitch_px, cols * pitch_px), 200, np.uint8)
    for r in range(rows):
        for c in range(cols):
            cv2.circle(gray, (pitch_px // 2 + c * pitch_px, pitch_px // 2 + r * pitch_px), 3, 40, -1)
    return gray


def test_more_markers_than_the_tracker_follows_are_refused_before_they_are_paired():
    from lemmo.demonstration.limits import MAX_MARKERS

    reference = _dots(50, 50)  # 2500 markers; the pairwise distances of 14 904 took 5 GB
    with pytest.raises(TactileError, match=rf"reference: 2500 markers; the tracker follows at most {MAX_MARKERS}"):
        marker_field([0.0], reference[None], reference)


def test_a_frame_of_more_blobs_than_the_tracker_matches_is_refused_naming_the_frame():
    from lemmo.demonstration.limits import MAX_BLOBS_PER_FRAME

    reference = np.full((1000, 1000), 200, np.uint8)
    reference[:100, :100] = _dots(10, 10)
    speckled = _dots(100, 100)  # 10 000 blobs
    with pytest.raises(
        TactileError, match=rf"pad: frame 1: 10000 dark blobs; the tracker matches at most {MAX_BLOBS_PER_FRAME}"
    ):
        marker_field([0.0, 0.1], np.stack([reference, speckled]), reference, where="pad")


class _Unread:
    """A clip of `n` frames that fails the test if a frame is read."""

    def __init__(self, n: int):
        self.n = n

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, index):
        pytest.fail("a frame was read")


def test_a_field_of_more_frames_x_markers_than_the_limit_is_refused_before_it_is_allocated():
    reference = _dots(10, 10)
    frames = 1_000_000  # 100 markers: 800 MB of displacements
    with pytest.raises(TactileError, match=r"1000000 frames of 100 markers; a marker field holds at most"):
        marker_field(np.arange(frames) / 30.0, _Unread(frames), reference)
