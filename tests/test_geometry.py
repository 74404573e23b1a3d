"""Poses: the 7-vector layout of the demonstration file, normalised quaternions, and refusal of bad values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lemmo.geometry import Pose, quat_from_yaw


def test_array_round_trip_normalises_the_quaternion():
    pose = Pose.from_array([0.1, 0.2, 0.3, 2.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(pose.as_array(), [0.1, 0.2, 0.3, 1.0, 0.0, 0.0, 0.0])


def test_yaw_quaternion():
    np.testing.assert_allclose(quat_from_yaw(math.pi), [0.0, 0.0, 0.0, 1.0], atol=1e-12)


def test_bad_poses_are_refused():
    with pytest.raises(ValueError, match="finite"):
        Pose([0.0, math.nan, 0.0])
    with pytest.raises(ValueError, match="non-zero quaternion"):
        Pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0])
