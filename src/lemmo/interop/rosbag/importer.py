"""`import_bag`: a ROS 1 bag or a ROS 2 bag (sqlite3 or MCAP) -> a demonstration file, one message at a time.

Messages are read in receive order with `rosbags` (no ROS install), converted, and appended to a
`DemonstrationWriter`, so memory stays bounded whatever the bag's size. Time is the header stamp.
"""

from __future__ import annotations

import struct
import time
import warnings
from collections import deque
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rosbags.highlevel import AnyReader, AnyReaderError
from rosbags.rosbag1 import ReaderError as Ros1ReaderError
from rosbags.rosbag2 import ReaderError as Ros2ReaderError
from rosbags.typesys import get_typestore
from rosbags.typesys.store import Typestore

from lemmo.demonstration.hdf5 import DemonstrationWriter
from lemmo.demonstration.meta import CameraCalibration, DemonstrationMeta
from lemmo.interop.rosbag.definitions import BUILT_IN, complete, msg_dir_types, typestore_with, undefined_types
from lemmo.interop.rosbag.errors import BagError, BagWarning, DisorderError, MessageTypeError, MissingTopicError
from lemmo.interop.rosbag.fields import FieldReader, resolve_field
from lemmo.interop.rosbag.mapping import (
    BagMapping,
    CameraSource,
    Disorder,
    FieldSource,
    GripperSource,
    PoseSource,
    TactileSource,
    TopicSource,
    WrenchSource,
    load_mapping,
)
from lemmo.interop.rosbag.messages import (
    CAMERA_INFO,
    COMPRESSED_IMAGE,
    IMAGE,
    JOINT_STATE,
    POSE,
    TF,
    WRENCH,
    calibration_from_info,
    decode_image,
    joint_width,
    pose_array,
    short_type,
    stamp_ns,
    wrench_array,
)
from lemmo.scene import load_scene
from lemmo.utils.yamlio import YamlProblem, load_yaml

ACCEPTED_TYPES: dict[str, tuple[str, ...]] = {
    "camera": (IMAGE, COMPRESSED_IMAGE),
    "tactile": (IMAGE, COMPRESSED_IMAGE),
    "wrench": (WRENCH,),
    "gripper": (JOINT_STATE,),
    "ee_pose": (POSE, TF),
    "objects": (POSE, TF),
    "info_topic": (CAMERA_INFO,),
    "reference_topic": (IMAGE, COMPRESSED_IMAGE),
    "command": (JOINT_STATE,),
}
_PROGRESS_EVERY = 64  # messages between progress callbacks
# rosbags' own errors, and what its decoders raise on damaged bytes: a corrupt record, random bytes named .bag, a
# record size beyond the file (an OverflowError, or a MemoryError from the one buffer rosbags allocates for it), an
# MCAP schema whose encoding name is damaged (a KeyError from rosbags' table of encodings)
_ROS_ERRORS = (
    AnyReaderError,
    Ros1ReaderError,
    Ros2ReaderError,
    UnicodeDecodeError,
    struct.error,
    EOFError,
    OverflowError,
    MemoryError,
    KeyError,
)

_REASON_CHARS = 300  # rosbags quotes a whole damaged message definition in its errors


def _reason(err: Exception) -> str:
    """A reader's error as one line of at most _REASON_CHARS characters."""
    text = " ".join(str(err).split()) or type(err).__name__
    return text if len(text) <= _REASON_CHARS else text[: _REASON_CHARS - 3] + "..."


@dataclass
class BagImport:
    """What one import read and wrote."""

    bag: Path
    out: Path
    storage: str  # 'ros1', 'ros2 mcap' or 'ros2 sqlite3'
    bag_bytes: int
    messages: int  # messages read from mapped topics
    samples: dict[str, int]  # per stream path
    dropped: dict[str, int]  # out-of-order messages dropped, per topic
    seconds: float

    @property
    def mb_per_s(self) -> float:
        """Bag bytes per second of import (10^6 bytes)."""
        return self.bag_bytes / 1e6 / self.seconds if self.seconds > 0 else float("inf")


def bag_bytes(path: Path) -> int:
    """Size of a bag on disk: the .bag file, or every file of a ROS 2 bag folder."""
    return path.stat().st_size if path.is_file() else sum(p.stat().st_size for p in path.iterdir() if p.is_file())


