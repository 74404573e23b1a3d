"""Scene files: the documented fields load; each bad field is named with what was expected."""

from __future__ import annotations

import pytest

from lemmo.errors import SceneError
from lemmo.scene import default_scene_path, load_scene, save_scene, scene_to_yaml

ISSUE_EXAMPLE = """
version: 1
task: cable                 # cable | cap
description: free text for the planner
objects:
  - {name: cable, type: cable}
  - {name: clip1, type: clip, kind: U, position: [0.55, -0.20, 0.0], yaw_deg: 0}   # metres, table frame
  - {name: clip2, type: clip, kind: C, position: [0.55,  0.05, 0.0], yaw_deg: 10}
goal: [clip1, clip2]        # optional; default: clips in file order (cap task: caps in order)
physics: {seed: 7}          # optional; unspecified physical parameters are drawn from documented ranges
"""


def _write(tmp_path, text):
    path = tmp_path / "scene.yaml"
    path.write_text(text)
    return path


def test_the_documented_example_loads(tmp_path):
    scene = load_scene(_write(tmp_path, ISSUE_EXAMPLE))
    assert scene.task == "cable" and scene.physics.seed == 7
    assert scene.object("clip2").kind == "C" and scene.object("clip2").yaw_deg == 10
    assert scene.goal_order == ["clip1", "clip2"]


def test_round_trip_through_yaml(tmp_path):
    scene = load_scene(default_scene_path("cap"))
    path = save_scene(scene, tmp_path / "again.yaml")
    assert load_scene(path) == scene
    assert "position: [" in scene_to_yaml(scene)  # numbers inline, as people write them


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("kind: C,", "kind: X,", r"objects\[2\]\.kind: Input should be 'U' or 'C'"),
        (
            "position: [0.55,  0.05, 0.0]",
            "position: [0.55, 0.05]",
            r"objects\[2\]\.position: List should have at least 3",
        ),
        (
            "position: [0.55,  0.05, 0.0]",
            "position: [2.0, 0.05, 0.0]",
            r"objects\[2\]\.position: .*outside the reachable workspace",
        ),
        ("yaw_deg: 10}", "yaw_deg: ten}", r"objects\[2\]\.yaw_deg: Input should be a valid number"),
        ("version: 1", "version: 2", r"version: Input should be 1"),
        ("task: cable ", "task: knot ", r"task: task 'knot' is not registered; registered tasks: cable, cap, peg$"),
        ("goal: [clip1, clip2]", "goal: [clip1, clip9]", r"goal\[1\] names 'clip9', which is not an object"),
        ("goal: [clip1, clip2]", "goal: [cable]", r"goal\[0\] names 'cable' of type 'cable'; goals are clips"),
        ("name: clip2", "name: clip1", r"object names must be unique, ignoring case .*; repeated: \['clip1'\]"),
        (
            "name: clip2",
            "name: CLIP1",
            r"object names must be unique, ignoring case .*; repeated: \['CLIP1', 'clip1'\]",
        ),
        ("yaw_deg: 10}", "yaw_deg: .nan}", r"objects\[2\]\.yaw_deg: Input should be a finite number"),
        ("yaw_deg: 10}", "yaw_deg: -.inf}", r"objects\[2\]\.yaw_deg: Input should be a finite number"),
        (
            "physics: {seed: 7}",
            "physics: {seed: 7, clip_c_stiffness_n_per_m: 1000000000}",
            r"'clip_c_stiffness_n_per_m' is 1e\+09 N/m; its documented range is 3000 to 6000 N/m",
        ),
        (
            "physics: {seed: 7}",
            "physics: {seed: 7, cable_friction: true}",
            r"'cable_friction' must be a finite number, got True",
        ),
        (
            "physics: {seed: 7}",
            "physics: {seed: 7, cable_friction: [0.4, 0.5]}",
            r"'cable_friction' must be a finite number, got \[0.4, 0.5\]",
        ),
        ("physics: {seed: 7}", "physics: {seed: 7, gravity: 3}", r"physics: .*unknown physics parameter 'gravity'"),
        (
            "{name: cable, type: cable}",
            "{name: cable, type: rope}",
            r"objects\[0\] \('cable'\) has type 'rope', a cable scene takes \['cable', 'clip'\]",
        ),
        (
            "{name: cable, type: cable}",
            "{name: cable, type: cable, colour: blue}",
            r"objects\[0\]\.colour: Extra inputs",
        ),
        (
            "{name: cable, type: cable}",
            "{name: bottle, type: bottle, position: [0.5, 0, 0]}",
            r"objects\[0\] \('bottle'\) has type 'bottle'",
        ),
    ],
)
def test_bad_fields_are_named(tmp_path, old, new, message):
    assert old in ISSUE_EXAMPLE
    path = _write(tmp_path, ISSUE_EXAMPLE.replace(old, new))
    with pytest.raises(SceneError, match=message) as err:
        load_scene(path)
    assert str(path) in str(err.value)


def test_unreadable_files_are_named(tmp_path):
    with pytest.raises(SceneError, match="no such file"):
        load_scene(tmp_path / "absent.yaml")
    with pytest.raises(SceneError, match="not valid YAML"):
        load_scene(_write(tmp_path, "task: [unclosed"))
    with pytest.raises(SceneError, match="expected a mapping at the top level"):
        load_scene(_write(tmp_path, "- just\n- a list\n"))


def test_unknown_default_task_is_named():
    with pytest.raises(SceneError, match="task 'knot' is not registered"):
        default_scene_path("knot")


def test_a_scene_with_hundreds_of_bad_objects_names_the_first_and_counts_the_rest(tmp_path):
    objects = "".join("  - {name: clip, type: clip, kind: U, position: [9, 9, 9]}\n" for _ in range(300))
    path = _write(tmp_path, ISSUE_EXAMPLE.split("objects:")[0] + "objects:\n" + objects)
    with pytest.raises(SceneError) as err:
        load_scene(path)
    message = str(err.value)
    assert len(message) < 3000 and "\n" not in message and message.endswith("more"), message[-200:]
