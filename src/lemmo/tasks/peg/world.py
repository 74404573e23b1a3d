"""The simulated peg world: one robot (hand on an impedance wrist), a board of holes and the pegs in their tray.

Each hole is a static block (`BLOCK_HALF_M` square, `HOLE_DEPTH_M` tall, on the table) whose walls are boxes: four
for a square hole, a ring of `ROUND_SEGMENTS` for a round one (a polygon whose inscribed circle is the hole). Each
wall carries a 45 degree chamfer of `chamfer_m` at the rim, an inclined box whose face runs from the hole's wall
outwards and up, so that no geom reaches inside the hole's clearance. Pegs are free bodies standing upright in the
tray. Contacts use the settings measured for a peg in a hole (solref 0.002 s, solimp 0.95 0.99 0.0005, elliptic
cones, impratio 10: with them a peg bottoms in a 0.1 mm clearance with 0.011 mm penetration; docs/tasks/peg.md).

Drawn per scene (`lemmo.tasks.peg.physics`, from the scene's physics seed and overrides): the clearance per side of
tight and loose holes, the chamfer, peg-board friction, the board's compliance (its contacts' time constant) and where each peg
stands in its tray pocket: off its scene position along the pocket's length (table y, the hand's pad axis) by
`peg_tray_offset_m`, to the side `peg_tray_side` gives. The fingers centre a peg across the pads, not along them, so
that offset is how far off the hole's axis a carried peg arrives.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import mujoco
import numpy as np

from lemmo.scene.model import Scene
from lemmo.scene.physics import draw_physics
from lemmo.sim.builder import ComposedWorld, WorldBuilder
from lemmo.sim.entities import Hand, PhysicsOptions, Prop
from lemmo.sim.robot import CONTACT_BIT_RIGID, HandSpec, ImpedanceHand, mat_to_quat
from lemmo.sim.sensors import WrenchNoise, wrench_noise_from_physics
from lemmo.sim.world import SensorRates
from lemmo.tasks.peg.physics import PHYSICS_RANGES
from lemmo.tasks.peg.scene import PEG_WIDTH_M

ROBOT = "robot"
HOME_M = (0.45, 0.0, 0.20)
HOLE_DEPTH_M = 0.025  # board top above the table; a hole goes down to the table
BLOCK_HALF_M = 0.03
ROUND_SEGMENTS = 16
PEG_MASS_KG = 0.05
CONTACT_SOLIMP = (0.95, 0.99, 0.0005)
PEG_SOLREF_S = 0.002
BOTTOMED_M = 0.001  # a peg whose tip is within this of the hole's bottom is inserted
SETTLE_S = 0.2
PEG_IMPRATIO = 10.0  # elliptic cones' frictional-to-normal impedance ratio for a peg in its hole (see above)
# MuJoCo's soft friction lets a held peg creep round in the pads under a steady load: swept over the board with its
# tip dragging (about 0.1 N*m), it turned 64 mrad in the fingers in 2 s, and a peg tilted so jams. The noslip
# solver removes that creep (1.6 mrad), as the gel's grip does (docs/tasks/peg.md).
NOSLIP_ITERATIONS = 3


@dataclass(frozen=True)
class HoleSpec:
    name: str
    xy_m: tuple[float, float]
    kind: str
    shape: str
    clearance_m: float


@dataclass(frozen=True)
class PegSpec:
    name: str
    shape: str
    length_m: float
    xy_m: tuple[float, float]  # where it stands: its scene position and its offset in the pocket


@dataclass(frozen=True)
class PegWorldSpec:
    """Everything the peg world is built from: holes, pegs, the drawn contact physics and sensor noise."""

    holes: tuple[HoleSpec, ...]
    pegs: tuple[PegSpec, ...]
    chamfer_m: float
    friction: float
    board_timeconst_s: float
    wrench_noise: WrenchNoise
    physics: dict[str, float]


def world_spec(scene: Scene, overrides: dict[str, float] | None = None) -> PegWorldSpec:
    """Geometry and physics of a peg scene: its parameters (`PHYSICS_RANGES`) from its physics seed, the scene's
    overrides and `overrides` fixing any by name (`overrides` taking precedence)."""
    if scene.task != "peg":
        raise ValueError(f"a peg world needs a peg scene, got task '{scene.task}'")
    p = draw_physics(scene.physics.seed, {**scene.physics.overrides, **(overrides or {})}, PHYSICS_RANGES)
    offset = math.copysign(p["peg_tray_offset_m"], p["peg_tray_side"])
    holes = tuple(
        HoleSpec(h.name, (h.position[0], h.position[1]), h.kind, h.shape, p[f"{h.kind}_clearance_m"])
        for h in scene.of_type("hole")
    )
    pegs = tuple(
        PegSpec(g.name, g.shape, g.length_m, (g.position[0], g.position[1] + offset)) for g in scene.of_type("peg")
    )
    noise = wrench_noise_from_physics(p)
    return PegWorldSpec(holes, pegs, p["chamfer_m"], p["peg_friction"], p["board_timeconst_s"], noise, p)


def _add_wall(body, name: str, angle_rad: float, inner_m: float, half_along_m: float, spec: PegWorldSpec) -> None:
    """One side of a hole: the wall below the chamfer, the wall beyond it, and the chamfer's inclined box; the wall's
    face towards the hole's axis lies `inner_m` from it, along the direction `angle_rad` from table x."""
    c = spec.chamfer_m
    out = np.array([math.cos(angle_rad), math.sin(angle_rad), 0.0])
    along = np.array([-math.sin(angle_rad), math.cos(angle_rad), 0.0])
    top = HOLE_DEPTH_M
    contact = dict(
        contype=CONTACT_BIT_RIGID,
        conaffinity=CONTACT_BIT_RIGID,
        friction=[spec.friction, 0.005, 0.0001],
        solref=[spec.board_timeconst_s, 1.0],
        solimp=[*CONTACT_SOLIMP, 0.5, 2.0],
        rgba=[0.55, 0.45, 0.35, 1],
    )
    yaw = mat_to_quat(np.column_stack([out, along, [0.0, 0.0, 1.0]])).tolist()
    for part, r0, z1 in (("low", inner_m, top - c), ("high", inner_m + c, top)):
        thick = BLOCK_HALF_M * 1.5 - r0
        body.add_geom(
            name=f"{name}_{part}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[thick / 2, half_along_m, z1 / 2],
            pos=((r0 + thick / 2) * out + [0, 0, z1 / 2]).tolist(),
            quat=yaw,
            **contact,
        )
    # Chamfer: face from (inner, top - c) to (inner + c, top); the box lies behind it (outwards and down).
    u = (out + np.array([0.0, 0.0, 1.0])) / math.sqrt(2.0)
    n = np.cross(u, along)  # into the hole and up
    centre = (inner_m + c / 2) * out + np.array([0.0, 0.0, top - c / 2]) - (c / 2) * n
    body.add_geom(
        name=f"{name}_chamfer",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[c / math.sqrt(2.0), half_along_m, c / 2],
        pos=centre.tolist(),
        quat=mat_to_quat(np.column_stack([u, along, n])).tolist(),
        **contact,
    )


