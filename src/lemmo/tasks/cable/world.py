"""The cable-mounting world built from a Scene: table, cable fixed at one end, clips at the scene's poses, two hands.

Layout (table frame): the cable's fixture (a connector on a bracket) stands where the scene's cable
`fixture_position` says, or else before the first goal clip, in line with its slot, holding the cable's end HOVER_M
above the clip's lips; the cable starts straight and level from it,
diagonally in front of the clip row (it then settles onto the table), and the *leader* holds it just far enough
along to lay it over the first clip (`grasp_arcs_m`); for each later clip it takes the cable again further along. The *follower* waits high behind the fixture, out of the route. Physical parameters are drawn per scene from
`lemmo.tasks.cable.physics` (the scene's `physics.seed` and overrides).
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
from lemmo.sim.robot import FINGERS, HandSpec, ImpedanceHand, add_hand, downward_grasp_rotation, mat_to_quat
from lemmo.sim.sensors import WrenchNoise, WrenchSensor, pad_load
from lemmo.sim.sim_robot import REACH
from lemmo.sim.tactile import PadLoad
from lemmo.sim.world import SensorRates, SimWorld, new_mjspec
from lemmo.tasks.cable.body import CableIds, CableSpec, add_cable
from lemmo.tasks.cable.clips import ClipIds, ClipSpec, add_clip
from lemmo.tasks.cable.grip import GripWelds, add_grip_welds
from lemmo.tasks.cable.physics import PHYSICS_RANGES
from lemmo.tasks.cable.scene import FIXTURE_BEFORE_FIRST_CLIP_M

ROBOTS = ("leader", "follower")
WELDED = (
    ROBOTS  # a firm grip is welded (`lemmo.tasks.cable.grip`); the pads report the weld's load (`CableWorld.pad_loads`)
)
LAY_DIRECTION = (-0.5, 1.0)  # the cable first lies from the fixture diagonally in front of the clip row
SETTLE_S = 0.6
GRIP_OFFSET_M = 0.03  # at a clip, each hand holds the cable this far from the clip's centre, along the slot
HOVER_M = 0.008  # before inserting, the cable's centre line is this far above the closed lips
FOLLOWER_WAIT_BEHIND_M = 0.08  # the follower waits this far behind the fixture (away from the first clip) ...
FOLLOWER_WAIT_HEIGHT_M = 0.20  # ... this high: clear of the leader's hand and of the cable it carries
LEADER_HOME_M = (0.40, 0.30, 0.15)
LEADER_SLACK_M = 0.03  # the leader's hold leaves this much cable beyond the straight line over the clip
GRASP_FORCE_N = 40.0  # per pad: holds the stretch tension at the lowest cable friction


@dataclass(frozen=True)
class CableWorldSpec:
    """Everything the cable world is built from: the scene's geometry plus the drawn physics."""

    cable: CableSpec
    clips: tuple[ClipSpec, ...]
    grasp_arcs_m: dict[str, float]  # robots that start closed on the cable, and where (arc length from the fixture)
    wrench_noise: dict[str, WrenchNoise]
    physics: dict[str, float]
    follower_home_m: tuple[float, float, float]  # where a follower not holding the cable waits (table frame, m)


