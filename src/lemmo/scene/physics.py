"""Physical parameters of a simulated scene: documented ranges, per-scene draws, and overrides from the scene file.

Only the simulator and evaluation read these: the pipeline never sees the physics of the world it acts in.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Range:
    """A uniform range a parameter is drawn from, in `unit`."""

    low: float
    high: float
    unit: str
    doc: str


PHYSICS_RANGES: dict[str, Range] = {
    "cable_diameter_m": Range(0.0055, 0.0065, "m", "cable diameter"),
    "cable_bend_stiffness": Range(0.005, 0.02, "N*m/rad", "bending stiffness of each cable joint"),
    "cable_friction": Range(0.3, 0.6, "-", "sliding friction of the cable on clips, table and finger pads"),
    "clip_u_stiffness_n_per_m": Range(1500.0, 3000.0, "N/m", "U-clip slot wall stiffness"),
    "clip_c_stiffness_n_per_m": Range(3000.0, 6000.0, "N/m", "C-clip lip stiffness"),
    "clip_u_interference_m": Range(0.0015, 0.0025, "m", "how much narrower a U-clip's lip gap is than the cable"),
    "clip_c_interference_m": Range(0.0016, 0.0024, "m", "how much narrower a C-clip's lip gap is than the cable"),
    "clip_c_preload_n": Range(1.5, 3.0, "N", "spring preload of each C-clip lip against its stop"),
    "wrench_force_noise_n": Range(0.1, 0.5, "N", "wrist F/T force noise std, per axis"),
    "wrench_torque_noise_nm": Range(0.005, 0.02, "N*m", "wrist F/T torque noise std, per axis"),
    "wrench_force_bias_n": Range(-1.5, 1.5, "N", "wrist F/T force bias, per axis"),
    "wrench_torque_bias_nm": Range(-0.05, 0.05, "N*m", "wrist F/T torque bias, per axis"),
    "thread_pitch_m": Range(0.0025, 0.0040, "m", "cap thread pitch (descent per turn)"),
    "cap_seating_stiffness_nm_per_rad": Range(1.0, 3.0, "N*m/rad", "torque rise per radian once the cap seats"),
    "cap_thread_friction_nm": Range(0.005, 0.015, "N*m", "running torque while the cap turns down the thread"),
}


def _unit_draw(seed: int, name: str) -> float:
    """A number in [0, 1) fixed by (seed, name): adding a parameter never shifts the draws of the others."""
    digest = hashlib.sha256(f"{seed}:{name}".encode()).digest()
    return float(np.random.default_rng(int.from_bytes(digest[:8], "little")).random())


def draw_physics(
    seed: int, overrides: dict[str, float] | None = None, ranges: dict[str, Range] | None = None
) -> dict[str, float]:
    """Every parameter of `ranges` (PHYSICS_RANGES unless a task brings its own), drawn from its range by `seed`,
    with `overrides` taking precedence."""
    overrides = overrides or {}
    ranges = PHYSICS_RANGES if ranges is None else ranges
    unknown = sorted(set(overrides) - set(ranges))
    if unknown:
        raise KeyError(f"unknown physics parameter(s) {unknown}; known: {sorted(ranges)}")
    drawn = {}
    for name, rng in ranges.items():
        drawn[name] = (
            float(overrides[name]) if name in overrides else rng.low + (rng.high - rng.low) * _unit_draw(seed, name)
        )
    return drawn