def add_hole(mj: mujoco.MjSpec, hole: HoleSpec, spec: PegWorldSpec) -> None:
    """A hole's block: four walls (square) or a ring of walls (round), each with its chamfer."""
    body = mj.worldbody.add_body(name=hole.name, pos=[*hole.xy_m, 0.0])
    inner = PEG_WIDTH_M / 2 + hole.clearance_m
    if hole.shape == "square":
        for k in range(4):
            _add_wall(body, f"{hole.name}_w{k}", k * math.pi / 2, inner, BLOCK_HALF_M * 1.5, spec)
        return
    for k in range(ROUND_SEGMENTS):
        half = BLOCK_HALF_M * 1.5 * math.tan(math.pi / ROUND_SEGMENTS) * 1.05
        _add_wall(body, f"{hole.name}_w{k}", 2 * math.pi * k / ROUND_SEGMENTS, inner, half, spec)


def add_peg(mj: mujoco.MjSpec, peg: PegSpec, spec: PegWorldSpec) -> None:
    """A peg standing upright on the table at its tray position, free."""
    body = mj.worldbody.add_body(name=peg.name, pos=[*peg.xy_m, peg.length_m / 2])
    body.add_freejoint(name=f"{peg.name}_free")
    half = PEG_WIDTH_M / 2
    shape = (
        dict(type=mujoco.mjtGeom.mjGEOM_BOX, size=[half, half, peg.length_m / 2])
        if peg.shape == "square"
        else dict(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[half, peg.length_m / 2, 0])
    )
    body.add_geom(
        name=peg.name,
        mass=PEG_MASS_KG,
        friction=[spec.friction, 0.005, 0.0001],
        condim=4,
        solref=[PEG_SOLREF_S, 1.0],
        solimp=[*CONTACT_SOLIMP, 0.5, 2.0],
        rgba=[0.2, 0.45, 0.8, 1],
        contype=CONTACT_BIT_RIGID,
        conaffinity=CONTACT_BIT_RIGID,
        **shape,
    )


