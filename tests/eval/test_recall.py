"""A trial's skills recalled, on the kinematic cable bench: a skill run before from the same start (the same skills
before it, the same step and conditions) is recalled instead of run, and the execution goes on exactly as if it
had run it."""

from __future__ import annotations

import copy

from lemmo.eval.recall import RecallingStepRunner, TrialSkills
from lemmo.planning import run_step
from lemmo.tasks.cable.scene import random_cable_scene
from planning.doubles import CableBench, comparable, execute_on_bench
from planning.fixtures import cable_demo_plan


class RestorableBench(CableBench):
    """A CableBench whose whole state can be copied and put back, as the simulator's robot's can."""

    def snapshot(self):
        return copy.deepcopy(vars(self))

    def restore(self, snapshot):
        vars(self).update(copy.deepcopy(snapshot))


def _execute(demo, scene, skills=None, bench_type=RestorableBench):
    return execute_on_bench(demo, scene, skills.runner_for if skills else lambda bench: run_step, bench_type)


def test_a_plan_that_parts_from_an_earlier_one_recalls_the_skills_before_and_runs_the_rest_as_on_its_own():
    scene = random_cable_scene(21, 3)
    skills = TrialSkills()
    _execute(cable_demo_plan(), scene, skills)
    naive = cable_demo_plan(updated=False)  # other insert (and stretch) conditions: the plans part there
    before = skills.recalled
    shared, shared_bench = _execute(naive, scene, skills)
    alone, alone_bench = _execute(naive, scene)
    assert skills.recalled - before == 2  # (move_object cable clip1), (grasp cable)
    assert [r.step for r in shared.skills[:2]] == ["(move_object cable clip1)", "(grasp cable)"]
    assert comparable(shared) == comparable(alone)
    assert shared_bench.seated == alone_bench.seated and shared_bench.t == alone_bench.t


def test_the_same_plan_again_recalls_every_skill_and_moves_nothing(monkeypatch):
    scene = random_cable_scene(22, 2)
    skills = TrialSkills()
    first, _ = _execute(cable_demo_plan(), scene, skills)
    assert skills.recalled == 0 and skills.recalled_s == 0.0
    moved = []
    for action in ("move_to", "grasp", "release", "push", "push_together"):
        run = getattr(CableBench, action)
        monkeypatch.setattr(
            CableBench, action, lambda self, *a, _run=run, _name=action, **k: moved.append(_name) or _run(self, *a, **k)
        )
    again, _ = _execute(cable_demo_plan(), scene, skills)
    assert moved == []  # every state came from the kept skills
    assert skills.recalled == len(first.skills)
    assert skills.recalled_s == sum(r.end_s - r.start_s for r in first.skills)
    assert comparable(again) == comparable(first)


def test_a_robot_that_cannot_be_put_back_runs_every_step():
    scene = random_cable_scene(22, 2)
    skills = TrialSkills()
    assert isinstance(skills.runner_for(RestorableBench(scene)), RecallingStepRunner)
    assert skills.runner_for(CableBench(scene)) is run_step
    _execute(cable_demo_plan(), scene, skills, bench_type=CableBench)
    _execute(cable_demo_plan(), scene, skills, bench_type=CableBench)
    assert skills.recalled == 0
