"""The generic recorder refuses a world or a demonstrator that lacks what it needs, naming it, before it writes."""

from __future__ import annotations

import pytest

from lemmo.scene import default_scene_path, load_scene
from lemmo.sim.demonstrator import RecorderError, record_demonstration
from lemmo.sim.world import SimWorld


class _WorldWithoutTruth(SimWorld):
    """A SimWorld that says nothing about its goals (no `seated()`)."""


class _Demonstrator:
    def __init__(self, world, robot, seed=0):
        pass

    def demonstrate(self, goals):
        pass

    def ground_truth(self):
        pass


class _DemonstratorWithoutTruth:
    def __init__(self, world, robot, seed=0):
        pass

    def demonstrate(self, goals):
        pass


def _bare_world() -> SimWorld:
    return object.__new__(_WorldWithoutTruth)  # its type is all the check reads


def test_a_world_without_seated_is_refused_naming_it(tmp_path):
    scene = load_scene(default_scene_path("peg"))
    out = tmp_path / "d.h5"
    with pytest.raises(RecorderError, match=r"world _WorldWithoutTruth has no seated\(\); the recorder needs it"):
        record_demonstration(scene, out, _bare_world, _Demonstrator, camera=False)
    assert not out.exists()


def test_a_world_that_is_no_sim_world_is_refused(tmp_path):
    scene = load_scene(default_scene_path("peg"))
    with pytest.raises(RecorderError, match="world object: not a lemmo.sim.world.SimWorld"):
        record_demonstration(scene, tmp_path / "d.h5", object, _Demonstrator, camera=False)


def test_a_demonstrator_without_ground_truth_is_refused_before_the_world_is_built(tmp_path):
    scene = load_scene(default_scene_path("peg"))
    built = []
    with pytest.raises(RecorderError, match=r"demonstrator _DemonstratorWithoutTruth has no ground_truth\(\)"):
        record_demonstration(scene, tmp_path / "d.h5", lambda: built.append(1), _DemonstratorWithoutTruth)
    assert not built and not (tmp_path / "d.h5").exists()