@contextmanager
def open_bag(path: str | Path, typestore: Typestore | None = None) -> Iterator[AnyReader]:
    """An open `rosbags` reader for a ROS 1 `.bag` file or a ROS 2 bag folder; BagError if it is neither.

    `typestore` holds the definitions used when the bag carries none (default: the built-in standard messages).
    """
    path = Path(path)
    if not path.exists():
        raise BagError(path, "(bag)", "no such file or folder")
    if path.is_dir() and not (path / "metadata.yaml").is_file():
        raise BagError(path, "(bag)", "a ROS 2 bag is a folder with metadata.yaml; this folder has none")
    if path.is_file() and path.suffix != ".bag":
        raise BagError(path, "(bag)", "expected a ROS 1 .bag file or a ROS 2 bag folder (metadata.yaml + .db3/.mcap)")
    if path.is_dir():
        try:  # rosbags parses it unguarded: refuse what would crash its YAML reader
            load_yaml(path / "metadata.yaml")
        except (YamlProblem, OSError) as err:
            raise BagError(path, "metadata.yaml", str(err)) from None
    try:
        reader = AnyReader([path], default_typestore=typestore or get_typestore(BUILT_IN))
        reader.open()
    except _ROS_ERRORS as err:
        raise BagError(path, "(bag)", f"cannot be read: {_reason(err)}") from None
    try:
        yield reader
    finally:
        reader.close()


def _storage(path: Path, reader: AnyReader) -> str:
    if not reader.is2:
        return "ros1"
    return "ros2 mcap" if any(path.glob("*.mcap")) else "ros2 sqlite3"


class _Order:
    """Header stamps of one topic feeding one stream must strictly increase: raise, or drop and count."""

    def __init__(self, bag: Path, topic: str, stream: str, policy: Disorder):
        self.bag, self.topic, self.stream, self.policy = bag, topic, stream, policy
        self.last: int | None = None
        self.seen = 0
        self.dropped = 0

    def accept(self, ns: int) -> bool:
        self.seen += 1
        if self.last is None or ns > self.last:
            self.last = ns
            return True
        if self.policy == "error":
            raise DisorderError(
                self.bag,
                self.topic,
                f"header stamps out of order for {self.stream}: message {self.seen - 1} is stamped {ns / 1e9:.9f} s, "
                f"not after {self.last / 1e9:.9f} s; use --on-disorder drop (or on_disorder: drop) to drop such messages",
            )
        self.dropped += 1
        return False


@dataclass
class _Run:
    """State shared by the handlers of one import: the writer, time origin, counters, calibrations from CameraInfo."""

    bag: Path
    writer: DemonstrationWriter
    origin_ns: int
    default_policy: Disorder
    samples: dict[str, int] = field(default_factory=dict)
    first_last_s: dict[str, tuple[float, float]] = field(default_factory=dict)
    orders: list[_Order] = field(default_factory=list)
    calibrations: dict[str, CameraCalibration] = field(default_factory=dict)

    def order(self, topic: str, stream: str, source: TopicSource) -> _Order:
        order = _Order(self.bag, topic, stream, source.on_disorder or self.default_policy)
        self.orders.append(order)
        return order

    def append(self, stream: str, ns: int, **values: Any) -> None:
        t_s = (ns - self.origin_ns) / 1e9
        self.writer.append(stream, t_s, **values)
        self.samples[stream] = self.samples.get(stream, 0) + 1
        first = self.first_last_s.get(stream, (t_s, t_s))[0]
        self.first_last_s[stream] = (first, t_s)


class _ImageSink:
    """Camera or tactile frames from Image / CompressedImage messages."""

    def __init__(self, run: _Run, stream: str, source: CameraSource | TactileSource, rgb: bool):
        self.run, self.stream, self.source, self.rgb = run, stream, source, rgb
        self.order = run.order(source.topic, stream, source)
        self.shape: tuple[int, ...] | None = None

    def __call__(self, msg: Any, msgtype: str) -> None:
        ns = stamp_ns(msg.header)
        if not self.order.accept(ns):
            return
        image = decode_image(msg, msgtype, rgb=self.rgb, bag=self.run.bag, topic=self.source.topic)
        if self.shape is None:
            self.shape = image.shape
            if isinstance(self.source, TactileSource) and self.source.reference_first_frame:
                self.run.writer.set_reference(self.stream, image)
        elif image.shape != self.shape:
            raise BagError(
                self.run.bag,
                self.source.topic,
                f"image shape changed from {self.shape} to {image.shape} "
                f"at stamp {ns / 1e9:.9f} s; a stream keeps one size",
            )
        self.run.append(self.stream, ns, frames=image)


