"""`export_bag`: a demonstration file -> a ROS 2 bag (MCAP by default) with the message types `import_bag` reads.

The bag folder also holds the mapping that imports it back (`lemmo_mapping.yaml`, and `scene.yaml` when the
demonstration has a scene), so `import_bag(out, out / MAPPING_NAME, ...)` restores every stream.
"""

from __future__ import annotations

import heapq
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from lemmo.demonstration.hdf5 import load
from lemmo.demonstration.model import Demonstration
from lemmo.demonstration.streams import Stream
from lemmo.interop.rosbag.errors import BagError
from lemmo.interop.rosbag.mapping import (
    BagMapping,
    CameraSource,
    GripperSource,
    JointWidth,
    PoseSource,
    TactileSource,
    WrenchSource,
    save_mapping,
)
from lemmo.interop.rosbag.messages import (
    CAMERA_INFO,
    COMPRESSED_IMAGE,
    IMAGE,
    JOINT_STATE,
    POSE,
    TF,
    WRENCH,
    MessageFactory,
    to_ns,
)
from lemmo.scene import save_scene
from lemmo.utils.atomic import atomic_dir

MAPPING_NAME = "lemmo_mapping.yaml"
SCENE_NAME = "scene.yaml"
ROS_DISTRO = Stores.ROS2_JAZZY
FINGER_JOINTS = ["panda_finger_joint1", "panda_finger_joint2"]  # each at half the width, as a Franka Hand reports
ImageFormat = Literal["raw", "png", "jpeg"]
_FRAMES_PER_READ = 32

Message = tuple[int, int, str, str, Any]  # (stamp ns, stream index, topic, message type, message)


@dataclass
class BagExport:
    """What one export wrote."""

    out: Path
    mapping_path: Path
    messages: int
    topics: dict[str, str]  # topic -> message type


def topic_of(stream_path: str) -> str:
    """The main topic a stream is exported on ('camera/top' -> '/camera/top/image', 'wrench/leader' -> '/leader/wrench')."""
    group, name = stream_path.split("/", 1)
    return {
        "camera": f"/camera/{name}/image",
        "tactile": f"/tactile/{name}/image",
        "wrench": f"/{name}/wrench",
        "gripper": f"/{name}/gripper/joint_states",
        "ee_pose": "/tf",
        "objects": f"/objects/{name}/pose",
    }[group]


def _frame_blocks(stream: Stream) -> Iterator[tuple[float, np.ndarray]]:
    """(t_s, frame) of an image stream, read from disk a block at a time."""
    for start in range(0, len(stream), _FRAMES_PER_READ):
        block = np.asarray(stream.frames[start : start + _FRAMES_PER_READ])
        yield from zip(stream.t_s[start : start + _FRAMES_PER_READ], block)


