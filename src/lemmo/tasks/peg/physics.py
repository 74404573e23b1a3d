"""The peg task's physical parameters: the ranges its world draws per scene (`lemmo.scene.physics`), each a
scene's `physics:` block may fix."""

from __future__ import annotations

from lemmo.scene.physics import WRENCH_RANGES, Range

PEG_PHYSICS_RANGES: dict[str, Range] = {
    "tight_clearance_m": Range(0.0001, 0.0003, "m", "clearance per side between a peg and a tight hole"),
    "loose_clearance_m": Range(0.0010, 0.0013, "m", "clearance per side between a peg and a loose hole"),
    "chamfer_m": Range(0.0002, 0.0004, "m", "45 degree chamfer at every hole's rim (width and depth)"),
    "peg_friction": Range(0.3, 0.5, "-", "sliding friction between pegs and the board"),
    "board_timeconst_s": Range(0.002, 0.004, "s", "time constant of the board's contacts (its compliance)"),
    "peg_tray_offset_m": Range(0.0010, 0.0013, "m", "how far a peg stands off its scene position in its pocket"),
    "peg_tray_side": Range(-1.0, 1.0, "-", "the side it stands off to: sign of this draw, along table y"),
}
"""The holes', the board's and the tray's parameters."""

PHYSICS_RANGES: dict[str, Range] = {**WRENCH_RANGES, **PEG_PHYSICS_RANGES}
"""Everything a peg world draws: the wrist F/T sensor's parameters, then the holes', board's and tray's."""
