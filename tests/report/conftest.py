"""Two executed runs on the kinematic benches, for the report's tests: a cable run (force conditions) and a cap run
(a torque condition, strokes cycled as the demonstration does)."""

from __future__ import annotations

import pytest

from lemmo.planning import SymbolicPlanner, execute
from lemmo.planning.executor import ExecutionBounds
from lemmo.tasks.cable.scene import random_cable_scene
from lemmo.tasks.cap.scene import random_cap_scene
from planning.doubles import CableBench, CapBench
from planning.fixtures import cable_demo_plan, cap_demo_plan


@pytest.fixture(scope="module")
def executed():
    scene = random_cable_scene(31, 3)
    demo = cable_demo_plan()
    demo.conditions[
        0
    ].updated.source = "def stretch(p, s):\n    threshold_n = 9.5\n    return p.resistance_force_n() > threshold_n\n"
    demo.conditions[0].updated.thresholds = {"threshold_n": 9.5}
    planner = SymbolicPlanner(demo)
    plan = planner.plan(scene)
    return scene, demo, plan, execute(plan, CableBench(scene), scene, planner)


@pytest.fixture(scope="module")
def tightened():
    """A cap run on the kinematic bench, its demonstration cycling release, grasp, tighten, its threshold in N*m."""
    scene = random_cap_scene(7)
    demo = cap_demo_plan()
    grasp, move, tighten, release = demo.steps
    demo.steps = [grasp, move, tighten, release, grasp, tighten, release]
    demo.conditions[
        0
    ].updated.source = (
        "def tighten(p, s):\n    threshold_nm = 2.0\n    return p.resistance_torque_nm() > threshold_nm\n"
    )
    demo.conditions[0].updated.thresholds = {"threshold_nm": 2.0}
    planner = SymbolicPlanner(demo)
    plan = planner.plan(scene)
    return scene, demo, plan, execute(plan, CapBench(scene), scene, planner, ExecutionBounds(max_retries_per_step=4))
