"""Poses in the table frame: position in metres, orientation as a unit quaternion (w, x, y, z) as MuJoCo writes it."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Pose:
    """A rigid pose: `position_m` (3,) and `quat_wxyz` (4,), unit norm."""

    position_m: np.ndarray
    quat_wxyz: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))

    def __post_init__(self) -> None:
        p = np.asarray(self.position_m, dtype=float).reshape(3)
        q = np.asarray(self.quat_wxyz, dtype=float).reshape(4)
        n = np.linalg.norm(q)
        if not np.isfinite(p).all() or not np.isfinite(q).all() or n < 1e-9:
            raise ValueError(f"pose must be finite with a non-zero quaternion, got position {p}, quaternion {q}")
        object.__setattr__(self, "position_m", p)
        object.__setattr__(self, "quat_wxyz", q / n)

    @classmethod
    def from_array(cls, values: np.ndarray) -> Pose:
        """From the 7-vector [x, y, z, qw, qx, qy, qz] the demonstration file stores."""
        values = np.asarray(values, dtype=float).reshape(7)
        return cls(values[:3], values[3:])

    def as_array(self) -> np.ndarray:
        """The 7-vector [x, y, z, qw, qx, qy, qz]."""
        return np.concatenate([self.position_m, self.quat_wxyz])

    @classmethod
    def from_xyz_yaw(cls, position_m, yaw_rad: float) -> Pose:
        """A pose rotated by `yaw_rad` about the table's z axis."""
        return cls(np.asarray(position_m, dtype=float), quat_from_yaw(yaw_rad))


def quat_from_yaw(yaw_rad: float) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation by `yaw_rad` about z."""
    return np.array([math.cos(yaw_rad / 2.0), 0.0, 0.0, math.sin(yaw_rad / 2.0)])
