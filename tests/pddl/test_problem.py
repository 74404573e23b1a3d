"""A scene (and what is known now) becomes a PDDL problem: typed objects, facts, goals in the scene's order."""

from __future__ import annotations

import pytest

from lemmo.pddl.domain import Atom
from lemmo.pddl.errors import PddlError
from lemmo.pddl.problem import problem_from_scene
from lemmo.pddl.skill_domain import domain_from_library
from lemmo.scene import default_scene_path, load_scene
from lemmo.tasks.cable.scene import random_cable_scene
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.scene import random_cap_scene
from lemmo.tasks.cap.skills import CapSkillLibrary
from pddl import parse_problem


@pytest.fixture
def cable_domain():
    return domain_from_library(CableSkillLibrary)


def test_objects_come_typed_from_the_scene_and_the_goal_in_its_order(cable_domain):
    scene = random_cable_scene(2, n_clips=3).model_copy(update={"goal": ["clip2", "clip3", "clip1"]})
    problem = problem_from_scene(scene, cable_domain)
    assert problem.objects == (("cable", "cable"), ("clip1", "clip"), ("clip2", "clip"), ("clip3", "clip"))
    assert problem.goal == tuple(Atom("inserted", ("cable", c)) for c in ("clip2", "clip3", "clip1"))
    assert problem.init == frozenset()  # nothing grasped, placed or inserted at the start


def test_the_library_defaults_to_the_scenes_task():
    scene = random_cap_scene(0)
    problem = problem_from_scene(scene, domain_from_library(CapSkillLibrary))
    assert problem.goal == (Atom("tightened", ("inner_cap", "bottle")), Atom("tightened", ("outer_cap", "bottle")))


def test_facts_known_during_execution_become_the_initial_state(cable_domain):
    scene = load_scene(default_scene_path("cable"))
    problem = problem_from_scene(scene, cable_domain, facts=["(inserted cable clip1)", Atom("grasped", ("cable",))])
    assert problem.init == {Atom("inserted", ("cable", "clip1")), Atom("grasped", ("cable",))}


def test_facts_that_do_not_fit_the_domain_or_scene_are_rejected(cable_domain):
    scene = load_scene(default_scene_path("cable"))
    with pytest.raises(PddlError, match=r"fact \(taut cable\): domain 'cable' declares no predicate 'taut'"):
        problem_from_scene(scene, cable_domain, facts=["(taut cable)"])
    with pytest.raises(PddlError, match=r"'clip7' is not an object of the problem"):
        problem_from_scene(scene, cable_domain, facts=["(inserted cable clip7)"])
    with pytest.raises(PddlError, match=r"'clip1' is a clip, 'stretched' expects a cable"):
        problem_from_scene(scene, cable_domain, facts=["(stretched clip1)"])


def test_a_scene_whose_types_the_domain_lacks_is_rejected(cable_domain):
    with pytest.raises(
        PddlError, match="scene object 'bottle' has type 'bottle', which domain 'cable' does not declare"
    ):
        problem_from_scene(random_cap_scene(0), cable_domain, CapSkillLibrary)


def test_the_problem_text_parses_with_the_pddl_package(cable_domain, tmp_path):
    scene = random_cable_scene(4, n_clips=2)
    problem = problem_from_scene(scene, cable_domain, facts=["(grasped cable)"])
    path = tmp_path / "p.pddl"
    path.write_text(problem.to_pddl())
    parsed = parse_problem(path)
    assert {o.name for o in parsed.objects} == {"cable", "clip1", "clip2"}
    assert {str(a) for a in parsed.init} == {"(grasped cable)"}


def test_kinds_the_domain_names_are_static_facts_of_every_state(cable_domain):
    scene = load_scene(default_scene_path("cable"))
    assert problem_from_scene(scene, cable_domain).static == frozenset()  # a domain without variants: none
    domain = cable_domain.with_precondition("insert", "(stretched ?target)", "C")
    problem = problem_from_scene(scene, domain)
    assert problem.static == {Atom("kind-C", ("clip2",))}
    later = problem.with_state({Atom("grasped", ("cable",))})
    assert later.init == {Atom("grasped", ("cable",)), Atom("kind-C", ("clip2",))}
    assert "(kind-C clip2)" in later.to_pddl()
