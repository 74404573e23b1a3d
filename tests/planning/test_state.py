"""The abstract state: effects of successful skills, and perception's word on the grasp."""

from __future__ import annotations

from lemmo.pddl.domain import Atom
from lemmo.pddl.grounded import GroundedSkill
from lemmo.planning import SymbolicPlanner
from lemmo.planning.state import after_skill, initial_state, perceived
from lemmo.tasks.cable.scene import random_cable_scene
from planning.fixtures import cable_demo_plan


def _setup():
    planner = SymbolicPlanner(cable_demo_plan())
    scene = random_cable_scene(1, 2)
    return planner.domain, planner.problem(scene)


def test_a_successful_skill_applies_its_effects():
    domain, problem = _setup()
    state = initial_state(problem)
    state = after_skill(state, domain, problem, GroundedSkill("move_object", ("cable", "clip1")))
    state = after_skill(state, domain, problem, GroundedSkill("grasp", ("cable",)))
    assert state.describe() == ["(at cable clip1)", "(grasped cable)", "(holding)", "(placed cable)"]
    assert not state.done and state.goals_reached == ()


def test_a_grasp_perception_denies_is_released_in_the_state():
    domain, problem = _setup()
    state = initial_state(problem)
    for step in (("move_object", "cable", "clip1"), ("grasp", "cable"), ("stretch", "cable")):
        state = after_skill(state, domain, problem, GroundedSkill(step[0], step[1:]))
    assert Atom.parse("(stretched cable)") in state.facts
    dropped = perceived(state, domain, problem, observed=())
    assert dropped.describe() == ["(at cable clip1)", "(placed cable)"]  # no grasp, so no tension either
    kept = perceived(state, domain, problem, observed=("(grasped cable)", "(holding)"))
    assert kept == state
