"""The analyzer on a recorded cable demonstration (seed 0, the default scene: a U clip, then a C clip): the skill
sequence per clip against the simulator's ground truth, the learned precondition, and the thresholds placed on the
follower's own pull and push."""

from __future__ import annotations

import os

import pytest

from lemmo.demonstration import load
from lemmo.demonstration.ground_truth import read_ground_truth
from lemmo.reasoning.analyzer import analyze
from lemmo.reasoning.registry import ConditionStyle
from lemmo.reasoning.signals import resistance
from lemmo.reasoning.symbolic import SymbolicReasoner
from lemmo.scene import default_scene_path, load_scene
from lemmo.tactile.pipeline import segment_file
from lemmo.tasks.cable.skills import CableSkillLibrary

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: the recorder renders the camera offscreen
PER_CLIP = ["move_object", "grasp", "stretch", "insert", "release"]

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def cable_recording(tmp_path_factory):
    """The seed-0 cable demonstration and the symbolic task plans (plain and stateful insert), made once."""
    from lemmo.tasks.cable.demonstrator import record_cable

    path = tmp_path_factory.mktemp("cable") / "cable.h5"
    report = record_cable(load_scene(default_scene_path("cable")), path, seed=0)
    segmentation = segment_file(path)
    plain = analyze(path, CableSkillLibrary, SymbolicReasoner(ConditionStyle.PLAIN), segmentation=segmentation)
    stateful = analyze(path, CableSkillLibrary, SymbolicReasoner(), segmentation=segmentation)
    return path, report, plain, stateful


def test_the_sequence_per_clip_and_stretch_before_insert(cable_recording):
    path, report, plan, _ = cable_recording
    assert report.seated == {"clip1": True, "clip2": True}
    assert [s.skill for s in plan.steps] == PER_CLIP * 2
    assert all(s.observed for s in plan.steps)
    assert [s.context for s in plan.steps if s.context] == ["clip1", "clip1", "clip2", "clip2"]
    assert [s.robot for s in plan.steps] == ["leader", "follower", "follower", "follower", "follower"] * 2
    assert ("insert", "(stretched ?target)") in {(p.action, p.literal) for p in plan.learned_preconditions}
    truth = [s for s in read_ground_truth(path).segments if s.skill in PER_CLIP and s.robot in ("leader", "follower")]
    for step in plan.steps:  # each step's span overlaps the demonstrator's segment of that skill by that hand
        same = [s for s in truth if s.skill == step.skill and s.robot == step.robot]
        assert any(min(s.end_s, step.end_s) > max(s.start_s, step.start_s) for s in same), step


def test_thresholds_sit_on_the_follower_pull_and_push(cable_recording):
    path, _, plain, stateful = cable_recording
    updated = {(c.skill, c.variant): c.updated.thresholds for c in plain.conditions}
    placed = {(c.skill, c.variant): c.updated.thresholds for c in stateful.conditions}
    with load(path) as demo:

        def peak(skill, clip_kind=""):
            step = next(
                s
                for s in plain.steps
                if s.skill == skill and (not clip_kind or demo.meta.scene.object(s.context).kind == clip_kind)
            )
            return float(resistance(demo, "follower", step.start_s, step.end_s, "force").values.max())

        pull = peak("stretch")
        assert 0.5 * pull < updated[("stretch", "")]["threshold_n"] < pull  # the rise to the demonstrated tension
        for kind in ("U", "C"):
            push = peak("insert", kind)
            assert 0.0 < updated[("insert", kind)]["threshold_n"] < push  # under the lips' peak
            assert 0.0 < placed[("insert", kind)]["peak_n"] < push
            assert 0.0 < placed[("insert", kind)]["drop_fraction"] < 1.0
        assert peak("insert", "C") > peak("insert", "U")  # the C clip resists harder than the U clip


def test_every_demonstrated_span_maps_to_a_step(cable_recording):
    *_, plain, stateful = cable_recording
    assert plain.unexplained == [] and stateful.unexplained == []