class PegBoard(Prop):
    """The board's hole blocks and the pegs standing in their tray, and the truth about where each peg is.

    Args:
        spec: The holes, the pegs and the drawn contact physics.
    """

    name = "peg_board"

    def __init__(self, spec: PegWorldSpec):
        self.spec = spec
        self._peg_body: dict[str, int] = {}
        self._length = {p.name: p.length_m for p in spec.pegs}

    def add_to(self, mj: mujoco.MjSpec) -> None:
        """The hole blocks, then the pegs."""
        for hole in self.spec.holes:
            add_hole(mj, hole, self.spec)
        for peg in self.spec.pegs:
            add_peg(mj, peg, self.spec)

    def bind(self, model: mujoco.MjModel, hands: Mapping[str, ImpedanceHand]) -> None:
        self._peg_body = {p.name: model.body(p.name).id for p in self.spec.pegs}

    def peg_tip_m(self, data: mujoco.MjData, peg: str) -> np.ndarray:
        """Where the peg's lower end centre is now (its axis taken as the body's z)."""
        body = self._peg_body[peg]
        axis = data.xmat[body].reshape(3, 3)[:, 2]
        return data.xpos[body] - axis * self._length[peg] / 2

    def hole_of(self, data: mujoco.MjData, peg: str) -> str | None:
        """The hole whose opening the peg's tip is inside, if any."""
        tip = self.peg_tip_m(data, peg)
        for hole in self.spec.holes:
            if np.linalg.norm(tip[:2] - hole.xy_m) < PEG_WIDTH_M / 2 and tip[2] < HOLE_DEPTH_M:
                return hole.name
        return None

    def depth_m(self, data: mujoco.MjData, peg: str) -> float:
        """How far the peg's tip is below the board's top (negative above it)."""
        return HOLE_DEPTH_M - float(self.peg_tip_m(data, peg)[2])

    def bottomed(self, data: mujoco.MjData, peg: str) -> bool:
        """The peg's tip is within `BOTTOMED_M` of a hole's bottom."""
        return self.depth_m(data, peg) >= HOLE_DEPTH_M - BOTTOMED_M

    def inserted(self, data: mujoco.MjData, peg: str, hole: str) -> bool:
        """The peg is in `hole` and bottomed there."""
        return self.hole_of(data, peg) == hole and self.bottomed(data, peg)

    def seated(self, data: mujoco.MjData) -> dict[str, bool]:
        """Per hole: its peg inserted and bottomed in it."""
        return {h.name: any(self.inserted(data, p, h.name) for p in self._peg_body) for h in self.spec.holes}

    def states(self, model: mujoco.MjModel, data: mujoco.MjData) -> dict[str, dict]:
        """Per peg: the hole it is in (or None), its tip's depth below the board top (m), bottomed or not."""
        return {peg: self._state(data, peg) for peg in self._peg_body}

    def _state(self, data: mujoco.MjData, peg: str) -> dict:
        depth = round(self.depth_m(data, peg), 5)
        return {"hole": self.hole_of(data, peg), "depth_m": depth, "bottomed": self.bottomed(data, peg)}


def world_builder(spec: PegWorldSpec, board: PegBoard, hand: HandSpec = HandSpec()) -> WorldBuilder:
    """The peg world's entities: the solver settings a peg in a hole needs, the robot waiting open at home, the
    board.

    Args:
        spec: The world's geometry and drawn physics.
        board: The board prop (the world keeps it to read the pegs).
        hand: The robot's hand.

    Returns:
        The builder, ready for `ComposedWorld`.
    """
    options = PhysicsOptions(impratio=PEG_IMPRATIO, noslip_iterations=NOSLIP_ITERATIONS)
    robot = Hand.waiting_open(ROBOT, HOME_M, hand, spec.wrench_noise)
    return WorldBuilder("lemmo_peg", options).add_hand(robot).add_prop(board)


class PegWorld(ComposedWorld):
    """The peg task's world: one robot and the `PegBoard`, whose readers give the pegs' state for the ground truth.

    Args:
        spec: The world's geometry and drawn physics (`world_spec`).
        rates: The sensors' rates.
        seed: Seeds the F/T sensor's noise.
        hand: The robot's hand.
        scene: The scene the world was built from, kept for its readers.
    """

    def __init__(
        self,
        spec: PegWorldSpec,
        rates: SensorRates = SensorRates(),
        seed: int = 0,
        hand: HandSpec = HandSpec(),
        scene: Scene | None = None,
    ):
        self.spec = spec
        self.scene = scene
        self.board = PegBoard(spec)
        super().__init__(world_builder(spec, self.board, hand), rates, seed, SETTLE_S)

    def hole_of(self, peg: str) -> str | None:
        """The hole whose opening the peg's tip is inside, if any (`PegBoard.hole_of`)."""
        return self.board.hole_of(self.data, peg)

    def depth_m(self, peg: str) -> float:
        """How far the peg's tip is below the board's top (`PegBoard.depth_m`)."""
        return self.board.depth_m(self.data, peg)

    def inserted(self, peg: str, hole: str) -> bool:
        """The peg is in `hole` and bottomed there (`PegBoard.inserted`)."""
        return self.board.inserted(self.data, peg, hole)

    def peg_states(self) -> dict[str, dict]:
        """Per peg: its hole, depth and whether it is bottomed (`PegBoard.states`)."""
        return self.object_states()


def build_world(scene: Scene, seed: int = 0) -> PegWorld:
    """The world a plan runs in for `scene` (the task's `TaskSimulator.world`)."""
    return PegWorld(world_spec(scene), seed=seed, scene=scene)
