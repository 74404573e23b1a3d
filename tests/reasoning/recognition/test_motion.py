"""Turns of a held hand, the torque observations of a cap's running strokes (their twist is faint on the pads)."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from lemmo.reasoning.recognition.motion import turns
from lemmo.reasoning.signals import Track


def _track(yaw_rate_rad_s) -> Track:
    """A hand at rest in place, turning about the vertical at the given rate per 10 ms sample."""
    rate = np.asarray(yaw_rate_rad_s, float)
    t = np.arange(len(rate) + 1) * 0.01
    yaw = np.r_[0.0, np.cumsum(rate * 0.01)]
    quat = Rotation.from_euler("z", -yaw[:, None]).as_quat(scalar_first=True)
    return Track(t, np.zeros((len(t), 3)), quat)


def test_a_stroke_is_one_turn_that_ends_at_the_stop_not_after_the_coast():
    coast = 0.5 * np.exp(-np.arange(12) / 3.0)
    (turn,) = turns(_track(np.r_[np.zeros(50), np.full(200, 0.5), coast, np.zeros(50)]))
    assert abs(turn[0] - 0.5) < 0.02 and abs(turn[1] - 2.5) < 0.05  # the coast turns on to 2.55 s


def test_strokes_apart_are_two_turns_and_a_settling_twitch_is_none():
    stroke = np.full(150, 0.5)
    rates = np.r_[stroke, np.zeros(100), np.full(10, 0.5), np.zeros(100), stroke]  # 0.05 rad twitch between
    assert [(round(a, 2), round(b, 2)) for a, b in turns(_track(rates))] == [(0.0, 1.5), (3.6, 5.1)]
    assert turns(_track(np.r_[stroke[:30], np.zeros(5), stroke[:30]])) == [(0.0, 0.65)]  # a short pause joins
