"""Random new-task scenes: valid, inside the workspace, well separated, mixed, and reproducible by seed."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from lemmo.tasks.cable.scene import CLIP_MIN_SPACING_M, CLIP_YAW_DEG, MAX_RANDOM_CLIPS, random_cable_scene
from lemmo.tasks.cap.scene import CAP_MIN_SPACING_M, CAP_YAW_DEG, random_cap_scene


@pytest.mark.parametrize("n_clips", range(1, MAX_RANDOM_CLIPS + 1))
def test_cable_scenes_space_clips_and_mix_kinds(n_clips):
    for seed in range(10):
        scene = random_cable_scene(seed, n_clips=n_clips)
        clips = scene.of_type("clip")
        ys = [c.position[1] for c in clips]
        assert len(clips) == n_clips
        assert np.all(np.diff(ys) >= CLIP_MIN_SPACING_M - 1e-3)
        assert all(CLIP_YAW_DEG[0] <= c.yaw_deg <= CLIP_YAW_DEG[1] for c in clips)
        if n_clips >= 2:
            assert {c.kind for c in clips} == {"U", "C"}


def test_cap_scenes_keep_objects_apart_and_caps_turned():
    for seed in range(20):
        scene = random_cap_scene(seed)
        xy = [np.array(o.position[:2]) for o in scene.objects]
        assert all(np.linalg.norm(a - b) >= CAP_MIN_SPACING_M for a, b in itertools.combinations(xy, 2))
        assert all(CAP_YAW_DEG[0] <= c.yaw_deg <= CAP_YAW_DEG[1] for c in scene.of_type("cap"))
        assert scene.goal_order == ["inner_cap", "outer_cap"]


def test_same_seed_same_scene_and_different_seed_different_scene():
    assert random_cable_scene(5) == random_cable_scene(5)
    assert random_cable_scene(5) != random_cable_scene(6)


def test_bad_counts_are_refused():
    with pytest.raises(ValueError, match=f"between 1 and {MAX_RANDOM_CLIPS}"):
        random_cable_scene(0, n_clips=MAX_RANDOM_CLIPS + 1)
    with pytest.raises(ValueError, match="kinds has 1 entries for 2 clips"):
        random_cable_scene(0, n_clips=2, kinds=["U"])
