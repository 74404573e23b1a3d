import numpy as np
import pytest

from lemmo.errors import SceneError
from lemmo.scene.io import scene_from_dict
from lemmo.tasks.cable.scene import random_cable_scene
from lemmo.tasks.cable.world import world_spec


def test_world_follows_the_scene_and_starts_with_the_leader_holding_the_cable(demo_scene, robot):
    world = robot.world
    assert set(world.clips) == {"clip1", "clip2"}
    for name, ids in world.clips.items():
        assert np.allclose(world.data.xpos[ids.body], demo_scene.object(name).position, atol=1e-9)
    assert robot.is_grasped("leader") and not robot.is_grasped("follower")
    assert world.seated() == {"clip1": False, "clip2": False}
    width = robot.gripper_width_m("leader")
    assert width == pytest.approx(world.spec.cable.diameter_m, abs=0.0015)


def test_cable_rests_stably_without_sinking_into_the_table(robot):
    world = robot.world
    world.run(0.5)
    points = world.cable.points(world.data)
    assert np.isfinite(points).all()
    assert points[:, 2].min() > world.spec.cable.radius_m - 0.001
    assert min(world.data.contact[i].dist for i in range(world.data.ncon)) > -0.002


def test_physics_parameters_are_drawn_per_scene_from_their_ranges():
    specs = [world_spec(random_cable_scene(seed, n_clips=2, kinds=["U", "C"])) for seed in range(4)]
    u_stiffness = {s.clips[0].stiffness_n_per_m for s in specs}
    assert len(u_stiffness) == 4
    assert all(1500.0 <= k <= 3000.0 for k in u_stiffness)
    for s in specs:
        u, c = s.clips
        assert u.preload_n == 0.0 and c.preload_n > 0.0
        assert c.gap_m < s.cable.diameter_m and u.gap_m < s.cable.diameter_m


def test_a_cable_too_short_for_the_route_is_refused_by_the_scene_check(demo_scene):
    data = demo_scene.model_dump()
    data["objects"][0]["length_m"] = 0.4
    with pytest.raises(SceneError, match=r"the cable \(0.4 m\) is too short for the clips' route"):
        scene_from_dict(data)


def test_eight_clips_a_tenth_of_a_metre_apart_need_more_than_a_metre_of_cable():
    clips = [
        {"name": f"clip{i}", "type": "clip", "kind": "U", "position": [0.55, -0.35 + 0.10 * i, 0.0]} for i in range(8)
    ]
    data = {"version": 1, "task": "cable", "objects": [{"name": "cable", "type": "cable"}, *clips]}
    with pytest.raises(SceneError, match=r"the cable \(1.0 m\) is too short .*\(0.96 m needed"):
        scene_from_dict(data)
    data["objects"][0]["length_m"] = 1.1
    assert len(world_spec(scene_from_dict(data)).clips) == 8  # long enough: the world is built from it
