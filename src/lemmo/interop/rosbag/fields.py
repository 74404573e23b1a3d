"""A field inside a message, named by a dotted path (`O_T_EE`, `o_t_ee.pose`, `transforms[0].transform`).

The path is resolved once against the message type's definition, so a bad path fails before any message is read
and the error lists the fields the type has. `FieldReader.read` then takes, from each message, the value and the
header that stamps it: the header of the field itself when it is a stamped message, else the nearest one above it.

A wrench is read from a Wrench or WrenchStamped field, or from a plain 6-vector `[fx, fy, fz, tx, ty, tz]`
(layout `wrench6`); a pose from a Pose, PoseStamped, Transform or TransformStamped field, or from a plain 16-vector
holding a 4x4 homogeneous transform column by column (layout `column_major_4x4`, libfranka's O_T_EE).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from rosbags.typesys.base import Nodetype

from lemmo.interop.rosbag.errors import BagError, MessageTypeError
from lemmo.interop.rosbag.messages import HEADER, pose_array, pose_from_column_major, short_type, stamp_ns, wrench_array

Kind = Literal["wrench", "pose"]
Layout = Literal["wrench6", "column_major_4x4"]
LAYOUT_VALUES: dict[str, int] = {"wrench6": 6, "column_major_4x4": 16}
LAYOUT_MEANING = {"wrench6": "[fx, fy, fz, tx, ty, tz]", "column_major_4x4": "a 4x4 pose matrix, column by column"}
DEFAULT_LAYOUT: dict[Kind, Layout] = {"wrench": "wrench6", "pose": "column_major_4x4"}
NUMERIC = {"float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64"}
FIELD_PATH = re.compile(r"[A-Za-z_]\w*(\[\d+\])?(\.[A-Za-z_]\w*(\[\d+\])?)*")

MESSAGE_VALUES: dict[Kind, dict[str, Callable[[Any], np.ndarray]]] = {
    "wrench": {
        "geometry_msgs/msg/Wrench": wrench_array,
        "geometry_msgs/msg/WrenchStamped": lambda m: wrench_array(m.wrench),
    },
    "pose": {
        "geometry_msgs/msg/Pose": lambda m: pose_array(m.position, m.orientation),
        "geometry_msgs/msg/PoseStamped": lambda m: pose_array(m.pose.position, m.pose.orientation),
        "geometry_msgs/msg/Transform": lambda m: pose_array(m.translation, m.rotation),
        "geometry_msgs/msg/TransformStamped": lambda m: pose_array(m.transform.translation, m.transform.rotation),
    },
}

Fielddefs = dict[str, tuple[list[Any], list[tuple[str, Any]]]]


@dataclass(frozen=True)
class Step:
    """One element of a field path: a field name, and an index when the field is an array of messages."""

    name: str
    index: int | None = None


def parse_field(path: str) -> list[Step]:
    """'transforms[0].transform' -> [Step('transforms', 0), Step('transform')]; ValueError if it is no path."""
    if not FIELD_PATH.fullmatch(path):
        raise ValueError(
            f"'{path}' is not a field path; expected field names joined by '.', each with an optional [index], "
            "e.g. 'O_T_EE', 'o_t_ee.pose' or 'transforms[0].transform'"
        )
    steps = []
    for part in path.split("."):
        name, _, index = part.partition("[")
        steps.append(Step(name, int(index[:-1]) if index else None))
    return steps


@dataclass(frozen=True)
class FieldReader:
    """Reads one field of each message of a topic as a wrench (6,) or a pose (7,), with the header that stamps it."""

    bag: Path
    topic: str
    path: str
    steps: tuple[Step, ...]
    header_depth: int  # 0: the message's own header; k: the header of the value reached after step k
    message_value: Callable[[Any], np.ndarray] | None  # a message field; None: a plain array in `layout`
    layout: Layout | None

    def read(self, msg: Any) -> tuple[Any, np.ndarray]:
        """(header, value) of one message; BagError naming the field when an array is too short."""
        value, header = msg, msg.header if self.header_depth == 0 else None
        for depth, step in enumerate(self.steps, 1):
            value = getattr(value, step.name)
            if step.index is not None:
                if step.index >= len(value):
                    where = "a message" if header is None else f"the message stamped {stamp_ns(header) / 1e9:.9f} s"
                    raise BagError(
                        self.bag,
                        self.topic,
                        f"field '{self.path}': '{step.name}' has {len(value)} elements in {where}, "
                        f"no index {step.index}",
                    )
                value = value[step.index]
            if depth == self.header_depth:
                header = value.header
        if self.message_value is not None:
            return header, self.message_value(value)
        return header, self._plain(np.asarray(value, dtype=np.float64), header)

    def _plain(self, values: np.ndarray, header: Any) -> np.ndarray:
        need = LAYOUT_VALUES[self.layout]
        stamp = f"{stamp_ns(header) / 1e9:.9f} s"
        if values.shape != (need,):
            raise BagError(
                self.bag,
                self.topic,
                f"field '{self.path}' has {values.size} values in the message stamped {stamp}; "
                f"layout {self.layout} expects {need} ({LAYOUT_MEANING[self.layout]})",
            )
        if self.layout == "wrench6":
            return values
        try:
            return pose_from_column_major(values)
        except ValueError as err:
            raise BagError(self.bag, self.topic, f"field '{self.path}' in the message stamped {stamp}: {err}") from None


def _has_header(fielddefs: Fielddefs, msgtype: str) -> bool:
    return any(name == "header" and node == (Nodetype.NAME, HEADER) for name, node in fielddefs[msgtype][1])


def _describe(node: tuple[Any, Any]) -> str:
    """A field's type as a .msg file writes it: 'float64', 'float64[16]', 'float64[]', 'geometry_msgs/Pose'."""
    kind, detail = node
    if kind == Nodetype.BASE:
        return detail[0]
    if kind == Nodetype.NAME:
        return short_type(detail)
    element, count = detail
    return f"{_describe(element)}[{count if kind == Nodetype.ARRAY and count else ''}]"


