"""The meta record: a camera calibration is a 4x4 transform of finite numbers, row by row."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from lemmo.demonstration.meta import CameraCalibration

EYE = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]


def _calibration(matrix):
    return CameraCalibration(
        width_px=640, height_px=480, fx_px=500.0, fy_px=500.0, cx_px=320.0, cy_px=240.0, table_from_camera=matrix
    )


def test_a_4x4_transform_is_accepted():
    assert _calibration(EYE).table_from_camera == EYE


@pytest.mark.parametrize(
    ("matrix", "where"),
    [
        ([EYE[0], [0.0, 1.0], EYE[2], EYE[3]], ("table_from_camera", 1)),
        ([EYE[0], EYE[1], EYE[2], [0.0, 0.0, 0.0, 1.0, 0.0]], ("table_from_camera", 3)),
        ([EYE[0], EYE[1], [0.0, 0.0, float("nan"), 0.0], EYE[3]], ("table_from_camera", 2, 2)),
    ],
)
def test_a_row_of_the_wrong_length_or_a_non_finite_entry_is_refused_by_position(matrix, where):
    with pytest.raises(ValidationError) as err:
        _calibration(matrix)
    assert tuple(err.value.errors()[0]["loc"]) == where
