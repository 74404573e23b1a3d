"""The executor's skill memory on the kinematic cable bench: a skill run before from the same start (the same skills
before it, the same step and conditions) is recalled instead of run, and the execution goes on exactly as if it
had run it."""

from __future__ import annotations

import copy
import json

from lemmo.planning import SymbolicPlanner, execute
from lemmo.tasks.cable.scene import random_cable_scene
from planning.doubles import CableBench
from planning.fixtures import cable_demo_plan


class BenchMemory:
    """A SkillMemory over one CableBench, sharing what it keeps (`kept`) with the other benches' memories."""

    def __init__(self, bench: CableBench, kept: dict):
        self.bench = bench
        self.kept = kept
        self.recalled: list[str] = []

    def recall(self, key, library):
        if key not in self.kept:
            return None
        record, ret, bench, memory = self.kept[key]
        vars(self.bench).update(copy.deepcopy(bench))
        library.recall(memory)
        self.recalled.append(record.step)
        return record, ret

    def keep(self, key, library, record, ret):
        self.kept[key] = (record, ret, copy.deepcopy(vars(self.bench)), library.memory())


def _execute(demo, scene, memory_of=None):
    planner = SymbolicPlanner(demo)
    plan = planner.plan(scene)
    bench = CableBench(scene)
    memory = memory_of(bench) if memory_of else None
    return execute(plan, bench, scene, planner, memory=memory), bench, memory


def _comparable(log) -> str:
    return json.dumps(log.model_dump(mode="json", exclude={"wall_s"}), sort_keys=True)


def test_a_plan_that_parts_from_an_earlier_one_recalls_the_skills_before_and_runs_the_rest_as_on_its_own():
    scene = random_cable_scene(21, 3)
    kept: dict = {}
    _execute(cable_demo_plan(), scene, lambda bench: BenchMemory(bench, kept))
    naive = cable_demo_plan(updated=False)  # other insert (and stretch) conditions: the plans part there
    shared, shared_bench, memory = _execute(naive, scene, lambda bench: BenchMemory(bench, kept))
    alone, alone_bench, _ = _execute(naive, scene)
    assert memory.recalled == ["(move_object cable clip1)", "(grasp cable)"]
    assert _comparable(shared) == _comparable(alone)
    assert shared_bench.seated == alone_bench.seated and shared_bench.t == alone_bench.t


def test_the_same_plan_again_recalls_every_skill_and_moves_nothing(monkeypatch):
    scene = random_cable_scene(22, 2)
    kept: dict = {}
    first, _, _ = _execute(cable_demo_plan(), scene, lambda bench: BenchMemory(bench, kept))
    moved = []
    for action in ("move_to", "grasp", "release", "push", "push_together"):
        run = getattr(CableBench, action)
        monkeypatch.setattr(
            CableBench, action, lambda self, *a, _run=run, _name=action, **k: moved.append(_name) or _run(self, *a, **k)
        )
    again, _, memory = _execute(cable_demo_plan(), scene, lambda bench: BenchMemory(bench, kept))
    assert memory.recalled == [r.step for r in first.skills]
    assert moved == []  # every state came from the memory
    assert _comparable(again) == _comparable(first)
