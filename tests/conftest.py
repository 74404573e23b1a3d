"""Shared fixtures: a small demonstration with one stream of every kind, written the way lemmo writes them."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.demonstration import (
    CameraCalibration,
    CameraStream,
    Demonstration,
    DemonstrationMeta,
    GripperStream,
    ObjectPoseStream,
    PoseStream,
    TactileStream,
    WrenchStream,
    save,
)
from lemmo.scene import default_scene_path, load_scene
from support.controllers import RecordingController, TwoHandController


def build_demonstration(seconds: float = 2.0, seed: int = 0) -> Demonstration:
    """Every stream kind at its own rate: camera 10 Hz, tactile 30 Hz, wrench 1 kHz, gripper/pose 100 Hz."""
    rng = np.random.default_rng(seed)
    scene = load_scene(default_scene_path("cable"))

    def times(rate_hz: float) -> np.ndarray:
        return np.arange(int(seconds * rate_hz)) / rate_hz + 0.0123

    t_cam, t_tac, t_ft, t_100 = times(10), times(30), times(1000), times(100)
    pose = np.tile([0.5, 0.0, 0.2, 1.0, 0.0, 0.0, 0.0], (len(t_100), 1))
    pose[:, 0] += np.linspace(0, 0.1, len(t_100))
    meta = DemonstrationMeta(
        task="cable",
        task_description=scene.description,
        object_descriptions={o.name: o.description or "" for o in scene.objects},
        scene=scene,
        robots=["leader", "follower"],
        rates_hz={
            "camera/top": 10,
            "tactile/leader/left": 30,
            "wrench/leader": 1000,
            "gripper/leader": 100,
            "ee_pose/leader": 100,
            "objects/cable": 100,
        },
        cameras={
            "top": CameraCalibration(
                width_px=32, height_px=24, fx_px=30, fy_px=30, cx_px=16, cy_px=12, table_from_camera=np.eye(4).tolist()
            )
        },
        source="test",
    )
    demo = Demonstration(meta=meta)
    demo.add(CameraStream("top", t_cam, frames=rng.integers(0, 255, (len(t_cam), 24, 32, 3), dtype=np.uint8)))
    demo.add(
        TactileStream(
            "leader/left",
            t_tac,
            frames=rng.integers(0, 255, (len(t_tac), 24, 32, 3), dtype=np.uint8),
            reference=np.full((24, 32, 3), 128, np.uint8),
        )
    )
    demo.add(WrenchStream("leader", t_ft, wrench=rng.normal(0, 1, (len(t_ft), 6)), frame="leader_wrist"))
    demo.add(
        GripperStream("leader", t_100, width_m=np.full(len(t_100), 0.04), command_width_m=np.full(len(t_100), 0.0))
    )
    demo.add(PoseStream("leader", t_100, pose=pose))
    demo.add(ObjectPoseStream("cable", t_100, pose=pose.copy()))
    return demo


@pytest.fixture
def make_demonstration():
    """The builder above, for tests that need an in-memory demonstration."""
    return build_demonstration


@pytest.fixture
def demo_file(tmp_path):
    """Path of a valid demonstration file with every stream kind."""
    return save(build_demonstration(), tmp_path / "demo.h5")


# Stand-ins for a robot (skills tests) and the default cable world behind its SimRobot (simulator and cable tests).


@pytest.fixture
def two_hand_robots():
    return TwoHandController(("leader", "follower"))


@pytest.fixture
def two_robots():
    return RecordingController(("leader", "follower"))


@pytest.fixture
def one_robot():
    return RecordingController(("robot",))


@pytest.fixture(scope="module")
def demo_scene():
    """The shipped cable demonstration scene."""
    return load_scene(default_scene_path("cable"))


@pytest.fixture()
def robot(demo_scene):
    """A fresh default cable world (leader holding the cable) behind its SimRobot."""
    from lemmo.sim.sim_robot import SimRobot
    from lemmo.tasks.cable.world import CableWorld, world_spec

    return SimRobot(CableWorld(world_spec(demo_scene), seed=1))
