"""Real clips: the grid found in the first frame, markers entering the image, a sudden return, the lattice reference."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from lemmo.tactile.errors import TactileError
from lemmo.tactile.realclip import Reference, track_real

PITCH, W, H = 30, 320, 240


def _canvas(rows: int = 12, cols: int = 16) -> tuple[np.ndarray, np.ndarray]:
    """A marker sheet larger than the image: dark dots on a lit, coloured gel with an illumination gradient."""
    height, width = rows * PITCH, cols * PITCH
    v, u = np.mgrid[0:height, 0:width]
    light = 150 + 40 * (u / width) - 30 * (v / height)
    sheet = np.stack([light * 0.7, light, light * 0.9], 2).clip(0, 255).astype(np.uint8)
    centres = np.array([(15 + c * PITCH, 15 + r * PITCH) for r in range(rows) for c in range(cols)], float)
    for x, y in centres:
        cv2.circle(sheet, (int(x), int(y)), 4, (25, 30, 28), -1, lineType=cv2.LINE_AA)
    return sheet, centres


def _window(sheet: np.ndarray, left: int, top: int) -> np.ndarray:
    return np.ascontiguousarray(sheet[top : top + H, left : left + W])


def _clip(shifts: list[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Frames of an image window moved right over the sheet by `shifts` px: the markers move left (-u), leave at the
    left edge and enter at the right one. Also the markers' true positions in the first frame."""
    sheet, centres = _canvas()
    left0, top = 40, 50
    frames = np.stack([_window(sheet, left0 + s, top) for s in shifts])
    return np.arange(len(shifts)) / 25.0, frames, centres - (left0, top)


def test_markers_leaving_and_entering_the_image_are_followed():
    t_s, frames, centres = _clip([3 * k for k in range(13)])  # 36 px: more than a pitch
    track = track_real(t_s, frames)
    field = track.field
    in_image = (centres[:, 0] >= 0) & (centres[:, 0] < W) & (centres[:, 1] >= 0) & (centres[:, 1] < H)
    assert (track.rows, track.cols) == (len(np.unique(centres[in_image, 1])), len(np.unique(centres[in_image, 0])))
    last = field.reference_px + field.displacement_px[-1]
    truth_last = centres - (36, 0)
    inside = (truth_last[:, 0] > 6) & (truth_last[:, 0] < W - 7) & (truth_last[:, 1] > 6) & (truth_last[:, 1] < H - 7)
    found = np.isfinite(last[:, 0])
    d = np.linalg.norm(last[found][:, None] - truth_last[inside][None], axis=2)
    assert d.min(axis=0).max() < 0.5  # every marker wholly inside the last frame is found where it is
    entered = found & ~track.seen_first
    assert entered.any() and (field.reference_px[entered, 0] > W - 1).all()  # rest positions beyond the edge
    assert all(issue == "" for issue in field.frame_issue)


def test_a_sudden_return_to_rest_is_followed():
    t_s, frames, _ = _clip([0, 3, 6, 9, 12, 15, 0, 0])  # half a pitch out, then back within one frame
    field = track_real(t_s, frames).field
    seen = np.isfinite(field.displacement_px[0, :, 0])
    back = field.displacement_px[6][seen]
    assert np.isfinite(back[:, 0]).mean() > 0.95
    assert np.nanmax(np.abs(back)) < 0.5


def test_the_lattice_reference_of_an_undeformed_frame_is_the_grid_as_printed():
    t_s, frames, centres = _clip([0, 0])
    track = track_real(t_s, frames, Reference.LATTICE)
    rest = track.field.reference_px[track.seen_first]
    error = np.min(np.linalg.norm(rest[:, None] - centres[None], axis=2), axis=1)
    assert np.median(error) < 0.3


def test_a_clip_without_markers_is_a_one_line_error():
    blank = np.full((3, H, W, 3), 120, np.uint8)
    with pytest.raises(TactileError, match=r"^clip.avi: frame 0: the image is blank; expected an image of the gel"):
        track_real(np.arange(3) / 25.0, blank, where="clip.avi")
    noise = np.random.default_rng(0).integers(100, 140, (3, H, W, 3)).astype(np.uint8)
    with pytest.raises(TactileError, match=r"^clip.avi: frame 0: found \d+ markers, expected a grid"):
        track_real(np.arange(3) / 25.0, noise, where="clip.avi")


def test_a_clip_of_many_dots_is_refused_before_its_grid_is_walked():
    from lemmo.demonstration.limits import MAX_MARKERS

    sheet = np.full((600, 600, 3), 180, np.uint8)
    for r in range(60):
        for c in range(60):
            cv2.circle(sheet, (5 + c * 10, 5 + r * 10), 3, (30, 30, 30), -1)
    with pytest.raises(TactileError, match=rf"clip: frame 0: 3600 markers; the tracker follows at most {MAX_MARKERS}"):
        track_real(np.zeros(1), sheet[None])
