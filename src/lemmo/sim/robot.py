"""A Franka-Hand-like gripper on a 6-DoF wrist, driven by a Cartesian impedance law computed every physics step.

The wrist is three slide joints along the table axes and three hinges (a free-flying flange, as a 7-DoF arm with
its null space resolved would present it at the flange). Its bodies are gravity compensated, so what the impedance
law commands is what pushes on the world: a force limit on a compliant hand is meaningful. The hand carries a
wrist force/torque site (the sensor flange) and two coupled slide fingers with gel pads; the TCP sits between the
pads.

Hand axes (Franka convention): z is the approach direction (out of the flange, towards the fingertips), y is the
finger closing axis, x = y × z. Pad frames: z is the pad normal out of the gel towards the object, x the image's
u axis (right), y its v axis (down, towards the fingertip).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from lemmo.geometry import Pose

CONTACT_BIT_RIGID = 1  # everything but the cable
CONTACT_BIT_CABLE = 2  # cable links: they touch rigid geoms, not each other


@dataclass(frozen=True)
class HandSpec:
    """Geometry, mass and controller gains of one hand. Units: m, kg, N/m, N*m/rad, N."""

    pad_width_m: float = 0.0186  # along the pad's u axis (hand x)
    pad_height_m: float = 0.014  # along the pad's v axis (hand z)
    pad_thickness_m: float = 0.004
    tcp_offset_m: float = 0.1034  # flange to TCP along hand z (Franka Hand)
    max_width_m: float = 0.08
    hand_mass_kg: float = 0.73
    finger_mass_kg: float = 0.02
    pad_friction: float = 1.0
    translational_stiffness_n_per_m: float = 2000.0
    rotational_stiffness_nm_per_rad: float = 60.0
    damping_ratio: float = 1.0
    finger_max_force_n: float = 70.0  # Franka Hand continuous grasp force
    finger_position_gain_n_per_m: float = 4000.0
    finger_damping_n_s_per_m: float = 800.0  # joint damping (implicit): a 40 N grasp closes at 0.05 m/s per finger


FINGERS = ("left", "right")


@dataclass
class HandIds:
    """Model indices of one hand, resolved after compiling."""

    wrist_dofs: np.ndarray
    finger_dofs: np.ndarray
    finger_qpos: np.ndarray
    tcp_site: int
    ft_site: int
    force_sensor_adr: int
    torque_sensor_adr: int
    pad_geoms: dict[str, int]
    pad_sites: dict[str, int]
    hand_bodies: np.ndarray


def add_hand(spec: mujoco.MjSpec, name: str, home: Pose, hand: HandSpec = HandSpec()) -> None:
    """Add hand `name` to `spec`, its TCP at `home` (table frame) when the wrist joints are at zero."""
    # Flange pose such that the TCP lands on `home`.
    r_home = quat_to_mat(home.quat_wxyz)
    flange_pos = home.position_m - r_home[:, 2] * hand.tcp_offset_m
    wrist = spec.worldbody.add_body(name=f"{name}_wrist", pos=flange_pos.tolist(), gravcomp=1.0)
    wrist.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.005, 0, 0], mass=0.05, contype=0, conaffinity=0, group=3)
    for axis, kind in (("x", "slide"), ("y", "slide"), ("z", "slide"), ("z", "hinge"), ("y", "hinge"), ("x", "hinge")):
        vec = {"x": [1, 0, 0], "y": [0, 1, 0], "z": [0, 0, 1]}[axis]
        wrist.add_joint(
            name=f"{name}_{kind}_{axis}",
            type=mujoco.mjtJoint.mjJNT_SLIDE if kind == "slide" else mujoco.mjtJoint.mjJNT_HINGE,
            axis=vec,
            armature=0.5 if kind == "slide" else 0.01,
        )
    body = wrist.add_body(name=f"{name}_hand", quat=list(home.quat_wxyz), gravcomp=1.0)
    body.add_site(name=f"{name}_ft", size=[0.01, 0, 0])
    body.add_geom(
        name=f"{name}_palm",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.02, 0.06, 0.025],
        pos=[0, 0, 0.035],
        mass=hand.hand_mass_kg,
        rgba=[0.9, 0.9, 0.92, 1],
        contype=CONTACT_BIT_RIGID,
        conaffinity=CONTACT_BIT_RIGID | CONTACT_BIT_CABLE,
    )
    body.add_site(name=f"{name}_tcp", pos=[0, 0, hand.tcp_offset_m], size=[0.003, 0, 0])
    finger_len = hand.tcp_offset_m + hand.pad_height_m / 2 - 0.06
    for finger, sign in zip(FINGERS, (1.0, -1.0)):
        fb = body.add_body(name=f"{name}_{finger}_finger", gravcomp=1.0)
        fb.add_joint(
            name=f"{name}_{finger}_finger",
            type=mujoco.mjtJoint.mjJNT_SLIDE,
            axis=[0, sign, 0],
            range=[0.0, hand.max_width_m / 2],
            limited=1,
            armature=0.05,
            damping=hand.finger_damping_n_s_per_m,
            solref_limit=[0.004, 1.0],
            solimp_limit=[0.99, 0.999, 0.0005, 0.5, 2.0],
        )
        half_t = hand.pad_thickness_m / 2
        # Finger beam (no contact with the cable's slot) and the gel pad at its tip; pad surface at q along ±y.
        fb.add_geom(
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.01, 0.004, finger_len / 2],
            pos=[0, sign * (hand.pad_thickness_m + 0.004), 0.06 + finger_len / 2],
            mass=hand.finger_mass_kg,
            rgba=[0.2, 0.2, 0.22, 1],
            contype=0,
            conaffinity=0,
        )
        fb.add_geom(
            name=f"{name}_{finger}_pad",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[hand.pad_width_m / 2, half_t, hand.pad_height_m / 2],
            pos=[0, sign * half_t, hand.tcp_offset_m],
            mass=0.005,
            friction=[hand.pad_friction, 0.005, 0.0001],
            condim=4,
            rgba=[0.3, 0.3, 0.35, 1],
            contype=CONTACT_BIT_RIGID,
            conaffinity=CONTACT_BIT_RIGID | CONTACT_BIT_CABLE,
        )
        # Pad frame: columns (u, v, n) in hand coordinates; n = u x v points from the gel towards the object.
        u = np.array([sign, 0.0, 0.0])
        v = np.array([0.0, 0.0, 1.0])
        n = np.cross(u, v)
        fb.add_site(
            name=f"{name}_{finger}_pad",
            pos=[0, 0, hand.tcp_offset_m],
            quat=mat_to_quat(np.column_stack([u, v, n])).tolist(),
            size=[0.002, 0, 0],
        )
    eq = spec.add_equality(type=mujoco.mjtEq.mjEQ_JOINT, name1=f"{name}_left_finger", name2=f"{name}_right_finger")
    eq.data[:5] = [0, 1, 0, 0, 0]
    spec.add_sensor(
        name=f"{name}_force", type=mujoco.mjtSensor.mjSENS_FORCE, objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"{name}_ft"
    )
    spec.add_sensor(
        name=f"{name}_torque",
        type=mujoco.mjtSensor.mjSENS_TORQUE,
        objtype=mujoco.mjtObj.mjOBJ_SITE,
        objname=f"{name}_ft",
    )


def _span(indices: np.ndarray) -> slice | np.ndarray:
    """`indices` as a slice where they are consecutive, else as they are."""
    first = int(indices[0])
    consecutive = np.array_equal(indices, np.arange(first, first + len(indices)))
    return slice(first, first + len(indices)) if consecutive else indices


def resolve_hand(model: mujoco.MjModel, name: str) -> HandIds:
    """Look up the indices of hand `name` in a compiled model."""
    jid = lambda j: model.joint(j).id  # noqa: E731
    wrist = [
        f"{name}_{k}_{a}"
        for k, a in (("slide", "x"), ("slide", "y"), ("slide", "z"), ("hinge", "z"), ("hinge", "y"), ("hinge", "x"))
    ]
    fingers = [f"{name}_{f}_finger" for f in FINGERS]
    return HandIds(
        wrist_dofs=np.array([model.jnt_dofadr[jid(j)] for j in wrist]),
        finger_dofs=np.array([model.jnt_dofadr[jid(j)] for j in fingers]),
        finger_qpos=np.array([model.jnt_qposadr[jid(j)] for j in fingers]),
        tcp_site=model.site(f"{name}_tcp").id,
        ft_site=model.site(f"{name}_ft").id,
        force_sensor_adr=int(model.sensor_adr[model.sensor(f"{name}_force").id]),
        torque_sensor_adr=int(model.sensor_adr[model.sensor(f"{name}_torque").id]),
        pad_geoms={f: model.geom(f"{name}_{f}_pad").id for f in FINGERS},
        pad_sites={f: model.site(f"{name}_{f}_pad").id for f in FINGERS},
        hand_bodies=np.array([model.body(f"{name}_{b}").id for b in ("hand", "left_finger", "right_finger")]),
    )


@dataclass
class HandCommand:
    """What the hand's controller tracks: a TCP pose and velocity (table frame) and a finger mode."""

    position_m: np.ndarray
    rotation: np.ndarray  # 3x3, hand axes in table coordinates
    velocity_m_s: np.ndarray = field(default_factory=lambda: np.zeros(3))
    grasp_force_n: float | None = None  # squeezing with this force per pad; None: position control to `width_m`
    width_m: float = 0.08


