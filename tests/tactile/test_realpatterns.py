"""Real-clip patterns: the flow that dominates the field, so a press that wobbles is a press, a slide is a slide."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from lemmo.tactile.clip import classify_track
from lemmo.tactile.patterns import Pattern
from lemmo.tactile.realclip import track_real

W, H, PITCH = 320, 240, 30


def _gel() -> np.ndarray:
    v, u = np.mgrid[0:H, 0:W]
    light = 150 + 40 * (u / W) - 30 * (v / H)
    image = np.stack([light * 0.7, light, light * 0.9], 2).clip(0, 255).astype(np.uint8)
    for y in range(15, H, PITCH):
        for x in range(15, W, PITCH):
            cv2.circle(image, (x, y), 4, (25, 30, 28), -1, lineType=cv2.LINE_AA)
    return image


def _press(load: np.ndarray, shift_per_load_px: tuple[float, float]) -> np.ndarray:
    """Frames of the gel pressed at its centre by `load` (peak radial displacement, px, per frame), sliding by
    `shift_per_load_px` per px of load."""
    rest = _gel()
    v, u = np.mgrid[0:H, 0:W].astype(np.float32)
    du, dv = u - W / 2, v - H / 2
    r = np.hypot(du, dv) + 1e-6
    a = 60.0  # contact radius, px
    profile = (r / a) * np.exp((1 - (r / a) ** 2) / 2)  # the radial field's shape, 1 at r = a
    frames = []
    for amount in load:
        shift_u, shift_v = amount * shift_per_load_px[0], amount * shift_per_load_px[1]
        # output pixel p shows the gel point p - d(p)
        map_u = u - amount * profile * du / r - shift_u * np.exp(-(r**2) / (2 * (2 * a) ** 2))
        map_v = v - amount * profile * dv / r - shift_v * np.exp(-(r**2) / (2 * (2 * a) ** 2))
        maps = map_u.astype(np.float32), map_v.astype(np.float32)
        frames.append(cv2.remap(rest, *maps, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE))
    return np.stack(frames)


def _load_profile() -> np.ndarray:
    """Peak radial displacement per frame at 25 fps: rest, press, hold, release, rest."""
    return np.concatenate([np.zeros(15), np.linspace(0, 6, 10), np.full(20, 6.0), np.linspace(6, 0, 6), np.zeros(15)])


@pytest.mark.parametrize("wobble", [0.0, 0.3])
def test_a_press_and_release_is_sourcing_then_sinking(wobble):
    load = _load_profile()
    frames = _press(load, (wobble, -wobble))
    runs = classify_track(track_real(np.arange(len(load)) / 25.0, frames)).runs
    assert [r.pattern for r in runs] == [Pattern.NO_CONTACT, Pattern.SOURCING, Pattern.SINKING, Pattern.NO_CONTACT]


def test_a_press_that_slides_more_than_it_presses_is_uniform_flow():
    load = _load_profile()
    frames = _press(load, (2.5, 0.0))
    track = track_real(np.arange(len(load)) / 25.0, frames)
    assert Pattern.UNIFORM_FLOW in [r.pattern for r in classify_track(track).runs]
    assert classify_track(track, window=True).pattern is Pattern.UNIFORM_FLOW
