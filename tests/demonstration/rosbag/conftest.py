"""Hand-built bags: topics written with `rosbags` and lemmo's MessageFactory, as a ROS recorder would."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from lemmo.demonstration.rosbag import MessageFactory

ROS2 = get_typestore(Stores.ROS2_HUMBLE)
ROS1 = get_typestore(Stores.ROS1_NOETIC)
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
