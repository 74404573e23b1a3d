"""Hand-built bags: topics written with `rosbags` and lemmo's MessageFactory, as a ROS recorder would."""

from __future__ import annotations

import sqlite3
from contextlib import closing
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from lemmo.interop.rosbag import MessageFactory

# Trimmed Franka messages: franka_ros's FrankaState (plain arrays, libfranka's names) and franka_ros2's
# FrankaRobotState (stamped geometry messages), each with a nested custom type.
FRANKA_MSGS = {
    "franka_msgs/msg/Errors": "bool joint_position_limits_violation\nbool cartesian_reflex\n",
    "franka_msgs/msg/FrankaState": (
        "std_msgs/Header header\nfloat64[6] K_F_ext_hat_K\nfloat64[6] O_F_ext_hat_K\nfloat64[16] O_T_EE\nfloat64 time\n"
        "Errors current_errors\n"
    ),
    "franka_msgs/msg/FrankaRobotState": (
        "std_msgs/Header header\ngeometry_msgs/WrenchStamped k_f_ext_hat_k\ngeometry_msgs/WrenchStamped o_f_ext_hat_k\n"
        "geometry_msgs/PoseStamped o_t_ee\nErrors current_errors\n"
    ),
}


def _with_franka(store: Any) -> Any:
    for name, text in FRANKA_MSGS.items():
        store.register(get_types_from_msg(text, name))
    return store


ROS2 = _with_franka(get_typestore(Stores.ROS2_HUMBLE))
ROS1 = _with_franka(get_typestore(Stores.ROS1_NOETIC))
ROS1.register(
    get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage")
)  # not in noetic's store


def _write_ros2_bag(path: Path, messages: list[tuple[str, Any]], storage: str = "mcap") -> Path:
    """A ROS 2 bag with `messages` [(topic, message)], each received at its header stamp (or 1 ms apart)."""
    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    with Writer(path, version=9, storage_plugin=plugin) as writer:
        connections: dict[str, Any] = {}
        for i, (topic, msg) in enumerate(messages):
            if topic not in connections:
                connections[topic] = writer.add_connection(topic, msg.__msgtype__, typestore=ROS2)
            writer.write(connections[topic], (i + 1) * 1_000_000, ROS2.serialize_cdr(msg, msg.__msgtype__))
    return path


def _write_ros1_bag(path: Path, messages: list[tuple[str, Any]]) -> Path:
    """A ROS 1 .bag with `messages` [(topic, message)], 1 ms apart."""
    with Writer1(path) as writer:
        connections: dict[str, Any] = {}
        for i, (topic, msg) in enumerate(messages):
            if topic not in connections:
                connections[topic] = writer.add_connection(topic, msg.__msgtype__, typestore=ROS1)
            writer.write(connections[topic], (i + 1) * 1_000_000, ROS1.serialize_ros1(msg, msg.__msgtype__))
    return path


@pytest.fixture
def ros2() -> MessageFactory:
    """Builds ROS 2 messages."""
    return MessageFactory(ROS2)


@pytest.fixture
def ros1() -> MessageFactory:
    """Builds ROS 1 messages."""
    return MessageFactory(ROS1)


@pytest.fixture
def write_ros2_bag():
    return _write_ros2_bag


@pytest.fixture
def write_ros1_bag():
    return _write_ros1_bag


@pytest.fixture
def wrench_bag(tmp_path, ros2):
    """make(stamps): a ROS 2 bag with one WrenchStamped per stamp on /ft (frame 'ft_sensor')."""

    def make(stamps) -> Path:
        return _write_ros2_bag(
            tmp_path / "bag", [("/ft", ros2.wrench(t, "ft_sensor", np.arange(6) + t)) for t in stamps]
        )

    return make


class FrankaMessages:
    """Builds the trimmed Franka messages of one typestore."""

    def __init__(self, store: Any):
        self.types, self.factory = store.types, MessageFactory(store)

    def _errors(self) -> Any:
        return self.types["franka_msgs/msg/Errors"](joint_position_limits_violation=False, cartesian_reflex=False)

    def state(self, t_s: float, wrench: Any, o_t_ee: Any) -> Any:
        """FrankaState: `wrench` [fx, fy, fz, tx, ty, tz] as O_F_ext_hat_K and, negated, as K_F_ext_hat_K; `o_t_ee`
        the 16 values of O_T_EE. The header's frame_id is empty, as franka_ros leaves it."""
        return self.types["franka_msgs/msg/FrankaState"](
            header=self.factory.header(t_s, ""),
            K_F_ext_hat_K=-np.asarray(wrench, dtype=np.float64),
            O_F_ext_hat_K=np.asarray(wrench, dtype=np.float64),
            O_T_EE=np.asarray(o_t_ee, dtype=np.float64),
            time=t_s,
            current_errors=self._errors(),
        )

    def robot_state(self, t_s: float, field_t_s: float, frame_id: str, wrench: Any, pose: Any) -> Any:
        """FrankaRobotState stamped `t_s`; its fields stamped `field_t_s`: `wrench` as o_f_ext_hat_k in `frame_id`
        and, negated, as k_f_ext_hat_k in 'fr3_K'; `pose` as o_t_ee in `frame_id`."""
        return self.types["franka_msgs/msg/FrankaRobotState"](
            header=self.factory.header(t_s, ""),
            k_f_ext_hat_k=self.factory.wrench(field_t_s, "fr3_K", -np.asarray(wrench)),
            o_f_ext_hat_k=self.factory.wrench(field_t_s, frame_id, wrench),
            o_t_ee=self.factory.pose(field_t_s, frame_id, pose),
            current_errors=self._errors(),
        )


@pytest.fixture
def franka2() -> FrankaMessages:
    return FrankaMessages(ROS2)


@pytest.fixture
def franka1() -> FrankaMessages:
    return FrankaMessages(ROS1)


@pytest.fixture
def franka_msg_dir(tmp_path) -> Path:
    """A folder laid out as a ROS package tree: <tmp>/msgs/franka_msgs/msg/<Name>.msg for each Franka message."""
    for name, text in FRANKA_MSGS.items():
        file = tmp_path / "msgs" / f"{name}.msg"
        file.parent.mkdir(parents=True, exist_ok=True)
        file.write_text(text)
    return tmp_path / "msgs"


def _without_definitions(bag: Path) -> Path:
    """Remove the message definitions a sqlite3 ROS 2 bag carries, as in bags recorded before ROS 2 Iron."""
    for db in bag.glob("*.db3"):
        with closing(sqlite3.connect(db)) as connection, connection:
            connection.execute("DELETE FROM message_definitions")
    return bag


@pytest.fixture
def without_definitions():
    return _without_definitions
