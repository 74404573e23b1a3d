"""Scene consistency rules beyond field types: what each task needs, and the goal order."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from lemmo.scene import Scene

CAP = {
    "task": "cap",
    "objects": [
        {"name": "bottle", "type": "bottle", "position": [0.55, 0.1, 0.0]},
        {"name": "inner", "type": "cap", "role": "inner", "position": [0.5, -0.15, 0.0], "yaw_deg": 90},
        {"name": "outer", "type": "cap", "role": "outer", "position": [0.6, -0.15, 0.0], "yaw_deg": 40},
    ],
}


def test_cap_goal_defaults_to_caps_in_file_order():
    assert Scene.model_validate(CAP).goal_order == ["inner", "outer"]


def test_outer_cap_before_inner_cap_is_refused():
    with pytest.raises(ValidationError, match="inner cap goes on first"):
        Scene.model_validate({**CAP, "goal": ["outer", "inner"]})


def test_each_task_needs_its_objects():
    with pytest.raises(ValidationError, match="exactly one object of type 'bottle'"):
        Scene.model_validate({**CAP, "objects": CAP["objects"][1:]})
    with pytest.raises(ValidationError, match="at least one object of type 'clip'"):
        Scene.model_validate({"task": "cable", "objects": [{"name": "cable", "type": "cable"}]})
    with pytest.raises(ValidationError, match="each cap role may appear once"):
        caps = [CAP["objects"][0], CAP["objects"][1], {**CAP["objects"][2], "role": "inner"}]
        Scene.model_validate({**CAP, "objects": caps})


def test_physics_overrides_must_be_known_numbers():
    scene = Scene.model_validate({**CAP, "physics": {"seed": 3, "thread_pitch_m": 0.003}})
    assert scene.physics.overrides == {"thread_pitch_m": 0.003}
    with pytest.raises(ValidationError, match="must be a finite number"):
        Scene.model_validate({**CAP, "physics": {"thread_pitch_m": "fine"}})


def test_a_scene_fixes_only_its_own_tasks_physics():
    """The physics a scene may fix are its task's (`Task.physics_ranges`), not another task's."""
    with pytest.raises(
        ValidationError, match="unknown physics parameter 'cable_diameter_m' for a cap scene; known: .*thread_pitch_m"
    ):
        Scene.model_validate({**CAP, "physics": {"cable_diameter_m": 0.006}})
    with pytest.raises(ValidationError, match="'thread_pitch_m' is 0.01 m; its documented range is 0.0025 to 0.004 m"):
        Scene.model_validate({**CAP, "physics": {"thread_pitch_m": 0.01}})


def test_cable_fixture_is_optional_and_must_be_finite():
    cable = {
        "task": "cable",
        "objects": [
            {"name": "cable", "type": "cable", "fixture_position": [0.55, -0.35, 0.02]},
            {"name": "clip1", "type": "clip", "kind": "U", "position": [0.55, -0.15, 0.0]},
        ],
    }
    assert Scene.model_validate(cable).object("cable").fixture_position == [0.55, -0.35, 0.02]
    cable["objects"][0]["fixture_position"] = [0.55, float("nan"), 0.0]
    with pytest.raises(ValidationError, match="fixture_position must be finite"):
        Scene.model_validate(cable)
