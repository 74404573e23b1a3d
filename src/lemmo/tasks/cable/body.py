"""A deformable cable: a chain of capsule links joined by ball joints with bend/twist stiffness and damping.

This is what MuJoCo's `composite type="cable"` used to generate. One end is fixed to a fixture on the table (as a
harness is fixed at one end); the rest lies along a straight line. Links are light, so their contacts are made
nearly hard (impedance close to 1) and the compliance the method feels lives in the clips' springs, in N/m.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from lemmo.sim.robot import CONTACT_BIT_CABLE, CONTACT_BIT_RIGID

# Near-hard contacts for light links: steady-state penetration ~ (1 - d) a0 tc^2, a fraction of a millimetre.
CABLE_SOLREF = (0.004, 1.0)
CABLE_SOLIMP = (0.99, 0.999, 0.0005, 0.5, 2.0)


@dataclass(frozen=True)
class CableSpec:
    """A cable of `length_m` from `anchor_m` along `direction` (unit, table frame). Stiffness per joint."""

    length_m: float
    diameter_m: float
    bend_stiffness_nm_per_rad: float
    friction: float
    anchor_m: tuple[float, float, float]
    direction: tuple[float, float, float] = (0.0, 1.0, 0.0)
    link_length_m: float = 0.05  # 20 links per metre: the chain's dense mass matrix is the cost
    density_kg_m3: float = 1500.0
    twist_stiffness_ratio: float = 1.0
    damping_ratio_s: float = 0.05  # joint damping = stiffness * this (seconds)

    @property
    def n_links(self) -> int:
        return max(2, int(round(self.length_m / self.link_length_m)))

    @property
    def radius_m(self) -> float:
        return self.diameter_m / 2.0


def link_name(i: int) -> str:
    return f"cable_link{i:02d}"


def add_cable(spec: mujoco.MjSpec, cable: CableSpec) -> None:
    """Add the fixture and the link chain to `spec`; link i spans arc length [i L, (i+1) L] from the anchor."""
    d = np.asarray(cable.direction, dtype=float)
    d /= np.linalg.norm(d)
    yaw = float(np.arctan2(d[1], d[0]))
    link_len = cable.length_m / cable.n_links
    anchor = np.asarray(cable.anchor_m, dtype=float)
    fixture = spec.worldbody.add_body(name="cable_fixture", pos=anchor.tolist())
    fixture.add_geom(
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.015, 0.015, 0.012],
        pos=[0, 0, 0.0],
        rgba=[0.35, 0.35, 0.38, 1],
        contype=0,
        conaffinity=0,
    )
    parent = fixture
    quat = [np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
    for i in range(cable.n_links):
        body = parent.add_body(
            name=link_name(i),
            pos=[0.0, 0.0, 0.0] if i == 0 else [link_len, 0.0, 0.0],
            quat=quat if i == 0 else [1, 0, 0, 0],
        )
        stiffness = cable.bend_stiffness_nm_per_rad
        body.add_joint(
            name=f"cable_joint{i:02d}",
            type=mujoco.mjtJoint.mjJNT_BALL,
            stiffness=stiffness,
            damping=stiffness * cable.damping_ratio_s,
            armature=1e-5,
        )
        body.add_geom(
            # Each capsule reaches a radius into its neighbours, so the surface stays cylindrical over a joint.
            name=f"cable_geom{i:02d}",
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            size=[cable.radius_m, link_len / 2 + cable.radius_m, 0],
            pos=[link_len / 2, 0, 0],
            quat=[np.cos(np.pi / 4), 0, np.sin(np.pi / 4), 0],
            density=cable.density_kg_m3,
            friction=[cable.friction, 0.005, 0.0001],
            solref=list(CABLE_SOLREF),
            solimp=list(CABLE_SOLIMP),
            contype=CONTACT_BIT_CABLE,
            conaffinity=CONTACT_BIT_RIGID,
            priority=1,
            rgba=[0.1, 0.35, 0.85, 1],
        )
        parent = body


@dataclass
class CableState:
    """Positions of the link start points and the free end (table frame), (n_links + 1, 3)."""

    points_m: np.ndarray


class CableIds:
    """Model indices of the cable's links."""

    def __init__(self, model: mujoco.MjModel, cable: CableSpec):
        self.cable = cable
        self.bodies = np.array([model.body(link_name(i)).id for i in range(cable.n_links)])
        self.geoms = np.array([model.geom(f"cable_geom{i:02d}").id for i in range(cable.n_links)])
        self.link_length_m = cable.length_m / cable.n_links

    def points(self, data: mujoco.MjData) -> np.ndarray:
        """Link start points plus the free end, (n_links + 1, 3): the cable's centre line."""
        starts = data.xpos[self.bodies]
        end = starts[-1] + data.xmat[self.bodies[-1]].reshape(3, 3)[:, 0] * self.link_length_m
        return np.vstack([starts, end])

    def nearest(self, data: mujoco.MjData, point_m: np.ndarray, samples_per_link: int = 10) -> tuple[np.ndarray, float]:
        """The centre-line point nearest to `point_m` in the horizontal plane, and its arc length from the anchor."""
        pts = self.points(data)
        s = np.linspace(0.0, 1.0, samples_per_link, endpoint=False)[:, None, None]
        dense = (pts[:-1][None] + s * (pts[1:] - pts[:-1])[None]).transpose(1, 0, 2).reshape(-1, 3)
        i = int(np.argmin(np.linalg.norm(dense[:, :2] - np.asarray(point_m)[:2], axis=1)))
        return dense[i], i / samples_per_link * self.link_length_m

    def point_at(self, data: mujoco.MjData, arc_m: float) -> np.ndarray:
        """The centre-line point at arc length `arc_m` from the anchor."""
        pts = self.points(data)
        s = np.clip(arc_m / self.link_length_m, 0.0, len(pts) - 1 - 1e-9)
        i = int(s)
        return pts[i] + (s - i) * (pts[i + 1] - pts[i])
