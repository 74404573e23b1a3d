"""Message conversions: a column-major 4x4 pose matrix (libfranka's O_T_EE) becomes lemmo's (7,) pose."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from lemmo.interop.rosbag.messages import pose_from_column_major


def test_a_column_major_matrix_gives_the_translation_and_the_w_first_quaternion():
    matrix = np.eye(4)
    matrix[:3, :3] = Rotation.from_euler("xyz", [0.3, -0.2, 1.1]).as_matrix()
    matrix[:3, 3] = [0.5, -0.25, 0.125]
    pose = pose_from_column_major(matrix.flatten(order="F"))
    np.testing.assert_allclose(pose[:3], [0.5, -0.25, 0.125])
    np.testing.assert_allclose(Rotation.from_quat(pose[3:], scalar_first=True).as_matrix(), matrix[:3, :3], atol=1e-12)
    assert pose[3] >= 0  # one of the two quaternions of a rotation: w >= 0


def test_a_row_major_or_non_rigid_matrix_is_refused():
    matrix = np.eye(4)
    matrix[:3, 3] = [0.5, -0.25, 0.125]
    with pytest.raises(ValueError, match=r"last row is \[0.5, -0.25, 0.125, 1.0\], expected \[0, 0, 0, 1\]"):
        pose_from_column_major(matrix.flatten())  # row by row: the translation lands in the last row
    matrix[0, 0] = 2.0
    with pytest.raises(ValueError, match="not a rotation matrix"):
        pose_from_column_major(matrix.flatten(order="F"))
