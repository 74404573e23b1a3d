"""Field paths: resolved against a message type's definition before any message is read, errors naming the field."""

from __future__ import annotations

from pathlib import Path

import pytest
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from lemmo.interop.rosbag import MessageTypeError
from lemmo.interop.rosbag.fields import Step, parse_field, resolve_field

STORE = get_typestore(Stores.ROS2_HUMBLE)
STORE.register(
    get_types_from_msg("float64[6] wrench\nfloat64[] values\nstring name\nfloat64 mass_kg\n", "lab_msgs/msg/Bare")
)
STORE.register(get_types_from_msg("std_msgs/Header header\nBare bare\nBare[2] pair\n", "lab_msgs/msg/Outer"))


STREAM = {"wrench": "wrench/leader", "pose": "ee_pose/leader"}


def _resolve(msgtype, path, kind="wrench", layout=None):
    return resolve_field(
        STORE.fielddefs, msgtype, path, kind, layout, bag=Path("x.bag"), topic="/t", stream=STREAM[kind]
    )


def test_a_path_is_names_joined_by_dots_each_with_an_optional_index():
    assert parse_field("transforms[0].transform") == [Step("transforms", 0), Step("transform")]
    assert parse_field("O_T_EE") == [Step("O_T_EE")]
    for bad in ("a..b", "a[x]", "a[0][1]", ".a", "a.", "0a", "a b"):
        with pytest.raises(ValueError, match="is not a field path"):
            parse_field(bad)


def test_the_value_is_stamped_by_the_nearest_header_at_or_above_the_field():
    assert _resolve("geometry_msgs/msg/WrenchStamped", "wrench").header_depth == 0
    assert _resolve("tf2_msgs/msg/TFMessage", "transforms[0]", kind="pose").header_depth == 1
    assert _resolve("tf2_msgs/msg/TFMessage", "transforms[0].transform", kind="pose").header_depth == 1
    assert _resolve("lab_msgs/msg/Outer", "pair[1].wrench").header_depth == 0


def test_a_plain_array_takes_the_layout_of_its_stream():
    assert _resolve("lab_msgs/msg/Outer", "bare.wrench").layout == "wrench6"
    assert _resolve("lab_msgs/msg/Outer", "bare.values", kind="pose").layout == "column_major_4x4"  # length: later
    assert _resolve("geometry_msgs/msg/PoseStamped", "pose", kind="pose").layout is None  # a message needs none


@pytest.mark.parametrize(
    ("msgtype", "path", "kind", "layout", "problem"),
    [
        ("lab_msgs/msg/Outer", "bare.force", "wrench", None, "lab_msgs/Bare has no field 'force'; its fields: wrench,"),
        ("lab_msgs/msg/Outer", "bare[0]", "wrench", None, "'bare' is a lab_msgs/Bare, not an array"),
        ("lab_msgs/msg/Outer", "pair[2]", "wrench", None, "'pair' is a lab_msgs/Bare[2]; index 2 is out of range"),
        ("lab_msgs/msg/Outer", "pair", "wrench", None, "it is a lab_msgs/Bare[2]; wrench/leader reads a"),
        ("lab_msgs/msg/Outer", "bare.mass_kg.x", "wrench", None, "'mass_kg' is a float64, not a message"),
        ("lab_msgs/msg/Outer", "bare.mass_kg", "wrench", None, "it is a float64; wrench/leader reads a"),
        ("lab_msgs/msg/Outer", "bare.name", "wrench", None, "it is a string; wrench/leader reads"),
        (
            "lab_msgs/msg/Outer",
            "header",
            "pose",
            None,
            "it is a std_msgs/Header; ee_pose/leader reads a geometry_msgs/Pose",
        ),
        ("lab_msgs/msg/Bare", "wrench", "wrench", None, "no std_msgs/Header on the way to it"),
        ("lab_msgs/msg/Outer", "bare.wrench", "pose", None, "float64[6]; layout column_major_4x4 expects 16 values"),
        (
            "geometry_msgs/msg/WrenchStamped",
            "wrench",
            "wrench",
            "wrench6",
            "it is a geometry_msgs/Wrench; 'layout' applies to plain arrays only",
        ),
    ],
)
def test_a_field_that_does_not_fit_is_named_with_what_was_expected(msgtype, path, kind, layout, problem):
    with pytest.raises(MessageTypeError, match=r"^x\.bag: /t: field ") as err:
        _resolve(msgtype, path, kind, layout)
    assert problem in str(err.value)