class _ReferenceSink:
    """The no-contact reference of a tactile stream: the first message of its reference topic."""

    def __init__(self, run: _Run, stream: str, topic: str):
        self.run, self.stream, self.topic, self.done = run, stream, topic, False

    def __call__(self, msg: Any, msgtype: str) -> None:
        if not self.done:
            self.run.writer.set_reference(
                self.stream, decode_image(msg, msgtype, rgb=False, bag=self.run.bag, topic=self.topic)
            )
            self.done = True


class _CameraInfoSink:
    """Intrinsics of a camera: the first CameraInfo message, with the pose from the mapping."""

    def __init__(self, run: _Run, name: str, source: CameraSource):
        self.run, self.name, self.source = run, name, source

    def __call__(self, msg: Any, msgtype: str) -> None:
        if self.name not in self.run.calibrations:
            self.run.calibrations[self.name] = calibration_from_info(msg, self.source.table_from_camera)


class _FramedSink:
    """A stream with a `frame` attribute: the mapping's, else the first accepted message's header frame_id.

    With a `field` reader, the value and the header that stamps it come from a field inside the message.
    """

    def __init__(self, run: _Run, stream: str, source: WrenchSource | PoseSource, field: FieldReader | None):
        self.run, self.stream, self.source, self.field = run, stream, source, field
        self.order = run.order(source.topic, stream, source)
        self.frame_set = False

    def _sample(self, header: Any, **values: Any) -> None:
        ns = stamp_ns(header)
        if not self.order.accept(ns):
            return
        if not self.frame_set:
            frame = self.source.frame or header.frame_id.lstrip("/")
            if frame:
                self.run.writer.set_attr(self.stream, "frame", frame)
            self.frame_set = True
        self.run.append(self.stream, ns, **values)


class _WrenchSink(_FramedSink):
    """WrenchStamped, or a field read as a wrench."""

    def __call__(self, msg: Any, msgtype: str) -> None:
        header, wrench = self.field.read(msg) if self.field else (msg.header, wrench_array(msg.wrench))
        self._sample(header, wrench=wrench)


class _PoseSink(_FramedSink):
    """PoseStamped, a field read as a pose, or from TF the one transform `parent` -> `child` (leading '/' of ROS 1
    frame names ignored)."""

    def __init__(self, run: _Run, stream: str, source: PoseSource, field: FieldReader | None):
        super().__init__(run, stream, source, field)
        self.pairs_seen: set[tuple[str, str]] = set()

    def __call__(self, msg: Any, msgtype: str) -> None:
        if self.field is not None:
            header, pose = self.field.read(msg)
            self._sample(header, pose=pose)
        elif msgtype == POSE:
            self._sample(msg.header, pose=pose_array(msg.pose.position, msg.pose.orientation))
        else:
            for tf in msg.transforms:
                pair = (tf.header.frame_id.lstrip("/"), tf.child_frame_id.lstrip("/"))
                if pair == (self.source.parent, self.source.child):
                    self._sample(tf.header, pose=pose_array(tf.transform.translation, tf.transform.rotation))
                elif len(self.pairs_seen) < 64:
                    self.pairs_seen.add(pair)


class _SampleHold:
    """Pairs each measured width with the latest command stamped at or before it (the first command before any).

    A measured sample waits until a later-stamped command arrives (or the bag ends), so topics may interleave freely.
    """

    def __init__(self) -> None:
        self.commands: deque[tuple[int, float]] = deque()
        self.pending: deque[tuple[int, float]] = deque()

    def command(self, ns: int, width: float) -> list[tuple[int, float, float]]:
        self.commands.append((ns, width))
        return self._resolve(final=False)

    def measured(self, ns: int, width: float) -> list[tuple[int, float, float]]:
        self.pending.append((ns, width))
        return self._resolve(final=False)

    def finish(self) -> list[tuple[int, float, float]]:
        return self._resolve(final=True)

    def _resolve(self, final: bool) -> list[tuple[int, float, float]]:
        out = []
        while self.pending and self.commands:
            ns, width = self.pending[0]
            if not final and self.commands[-1][0] <= ns:
                break  # a later command stamped at or before ns may still come
            while len(self.commands) > 1 and self.commands[1][0] <= ns:
                self.commands.popleft()
            out.append((ns, width, self.commands[0][1]))
            self.pending.popleft()
        return out


