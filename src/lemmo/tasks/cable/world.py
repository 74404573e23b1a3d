"""The cable-mounting world built from a Scene: table, cable fixed at one end, clips at the scene's poses, two hands.

Layout (table frame): the cable's fixture (a connector on a bracket) stands where the scene's cable
`fixture_position` says (a scene that gives none has the default written in by its check: 0.2 m before the first
goal clip, in line with its slot, `lemmo.tasks.cable.scene.default_fixture`); the cable starts straight and level from it,
diagonally in front of the clip row (it then settles onto the table), and the *leader* holds it just far enough
along to lay it over the first clip (`grasp_arcs_m`); for each later clip it takes the cable again further along. The *follower* waits high behind the fixture, out of the route. Physical parameters are drawn per scene from
`lemmo.tasks.cable.physics` (the scene's `physics.seed` and overrides).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace

import mujoco
import numpy as np

from lemmo.geometry import Pose
from lemmo.scene.model import Scene
from lemmo.scene.physics import draw_physics
from lemmo.sim.builder import ComposedWorld, WorldBuilder
from lemmo.sim.entities import FingerStart, Hand, Prop
from lemmo.sim.robot import FINGERS, HandSpec, ImpedanceHand, downward_grasp_rotation, mat_to_quat
from lemmo.sim.sensors import WrenchNoise, pad_load, wrench_noise_from_physics
from lemmo.sim.sim_robot import REACH
from lemmo.sim.tactile import PadLoad
from lemmo.sim.world import SensorRates
from lemmo.tasks.cable.body import CableIds, CableSpec, add_cable
from lemmo.tasks.cable.clips import ClipIds, ClipSpec, add_clip
from lemmo.tasks.cable.grip import GripWelds, add_grip_welds
from lemmo.tasks.cable.physics import PHYSICS_RANGES
from lemmo.tasks.cable.scene import FIXTURE_BEFORE_FIRST_CLIP_M

ROBOTS = ("leader", "follower")
# A firm grip is welded (`lemmo.tasks.cable.grip`); the pads report the weld's load (`Cable.pad_loads`).
WELDED = ROBOTS
LAY_DIRECTION = (-0.5, 1.0)  # the cable first lies from the fixture diagonally in front of the clip row
SETTLE_S = 0.6
GRIP_OFFSET_M = 0.03  # at a clip, each hand holds the cable this far from the clip's centre, along the slot
HOVER_M = 0.008  # before inserting, the cable's centre line is this far above the closed lips
FOLLOWER_WAIT_BEHIND_M = 0.08  # the follower waits this far behind the fixture (away from the first clip) ...
FOLLOWER_WAIT_HEIGHT_M = 0.20  # ... this high: clear of the leader's hand and of the cable it carries
LEADER_HOME_M = (0.40, 0.30, 0.15)
LEADER_SLACK_M = 0.03  # the leader's hold leaves this much cable beyond the straight line over the clip
GRASP_FORCE_N = 40.0  # per pad: holds the stretch tension at the lowest cable friction
GRASP_SQUEEZE_M = 0.0001  # a holding hand's fingers start this far inside the cable's radius: pressed on it
# Each wrist F/T's bias factors are cos(1.7 axis + phase) (`wrench_noise_from_physics`): the two sensors differ.
WRENCH_BIAS_PHASE_RAD = {"leader": 0.0, "follower": 2.3}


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
                name=c.name,
                kind=kind,
                position_m=tuple(c.position),
                yaw_rad=math.radians(c.yaw_deg),
                stiffness_n_per_m=p[f"clip_{kind.lower()}_stiffness_n_per_m"],
                interference_m=p[f"clip_{kind.lower()}_interference_m"],
                preload_n=p["clip_c_preload_n"] if kind == "C" else 0.0,
                cable_diameter_m=diameter,
            )
        )
    first = clips[0]
    anchor = tuple(float(v) for v in cable_obj.fixture_position)  # the scene check gave it one where it had none
    anchor_xy = np.array(anchor[:2])  # the scene check made sure the cable reaches over the route from here
    hold = float(np.linalg.norm(np.array(first.position_m[:2]) - anchor_xy)) + GRIP_OFFSET_M + LEADER_SLACK_M
    lay = np.r_[LAY_DIRECTION, 0.0] / np.linalg.norm(LAY_DIRECTION)
    cable = CableSpec(
        length_m=cable_obj.length_m,
        diameter_m=diameter,
        bend_stiffness_nm_per_rad=p["cable_bend_stiffness"],
        friction=p["cable_friction"],
        anchor_m=anchor,
        direction=tuple(lay),
    )
    noise = {robot: wrench_noise_from_physics(p, WRENCH_BIAS_PHASE_RAD[robot]) for robot in ROBOTS}
    slot = np.array([-math.sin(first.yaw_rad), math.cos(first.yaw_rad)])
    wait = np.clip(
        anchor_xy - FOLLOWER_WAIT_BEHIND_M * slot, [REACH.x_m[0], REACH.y_m[0]], [REACH.x_m[1], REACH.y_m[1]]
    )
    return CableWorldSpec(
        cable=cable,
        clips=tuple(clips),
        grasp_arcs_m={"leader": hold},
        wrench_noise=noise,
        physics=p,
        follower_home_m=(float(wait[0]), float(wait[1]), FOLLOWER_WAIT_HEIGHT_M),
    )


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


class Cable(Prop):
    """The cable on its fixture, and the hands' grips on it (`lemmo.tasks.cable.grip`): the grip constraints are
    switched every step, and while one holds, its force is felt on the pads.

    Args:
        spec: The cable's geometry and mechanics.
        welded: The hands whose grips are constraints.
    """

    name = "cable"

    def __init__(self, spec: CableSpec, welded: tuple[str, ...]):
        self.spec = spec
        self.welded = welded
        self.ids: CableIds | None = None
        self.grip: GripWelds | None = None

    def add_to(self, mj: mujoco.MjSpec) -> None:
        add_cable(mj, self.spec)

    def couple(self, mj: mujoco.MjSpec, hands: tuple[str, ...]) -> None:
        """Per welded hand and cable link, the (inactive) grip constraints."""
        add_grip_welds(mj, self.welded, self.spec.n_links)

    def bind(self, model: mujoco.MjModel, hands: Mapping[str, ImpedanceHand]) -> None:
        self.ids = CableIds(model, self.spec)
        self.grip = GripWelds(model, {r: hands[r] for r in self.welded}, self.spec.n_links)

    def before_step(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """A firm grasp welds the cable link between the pads (`lemmo.tasks.cable.grip`)."""
        self.grip.update(model, data)

    def pad_loads(
        self, model: mujoco.MjModel, data: mujoco.MjData, hand: ImpedanceHand, loads: dict[str, PadLoad]
    ) -> dict[str, PadLoad]:
        """The pads' loads from their contacts, plus, while the grip is welded, the weld's force on the hand split
        evenly between the two pads: the load friction would carry, so the tactile images show what the hand feels."""
        held = self.grip.force_on_hand(data, hand.name) if hand.name in self.grip.hands else None
        if held is None:
            return loads
        share = held / len(FINGERS)
        return {f: pad_load(model, data, hand.ids.pad_geoms[f], hand.ids.pad_sites[f], share) for f in FINGERS}

    def seated(self, data: mujoco.MjData) -> dict[str, bool]:
        """No goal names the cable (its clips are the goals)."""
        return {}


class Clips(Prop):
    """The snap-fit clips, and whether the cable is seated in each.

    Args:
        clips: The clips, in the route's order.
        cable: The cable prop, whose centre line the clips' readers test.
    """

    name = "clips"

    def __init__(self, clips: tuple[ClipSpec, ...], cable: Cable):
        self.specs = clips
        self.cable = cable
        self.ids: dict[str, ClipIds] = {}

    def add_to(self, mj: mujoco.MjSpec) -> None:
        for clip in self.specs:
            add_clip(mj, clip)

    def bind(self, model: mujoco.MjModel, hands: Mapping[str, ImpedanceHand]) -> None:
        self.ids = {c.name: ClipIds(model, c) for c in self.specs}

    def seated(self, data: mujoco.MjData) -> dict[str, bool]:
        """Per clip: is the cable seated in it now?"""
        pts = self.cable.ids.points(data)
        return {name: ids.seated(data, pts) for name, ids in self.ids.items()}


def hold_pose(spec: CableWorldSpec, arc_m: float) -> Pose:
    """A TCP on the cable's initial line at arc length `arc_m`, fingers across the cable."""
    cable = spec.cable
    pos = np.array(cable.anchor_m) + np.array(cable.direction) * arc_m
    yaw = math.atan2(-cable.direction[0], cable.direction[1])  # the hand's x along the cable
    return Pose(pos, mat_to_quat(downward_grasp_rotation(yaw)))