def world_spec(scene: Scene) -> CableWorldSpec:
    """Geometry and physics of a cable scene (parameters from its physics seed and overrides)."""
    if scene.task != "cable":
        raise ValueError(f"a cable world needs a cable scene, got task '{scene.task}'")
    p = draw_physics(scene.physics.seed, scene.physics.overrides, PHYSICS_RANGES)
    cable_obj = scene.of_type("cable")[0]
    diameter = p["cable_diameter_m"]
    clips = []
    for name in scene.goal_order + [c.name for c in scene.of_type("clip") if c.name not in scene.goal_order]:
        c = scene.object(name)
        kind = c.kind
        clips.append(
            ClipSpec(
                name=c.name, kind=kind, position_m=tuple(c.position), yaw_rad=math.radians(c.yaw_deg),
                stiffness_n_per_m=p[f"clip_{kind.lower()}_stiffness_n_per_m"],
                interference_m=p[f"clip_{kind.lower()}_interference_m"],
                preload_n=p["clip_c_preload_n"] if kind == "C" else 0.0, cable_diameter_m=diameter,
            )
        )  # fmt: skip
    first = clips[0]
    if cable_obj.fixture_position is not None:  # where the scene says the harness is clamped
        anchor = tuple(float(v) for v in cable_obj.fixture_position)
    else:  # before the first clip, in line with its slot, HOVER_M above its lips
        slot = np.array([-math.sin(first.yaw_rad), math.cos(first.yaw_rad)])
        xy = np.array(first.position_m[:2]) - FIXTURE_BEFORE_FIRST_CLIP_M * slot
        anchor = (float(xy[0]), float(xy[1]), first.entry_height_m + HOVER_M)
    anchor_xy = np.array(anchor[:2])  # the scene check made sure the cable reaches over the route from here
    hold = float(np.linalg.norm(np.array(first.position_m[:2]) - anchor_xy)) + GRIP_OFFSET_M + LEADER_SLACK_M
    lay = np.r_[LAY_DIRECTION, 0.0] / np.linalg.norm(LAY_DIRECTION)
    cable = CableSpec(
        length_m=cable_obj.length_m, diameter_m=diameter, bend_stiffness_nm_per_rad=p["cable_bend_stiffness"],
        friction=p["cable_friction"], anchor_m=anchor, direction=tuple(lay),
    )  # fmt: skip
    noise = {
        robot: WrenchNoise(
            force_bias_n=tuple(p["wrench_force_bias_n"] * _axis_signs(robot, i) for i in range(3)),
            torque_bias_nm=tuple(p["wrench_torque_bias_nm"] * _axis_signs(robot, i + 3) for i in range(3)),
            force_std_n=p["wrench_force_noise_n"],
            torque_std_nm=p["wrench_torque_noise_nm"],
        )  # fmt: skip
        for robot in ROBOTS
    }
    slot = np.array([-math.sin(first.yaw_rad), math.cos(first.yaw_rad)])
    wait = np.clip(
        anchor_xy - FOLLOWER_WAIT_BEHIND_M * slot, [REACH.x_m[0], REACH.y_m[0]], [REACH.x_m[1], REACH.y_m[1]]
    )
    return CableWorldSpec(
        cable=cable, clips=tuple(clips), grasp_arcs_m={"leader": hold}, wrench_noise=noise, physics=p,
        follower_home_m=(float(wait[0]), float(wait[1]), FOLLOWER_WAIT_HEIGHT_M),
    )  # fmt: skip


def over_clip(
    spec: CableWorldSpec, clip: str, hover_m: float, grip_offset_m: float, stretched: bool, slack_m: float = 0.0
) -> CableWorldSpec:
    """The same world started at one clip: the cable laid straight along its slot `hover_m` above the lips from a
    fixture 0.2 m before the clip, the leader holding it `grip_offset_m + slack_m` beyond the clip and, if
    `stretched`, the follower `grip_offset_m` before it. (The trial moves the leader back by `slack_m`.)"""
    c = next(c for c in spec.clips if c.name == clip)
    along = np.array([-math.sin(c.yaw_rad), math.cos(c.yaw_rad), 0.0])
    height = c.entry_height_m + hover_m
    anchor = np.r_[np.array(c.position_m[:2]) - FIXTURE_BEFORE_FIRST_CLIP_M * along[:2], height]
    cable = replace(spec.cable, anchor_m=tuple(anchor), direction=tuple(along))
    arcs = {"leader": FIXTURE_BEFORE_FIRST_CLIP_M + grip_offset_m + slack_m}
    if stretched:
        arcs["follower"] = FIXTURE_BEFORE_FIRST_CLIP_M - grip_offset_m
    return replace(spec, cable=cable, grasp_arcs_m=arcs)


def _axis_signs(robot: str, axis: int) -> float:
    """A fixed per-robot, per-axis factor in [-1, 1] so the two sensors' biases differ (the range bounds the size)."""
    return math.cos(1.7 * axis + (0.0 if robot == "leader" else 2.3))