class _GripperSink:
    """Measured width from one JointState topic; command width from another (or the same) or, if none, the measured."""

    def __init__(self, run: _Run, stream: str, source: GripperSource):
        self.run, self.stream, self.source = run, stream, source
        self.order = run.order(source.topic, stream, source)
        self.hold = _SampleHold() if source.command else None
        self.command_order = run.order(source.command.topic, f"{stream} (command)", source) if source.command else None

    def measured(self, msg: Any, msgtype: str) -> None:
        ns = stamp_ns(msg.header)
        if not self.order.accept(ns):
            return
        width = joint_width(msg, self.source.joints, self.source.scale, bag=self.run.bag, topic=self.source.topic)
        self._write([(ns, width, width)] if self.hold is None else self.hold.measured(ns, width))

    def command(self, msg: Any, msgtype: str) -> None:
        ns = stamp_ns(msg.header)
        if self.command_order.accept(ns):
            cmd = self.source.command
            self._write(
                self.hold.command(ns, joint_width(msg, cmd.joints, cmd.scale, bag=self.run.bag, topic=cmd.topic))
            )

    def finish(self) -> None:
        if self.hold is None:
            return
        if self.hold.pending and not self.hold.commands:
            raise MissingTopicError(
                self.run.bag, self.source.command.topic, f"no usable command message for {self.stream}"
            )
        self._write(self.hold.finish())

    def _write(self, rows: list[tuple[int, float, float]]) -> None:
        for ns, width, command in rows:
            self.run.append(self.stream, ns, width_m=width, command_width_m=command)


def _check_topics(bag: Path, reader: AnyReader, mapping: BagMapping) -> dict[str, str]:
    """Message type of every mapped topic; MissingTopicError / MessageTypeError naming the topic otherwise."""
    topics = reader.topics
    wanted: list[tuple[str, str, str]] = []  # (topic, role, stream path)
    for path, source in mapping.sources().items():
        wanted.append((source.topic, path.split("/")[0], path))
        for role in ("info_topic", "reference_topic"):
            if getattr(source, role, None):
                wanted.append((getattr(source, role), role, path))
        if isinstance(source, GripperSource) and source.command is not None:
            wanted.append((source.command.topic, "command", path))
    missing = sorted({t for t, _, _ in wanted if t not in topics or topics[t].msgcount == 0})
    if missing:
        have = ", ".join(f"{t} ({topics[t].msgcount} msgs)" for t in sorted(topics)) or "none"
        raise MissingTopicError(
            bag, ", ".join(missing), f"mapped but not in the bag or without messages; the bag has: {have}"
        )
    types: dict[str, str] = {}
    sources = mapping.sources()
    for topic, role, path in wanted:
        msgtype = topics[topic].msgtype
        accepted = ACCEPTED_TYPES[role]
        fielded = isinstance(sources[path], FieldSource)  # FieldSources read no auxiliary topic
        if msgtype is None or (msgtype not in accepted and not (fielded and sources[path].field)):
            got = short_type(msgtype) if msgtype else "several message types"
            hint = "; or give 'field' to read a field inside the message" if fielded else ""
            raise MessageTypeError(
                bag,
                topic,
                f"mapped as {role} of {path}: expected {' or '.join(short_type(a) for a in accepted)}, got {got}{hint}",
            )
        types[topic] = msgtype
    for path, source in sources.items():
        if (
            isinstance(source, PoseSource)
            and source.field is None
            and (types[source.topic] == TF) != (source.parent is not None)
        ):
            need = (
                "give 'parent' and 'child' to pick a transform"
                if source.parent is None
                else "'parent'/'child' apply to TF topics only"
            )
            raise MessageTypeError(bag, source.topic, f"{path} reads a {short_type(types[source.topic])} topic: {need}")
    unmapped = sorted(set(topics) - mapping.topics() - set(mapping.ignore_topics))
    if unmapped:
        listed = ", ".join(f"{t} ({short_type(topics[t].msgtype or '?')})" for t in unmapped)
        warnings.warn(BagWarning(f"{bag}: topics not in the mapping, skipped: {listed}"), stacklevel=3)
    return types


