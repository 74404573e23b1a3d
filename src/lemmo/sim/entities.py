"""The entities a simulated world is composed of: the rig's (table, light, camera, hands) and a task's props.

As dm_control's composer builds a model from an arena and its entities, `lemmo.sim.builder.WorldBuilder` builds a
task's world from these: the parts every task shares come from here, and a task supplies only its `Prop`s (its
objects' MJCF and joints, and the truth readers that say what state they are in). Each entity adds itself to an
`mujoco.MjSpec` (`add_to`); a prop then finds its joints in the compiled model (`bind`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import mujoco
import numpy as np

from lemmo.geometry import Pose
from lemmo.sim.robot import (
    CONTACT_BIT_CABLE,
    CONTACT_BIT_RIGID,
    HandSpec,
    ImpedanceHand,
    add_hand,
    downward_grasp_rotation,
    mat_to_quat,
)
from lemmo.sim.sensors import WrenchNoise
from lemmo.sim.tactile import PadLoad

CAMERA_NAME = "scene"


@dataclass(frozen=True)
class PhysicsOptions:
    """The solver settings of a world.

    Every task world steps at 1 ms with the implicit-in-velocity integrator (`implicitfast`) and elliptic friction
    cones. `impratio` 1 and no noslip iterations are MuJoCo's defaults; a task raises them where its contacts need
    it (the peg world: impratio 10, with which a peg bottoms in a 0.1 mm clearance with 0.011 mm penetration, and
    3 noslip iterations, which stop a held peg creeping round in the pads; docs/tasks/peg.md). The offscreen buffer
    is large enough for the recorder's camera.

    Attributes:
        timestep_s: The physics step.
        impratio: Ratio of frictional to normal constraint impedance.
        noslip_iterations: Iterations of MuJoCo's noslip solver (0: off).
        offscreen_px: Width and height of the offscreen render buffer.
    """

    timestep_s: float = 0.001
    impratio: float = 1.0
    noslip_iterations: int = 0
    offscreen_px: tuple[int, int] = (640, 480)

    def add_to(self, mj: mujoco.MjSpec) -> None:
        """Write the options into `mj`.

        Args:
            mj: The spec being built.
        """
        mj.option.timestep = self.timestep_s
        mj.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        mj.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
        mj.option.impratio = self.impratio
        mj.option.noslip_iterations = self.noslip_iterations
        mj.visual.global_.offwidth, mj.visual.global_.offheight = self.offscreen_px


@dataclass(frozen=True)
class Light:
    """The one overhead light. It casts no shadow: a shadow map made a 320 x 240 camera frame cost 83 ms instead of
    18 ms in Mesa's software renderer, most of a recording's time.

    Attributes:
        position_m: Where it hangs, table frame.
        direction: Where it points.
        diffuse: Its diffuse colour (RGB, 0-1).
    """

    position_m: tuple[float, float, float] = (0.5, 0.0, 1.5)
    direction: tuple[float, float, float] = (0.0, 0.0, -1.0)
    diffuse: tuple[float, float, float] = (0.8, 0.8, 0.8)

    def add_to(self, mj: mujoco.MjSpec) -> None:
        """Add the light to `mj`'s world body.

        Args:
            mj: The spec being built.
        """
        mj.worldbody.add_light(
            pos=list(self.position_m), dir=list(self.direction), diffuse=list(self.diffuse), castshadow=False
        )


@dataclass(frozen=True)
class Table:
    """The table: a static box whose top is the table frame's z = 0, touched by everything, the cable included.

    Attributes:
        friction: Its sliding friction (torsional 0.005 and rolling 0.0001, as every geom of the rig).
        half_size_m: Half its extent along x, y, z.
        centre_m: Its centre, table frame (half its thickness below z = 0).
        rgba: Its colour.
    """

    friction: float = 0.5
    half_size_m: tuple[float, float, float] = (0.6, 0.8, 0.02)
    centre_m: tuple[float, float, float] = (0.45, 0.0, -0.02)
    rgba: tuple[float, float, float, float] = (0.78, 0.74, 0.68, 1.0)

    def add_to(self, mj: mujoco.MjSpec) -> None:
        """Add the table's geom (named 'table') to `mj`'s world body.

        Args:
            mj: The spec being built.
        """
        mj.worldbody.add_geom(
            name="table",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=list(self.half_size_m),
            pos=list(self.centre_m),
            rgba=list(self.rgba),
            friction=[self.friction, 0.005, 0.0001],
            contype=CONTACT_BIT_RIGID,
            conaffinity=CONTACT_BIT_RIGID | CONTACT_BIT_CABLE,
        )


@dataclass(frozen=True)
class SceneCamera:
    """The third-person camera (a RealSense in front of the table): beyond the table, looking back at the objects
    and the robots. The recorder renders it and writes its pinhole calibration (`lemmo.sim.recorder`).

    Attributes:
        name: The MuJoCo camera's name.
        position_m: Where it stands, table frame.
        target_m: The point it looks at.
        fovy_deg: Its vertical field of view.
    """

    name: str = CAMERA_NAME
    position_m: tuple[float, float, float] = (1.25, 0.0, 0.75)
    target_m: tuple[float, float, float] = (0.5, 0.0, 0.0)
    fovy_deg: float = 45.0

    def add_to(self, mj: mujoco.MjSpec) -> None:
        """Add the camera to `mj`'s world body, its optical axis through `target_m`, the image's up towards +z.

        Args:
            mj: The spec being built.
        """
        pos = np.array(self.position_m)
        forward = np.array(self.target_m) - pos
        forward /= np.linalg.norm(forward)
        right = np.cross(forward, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        # MuJoCo cameras look along -z with y up.
        mat = np.column_stack([right, up, -forward])
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, mat.reshape(-1))
        mj.worldbody.add_camera(name=self.name, pos=pos.tolist(), quat=quat.tolist(), fovy=self.fovy_deg)


@dataclass(frozen=True)
class FingerStart:
    """How a hand's fingers start once the world is built (before it settles); None fields keep the command as the
    world made it (position control to the width the fingers have).

    Attributes:
        finger_m: Each finger's slide from closed.
        width_m: The width its position control then tracks.
        grasp_force_n: The squeeze per pad it then holds instead.
    """

    finger_m: float
    width_m: float | None = None
    grasp_force_n: float | None = None

    @classmethod
    def open(cls, hand: HandSpec) -> FingerStart:
        """Fully open, holding that width (a hand waiting at its home).

        Args:
            hand: The hand's geometry (its maximum width).

        Returns:
            The start.
        """
        return cls(finger_m=hand.max_width_m / 2, width_m=hand.max_width_m)

    @classmethod
    def squeezing(cls, finger_m: float, grasp_force_n: float) -> FingerStart:
        """Closed on an object, squeezing it (a hand that starts holding it).

        Args:
            finger_m: Each finger's slide from closed (a little less than the object's half width: the pads press
                on it).
            grasp_force_n: The squeeze per pad.

        Returns:
            The start.
        """
        return cls(finger_m=finger_m, grasp_force_n=grasp_force_n)


@dataclass(frozen=True)
class Hand:
    """One robot: a Franka-Hand-like gripper on an impedance-controlled 6-DoF wrist (`lemmo.sim.robot`), with its
    wrist F/T sensor and the two fingertip gel pads.

    The hand's geometry and gains are its `HandSpec`: the TCP 0.1034 m from the flange, 0.08 m opening and 70 N
    continuous grasp force are the Franka Hand's; each pad is 18.6 x 14 mm, the gel area a GelSight Mini's image
    covers (`lemmo.sim.tactile.GelPadConfig`), so a pad's contacts are the load its tactile image shows. The F/T is
    a Bota SensOne class 6-axis sensor on the flange site (MuJoCo `force` and `torque` sensors), read with the
    bias and white noise of `wrench_noise` (drawn per scene: `lemmo.sim.sensors.wrench_noise_from_physics`).

    Attributes:
        name: The robot's name: the prefix of its bodies, joints, sites and sensors, and its streams' key.
        home: Its TCP pose (table frame) with the wrist joints at zero.
        spec: Its geometry, masses and gains.
        wrench_noise: Its F/T sensor's imperfections.
        start: How its fingers start (None: closed, tracking that width).
    """

    name: str
    home: Pose
    spec: HandSpec = HandSpec()
    wrench_noise: WrenchNoise = WrenchNoise()
    start: FingerStart | None = None

    @classmethod
    def waiting_open(
        cls,
        name: str,
        home_m: tuple[float, float, float],
        spec: HandSpec = HandSpec(),
        wrench_noise: WrenchNoise = WrenchNoise(),
    ) -> Hand:
        """A robot whose TCP waits at `home_m` pointing down, the fingers closing along table y, the hand open.

        Args:
            name: The robot's name.
            home_m: Its TCP's home position, table frame.
            spec: Its geometry, masses and gains.
            wrench_noise: Its F/T sensor's imperfections.

        Returns:
            The hand entity.
        """
        home = Pose(np.array(home_m), mat_to_quat(downward_grasp_rotation(0.0)))
        return cls(name, home, spec, wrench_noise, FingerStart.open(spec))

    def add_to(self, mj: mujoco.MjSpec) -> None:
        """Add the wrist, hand, fingers, pads and F/T sensor to `mj`.

        Args:
            mj: The spec being built.
        """
        add_hand(mj, self.name, self.home, self.spec)


class Prop:
    """An object of a task's world (or a set of objects that act on each other): what a task supplies.

    A prop adds its bodies, geoms, joints and equalities to the spec (`add_to`, before the hands), may constrain
    itself to the hands once they exist (`couple`), finds its joints in the compiled model (`bind`) and answers the
    truth readers: `seated` (required: per goal it holds, reached or not; {} for a prop no goal names) and
    `states` (per object, the state the ground truth records). A prop that acts every step (a thread, a grip)
    does it in `before_step`; one that changes how the pads feel a contact (a grip's constraint force, a cap's
    twisting couple) in `pad_loads`. The hooks other than `add_to` and `seated` do nothing by default.

    Attributes:
        name: The prop's name, unique in its world.
        TRUTH_READERS: The methods every prop must have, checked when it is added to a `WorldBuilder`.
    """

    name: str = "prop"
    TRUTH_READERS = ("seated",)

    def add_to(self, mj: mujoco.MjSpec) -> None:
        """Add the prop's MJCF to `mj` (bodies, geoms, joints, equalities).

        Args:
            mj: The spec being built.
        """
        raise NotImplementedError(f"prop '{self.name}' ({type(self).__name__}) adds nothing: define add_to(mj)")

    def couple(self, mj: mujoco.MjSpec, hands: tuple[str, ...]) -> None:
        """Add constraints between the prop and the hands (added after them).

        Args:
            mj: The spec being built.
            hands: The hands' names, in the order they were added.
        """

    def bind(self, model: mujoco.MjModel, hands: Mapping[str, ImpedanceHand]) -> None:
        """Find the prop's ids in the compiled model.

        Args:
            model: The compiled model.
            hands: The world's hands by name.
        """

    def before_step(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Act on the physics before each step (switch constraints, set friction).

        Args:
            model: The world's model.
            data: The world's data.
        """

    def pad_loads(
        self, model: mujoco.MjModel, data: mujoco.MjData, hand: ImpedanceHand, loads: dict[str, PadLoad]
    ) -> dict[str, PadLoad]:
        """The loads on `hand`'s pads as this prop makes them felt.

        Args:
            model: The world's model.
            data: The world's data.
            hand: The hand whose pads are read.
            loads: The loads so far, by finger (from the pads' contacts).

        Returns:
            The loads by finger (`loads` itself when the prop changes nothing).
        """
        return loads

    def states(self, model: mujoco.MjModel, data: mujoco.MjData) -> dict[str, dict]:
        """Per object of the prop, its state for the ground truth.

        Args:
            model: The world's model.
            data: The world's data.

        Returns:
            A mapping from object name to its state ({} by default).
        """
        return {}
