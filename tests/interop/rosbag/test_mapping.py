"""Mapping files: what they must say, and errors that name the file and the field."""

from __future__ import annotations

import pytest

from lemmo.interop.rosbag import BagMapping, MappingError, load_mapping, mapping_from_dict, save_mapping

MINIMAL = """
task: cable
wrench:
  leader: {topic: /ft}
"""


def _write(tmp_path, text):
    path = tmp_path / "map.yaml"
    path.write_text(text)
    return path


def test_a_minimal_mapping_has_franka_defaults_and_names_its_robots(tmp_path):
    mapping = load_mapping(_write(tmp_path, MINIMAL + "gripper:\n  follower: {topic: /joints}\n"))
    assert mapping.gripper["follower"].joints == ["panda_finger_joint1", "panda_finger_joint2"]
    assert mapping.gripper["follower"].command is None
    assert mapping.robot_names() == ["leader", "follower"]
    assert mapping.topics() == {"/ft", "/joints"}


def test_a_relative_scene_path_is_read_from_the_mapping_folder(tmp_path):
    mapping = load_mapping(_write(tmp_path, MINIMAL + "scene: scenes/cable.yaml\n"))
    assert mapping.scene == tmp_path / "scenes" / "cable.yaml"


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ("wrench:\n  leader: {topic: /ft}\n", "task: Field required"),
        (
            MINIMAL + "tactile:\n  leader: {topic: /tac}\n",
            "tactile: tactile stream 'leader' must be named '<robot>/<finger>'",
        ),
        (
            MINIMAL + "camera:\n  top: {topic: /c, info_topic: /ci}\n",
            "camera.top: 'info_topic' and 'table_from_camera'",
        ),
        (
            MINIMAL + "ee_pose:\n  leader: {topic: /tf, parent: world}\n",
            "ee_pose.leader: 'parent' and 'child' go together",
        ),
        (MINIMAL + "wrench_frame: x\n", "wrench_frame: Extra inputs are not permitted"),
        ("task: cable\n", "maps no topic"),
        (MINIMAL + "time_origin: first\n", "time_origin: Input should be 'stamp' or 'bag_start'"),
        ("task: t\nwrench:\n  leader: {topic: /s, field: 'a..b'}\n", "wrench.leader.field: 'a..b' is not a field path"),
        ("task: t\nwrench:\n  leader: {topic: /s, layout: wrench6}\n", "wrench.leader: 'layout' says how to read"),
        (
            "task: t\nwrench:\n  leader: {topic: /s, field: O_T_EE, layout: column_major_4x4}\n",
            "wrench.leader.layout: Input should be 'wrench6'",
        ),
        (
            "task: t\nee_pose:\n  leader: {topic: /s, field: O_F_ext_hat_K, layout: wrench6}\n",
            "ee_pose.leader.layout: Input should be 'column_major_4x4'",
        ),
        (
            "task: t\nee_pose:\n  leader: {topic: /tf, field: 'transforms[0]', parent: a, child: b}\n",
            "ee_pose.leader: give either 'parent'/'child' (a TF topic) or 'field', not both",
        ),
    ],
)
def test_bad_mappings_name_the_file_and_the_field(tmp_path, text, field):
    path = _write(tmp_path, text)
    with pytest.raises(MappingError, match=str(path)) as err:
        load_mapping(path)
    assert field in str(err.value)


def test_a_file_that_is_not_yaml_or_not_there_is_named(tmp_path):
    with pytest.raises(MappingError, match="not valid YAML"):
        load_mapping(_write(tmp_path, "task: [unclosed\n"))
    with pytest.raises(MappingError, match="no such file"):
        load_mapping(tmp_path / "absent.yaml")


def test_a_saved_mapping_loads_back_equal(tmp_path):
    mapping = mapping_from_dict(
        {
            "task": "cap",
            "object_descriptions": {"cap": "a red cap"},
            "camera": {
                "top": {
                    "topic": "/c",
                    "info_topic": "/ci",
                    "table_from_camera": [[1, 0, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
                }
            },
            "gripper": {"leader": {"topic": "/j", "command": {"topic": "/cmd", "joints": ["a"], "scale": 0.5}}},
            "wrench": {"leader": {"topic": "/s", "field": "O_F_ext_hat_K", "layout": "wrench6"}},
            "ee_pose": {"leader": {"topic": "/tf", "field": "transforms[0].transform", "frame": "world"}},
        }
    )
    assert load_mapping(save_mapping(mapping, tmp_path / "m.yaml")) == mapping
    assert isinstance(mapping, BagMapping)
