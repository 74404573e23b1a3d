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
        return (
            self.x_m[0] <= x <= self.x_m[1] and self.y_m[0] <= y <= self.y_m[1] and self.z_m[0] <= z <= self.z_m[1]
        )

    def describe(self) -> str:
        return f"x in [{self.x_m[0]}, {self.x_m[1]}], y in [{self.y_m[0]}, {self.y_m[1]}], z in [{self.z_m[0]}, {self.z_m[1]}] m"


# Where objects may stand: what both arms reach with the hand pointing down.
REACHABLE = Box(x_m=(0.30, 0.80), y_m=(-0.45, 0.45), z_m=(0.0, 0.30))

# Where random scenes put their objects: a margin inside REACHABLE.
CABLE_CLIP_REGION = Box(x_m=(0.45, 0.65), y_m=(-0.40, 0.40), z_m=(0.0, 0.0))
CAP_REGION = Box(x_m=(0.40, 0.70), y_m=(-0.30, 0.30), z_m=(0.0, 0.0))

CLIP_YAW_DEG = (-20.0, 20.0)  # yaw 0: the clip's slot runs along the table's y axis
ROUTE_TURN_DEG = 15.0  # a random route turns by at most this much at each clip (harness boards route smoothly)
CLIP_ALIGN_DEG = 5.0  # a clip's slot lies within this of the route's direction through it
CLIP_MIN_SPACING_M = 0.14  # centre to centre, along y: the leader's hand fits between two clips
MAX_RANDOM_CLIPS = 1 + int((CABLE_CLIP_REGION.y_m[1] - CABLE_CLIP_REGION.y_m[0]) / CLIP_MIN_SPACING_M + 1e-9)
CAP_YAW_DEG = (30.0, 180.0)  # cap's initial angle from its thread start (the paper's evaluation range)
CAP_MIN_SPACING_M = 0.12  # centre to centre between any two of bottle and caps
