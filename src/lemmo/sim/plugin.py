"""The simulator as a robot plugin (`--robot sim`, the default): a `SimSession` of the scene's task world."""

from __future__ import annotations

from lemmo.robots.spec import RobotSpec
from lemmo.scene.model import Scene


def connect(scene: Scene, options: None, seed: int = 0, video: bool = False):
    """A simulated session of `scene` (its task's MuJoCo world; `seed` draws the sensors' noise; the simulator
    takes no options)."""
    from lemmo.sim.session import SimSession

    return SimSession(scene, seed=seed, video=video)


ROBOT = RobotSpec(
    name="sim",
    description="The MuJoCo simulator: the scene's task world with impedance-controlled hands, noisy wrist F/T "
    "at 500 Hz, and the world's truth about the goals",
    connect=connect,
)
