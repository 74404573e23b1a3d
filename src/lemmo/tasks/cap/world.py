"""The simulated cap world: one robot (hand on an impedance wrist), a bottle and its caps from a cap scene.

The bottle stands at its scene position; the caps lie upright on the table at theirs, each at its scene yaw (its
angle from the thread start). The inner cap threads onto the bottle's neck; the outer cap threads over the inner
one, and only once the inner cap is seated; set over a loose inner cap it sits on it without threading
(`threads.py`). Thread pitch, seating stiffness and running friction are
drawn per scene (`lemmo.tasks.cap.physics`, from the scene's physics seed and overrides).

Pads and twist: a cap held by its sides resists a twist of the hand with a couple of tangential forces on the two
pads (along each pad's u axis, the same sense in both pad frames). `CapWorld.pad_loads` reports that couple as
torsion of the pad's contact patch (force x the cap's radius) instead of shear, so tightening shows the twisted
marker flow a GelSight shows on a turned cap; the part of the shear that differs between the pads (a linear load)
stays shear.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import mujoco
import numpy as np

from lemmo.geometry import Pose
from lemmo.scene.model import Scene
from lemmo.scene.physics import draw_physics
from lemmo.sim.recorder import add_scene_camera
from lemmo.sim.robot import (
    CONTACT_BIT_RIGID,
    FINGERS,
    HandSpec,
    ImpedanceHand,
    add_hand,
    downward_grasp_rotation,
    mat_to_quat,
)
from lemmo.sim.sensors import WrenchNoise, WrenchSensor, wrench_noise_from_physics
from lemmo.sim.tactile import PadLoad
from lemmo.sim.world import SensorRates, SimWorld, new_mjspec
from lemmo.tasks.cap.physics import PHYSICS_RANGES
from lemmo.tasks.cap.threads import CapSpec, ThreadedCap, ThreadSpec, add_cap

ROBOT = "robot"
HOME_M = (0.45, 0.0, 0.20)
BOTTLE_RADIUS_M = 0.032
SHOULDER_Z_M = 0.085  # top of the bottle's body
NECK_RADIUS_M = 0.0125
NECK_TOP_Z_M = 0.103
# (radius, height, base height once seated) per role: the outer cap covers the seated inner cap.
CAP_GEOMETRY_M = {"inner": (0.015, 0.018, 0.087), "outer": (0.019, 0.024, 0.086)}
SETTLE_S = 0.2


@dataclass(frozen=True)
class CapWorldSpec:
    """Everything the cap world is built from: the bottle, the caps, the drawn thread and sensor physics."""

    bottle_xy_m: tuple[float, float]
    caps: tuple[CapSpec, ...]
    thread: ThreadSpec
    wrench_noise: WrenchNoise
    physics: dict[str, float]


def world_spec(scene: Scene) -> CapWorldSpec:
    """Geometry and physics of a cap scene (parameters from its physics seed and overrides)."""
    if scene.task != "cap":
        raise ValueError(f"a cap world needs a cap scene, got task '{scene.task}'")
    p = draw_physics(scene.physics.seed, scene.physics.overrides, PHYSICS_RANGES)
    bottle = scene.of_type("bottle")[0]
    caps = []
    for obj in scene.of_type("cap"):
        radius, height, seat_z = CAP_GEOMETRY_M[obj.role]
        caps.append(
            CapSpec(
                obj.name,
                obj.role,
                (obj.position[0], obj.position[1]),
                math.radians(obj.yaw_deg),
                radius,
                height,
                seat_z,
            )
        )
    thread = ThreadSpec(p["thread_pitch_m"], p["cap_seating_stiffness_nm_per_rad"], p["cap_thread_friction_nm"])
    return CapWorldSpec((bottle.position[0], bottle.position[1]), tuple(caps), thread, wrench_noise_from_physics(p), p)


def build_mjspec(spec: CapWorldSpec, hand: HandSpec = HandSpec()) -> mujoco.MjSpec:
    """The MjSpec of the cap world: options, table, camera, bottle, caps, the robot."""
    mj = new_mjspec("lemmo_cap")
    add_scene_camera(mj)
    bx, by = spec.bottle_xy_m
    bottle = mj.worldbody.add_body(name="bottle", pos=[bx, by, 0.0])
    # Static; the hand can touch it, the caps cannot (their threads are the constraints in threads.py).
    for name, radius, z0, z1 in (
        ("bottle", BOTTLE_RADIUS_M, 0.0, SHOULDER_Z_M),
        ("bottle_neck", NECK_RADIUS_M, SHOULDER_Z_M, NECK_TOP_Z_M),
    ):
        bottle.add_geom(
            name=name, type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[radius, (z1 - z0) / 2, 0], pos=[0, 0, (z0 + z1) / 2],
            rgba=[0.55, 0.8, 0.6, 0.9], contype=CONTACT_BIT_RIGID, conaffinity=0,
        )  # fmt: skip
    for cap in spec.caps:
        add_cap(mj, cap)
    add_hand(mj, ROBOT, Pose(np.array(HOME_M), mat_to_quat(downward_grasp_rotation(0.0))), hand)
    return mj


class CapWorld(SimWorld):
    """The cap task's SimWorld: threads stepped with the physics, caps' state for the ground truth."""

    def __init__(
        self, spec: CapWorldSpec, rates: SensorRates = SensorRates(), seed: int = 0, hand: HandSpec = HandSpec()
    ):
        model = build_mjspec(spec, hand).compile()
        hands = {ROBOT: ImpedanceHand(model, ROBOT, hand)}
        sensor = WrenchSensor(
            hands[ROBOT].ids.force_sensor_adr,
            hands[ROBOT].ids.torque_sensor_adr,
            spec.wrench_noise,
            np.random.default_rng(seed),
        )
        super().__init__(model, hands, {ROBOT: sensor}, rates)
        self.spec = spec
        self.caps = {c.name: ThreadedCap(model, c, spec.thread, spec.bottle_xy_m) for c in spec.caps}
        self._cap_by_geom = {cap.geom: cap for cap in self.caps.values()}
        robot = self.hands[ROBOT]  # waits at home with the hand open
        self.data.qpos[robot.ids.finger_qpos] = hand.max_width_m / 2
        robot.command.width_m = hand.max_width_m
        mujoco.mj_forward(self.model, self.data)
        self.run(SETTLE_S)

    def _host_ready(self, cap: ThreadedCap) -> bool:
        """The neck takes an inner cap; an outer cap threads over a seated inner cap."""
        if cap.cap.role == "inner":
            return True
        return any(c.cap.role == "inner" and c.seated(self.data) for c in self.caps.values())

    def _loose_host(self, cap: ThreadedCap) -> ThreadedCap | None:
        """The inner cap an outer cap would sit on without threading: on the neck's thread, not seated."""
        if cap.cap.role != "outer":
            return None
        return next(
            (c for c in self.caps.values() if c.cap.role == "inner" and c.engaged and not c.seated(self.data)), None
        )

    def step(self) -> bool:
        for cap in self.caps.values():
            ready = self._host_ready(cap)
            if (
                not cap.try_engage(self.model, self.data, ready)
                and not ready
                and (host := self._loose_host(cap)) is not None
            ):
                cap.try_rest(self.model, self.data, host)
            cap.apply(self.model, self.data)
        return super().step()

    def seated(self) -> dict[str, bool]:
        """Per cap: turned down onto its seat?"""
        return {name: cap.seated(self.data) for name, cap in self.caps.items()}

    def cap_states(self) -> dict[str, dict]:
        """Per cap: engaged on its thread, resting on a loose inner cap, seated, turn left to the seat (rad) and the
        torque to turn it on (N*m)."""
        return {
            name: {
                "engaged": cap.engaged, "resting": cap.resting, "seated": cap.seated(self.data),
                "to_seat_rad": round(cap.to_seat_rad(self.data), 4) if cap.engaged else None,
                "final_torque_nm": round(cap.torque_to_turn_nm(self.model, self.data), 4),
            }
            for name, cap in self.caps.items()
        }  # fmt: skip

    def pad_loads(self, hand: ImpedanceHand) -> dict[str, PadLoad]:
        """The pads' loads, with a held cap's twisting couple reported as torsion of each pad's contact patch."""
        loads = super().pad_loads(hand)
        cap = self._held_cap(hand)
        if cap is None:
            return loads
        couple_n = 0.5 * sum(loads[f].shear_force_n[0] for f in FINGERS)  # u-shear common to both pad frames
        return {
            f: replace(load, shear_force_n=(load.shear_force_n[0] - couple_n, load.shear_force_n[1]), torsion_nm=load.torsion_nm + couple_n * cap.cap.radius_m)
            for f, load in loads.items()
        }  # fmt: skip

    def _held_cap(self, hand: ImpedanceHand) -> ThreadedCap | None:
        """The cap both pads of `hand` touch, if any."""
        touching: dict[int, set[str]] = {}
        pads = {g: f for f, g in hand.ids.pad_geoms.items()}
        for i in range(self.data.ncon):
            con = self.data.contact[i]
            for pad, other in ((con.geom1, con.geom2), (con.geom2, con.geom1)):
                if pad in pads and other in self._cap_by_geom:
                    touching.setdefault(other, set()).add(pads[pad])
        for geom, fingers in touching.items():
            if len(fingers) == len(FINGERS):
                return self._cap_by_geom[geom]
        return None


def build_world(scene: Scene, seed: int = 0) -> CapWorld:
    """The world a plan runs in for `scene` (the task's `TaskSimulator.world`)."""
    return CapWorld(world_spec(scene), seed=seed)
