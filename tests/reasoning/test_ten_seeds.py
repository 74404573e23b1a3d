"""The symbolic reasoner on simulated demonstrations of ten seeds per task (each seed draws its own physics and
sensor noise): the recognised skill sequence equals the demonstrator's ground truth, and "stretch before insert"
is learned from every cable demonstration. Slow: each recording takes about a minute of simulation here."""

from __future__ import annotations

import os

import pytest

from lemmo.demonstration.ground_truth import read_ground_truth
from lemmo.reasoning.analyzer import analyze
from lemmo.reasoning.symbolic import SymbolicReasoner
from lemmo.scene import default_scene_path, load_scene
from lemmo.tactile.pipeline import segment_file
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.skills import CapSkillLibrary

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: the recorder renders the camera offscreen
pytestmark = pytest.mark.slow
SEEDS = range(10)


def _recorded(task: str, seed: int, folder):
    from lemmo.tasks.cable.demonstrator import record_cable
    from lemmo.tasks.cap.demonstrator import record_cap

    record, library = (record_cable, CableSkillLibrary) if task == "cable" else (record_cap, CapSkillLibrary)
    path = folder / f"{task}_{seed}.h5"
    report = record(load_scene(default_scene_path(task)), path, seed=seed)
    plan = analyze(path, library, SymbolicReasoner(), segmentation=segment_file(path))
    truth = read_ground_truth(path).segments
    path.unlink()  # about 1 GB each
    return report, plan, truth, library


@pytest.mark.parametrize("seed", SEEDS)
def test_the_cable_sequence_per_clip_equals_the_ground_truth(seed, tmp_path):
    report, plan, truth, library = _recorded("cable", seed, tmp_path)
    assert all(report.seated.values()), report.seated
    per_clip = ["move_object", "grasp", "stretch", "insert", "release"]
    assert [s.skill for s in plan.steps] == per_clip * len(report.seated)
    assert [s.context for s in plan.steps if s.skill in ("move_object", "insert")] == [
        c for c in report.seated for _ in range(2)
    ]
    assert ("insert", "(stretched ?target)") in {(p.action, p.literal) for p in plan.learned_preconditions}
    performed = [s for s in truth if s.skill in per_clip and s.robot in ("leader", "follower")]
    for step in plan.steps:  # each step's span overlaps the demonstrator's segment of that skill by that hand
        same = [s for s in performed if s.skill == step.skill and s.robot == step.robot]
        assert any(min(s.end_s, step.end_s) > max(s.start_s, step.start_s) for s in same), (seed, step)


@pytest.mark.parametrize("seed", SEEDS)
def test_the_cap_sequence_equals_the_ground_truth(seed, tmp_path):
    report, plan, truth, library = _recorded("cap", seed, tmp_path)
    assert all(report.seated.values()), report.seated
    performed = [s for s in truth if s.skill in set(library.skill_specs())]  # "move" is part of grasp
    assert [(s.skill, s.target, s.context) for s in plan.steps] == [(s.skill, s.target, s.context) for s in performed]
    assert [s.skill for s in plan.steps[:3]] == ["grasp", "move_object", "tighten"]
    assert plan.steps[-1].skill == "release"
