"""A cable scene's rules: a scene that gives no fixture gets the default one the length check measures from, written
into the scene, so that the skills, the world and a saved file all use that one fixture."""

from __future__ import annotations

from lemmo.scene import scene_to_yaml
from lemmo.scene.io import scene_from_dict
from lemmo.tasks.cable.scene import FIXTURE_BEFORE_FIRST_CLIP_M, FIXTURE_HEIGHT_M, route_needed_m
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cable.world import world_spec

WITHOUT_FIXTURE = {
    "version": 1,
    "task": "cable",
    "objects": [
        {"name": "cable", "type": "cable"},
        {"name": "clip1", "type": "clip", "kind": "U", "position": [0.55, -0.15, 0.0]},
        {"name": "clip2", "type": "clip", "kind": "C", "position": [0.55, 0.10, 0.0]},
    ],
    "goal": ["clip2", "clip1"],
}


def test_a_cable_without_a_fixture_gets_the_default_before_the_first_goal_clip_written_into_the_scene():
    scene = scene_from_dict(WITHOUT_FIXTURE)
    fixture = scene.object("cable").fixture_position
    assert fixture == [0.55, 0.10 - FIXTURE_BEFORE_FIRST_CLIP_M, FIXTURE_HEIGHT_M]  # before clip2, the first goal
    assert "fixture_position" in scene_to_yaml(scene)
    assert route_needed_m(scene) > 0.45  # measured from that fixture: 0.2 m to clip2, then back over clip1


def test_the_skills_and_the_world_use_the_fixture_the_length_check_measured_from():
    scene = scene_from_dict(WITHOUT_FIXTURE)
    library = CableSkillLibrary.__new__(CableSkillLibrary)  # the fixed point needs the scene only
    library.scene, library._fixed, library._actions = scene, {}, []
    assert library.fixed_point("cable").tolist() == scene.object("cable").fixture_position
    assert list(world_spec(scene).cable.anchor_m) == scene.object("cable").fixture_position