class CableWorld(SimWorld):
    """The cable task's SimWorld, with the cable's and the clips' state for the ground truth."""

    def __init__(
        self, spec: CableWorldSpec, rates: SensorRates = SensorRates(), seed: int = 0, hand: HandSpec = HandSpec()
    ):
        mj = build_mjspec(spec, hand)
        model = mj.compile()
        hands = {name: ImpedanceHand(model, name, hand) for name in ROBOTS}
        rng = np.random.default_rng(seed)
        sensors = {
            name: WrenchSensor(h.ids.force_sensor_adr, h.ids.torque_sensor_adr, spec.wrench_noise[name], rng)
            for name, h in hands.items()
        }
        super().__init__(model, hands, sensors, rates)
        self.spec = spec
        self.cable = CableIds(model, spec.cable)
        self.clips = {c.name: ClipIds(model, c) for c in spec.clips}
        self.grip = GripWelds(model, {r: hands[r] for r in WELDED}, spec.cable.n_links)
        self._grasp_initial()

    def step(self) -> bool:
        """One physics step, a firm grasp welding the cable link between the pads (`lemmo.tasks.cable.grip`)."""
        self.grip.update(self.model, self.data)
        return super().step()

    def pad_loads(self, hand: ImpedanceHand) -> dict[str, PadLoad]:
        """The pads' loads from their contacts, plus, while the grip is welded, the weld's force on the hand split
        evenly between the two pads: the load friction would carry, so the tactile images show what the hand feels."""
        name = next(n for n, h in self.hands.items() if h is hand)
        held = self.grip.force_on_hand(self.data, name) if name in self.grip.hands else None
        share = None if held is None else held / len(FINGERS)
        return {
            f: pad_load(self.model, self.data, hand.ids.pad_geoms[f], hand.ids.pad_sites[f], share) for f in FINGERS
        }

    def _grasp_initial(self) -> None:
        """Start with the holding hands' fingers closed on the cable, then let the cable settle."""
        for robot in self.spec.grasp_arcs_m:
            hand = self.hands[robot]
            self.data.qpos[hand.ids.finger_qpos] = self.spec.cable.radius_m - 0.0001
            hand.command.grasp_force_n = GRASP_FORCE_N
        mujoco.mj_forward(self.model, self.data)
        self.run(SETTLE_S)

    def seated(self) -> dict[str, bool]:
        """Per clip: is the cable seated in it now?"""
        pts = self.cable.points(self.data)
        return {name: ids.seated(self.data, pts) for name, ids in self.clips.items()}


def hold_pose(spec: CableWorldSpec, arc_m: float) -> Pose:
    """A TCP on the cable's initial line at arc length `arc_m`, fingers across the cable."""
    cable = spec.cable
    pos = np.array(cable.anchor_m) + np.array(cable.direction) * arc_m
    yaw = math.atan2(-cable.direction[0], cable.direction[1])  # the hand's x along the cable
    return Pose(pos, mat_to_quat(downward_grasp_rotation(yaw)))


def build_mjspec(spec: CableWorldSpec, hand: HandSpec = HandSpec()) -> mujoco.MjSpec:
    """The MjSpec of the cable world: options, table, light, cable, clips, hands."""
    mj = new_mjspec("lemmo_cable")
    add_scene_camera(mj)
    add_cable(mj, spec.cable)
    for clip in spec.clips:
        add_clip(mj, clip)
    homes = {
        "leader": Pose(np.array(LEADER_HOME_M), mat_to_quat(downward_grasp_rotation(0.0))),
        "follower": Pose(np.array(spec.follower_home_m), mat_to_quat(downward_grasp_rotation(0.0))),
    }
    for robot in ROBOTS:
        arc = spec.grasp_arcs_m.get(robot)
        add_hand(mj, robot, hold_pose(spec, arc) if arc is not None else homes[robot], hand)
    add_grip_welds(mj, WELDED, spec.cable.n_links)
    return mj


def build_world(scene: Scene, seed: int = 0) -> CableWorld:
    """The world a plan runs in for `scene` (the task's `TaskSimulator.world`)."""
    return CableWorld(world_spec(scene), seed=seed)