def world_builder(spec: CableWorldSpec, cable: Cable, clips: Clips, hand: HandSpec = HandSpec()) -> WorldBuilder:
    """The cable world's entities: the two robots (a holding hand starts closed on the cable at its arc, squeezing),
    the cable, the clips.

    Args:
        spec: The world's geometry and drawn physics.
        cable: The cable prop.
        clips: The clips prop.
        hand: Both robots' hand.

    Returns:
        The builder, ready for `ComposedWorld`.
    """
    builder = WorldBuilder("lemmo_cable")
    homes = {
        "leader": Pose(np.array(LEADER_HOME_M), mat_to_quat(downward_grasp_rotation(0.0))),
        "follower": Pose(np.array(spec.follower_home_m), mat_to_quat(downward_grasp_rotation(0.0))),
    }
    for robot in ROBOTS:
        arc = spec.grasp_arcs_m.get(robot)
        if arc is None:
            builder.add_hand(Hand(robot, homes[robot], hand, spec.wrench_noise[robot]))
            continue
        start = FingerStart.squeezing(spec.cable.radius_m - GRASP_SQUEEZE_M, GRASP_FORCE_N)
        builder.add_hand(Hand(robot, hold_pose(spec, arc), hand, spec.wrench_noise[robot], start))
    return builder.add_prop(cable).add_prop(clips)


class CableWorld(ComposedWorld):
    """The cable task's world: two robots, the `Cable` and the `Clips`; the cable's and the clips' ids (`cable`,
    `clips`) and the grips (`grip`) for the demonstrator and the ground truth.

    Args:
        spec: The world's geometry and drawn physics (`world_spec`, `over_clip`).
        rates: The sensors' rates.
        seed: Seeds both F/T sensors' noise.
        hand: Both robots' hand.
    """

    def __init__(
        self, spec: CableWorldSpec, rates: SensorRates = SensorRates(), seed: int = 0, hand: HandSpec = HandSpec()
    ):
        self.spec = spec
        cable = Cable(spec.cable, WELDED)
        clips = Clips(spec.clips, cable)
        super().__init__(world_builder(spec, cable, clips, hand), rates, seed, SETTLE_S)
        self.cable = cable.ids
        self.clips = clips.ids
        self.grip = cable.grip


def build_world(scene: Scene, seed: int = 0) -> CableWorld:
    """The world a plan runs in for `scene` (the task's `TaskSimulator.world`)."""
    return CableWorld(world_spec(scene), seed=seed)
