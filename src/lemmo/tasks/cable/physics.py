"""The cable task's physical parameters: the ranges its world draws per scene (`lemmo.scene.physics`), each a
scene's `physics:` block may fix."""

from __future__ import annotations

from lemmo.scene.physics import WRENCH_RANGES, Range

CABLE_PHYSICS_RANGES: dict[str, Range] = {
    "cable_diameter_m": Range(0.0055, 0.0065, "m", "cable diameter"),
    "cable_bend_stiffness": Range(0.005, 0.02, "N*m/rad", "bending stiffness of each cable joint"),
    "cable_friction": Range(0.3, 0.6, "-", "sliding friction of the cable on clips, table and finger pads"),
    "clip_u_stiffness_n_per_m": Range(1500.0, 3000.0, "N/m", "U-clip slot wall stiffness"),
    "clip_c_stiffness_n_per_m": Range(3000.0, 6000.0, "N/m", "C-clip lip stiffness"),
    "clip_u_interference_m": Range(0.0015, 0.0025, "m", "how much narrower a U-clip's lip gap is than the cable"),
    "clip_c_interference_m": Range(0.0016, 0.0024, "m", "how much narrower a C-clip's lip gap is than the cable"),
    "clip_c_preload_n": Range(1.5, 3.0, "N", "spring preload of each C-clip lip against its stop"),
}
"""The cable's and the clips' parameters."""

PHYSICS_RANGES: dict[str, Range] = {**CABLE_PHYSICS_RANGES, **WRENCH_RANGES}
"""Everything a cable world draws: the cable's and clips' parameters, then the wrist F/T sensor's."""