class ImpedanceHand:
    """Computes the wrist and finger forces of one hand each step: F = K (x_d - x) + D (v_d - v), fingers by mode."""

    def __init__(self, model: mujoco.MjModel, name: str, hand: HandSpec = HandSpec()):
        self.name = name
        self.spec = hand
        self.ids = resolve_hand(model, name)
        self._jacp = np.zeros((3, model.nv))
        self._jacr = np.zeros((3, model.nv))
        self.command: HandCommand | None = None
        # Critical damping for the effective mass seen at the TCP (slide armature + bodies).
        m_eff = 0.5 + hand.hand_mass_kg + 2 * (hand.finger_mass_kg + 0.005) + 0.05
        self._d_t = 2.0 * hand.damping_ratio * np.sqrt(hand.translational_stiffness_n_per_m * m_eff)
        self._d_r = 2.0 * hand.damping_ratio * np.sqrt(hand.rotational_stiffness_nm_per_rad * 0.02)
        self._k_t, self._k_r = hand.translational_stiffness_n_per_m, hand.rotational_stiffness_nm_per_rad
        self._wrist = _span(self.ids.wrist_dofs)  # a slice where the dofs are contiguous: views, not copies
        self._finger_dofs = tuple(int(i) for i in self.ids.finger_dofs)
        self._finger_qpos = tuple(int(i) for i in self.ids.finger_qpos)

    def hold_current(self, data: mujoco.MjData) -> None:
        """Track the pose the hand has now, fingers keeping their current mode (or the current width)."""
        prev = self.command
        self.command = HandCommand(
            position_m=self.tcp_position(data).copy(),
            rotation=self.tcp_rotation(data).copy(),
            grasp_force_n=None if prev is None else prev.grasp_force_n,
            width_m=self.width_m(data) if prev is None else prev.width_m,
        )

    def tcp_position(self, data: mujoco.MjData) -> np.ndarray:
        return data.site_xpos[self.ids.tcp_site]

    def tcp_rotation(self, data: mujoco.MjData) -> np.ndarray:
        return data.site_xmat[self.ids.tcp_site].reshape(3, 3)

    def pose(self, data: mujoco.MjData) -> Pose:
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, data.site_xmat[self.ids.tcp_site])
        return Pose(data.site_xpos[self.ids.tcp_site].copy(), quat)

    def width_m(self, data: mujoco.MjData) -> float:
        left, right = self._finger_qpos
        return float(data.qpos[left] + data.qpos[right])

    def apply(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Write this step's wrist and finger forces into data.qfrc_applied (every physics step: kept lean)."""
        cmd = self.command
        wrist, site = self._wrist, self.ids.tcp_site
        mujoco.mj_jacSite(model, data, self._jacp, self._jacr, site)
        jp, jr = np.asfortranarray(self._jacp[:, wrist]), np.asfortranarray(self._jacr[:, wrist])
        qvel = data.qvel[wrist]
        force = self._k_t * (cmd.position_m - data.site_xpos[site]) + self._d_t * (cmd.velocity_m_s - jp @ qvel)
        rotation = data.site_xmat[site].reshape(3, 3)
        torque = self._k_r * rotation_error(cmd.rotation, rotation) - self._d_r * (jr @ qvel)
        data.qfrc_applied[wrist] = jp.T @ force + jr.T @ torque
        left, right = self._finger_dofs
        max_force = self.spec.finger_max_force_n
        if cmd.grasp_force_n is not None:
            # Against the fingers' (implicit) joint damping this closes at force / damping; stopped, it squeezes.
            data.qfrc_applied[left] = data.qfrc_applied[right] = -min(cmd.grasp_force_n, max_force)
            return
        target = min(max(cmd.width_m, 0.0), self.spec.max_width_m) / 2.0
        gain = self.spec.finger_position_gain_n_per_m
        for dof, qpos in zip(self._finger_dofs, self._finger_qpos, strict=True):
            data.qfrc_applied[dof] = min(max(gain * (target - data.qpos[qpos]), -max_force), max_force)


def rotation_error(target: np.ndarray, current: np.ndarray) -> np.ndarray:
    """Rotation vector (table frame, rad) that turns `current` into `target`."""
    err = target @ current.T
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, err.reshape(-1))
    if quat[0] < 0:
        quat = -quat
    vec = np.zeros(3)
    mujoco.mju_quat2Vel(vec, quat, 1.0)
    return vec


def quat_to_mat(quat: np.ndarray) -> np.ndarray:
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.asarray(quat, dtype=float))
    return mat.reshape(3, 3)


def mat_to_quat(mat: np.ndarray) -> np.ndarray:
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(mat, dtype=float).reshape(-1))
    return quat


def downward_grasp_rotation(cable_yaw_rad: float) -> np.ndarray:
    """Hand pointing down (z = -table z), fingers closing across a cable that runs at `cable_yaw_rad` from table y."""
    along = np.array([-np.sin(cable_yaw_rad), np.cos(cable_yaw_rad), 0.0])  # hand x: along the cable
    closing = np.array([np.cos(cable_yaw_rad), np.sin(cable_yaw_rad), 0.0])  # hand y
    return np.column_stack([along, closing, np.cross(along, closing)])