class _Messages:
    """Each stream as a time-ordered message generator, and the mapping entry that reads it back."""

    def __init__(self, demo: Demonstration, factory: MessageFactory, images: ImageFormat):
        self.demo, self.f, self.images = demo, factory, images
        self.sources: dict[str, dict[str, Any]] = {
            g: {} for g in ("camera", "tactile", "wrench", "gripper", "ee_pose", "objects")
        }
        self.ignored: set[str] = set()  # topics for ROS tools only (CameraInfo: the mapping holds the calibration)

    def mapping(self) -> BagMapping:
        """The mapping that imports the bag back: every source added so far and the meta record's content."""
        meta = self.demo.meta
        return BagMapping(
            task=meta.task,
            task_description=meta.task_description,
            object_descriptions=meta.object_descriptions,
            scene=Path(SCENE_NAME) if meta.scene is not None else None,
            robots=list(meta.robots),
            ignore_topics=sorted(self.ignored),
            **self.sources,
        )

    def _common(self, path: str) -> dict[str, Any]:
        return {"rate_hz": self.demo.meta.rates_hz.get(path), "sensor": self.demo.meta.sensors.get(path, {})}

    def _image(self, t_s: float, frame_id: str, pixels: np.ndarray) -> tuple[str, Any]:
        if self.images == "raw":
            return IMAGE, self.f.image(t_s, frame_id, pixels)
        return COMPRESSED_IMAGE, self.f.compressed_image(t_s, frame_id, pixels, self.images)

    def of(self, index: int, stream: Stream) -> Iterator[Message]:
        group, name = stream.path.split("/", 1)
        topic, common = topic_of(stream.path), self._common(stream.path)
        if group == "camera":
            cal = self.demo.meta.cameras.get(name)
            info = f"/camera/{name}/camera_info"
            self.sources["camera"][name] = CameraSource(topic=topic, calibration=cal, **common)
            if cal is not None:
                self.ignored.add(info)
            for t, frame in _frame_blocks(stream):
                msgtype, msg = self._image(t, f"{name}_camera", frame)
                yield to_ns(t), index, topic, msgtype, msg
                if cal is not None:
                    yield to_ns(t), index, info, CAMERA_INFO, self.f.camera_info(t, f"{name}_camera", cal)
        elif group == "tactile":
            frame_id = f"{name.replace('/', '_')}_tactile"
            reference = f"/tactile/{name}/reference" if stream.reference is not None else None
            self.sources["tactile"][name] = TactileSource(topic=topic, reference_topic=reference, **common)
            if reference is not None and len(stream):
                msgtype, msg = self._image(float(stream.t_s[0]), frame_id, stream.reference)
                yield to_ns(stream.t_s[0]), index, reference, msgtype, msg
            for t, frame in _frame_blocks(stream):
                msgtype, msg = self._image(t, frame_id, frame)
                yield to_ns(t), index, topic, msgtype, msg
        elif group == "wrench":
            self.sources["wrench"][name] = WrenchSource(topic=topic, **common)
            for t, w in zip(stream.t_s, np.asarray(stream.wrench)):
                yield to_ns(t), index, topic, WRENCH, self.f.wrench(t, stream.frame, w)
        elif group == "gripper":
            command = f"/{name}/gripper/command"
            self.sources["gripper"][name] = GripperSource(
                topic=topic, joints=FINGER_JOINTS, command=JointWidth(topic=command, joints=FINGER_JOINTS), **common
            )
            for t, width, cmd in zip(stream.t_s, np.asarray(stream.width_m), np.asarray(stream.command_width_m)):
                yield to_ns(t), index, topic, JOINT_STATE, self.f.joint_state(t, FINGER_JOINTS, [width / 2, width / 2])
                yield to_ns(t), index, command, JOINT_STATE, self.f.joint_state(t, FINGER_JOINTS, [cmd / 2, cmd / 2])
        elif group == "ee_pose":
            child = f"{name}_ee"
            self.sources["ee_pose"][name] = PoseSource(topic=topic, parent=stream.frame, child=child, **common)
            for t, pose in zip(stream.t_s, np.asarray(stream.pose)):
                yield to_ns(t), index, topic, TF, self.f.tf(t, stream.frame, child, pose)
        else:
            self.sources["objects"][name] = PoseSource(topic=topic, **common)
            for t, pose in zip(stream.t_s, np.asarray(stream.pose)):
                yield to_ns(t), index, topic, POSE, self.f.pose(t, stream.frame, pose)


def export_bag(
    demo: Demonstration | str | Path,
    out: str | Path,
    *,
    storage: Literal["mcap", "sqlite3"] = "mcap",
    images: ImageFormat = "raw",
) -> BagExport:
    """Write `demo` as a ROS 2 bag folder `out` (which must not exist), messages in stamp order.

    `images`: 'raw' (sensor_msgs/Image, exact), 'png' (CompressedImage, exact) or 'jpeg' (CompressedImage, lossy).
    The folder is written beside `out` and renamed into place, so a failed export leaves nothing under `out`.
    """
    out = Path(out)
    if out.exists():
        raise BagError(out, "(output)", "exists already; a bag is written to a new folder")
    owned = not isinstance(demo, Demonstration)
    demo = load(demo) if owned else demo
    try:
        streams = demo.streams.all()
        negative = [s.path for s in streams if len(s) and float(s.t_s[0]) < 0]
        if negative:
            raise BagError(out, "(output)", f"ROS stamps cannot be negative; streams starting before t=0: {negative}")
        with atomic_dir(out) as tmp:  # rosbags creates the bag folder itself: written one level down
            result = _write(demo, streams, tmp / out.name, storage, images)
            for entry in (tmp / out.name).iterdir():
                entry.rename(tmp / entry.name)
            (tmp / out.name).rmdir()
    finally:
        if owned:
            demo.close()
    return BagExport(out=out, mapping_path=out / MAPPING_NAME, messages=result[0], topics=result[1])


def _write(
    demo: Demonstration, streams: list[Stream], bag: Path, storage: str, images: ImageFormat
) -> tuple[int, dict[str, str]]:
    typestore = get_typestore(ROS_DISTRO)
    messages = _Messages(demo, MessageFactory(typestore), images)
    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    connections: dict[str, Any] = {}
    count = 0
    with Writer(bag, version=Writer.VERSION_LATEST, storage_plugin=plugin) as writer:
        ordered = heapq.merge(*(messages.of(i, s) for i, s in enumerate(streams)), key=lambda m: (m[0], m[1]))
        for ns, _, topic, msgtype, msg in ordered:
            if topic not in connections:
                connections[topic] = writer.add_connection(topic, msgtype, typestore=typestore)
            writer.write(connections[topic], ns, typestore.serialize_cdr(msg, msgtype))
            count += 1
    save_mapping(messages.mapping(), bag / MAPPING_NAME)
    if demo.meta.scene is not None:
        save_scene(demo.meta.scene, bag / SCENE_NAME)
    return count, {topic: c.msgtype for topic, c in connections.items()}
