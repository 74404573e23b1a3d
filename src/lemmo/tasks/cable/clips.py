"""Snap-fit cable clips: a seat channel under two spring-loaded lips that the cable must force apart.

Clip frame: origin on the table at the clip's centre, the slot along local y (the cable's run), local x across,
z up. Each lip is a bar along y on a slide joint across the slot, its spring in N/m:

- **U-type**: rounded bars (capsules), a gap `interference_m` narrower than the cable, unloaded springs: the push
  rises with the lip opening and falls smoothly as the cable passes the lips' waist into the seat;
- **C-type**: square bars standing on an edge (45 deg ramps ending in a sharp waist), stiffer springs preloaded
  against their stops (`preload_n` each): the push climbs to a higher peak along the ramps and drops at once as
  the cable passes the edges and the springs snap it in.

Under the lips a channel holds the seated cable; pushing on after seating presses the cable onto the floor.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from lemmo.sim.robot import CONTACT_BIT_CABLE, CONTACT_BIT_RIGID

FLOOR_HEIGHT_M = 0.02  # seat floor above the table
CHANNEL_HALF_WIDTH_M = 0.0036  # walls of the seat channel, wide enough for the largest cable
LIP_RADIUS_M = 0.003
LIP_HALF_LENGTH_M = 0.006
LIP_HEIGHT_M = FLOOR_HEIGHT_M + 0.008  # lip axis above the table: clear of the largest seated cable
LIP_TRAVEL_M = 0.004
LIP_MASS_KG = 0.05  # heavy enough that the stiffest spring is stable at a 1 ms step
SEATED_BELOW_LIPS_M = 0.001  # seated: the centre line is this far below the lips' axis (past their waist)
BASE_HALF_LENGTH_M = LIP_HALF_LENGTH_M  # no longer than the lips: a bent cable must not bottom out on the ends


@dataclass(frozen=True)
class ClipSpec:
    """One clip at its pose, with the mechanics drawn for its scene."""

    name: str
    kind: str  # "U" or "C"
    position_m: tuple[float, float, float]
    yaw_rad: float
    stiffness_n_per_m: float
    interference_m: float  # how much narrower the lip gap is than the cable
    preload_n: float  # spring force on each lip at rest (0 for U)
    cable_diameter_m: float

    @property
    def gap_m(self) -> float:
        return self.cable_diameter_m - self.interference_m

    @property
    def seat_height_m(self) -> float:
        """Height of a seated cable's centre line above the table."""
        return FLOOR_HEIGHT_M + self.cable_diameter_m / 2

    @property
    def entry_height_m(self) -> float:
        """Height of the cable's centre line resting on top of the closed lips."""
        half_gap_centre = self.gap_m / 2 + LIP_RADIUS_M
        reach = self.cable_diameter_m / 2 + LIP_RADIUS_M
        return LIP_HEIGHT_M + float(np.sqrt(max(reach**2 - half_gap_centre**2, 0.0)))


