"""A ROS 2 robot through rosbridge (`--robot ros2:CONFIG.yaml`): Cartesian impedance targets out, the wrist wrench
in, the gripper through its actions, every name in the YAML file (`config`; `fr3.yaml` is the Franka FR3 example).

The planning computer needs no ROS install: `roslibpy` (the `robot` extra) speaks rosbridge's JSON over a
websocket. Serve it beside the robot (`lemmo robot serve --robot ros2:CONFIG.yaml`) so that the control loop and
the success condition run next to the wrench stream.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import Field

from lemmo.robots.options import RobotOptions
from lemmo.robots.spec import RobotSpec
from lemmo.scene.model import Scene


class Ros2Options(RobotOptions):
    """The robot's configuration file: `--robot ros2:CONFIG.yaml` (`lemmo.robots.ros2.config.Ros2Config`).

    Attributes:
        config_path: the YAML file, as written (read when the session opens).
    """

    SPELLING = "CONFIG.yaml"
    EXAMPLE = f"ros2:{Path(__file__).with_name('fr3.yaml')}"

    config_path: str = Field(min_length=1)

    @classmethod
    def fields_of(cls, text: str) -> dict[str, Any]:
        return {"config_path": text} if text else {}

    def __str__(self) -> str:
        return self.config_path


def connect(scene: Scene, options: Ros2Options, seed: int = 0, video: bool = False):
    """A session on the arms the YAML file of `options` names (`seed` and `video` are a simulator's: ignored)."""
    from lemmo.robots import RobotError
    from lemmo.robots.ros2.config import load_config

    config = load_config(options.config_path)
    try:
        import roslibpy  # noqa: F401
    except ImportError:
        raise RobotError("the ros2 robot needs roslibpy: pip install 'lemmo[robot]'") from None
    from lemmo.robots.ros2.robot import Ros2Session

    return Ros2Session(config)


ROBOT = RobotSpec(
    name="ros2",
    description="A ROS 2 arm through rosbridge (roslibpy): PoseStamped impedance targets, WrenchStamped wrench, "
    "franka_msgs or control_msgs gripper actions; not yet run on a real robot",
    connect=connect,
    options="CONFIG.yaml: rosbridge address, topic and action names (Franka FR3 example: lemmo/robots/ros2/fr3.yaml)",
    options_model=Ros2Options,
)
