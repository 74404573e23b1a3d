"""Custom message types from a folder of .msg files, and the definitions a type still lacks."""

from __future__ import annotations

import pytest
from rosbags.typesys import Stores, get_typestore

from lemmo.interop.rosbag import DefinitionError
from lemmo.interop.rosbag.definitions import complete, msg_dir_types, typestore_with, undefined_types


def _msg(root, name, text):
    path = root / f"{name}.msg"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def test_msg_files_anywhere_in_a_package_tree_are_named_by_package_and_file(tmp_path):
    _msg(tmp_path / "src" / "franka_ros2" / "franka_msgs" / "msg", "Errors", "bool cartesian_reflex\n")
    _msg(tmp_path / "lab_msgs" / "msg", "Pad", "std_msgs/Header header\nErrors errors\nfloat64[6] wrench\n")
    _msg(tmp_path / "lab_msgs" / "srv_like", "Ignored", "this is not in a msg folder\n")
    types = msg_dir_types(tmp_path)
    assert sorted(types) == ["franka_msgs/msg/Errors", "lab_msgs/msg/Pad"]
    assert dict(types["lab_msgs/msg/Pad"][1])["errors"][1] == "lab_msgs/msg/Errors"  # relative to its package


def test_a_type_lacking_a_nested_definition_names_it_until_a_store_that_has_it_completes_it(tmp_path):
    _msg(tmp_path / "franka_msgs" / "msg", "State", "std_msgs/Header header\nErrors current_errors\n")
    store = typestore_with(msg_dir_types(tmp_path))
    assert undefined_types(store, "franka_msgs/msg/State") == ["franka_msgs/msg/Errors"]
    assert undefined_types(store, "geometry_msgs/msg/WrenchStamped") == []
    _msg(tmp_path / "franka_msgs" / "msg", "Errors", "bool cartesian_reflex\n")
    complete(store, typestore_with(msg_dir_types(tmp_path)), ["franka_msgs/msg/State"])
    assert undefined_types(store, "franka_msgs/msg/State") == []


def test_a_msg_dir_definition_of_a_standard_type_wins_over_the_built_in_one(tmp_path):
    _msg(tmp_path / "std_msgs" / "msg", "ColorRGBA", "float64 r\nfloat64 g\nfloat64 b\n")
    assert [n for n, _ in typestore_with(msg_dir_types(tmp_path)).fielddefs["std_msgs/msg/ColorRGBA"][1]] == [
        "r",
        "g",
        "b",
    ]
    assert len(get_typestore(Stores.LATEST).fielddefs["std_msgs/msg/ColorRGBA"][1]) == 4


def test_bad_msg_folders_are_named(tmp_path):
    with pytest.raises(DefinitionError, match="no such folder"):
        msg_dir_types(tmp_path / "absent")
    with pytest.raises(DefinitionError, match=r"no \.msg file in a <package>/msg/ folder"):
        msg_dir_types(tmp_path)
    bad = _msg(tmp_path / "a" / "lab_msgs" / "msg", "Broken", "float64[ x\n")
    with pytest.raises(DefinitionError, match=rf"{bad}: not a valid \.msg definition of lab_msgs/msg/Broken"):
        msg_dir_types(tmp_path / "a")
    _msg(tmp_path / "b" / "one" / "lab_msgs" / "msg", "Pad", "float64 x\n")
    twin = _msg(tmp_path / "b" / "two" / "lab_msgs" / "msg", "Pad", "float32 x\n")
    with pytest.raises(DefinitionError, match=rf"{twin}: defines lab_msgs/msg/Pad differently from .*one"):
        msg_dir_types(tmp_path / "b")