def add_clip(spec: mujoco.MjSpec, clip: ClipSpec) -> None:
    """Add the clip body, its channel and its two sprung lips to `spec`."""
    yaw = clip.yaw_rad
    body = spec.worldbody.add_body(
        name=clip.name, pos=list(clip.position_m), quat=[np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]
    )
    rigid = {"contype": CONTACT_BIT_RIGID, "conaffinity": CONTACT_BIT_RIGID | CONTACT_BIT_CABLE}
    colour = [0.85, 0.55, 0.15, 1] if clip.kind == "U" else [0.75, 0.2, 0.2, 1]
    body.add_geom(
        name=f"{clip.name}_floor",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.012, BASE_HALF_LENGTH_M, FLOOR_HEIGHT_M / 2],
        pos=[0, 0, FLOOR_HEIGHT_M / 2],
        rgba=colour,
        **rigid,
    )
    wall_top = LIP_HEIGHT_M - LIP_RADIUS_M
    wall_half_h = (wall_top - FLOOR_HEIGHT_M) / 2
    for side in (-1.0, 1.0):
        body.add_geom(
            name=f"{clip.name}_wall{'L' if side < 0 else 'R'}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.003, BASE_HALF_LENGTH_M, wall_half_h],
            pos=[side * (CHANNEL_HALF_WIDTH_M + 0.003), 0, FLOOR_HEIGHT_M + wall_half_h],
            rgba=colour,
            **rigid,
        )
        lip = body.add_body(
            name=f"{clip.name}_lip{'L' if side < 0 else 'R'}",
            pos=[side * (clip.gap_m / 2 + LIP_RADIUS_M), 0, LIP_HEIGHT_M],
        )
        lip.add_joint(
            name=f"{clip.name}_lip{'L' if side < 0 else 'R'}",
            type=mujoco.mjtJoint.mjJNT_SLIDE,
            axis=[side, 0, 0],
            range=[0.0, LIP_TRAVEL_M],
            limited=1,
            stiffness=clip.stiffness_n_per_m,
            springref=-clip.preload_n / clip.stiffness_n_per_m,
            damping=0.5 * 2.0 * np.sqrt(clip.stiffness_n_per_m * LIP_MASS_KG),
            armature=LIP_MASS_KG,
            solref_limit=[0.004, 1.0],
            solimp_limit=[0.99, 0.999, 0.0005, 0.5, 2.0],
        )
        if clip.kind == "U":  # a rounded bar: the push rises and falls smoothly
            shape = {
                "type": mujoco.mjtGeom.mjGEOM_CAPSULE,
                "size": [LIP_RADIUS_M, LIP_HALF_LENGTH_M, 0],
                "quat": [np.cos(np.pi / 4), np.sin(np.pi / 4), 0, 0],
            }
        else:  # a square bar on its edge: a 45 deg ramp that ends in a sharp waist, so the push drops at once
            half = LIP_RADIUS_M / np.sqrt(2.0)
            shape = {
                "type": mujoco.mjtGeom.mjGEOM_BOX,
                "size": [half, LIP_HALF_LENGTH_M, half],
                "quat": [np.cos(np.pi / 8), 0, np.sin(np.pi / 8), 0],
            }
        lip.add_geom(
            name=f"{clip.name}_lipgeom{'L' if side < 0 else 'R'}",
            mass=0.002,
            friction=[0.3, 0.005, 0.0001],
            rgba=colour,
            **shape,
            **rigid,
        )


class ClipIds:
    """Model indices of one clip, and its seated test."""

    def __init__(self, model: mujoco.MjModel, clip: ClipSpec):
        self.clip = clip
        self.body = model.body(clip.name).id
        self.lip_qpos = np.array([model.jnt_qposadr[model.joint(f"{clip.name}_lip{s}").id] for s in "LR"])

    def to_local(self, data: mujoco.MjData, points_m: np.ndarray) -> np.ndarray:
        """Points in the clip frame."""
        r = data.xmat[self.body].reshape(3, 3)
        return (np.atleast_2d(points_m) - data.xpos[self.body]) @ r

    def seated(self, data: mujoco.MjData, cable_points_m: np.ndarray) -> bool:
        """True when the cable's centre line crosses the slot below the lips and inside the channel."""
        local = self.to_local(data, cable_points_m)
        # Sample the centre line densely where it crosses the clip's length.
        seg = np.linspace(0.0, 1.0, 8)[:, None, None]
        dense = (local[:-1][None] + seg * (local[1:] - local[:-1])[None]).reshape(-1, 3)
        inside = np.abs(dense[:, 1]) <= LIP_HALF_LENGTH_M
        if not inside.any():
            return False
        pts = dense[inside]
        below = pts[:, 2] < LIP_HEIGHT_M - SEATED_BELOW_LIPS_M
        within = np.abs(pts[:, 0]) < CHANNEL_HALF_WIDTH_M
        return bool((below & within).all())

    def lip_opening_m(self, data: mujoco.MjData) -> float:
        return float(data.qpos[self.lip_qpos].sum())
