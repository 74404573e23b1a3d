"""The demonstration task plan file: round trip, active conditions, and named errors for bad files."""

from __future__ import annotations

import json

import pytest

from lemmo.reasoning.demo_plan import (
    ConditionVersion,
    DemoPlanError,
    DemoStep,
    DemoTaskPlan,
    LearnedCondition,
    Provenance,
    load_demo_plan,
)


def _plan(**changes) -> DemoTaskPlan:
    base = dict(
        task="cable",
        library="cable",
        domain_pddl="(define (domain cable))",
        steps=[DemoStep(skill="insert", target="cable", context="clip1", start_s=3.0, end_s=4.5)],
        conditions=[
            LearnedCondition(
                skill="insert",
                variant="C",
                signal="resistance_force_n",
                initial=ConditionVersion(source="p.resistance_force_n() < 10.0", thresholds={"t0": 10.0}),
                updated=ConditionVersion(source="p.resistance_force_n() < 4.2", thresholds={"t0": 4.2}),
            ),
            LearnedCondition(
                skill="stretch",
                signal="resistance_force_n",
                initial=ConditionVersion(source="p.resistance_force_n() > 10.0"),
            ),
        ],
        provenance=Provenance(reasoner="symbolic"),
    )
    return DemoTaskPlan(**{**base, **changes})


def test_round_trip(tmp_path):
    plan = _plan()
    assert load_demo_plan(plan.save(tmp_path / "p.json")) == plan


def test_the_updated_condition_is_the_active_one_and_variants_fall_back():
    plan = _plan()
    assert plan.condition("insert", "C").active.thresholds == {"t0": 4.2}
    assert plan.condition("insert", "U") is None
    assert plan.condition("stretch", "anything").active.source == "p.resistance_force_n() > 10.0"
    assert plan.steps[0].to_pddl() == "(insert cable clip1)"


def test_two_conditions_for_one_skill_variant_are_refused():
    with pytest.raises(ValueError, match=r"more than one condition for \(skill, variant\) \[\('stretch', ''\)\]"):
        _plan(conditions=_plan().conditions + [_plan().conditions[1]])


def test_bad_files_are_named(tmp_path):
    path = tmp_path / "p.json"
    with pytest.raises(DemoPlanError, match="no such file"):
        load_demo_plan(path)
    path.write_text("{")
    with pytest.raises(DemoPlanError, match="not valid JSON"):
        load_demo_plan(path)
    data = json.loads(_plan().model_dump_json())
    data["steps"][0]["skill"] = 3
    data["provenance"]["ablation"] = "E"
    path.write_text(json.dumps(data))
    with pytest.raises(DemoPlanError, match=r"steps\.0\.skill: Input should be a valid string.*provenance\.ablation"):
        load_demo_plan(path)
