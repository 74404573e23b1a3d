"""The table frame and the reachable workspace that scene files are checked against.

Table frame: origin on the table surface, midway between the two robot bases; x points away from the robots
(towards the camera), y to the left seen from the robots, z up. Units: metres and degrees.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Box:
    """An axis-aligned box in the table frame, metres."""

    x_m: tuple[float, float]
    y_m: tuple[float, float]
    z_m: tuple[float, float]

    def contains(self, position: tuple[float, float, float] | list[float]) -> bool:
        x, y, z = position
        return self.x_m[0] <= x <= self.x_m[1] and self.y_m[0] <= y <= self.y_m[1] and self.z_m[0] <= z <= self.z_m[1]

    def describe(self) -> str:
        return f"x in [{self.x_m[0]}, {self.x_m[1]}], y in [{self.y_m[0]}, {self.y_m[1]}], z in [{self.z_m[0]}, {self.z_m[1]}] m"


# Where objects may stand: what both arms reach with the hand pointing down.
REACHABLE = Box(x_m=(0.30, 0.80), y_m=(-0.45, 0.45), z_m=(0.0, 0.30))
