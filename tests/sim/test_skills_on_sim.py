"""`CableSkillLibrary` executed on `SimRobot`: the sequence move_object, grasp, stretch, insert, release per clip.

First stopped by feel (the simulator's seated state, as a teleoperator feels the snap), which records each clip
kind's insert signal; then with the analyzer's stateful drop indicator placed on those signals by its own rule
(`lemmo.reasoning.thresholds.peak_drop`) and the library's push on; and with the naive default."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.reasoning.condition_source import ConditionSlot, peak_drop_source
from lemmo.reasoning.thresholds import peak_drop
from lemmo.sim.sim_robot import SimRobot
from lemmo.skills.controller import Outcome
from lemmo.tasks.cable.scene import random_cable_scene
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cable.trials import FeelStop
from lemmo.tasks.cable.world import CableWorld, world_spec

SEQUENCE = ("move_object", "grasp", "stretch", "insert", "release")
OVERPUSH_S = 0.15  # a person pushes on ~1 mm after the snap


def _mount_all(scene, seed, conditions=None, feel=False):
    """Every goal clip in order; stops at the first skill that fails. Returns the world, each clip's returns and
    (with `feel`) each clip's FeelStop."""
    world = CableWorld(world_spec(scene), seed=seed)
    lib = CableSkillLibrary(SimRobot(world), scene)
    for kind, condition in (conditions or {}).items():
        lib.set_condition("insert", condition, variant=kind)
    if feel:
        lib.set_params("insert", push_on_m=0.0)  # the feel stop already is the person's push on
    returns, feels = {}, {}
    for clip in scene.goal_order:
        if feel:
            feels[clip] = FeelStop(world, clip, OVERPUSH_S)
            lib.set_condition("insert", feels[clip], variant=scene.object(clip).kind)
        returns[clip] = []
        for name in SEQUENCE:
            returns[clip].append(lib.run(name, "cable", clip if name in ("move_object", "insert") else None))
            if not returns[clip][-1].ok:
                return world, returns, feels
    return world, returns, feels


def _failures(returns):
    return [(clip, r.skill, r.outcome.value, r.message) for clip, rs in returns.items() for r in rs if not r.ok]


@pytest.fixture(scope="module")
def felt(demo_scene):
    """Both clips mounted with the feel stop: the 'demonstration' whose insert signals the thresholds are placed on."""
    return _mount_all(demo_scene, seed=0, feel=True)


@pytest.fixture(scope="module")
def placed(demo_scene, felt):
    """Per clip kind: the analyzer's stateful drop indicator (peak passed, then fell by a fraction), placed by its
    `peak_drop` rule on the felt insert signal and compiled in its sandbox."""
    _, _, feels = felt
    conditions = {}
    for clip, f in feels.items():
        kind = demo_scene.object(clip).kind
        slot = ConditionSlot("insert", kind, CableSkillLibrary.spec("insert").success[kind])
        peak_n, fraction = peak_drop(np.array(f.t_s), np.array(f.f_n))
        conditions[kind] = compile_condition(peak_drop_source(slot, peak_n, fraction), slot.name)
    return conditions


def test_with_a_feel_stop_the_skills_seat_both_clips_of_the_demo_scene(felt, demo_scene):
    world, returns, feels = felt
    assert not _failures(returns), _failures(returns)
    assert {demo_scene.object(c).kind for c in feels} == {"U", "C"}
    assert all(world.seated().values()) and all(f.seated_s is not None for f in feels.values())


def test_thresholds_placed_on_the_felt_signals_with_the_push_on_seat_both_clips_in_another_run(demo_scene, placed):
    world, returns, _ = _mount_all(demo_scene, seed=1, conditions=placed)
    assert not _failures(returns), (_failures(returns), world.seated(), placed)
    assert all(world.seated().values()), (world.seated(), placed)


def test_the_naive_default_is_met_as_soon_as_the_cable_presses_on_the_lips_and_the_clip_stays_unseated(demo_scene):
    world = CableWorld(world_spec(demo_scene), seed=3)
    lib = CableSkillLibrary(SimRobot(world), demo_scene)
    lib.set_params("insert", push_on_m=0.0)  # the naive condition alone
    for name in SEQUENCE[:3]:
        assert lib.run(name, "cable", "clip1" if name == "move_object" else None).ok
    insert = lib.run("insert", "cable", "clip1").actions[-1]
    assert insert.outcome is Outcome.SUCCESS
    assert insert.resistance_force_n < 5.0  # "f_r < 5 N" held at the engage force, before any snap
    assert not world.seated()["clip1"]


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(10))
def test_placed_thresholds_seat_the_clips_of_random_scenes(demo_scene, placed, seed):
    scene = random_cable_scene(seed, n_clips=3 + seed % 4)
    world, returns, _ = _mount_all(scene, seed=seed, conditions=placed)
    seated = world.seated()
    print(f"seed {seed}: {sum(seated.values())}/{len(seated)} clips seated; {_failures(returns)}")
    assert all(seated.values()) and not _failures(returns), (seated, _failures(returns))
