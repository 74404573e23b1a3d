"""`CableSkillLibrary` executed on `SimRobot` in the demo scene: the sequence move_object, grasp, stretch, insert,
release at the U clip, stopped by feel (the simulator's seated state, as a teleoperator feels the snap), and with the
library's naive default condition."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.sim.cable_world import CableWorld, world_spec
from lemmo.sim.sim_robot import SimRobot
from lemmo.skills import CableSkillLibrary, ForceBelow
from lemmo.skills.controller import Outcome

SEQUENCE = ("move_object", "grasp", "stretch", "insert", "release")
OVERPUSH_S = 0.15  # a person pushes on ~1 mm after the snap


class Feel:
    """Stops the insert push shortly after the cable is seated; records the resistance it was consulted with."""

    def __init__(self, world: CableWorld, clip: str):
        self.world, self.clip = world, clip
        self.t_s: list[float] = []
        self.f_n: list[float] = []
        self.seated_at: float | None = None

    def __call__(self, p) -> bool:
        self.t_s.append(p.time_s())
        self.f_n.append(p.resistance_force_n())
        if self.seated_at is None and self.world.seated()[self.clip]:
            self.seated_at = p.time_s()
        return self.seated_at is not None and p.time_s() - self.seated_at >= OVERPUSH_S


def _mount(scene, clip, seed, condition=None):
    world = CableWorld(world_spec(scene), seed=seed)
    lib = CableSkillLibrary(SimRobot(world), scene)
    if condition is not None:
        lib.set_condition("insert", condition, variant=scene.object(clip).kind)
    returns = {}
    for name in SEQUENCE:
        returns[name] = lib.run(name, "cable", clip if name in ("move_object", "insert") else None)
        if not returns[name].ok:
            break
    return world, lib, returns


@pytest.fixture(scope="module")
def felt(demo_scene):
    """The U clip mounted with the feel stop: the 'demonstration' whose insert signal the threshold is placed on."""
    world = CableWorld(world_spec(demo_scene), seed=0)
    lib = CableSkillLibrary(SimRobot(world), demo_scene)
    feel = Feel(world, "clip1")
    lib.set_condition("insert", feel, variant="U")
    lib.set_params("insert", push_on_m=0.0)  # the feel stop already is the person's push on
    returns = [lib.run(n, "cable", "clip1" if n in ("move_object", "insert") else None) for n in SEQUENCE]
    return world, feel, returns


def test_with_a_feel_stop_the_skills_seat_the_u_clip_of_the_demo_scene(felt):
    world, feel, returns = felt
    assert all(r.ok for r in returns), [(r.outcome.value, r.message) for r in returns if not r.ok]
    assert world.seated()["clip1"] and feel.seated_at is not None


def test_the_naive_default_is_met_as_soon_as_the_cable_presses_on_the_lips_and_the_clip_stays_unseated(demo_scene):
    world, _, returns = _mount(demo_scene, "clip1", seed=3)
    insert = returns["insert"].actions[-1]
    assert insert.outcome is Outcome.SUCCESS
    assert insert.resistance_force_n < 5.0  # "f_r < 5 N" held at the engage force, before any snap
    assert not world.seated()["clip1"]