def resolve_field(
    fielddefs: Fielddefs,
    msgtype: str,
    path: str,
    kind: Kind,
    layout: Layout | None,
    *,
    bag: Path,
    topic: str,
    stream: str,
) -> FieldReader:
    """The reader of `path` inside `msgtype` for a wrench or pose stream; MessageTypeError naming what is wrong."""

    def fail(problem: str) -> MessageTypeError:
        return MessageTypeError(bag, topic, f"field '{path}' of {short_type(msgtype)} for {stream}: {problem}")

    steps = parse_field(path)
    header_depth = 0 if _has_header(fielddefs, msgtype) else None
    current: str | None = msgtype  # message type reached so far; None once the path reached a non-message
    node: tuple[Any, Any] = (Nodetype.NAME, msgtype)
    for depth, step in enumerate(steps, 1):
        if current is None:
            raise fail(f"'{steps[depth - 2].name}' is a {_describe(node)}, not a message; it has no '{step.name}'")
        fields = dict(fielddefs[current][1])
        if step.name not in fields:
            raise fail(f"{short_type(current)} has no field '{step.name}'; its fields: {', '.join(fields)}")
        node = fields[step.name]
        if step.index is not None:
            if node[0] not in (Nodetype.ARRAY, Nodetype.SEQUENCE):
                raise fail(f"'{step.name}' is a {_describe(node)}, not an array; it takes no [{step.index}]")
            element, count = node[1]
            if node[0] == Nodetype.ARRAY and step.index >= count:
                raise fail(f"'{step.name}' is a {_describe(node)}; index {step.index} is out of range")
            node = element
        current = node[1] if node[0] == Nodetype.NAME else None
        if current is not None and _has_header(fielddefs, current):
            header_depth = depth
    if header_depth is None:
        raise fail(
            "no std_msgs/Header on the way to it (lemmo takes time from header stamps); "
            f"{short_type(msgtype)} has fields {', '.join(name for name, _ in fielddefs[msgtype][1])}"
        )
    wanted = " or ".join(short_type(t) for t in MESSAGE_VALUES[kind])
    need = LAYOUT_VALUES[DEFAULT_LAYOUT[kind]]
    expected = f"{stream} reads a {wanted} field or a plain array of {need} numbers"
    if current is not None:
        if current not in MESSAGE_VALUES[kind]:
            raise fail(f"it is a {short_type(current)}; {expected}")
        if layout is not None:
            raise fail(f"it is a {short_type(current)}; 'layout' applies to plain arrays only")
        return FieldReader(bag, topic, path, tuple(steps), header_depth, MESSAGE_VALUES[kind][current], None)
    if node[0] not in (Nodetype.ARRAY, Nodetype.SEQUENCE) or node[1][0][0] != Nodetype.BASE:
        raise fail(f"it is a {_describe(node)}; {expected}")
    element, count = node[1]
    if element[1][0] not in NUMERIC:
        raise fail(f"it is a {_describe(node)}; {expected}")
    layout = layout or DEFAULT_LAYOUT[kind]
    if node[0] == Nodetype.ARRAY and count != LAYOUT_VALUES[layout]:
        raise fail(
            f"it is a {_describe(node)}; layout {layout} expects {LAYOUT_VALUES[layout]} values "
            f"({LAYOUT_MEANING[layout]})"
        )
    return FieldReader(bag, topic, path, tuple(steps), header_depth, None, layout)
