"""Sharing an execution: a later planner shares an earlier execution only if it would decide every step alike, and
asking it leaves the planner as it was."""

from __future__ import annotations

import dataclasses

from lemmo.eval.sharing import RecordingPlanner, decides_alike, plan_key
from lemmo.planning import StepDecision, SymbolicPlanner, execute
from lemmo.tasks.cable.scene import random_cable_scene
from planning.doubles import CableBench
from planning.fixtures import cable_demo_plan


def _recorded(scene, bench):
    recording = RecordingPlanner(SymbolicPlanner(cable_demo_plan()))
    log = execute(recording.plan(scene), bench, scene, recording)
    return recording, log


class AbortsAt:
    """A symbolic planner that aborts after the `n`-th skill (counting every call it is asked)."""

    def __init__(self, n: int):
        self.inner = SymbolicPlanner(cable_demo_plan())
        self.name, self.domain, self.n, self.calls = self.inner.name, self.inner.domain, n, 0

    def problem(self, scene, state=None):
        return self.inner.problem(scene, state)

    def next_step(self, scene, state, history, remaining):
        self.calls += 1
        if self.calls == self.n:
            return StepDecision("abort", "asked to")
        return self.inner.next_step(scene, state, history, remaining)


def test_the_recording_keeps_one_question_per_skill_as_the_planner_saw_it():
    scene = random_cable_scene(23, 2)
    recording, log = _recorded(scene, CableBench(scene, fail_grasps=1))
    assert len(recording.asked) == len(log.skills)
    assert [a.history[-1].step for a in recording.asked] == [r.step for r in log.skills]
    assert [a.history[-1].decision_reason for a in recording.asked] == [""] * len(log.skills)  # written after asking
    assert [a.decision.decision for a in recording.asked] == [r.decision for r in log.skills]
    assert "retry" in [r.decision for r in log.skills]


def test_a_planner_with_the_same_knowledge_decides_alike():
    scene = random_cable_scene(23, 2)
    recording, _ = _recorded(scene, CableBench(scene, fail_grasps=1))
    assert decides_alike(recording, SymbolicPlanner(cable_demo_plan(ablation="B")), scene)


def test_a_planner_that_answers_one_step_otherwise_does_not_share_and_is_left_unasked():
    scene = random_cable_scene(23, 2)
    recording, log = _recorded(scene, CableBench(scene))
    other = AbortsAt(len(log.skills) - 1)
    assert not decides_alike(recording, other, scene)
    assert other.calls == 0  # asked through a copy: its own execution starts fresh
    assert decides_alike(recording, AbortsAt(len(log.skills) + 1), scene)


def test_a_planner_with_another_domain_does_not_share():
    scene = random_cable_scene(23, 2)
    recording, _ = _recorded(scene, CableBench(scene))
    other = SymbolicPlanner(cable_demo_plan())
    assert decides_alike(recording, other, scene)
    other.domain = dataclasses.replace(other.domain, actions=other.domain.actions[:-1])
    assert not decides_alike(recording, other, scene)


def test_the_plan_key_ignores_the_demonstration_task_plan_but_not_the_steps():
    scene = random_cable_scene(23, 2)
    plan = SymbolicPlanner(cable_demo_plan()).plan(scene)
    other = SymbolicPlanner(cable_demo_plan(ablation="B")).plan(scene)
    assert plan_key(plan) == plan_key(other)
    fewer = plan.model_copy(update={"steps": plan.steps[:-1]})
    assert plan_key(fewer) != plan_key(plan)