def _field_readers(
    bag: Path,
    reader: AnyReader,
    mapping: BagMapping,
    types: dict[str, str],
    definitions: Typestore,
    msg_dir: Path | None,
) -> dict[str, FieldReader]:
    """Check every mapped topic's type is defined, and resolve each `field`.

    A ROS 2 bag's missing definitions are taken from `definitions` (the built-in standard messages and `msg_dir`);
    a ROS 1 bag's are its own. MessageTypeError naming the topic: a type without definition, or a field path that
    does not fit its type.
    """
    if reader.is2:
        complete(reader.typestore, definitions, sorted(set(types.values())))
    for topic, msgtype in types.items():
        missing = undefined_types(reader.typestore, msgtype)
        if missing:
            names = ", ".join(short_type(m) for m in missing)
            which = "has" if len(missing) == 1 else "have"
            what = "has no definition" if missing == [msgtype] else f"uses {names}, which {which} no definition"
            files = ", ".join(f"{m}.msg" for m in missing)
            if not reader.is2:
                where = "the bag's own definitions lack it (a ROS 1 bag is read with the definitions it carries)"
            elif msg_dir:
                where = f"not in the bag nor in --msg-dir {msg_dir}; add {files} there"
            else:
                where = f"the bag carries none; give --msg-dir DIR holding {files}"
            raise MessageTypeError(bag, topic, f"message type {short_type(msgtype)} {what}: {where}")
    readers: dict[str, FieldReader] = {}
    for path, source in mapping.sources().items():
        if isinstance(source, FieldSource) and source.field is not None:
            readers[path] = resolve_field(
                reader.typestore.fielddefs,
                types[source.topic],
                source.field,
                "wrench" if path.startswith("wrench/") else "pose",
                source.layout,
                bag=bag,
                topic=source.topic,
                stream=path,
            )
    return readers


def _handlers(
    run: _Run, mapping: BagMapping, fields: dict[str, FieldReader]
) -> tuple[dict[str, list[Callable[[Any, str], None]]], list[Any]]:
    """Handlers per topic (a topic may feed several streams), and the sinks to check or finish at the end."""
    handlers: dict[str, list[Callable[[Any, str], None]]] = {}
    sinks: list[Any] = []

    def on(topic: str, handler: Callable[[Any, str], None]) -> None:
        handlers.setdefault(topic, []).append(handler)

    for path, source in mapping.sources().items():
        group, name = path.split("/", 1)
        if group in ("camera", "tactile"):
            sink = _ImageSink(run, path, source, rgb=group == "camera")
            on(source.topic, sink)
            if isinstance(source, CameraSource) and source.info_topic:
                on(source.info_topic, _CameraInfoSink(run, name, source))
            if isinstance(source, TactileSource) and source.reference_topic:
                on(source.reference_topic, _ReferenceSink(run, path, source.reference_topic))
        elif group == "wrench":
            sink = _WrenchSink(run, path, source, fields.get(path))
            on(source.topic, sink)
        elif group == "gripper":
            sink = _GripperSink(run, path, source)
            on(source.topic, sink.measured)
            if source.command is not None:
                on(source.command.topic, sink.command)
        else:
            sink = _PoseSink(run, path, source, fields.get(path))
            on(source.topic, sink)
        sinks.append(sink)
    return handlers, sinks


def _meta(mapping: BagMapping, run: _Run, storage: str) -> DemonstrationMeta:
    rates = {}
    for path, source in mapping.sources().items():
        first, last = run.first_last_s[path]
        n = run.samples[path]
        if source.rate_hz is not None:
            rates[path] = source.rate_hz
        elif n > 1 and last > first:
            rates[path] = (n - 1) / (last - first)
    cameras = {name: src.calibration for name, src in mapping.camera.items() if src.calibration is not None}
    return DemonstrationMeta(
        task=mapping.task,
        task_description=mapping.task_description,
        object_descriptions=mapping.object_descriptions,
        scene=load_scene(mapping.scene) if mapping.scene is not None else None,
        robots=mapping.robot_names(),
        rates_hz=rates,
        cameras={**cameras, **run.calibrations},
        sensors={path: src.sensor for path, src in mapping.sources().items() if src.sensor},
        source=f"{storage} bag",
    )


