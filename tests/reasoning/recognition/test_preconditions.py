"""Learned preconditions: a skill that always follows another learns its effect (not an implied one), per variant
where only one variant's occurrences follow it."""

from __future__ import annotations

from lemmo.pddl.grounded import GroundedSkill
from lemmo.reasoning.recognition.preconditions import learned_preconditions, step_variant
from lemmo.scene import default_scene_path, load_scene
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.peg.skills import PegSkillLibrary
from support.recognition import domain_and_problem


def test_an_always_preceding_skill_gives_its_effect_but_not_an_implied_one():
    domain, problem = domain_and_problem(CableSkillLibrary, "cable")
    clip = ["move_object cable {c}", "grasp cable", "stretch cable", "insert cable {c}", "release cable"]
    sequence = [GroundedSkill.parse(f"({s.format(c=c)})") for c in ("clip1", "clip2") for s in clip]
    learned = {(p.action, p.literal) for p in learned_preconditions(domain, problem, sequence)}
    assert ("insert", "(stretched ?target)") in learned
    assert ("stretch", "(holding)") not in learned  # holding comes and goes with (grasped ?target)
    assert not any(action == "move_object" for action, _ in learned)  # the first has no predecessor


def _kind_of(scene):
    return lambda step: step_variant(CableSkillLibrary, scene, step)


def test_a_skill_that_follows_another_for_one_variant_only_learns_it_for_that_variant():
    scene = load_scene(default_scene_path("cable"))  # clip1 U, clip2 C
    domain, problem = domain_and_problem(CableSkillLibrary, "cable")
    u = ["move_object cable clip1", "grasp cable", "insert cable clip1", "release cable"]
    c = ["move_object cable clip2", "grasp cable", "stretch cable", "insert cable clip2", "release cable"]
    sequence = [GroundedSkill.parse(f"({s})") for s in u + c]
    learned = {
        (p.action, p.variant, p.literal) for p in learned_preconditions(domain, problem, sequence, _kind_of(scene))
    }
    assert ("insert", "C", "(stretched ?target)") in learned
    assert not any(a == "insert" and v in ("", "U") and lit == "(stretched ?target)" for a, v, lit in learned)
    # Without variants the same sequence teaches the insert nothing: its occurrences follow different skills.
    assert not any(
        a == "insert"
        for a, _, _ in {(p.action, p.variant, p.literal) for p in learned_preconditions(domain, problem, sequence)}
    )


def test_an_effect_whose_predicate_does_not_take_the_followers_type_is_not_learned():
    domain, problem = domain_and_problem(PegSkillLibrary, "peg")
    steps = ["grasp {p}", "move_object {p} {h}", "search {p}", "release {p}"]
    pairs = (("peg1", "hole1"), ("peg2", "hole2"))
    sequence = [GroundedSkill.parse(f"({s.format(p=p, h=h)})") for p, h in pairs for s in steps]
    learned = {(p.action, p.literal) for p in learned_preconditions(domain, problem, sequence)}
    # every release follows a search, whose effect (found ?p - peg) takes a peg; release takes any thing
    assert ("release", "(found ?target)") not in learned
