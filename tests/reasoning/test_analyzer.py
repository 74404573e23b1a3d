"""The analyzer with the symbolic reasoner on a scripted cable demonstration, and what each ablation changes."""

from __future__ import annotations

import pytest

from lemmo.reasoning.analyzer import analyze
from lemmo.reasoning.errors import ReasoningError
from lemmo.reasoning.registry import ConditionStyle
from lemmo.reasoning.symbolic import SymbolicReasoner

PER_CLIP = ["move_object", "grasp", "stretch", "insert", "release"]


def _skills(plan):
    return [s.skill for s in plan.steps]


def test_the_full_pipeline_recognises_the_cable_sequence_and_learns_stretch_before_insert(cable_demo):
    demo, segmentation = cable_demo
    plan = analyze(demo, "cable", SymbolicReasoner(), segmentation=segmentation)
    assert _skills(plan) == PER_CLIP * 2
    assert [s.context for s in plan.steps if s.skill in ("move_object", "insert")] == [
        "clip1",
        "clip1",
        "clip2",
        "clip2",
    ]
    assert all(s.observed and s.start_s is not None for s in plan.steps)
    learned = {(p.action, p.literal) for p in plan.learned_preconditions}
    assert ("insert", "(stretched ?target)") in learned
    assert "(stretched ?target)" in plan.domain_pddl.split("(:action insert")[1]


def test_plain_thresholds_move_from_the_defaults_onto_the_demonstrated_signal(cable_demo):
    demo, segmentation = cable_demo
    plan = analyze(demo, "cable", SymbolicReasoner(ConditionStyle.PLAIN), segmentation=segmentation)
    stretch, insert_u, insert_c = (
        plan.condition("stretch"),
        plan.condition("insert", "U"),
        plan.condition("insert", "C"),
    )
    assert stretch.initial.thresholds == {"threshold_n": 10.0}
    assert 9.0 < stretch.updated.thresholds["threshold_n"] < 11.0  # just under the demonstrated 11 N tension
    assert 1.0 < insert_u.updated.thresholds["threshold_n"] < 8.0  # between the level after the snap and the peak
    assert 1.0 < insert_c.updated.thresholds["threshold_n"] < 16.0
    assert insert_c.updated.thresholds["threshold_n"] > insert_u.updated.thresholds["threshold_n"]


def test_by_default_insert_is_written_as_peak_then_drop(cable_demo):
    demo, segmentation = cable_demo
    plan = analyze(demo, "cable", SymbolicReasoner(), segmentation=segmentation)
    updated = plan.condition("insert", "C").updated
    assert "s.dropped_from_peak" in updated.source and set(updated.thresholds) == {"peak_n", "drop_fraction"}
    assert 0.0 < updated.thresholds["peak_n"] < 16.0
    assert "s.peak" not in plan.condition("stretch").updated.source


@pytest.mark.parametrize("ablation", ["A", "B"])
def test_without_statuses_frames_carry_none_and_force_skills_are_not_seen(cable_demo, ablation):
    demo, segmentation = cable_demo
    plan = analyze(demo, "cable", SymbolicReasoner(), ablation, segmentation=segmentation)
    assert all(s.status is None for s in plan.steps)
    assert "stretch" not in _skills(plan)  # only the tactile status shows it
    assert not any(p.literal == "(stretched ?target)" for p in plan.learned_preconditions)
    assert plan.provenance.ablation == ablation


def test_ablation_c_keeps_the_initial_thresholds(cable_demo):
    demo, segmentation = cable_demo
    plan = analyze(demo, "cable", SymbolicReasoner(), "C", segmentation=segmentation)
    assert _skills(plan) == PER_CLIP * 2
    assert all(c.updated is None for c in plan.conditions)


def test_ablation_d_sees_no_demonstration(cable_demo):
    demo, segmentation = cable_demo
    plan = analyze(demo, "cable", SymbolicReasoner(), "D", segmentation=segmentation)
    assert plan.provenance.demonstration is None
    assert all(s.start_s is None and not s.observed for s in plan.steps)
    assert "stretch" not in _skills(plan)  # the author's domain does not need it
    assert plan.learned_preconditions == [] and all(c.updated is None for c in plan.conditions)


def test_provenance_records_every_stage(cable_demo):
    demo, segmentation = cable_demo
    plan = analyze(demo, "cable", SymbolicReasoner(), segmentation=segmentation)
    assert set(plan.provenance.stages) == {"translate", "skills", "conditions"}
    assert plan.provenance.reasoner == "symbolic" and plan.provenance.model is None


def test_bad_input_is_named(cable_demo):
    demo, segmentation = cable_demo
    with pytest.raises(ReasoningError, match="ablation: 'E' is unknown"):
        analyze(demo, "cable", SymbolicReasoner(), "E", segmentation=segmentation)
    demo.meta.scene = None
    with pytest.raises(ReasoningError, match="meta.scene: missing"):
        analyze(demo, "cable", SymbolicReasoner(), segmentation=segmentation)


@pytest.mark.parametrize("ablation", ["A", "B"])
def test_without_statuses_an_inferred_insert_is_updated_on_the_hold_it_must_have_run_in(cable_demo, ablation):
    demo, segmentation = cable_demo
    plan = analyze(demo, "cable", SymbolicReasoner(), ablation, segmentation=segmentation)
    inserts = [s for s in plan.steps if s.skill == "insert"]
    assert inserts and not any(s.observed for s in inserts)  # nothing in the hand's motion alone shows the push
    for kind in ("U", "C"):
        assert plan.condition("insert", kind).updated is not None  # the F/T update still sees the skill
    assert plan.condition("stretch").updated is None  # not in the sequence: nothing to update
