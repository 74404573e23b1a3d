"""The world builder: hands, the rig and a task's props make a world that steps and answers its truth readers."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from lemmo.geometry import Pose
from lemmo.sim.builder import ComposedWorld, WorldBuilder, WorldError
from lemmo.sim.entities import CAMERA_NAME, Hand, Prop
from lemmo.sim.robot import CONTACT_BIT_RIGID, HandSpec, downward_grasp_rotation, mat_to_quat

HOME = Pose(np.array([0.45, 0.0, 0.20]), mat_to_quat(downward_grasp_rotation(0.0)))


class SlidingBlock(Prop):
    """A block on a slide joint along table x; its goal is reached once it has slid past `goal_m`."""

    name = "block"

    def __init__(self, goal_m: float):
        self.goal_m = goal_m
        self.steps = 0
        self.qpos = -1

    def add_to(self, mj: mujoco.MjSpec) -> None:
        body = mj.worldbody.add_body(name="block", pos=[0.3, 0.2, 0.02])
        body.add_joint(name="block_x", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0])
        body.add_geom(
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.02, 0.02, 0.02],
            mass=0.1,
            contype=CONTACT_BIT_RIGID,
            conaffinity=CONTACT_BIT_RIGID,
        )

    def bind(self, model, hands) -> None:
        self.qpos = int(model.jnt_qposadr[model.joint("block_x").id])

    def before_step(self, model, data) -> None:
        self.steps += 1

    def seated(self, data) -> dict[str, bool]:
        return {"block": bool(data.qpos[self.qpos] > self.goal_m)}


class Mute(Prop):
    """A prop that adds a body but cannot say whether its goal is reached."""

    name = "mute"
    seated = None  # no truth reader

    def add_to(self, mj: mujoco.MjSpec) -> None:
        mj.worldbody.add_body(name="mute")


def one_hand_world(block: SlidingBlock, settle_s: float = 0.05) -> ComposedWorld:
    builder = WorldBuilder("test_block").add_hand(Hand.waiting_open("robot", (0.45, 0.0, 0.20)))
    return ComposedWorld(builder.add_prop(block), seed=0, settle_s=settle_s)


def test_a_world_of_one_hand_and_a_prop_on_a_joint_builds_steps_and_answers_its_truth_reader():
    block = SlidingBlock(goal_m=0.01)
    world = one_hand_world(block)
    assert set(world.hands) == set(world.wrench_sensors) == {"robot"}
    assert world.model.camera(CAMERA_NAME).id >= 0 and world.model.geom("table").id >= 0
    assert world.model.opt.timestep == 0.001
    assert block.steps == 50  # the prop acted before every settling step
    assert world.hands["robot"].width_m(world.data) == pytest.approx(HandSpec().max_width_m, abs=1e-3)  # open
    assert world.hands["robot"].tcp_position(world.data) == pytest.approx([0.45, 0.0, 0.20], abs=1e-3)  # at home
    assert world.seated() == {"block": False}
    world.run(0.01)
    assert block.steps == 60
    world.data.qpos[block.qpos] = 0.02
    mujoco.mj_forward(world.model, world.data)
    assert world.seated() == {"block": True}


def test_the_hands_wrench_sensor_reads_the_hands_weight():
    world = one_hand_world(SlidingBlock(goal_m=0.01), settle_s=0.3)
    weight_n = 9.81 * (HandSpec().hand_mass_kg + 2 * (HandSpec().finger_mass_kg + 0.005))
    force = world.wrench_sensors["robot"].true_wrench(world.data)[:3]
    assert np.linalg.norm(force) == pytest.approx(weight_n, rel=0.05)


def test_a_prop_without_its_truth_reader_is_refused_by_name():
    with pytest.raises(WorldError, match=r"prop 'mute' \(Mute\) has no truth reader seated\(data\)"):
        WorldBuilder("test_mute").add_prop(Mute())


def test_a_name_taken_twice_is_refused():
    builder = WorldBuilder("test_twice").add_hand(Hand("robot", HOME)).add_prop(SlidingBlock(0.01))
    with pytest.raises(WorldError, match="hand 'robot' is added twice"):
        builder.add_hand(Hand("robot", HOME))
    with pytest.raises(WorldError, match="prop 'block' is added twice"):
        builder.add_prop(SlidingBlock(0.02))


def test_a_camera_listener_alone_hears_the_camera():
    """An execution's video (`lemmo demo`) listens to the camera only: it is served without any general listener."""
    world = one_hand_world(SlidingBlock(goal_m=1.0))
    heard = []
    world.camera_listeners.append(heard.append)
    assert not world.listeners
    for _ in range(int(round(1.0 / world.model.opt.timestep))):
        world.step()
    assert heard and all(sample.stream == "camera" for sample in heard)
    assert len(heard) == pytest.approx(world.rate_hz("camera"), abs=1)
