import pytest

from lemmo.scene import default_scene_path, load_scene
from lemmo.tasks.cable.world import CableWorld, world_spec
from lemmo.sim.sim_robot import SimRobot


@pytest.fixture(scope="module")
def demo_scene():
    return load_scene(default_scene_path("cable"))


@pytest.fixture()
def robot(demo_scene) -> SimRobot:
    """A fresh default cable world (leader holding the cable) behind its SimRobot."""
    return SimRobot(CableWorld(world_spec(demo_scene), seed=1))