def import_bag(
    bag: str | Path,
    mapping: BagMapping | str | Path,
    out: str | Path,
    *,
    on_disorder: Disorder = "error",
    msg_dir: str | Path | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> BagImport:
    """Read the mapped topics of `bag` into the demonstration file `out` (written atomically).

    `on_disorder` is the policy for header stamps that do not increase ('error' or 'drop'; a stream's own
    `on_disorder` wins). `msg_dir`: a folder of `<package>/msg/<Name>.msg` files defining the message types a ROS 2
    bag does not (custom types in a bag recorded without definitions; a ROS 1 bag defines all its types).
    `progress(read, total)` is called now and then with the messages read so far and the number of messages on
    mapped topics.
    Unmapped topics and dropped messages give a BagWarning naming the topic.
    """
    bag, out = Path(bag), Path(out)
    if not isinstance(mapping, BagMapping):
        mapping = load_mapping(mapping)
    if mapping.scene is not None:
        load_scene(mapping.scene)  # fail before reading the bag
    msg_dir = None if msg_dir is None else Path(msg_dir)
    definitions = typestore_with(msg_dir_types(msg_dir)) if msg_dir is not None else get_typestore(BUILT_IN)
    start = time.perf_counter()
    with open_bag(bag, definitions) as reader:
        types = _check_topics(bag, reader, mapping)
        fields = _field_readers(bag, reader, mapping, types, definitions, msg_dir)
        storage = _storage(bag, reader)
        origin = reader.start_time if mapping.time_origin == "bag_start" else 0
        connections = [c for c in reader.connections if c.topic in types]
        expected = sum(reader.topics[t].msgcount for t in types)
        total = 0
        placeholder = DemonstrationMeta(task=mapping.task)
        with DemonstrationWriter(out, placeholder) as writer:
            run = _Run(bag, writer, origin, on_disorder)
            handlers, sinks = _handlers(run, mapping, fields)
            try:
                for connection, _, raw in reader.messages(connections=connections):
                    msg = reader.deserialize(raw, connection.msgtype)
                    for handler in handlers[connection.topic]:
                        handler(msg, connection.msgtype)
                    total += 1
                    if progress is not None and total % _PROGRESS_EVERY == 0:
                        progress(total, expected)
            except _ROS_ERRORS as err:
                raise BagError(bag, "(bag)", f"cannot be read after {total} messages: {_reason(err)}") from None
            for sink in sinks:
                if isinstance(sink, _GripperSink):
                    sink.finish()
            _require_samples(bag, run, mapping, sinks)
            writer.meta = _meta(mapping, run, storage)
    if progress is not None:
        progress(total, expected)
    dropped: dict[str, int] = {}
    for order in run.orders:
        if order.dropped:
            dropped[order.topic] = dropped.get(order.topic, 0) + order.dropped
            warnings.warn(
                BagWarning(
                    f"{bag}: topic {order.topic}: dropped {order.dropped} of {order.seen} messages of "
                    f"{order.stream} whose header stamps did not increase"
                ),
                stacklevel=2,
            )
    return BagImport(
        bag=bag,
        out=out,
        storage=storage,
        bag_bytes=bag_bytes(bag),
        messages=total,
        samples=dict(run.samples),
        dropped=dropped,
        seconds=time.perf_counter() - start,
    )


def _require_samples(bag: Path, run: _Run, mapping: BagMapping, sinks: list[Any]) -> None:
    """Every mapped stream got at least one sample (a TF topic may lack the asked transform)."""
    for sink in sinks:
        if run.samples.get(sink.stream):
            continue
        if isinstance(sink, _PoseSink) and sink.source.parent is not None:
            seen = ", ".join(f"{p}->{c}" for p, c in sorted(sink.pairs_seen)) or "none"
            raise MissingTopicError(
                bag,
                sink.source.topic,
                f"no transform {sink.source.parent}->{sink.source.child} for {sink.stream}; transforms seen: {seen}",
            )
        raise MissingTopicError(bag, sink.source.topic, f"no message kept for {sink.stream}")
    for name, source in mapping.camera.items():
        if source.info_topic and name not in run.calibrations:
            raise MissingTopicError(bag, source.info_topic, f"no CameraInfo for camera/{name}")
