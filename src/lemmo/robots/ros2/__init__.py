"""A ROS 2 robot through rosbridge (`--robot ros2:CONFIG.yaml`): Cartesian impedance targets out, the wrist wrench
in, the gripper through its actions, every name in the YAML file (`config`; `fr3.yaml` is the Franka FR3 example).

The planning computer needs no ROS install: `roslibpy` (the `robot` extra) speaks rosbridge's JSON over a
websocket. Serve it beside the robot (`lemmo robot serve --robot ros2:CONFIG.yaml`) so that the control loop and
the success condition run next to the wrench stream.
"""

from __future__ import annotations

from lemmo.robots.spec import RobotSpec
from lemmo.scene.model import Scene


def connect(scene: Scene, options: str, seed: int = 0, video: bool = False):
    """A session on the arms the YAML file `options` names (`seed` and `video` are a simulator's: ignored)."""
    from lemmo.robots import RobotError
    from lemmo.robots.ros2.config import FR3_EXAMPLE, load_config

    if not options:
        raise RobotError(f"--robot ros2 needs its configuration: --robot ros2:CONFIG.yaml (e.g. {FR3_EXAMPLE})")
    config = load_config(options)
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
)
