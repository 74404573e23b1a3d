"""Plan recognition on observations alone: gaps are filled by the shortest skill sequence, preconditions learned."""

from __future__ import annotations

from lemmo.pddl.grounded import GroundedSkill
from lemmo.pddl.problem import problem_from_scene
from lemmo.pddl.skill_domain import domain_from_library
from lemmo.reasoning.recognition.kinds import skill_kinds
from lemmo.reasoning.recognition.observing import Observation
from lemmo.reasoning.recognition.preconditions import learned_preconditions, step_variant
from lemmo.reasoning.recognition.search import recognize
from lemmo.scene import default_scene_path, load_scene
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.skills import CapSkillLibrary


def _setup(library, task):
    scene = load_scene(default_scene_path(task))
    domain = domain_from_library(library)
    return domain, problem_from_scene(scene, domain, library)


def test_signatures_come_from_the_declarations():
    kinds = skill_kinds(CableSkillLibrary)
    assert kinds == {
        "grasp": {"grasp"},
        "move_object": {"move"},
        "release": {"release"},
        "stretch": {"force"},
        "insert": {"force"},
    }
    assert skill_kinds(CapSkillLibrary)["tighten"] == {"torque"}


def test_a_missing_observation_is_filled_by_the_shortest_sequence():
    domain, problem = _setup(CableSkillLibrary, "cable")
    domain = domain.with_precondition(
        "grasp", "(placed ?target)"
    )  # the follower joins only once the cable is over a clip
    seen = [Observation(1.0, 2.0, "follower", "grasp"), Observation(3.0, 4.0, "follower", "release")]
    steps = recognize(domain, problem, CableSkillLibrary, seen)
    text = [(s.skill.to_pddl(), s.observation is not None) for s in steps]
    assert text[:2] == [("(move_object cable clip1)", False), ("(grasp cable)", True)]
    assert ("(release cable)", True) in text
    assert all(step.observation is None for step in steps[3:])  # the rest reaches the goal


def test_the_cap_sequence_with_a_repeated_stroke():
    domain, problem = _setup(CapSkillLibrary, "cap")
    seen = [
        Observation(1, 2, "robot", "grasp", "cap"),
        Observation(2, 3, "robot", "move", "bottle"),
        Observation(3, 4, "robot", "torque", "bottle"),
        Observation(4, 5, "robot", "release", "bottle"),
        Observation(5, 6, "robot", "grasp", "bottle"),
        Observation(6, 7, "robot", "torque", "bottle"),
        Observation(7, 8, "robot", "release", "bottle"),
    ]
    steps = recognize(domain, problem, CapSkillLibrary, seen)
    assert [s.skill.name for s in steps] == [
        "grasp",
        "move_object",
        "tighten",
        "release",
        "grasp",
        "tighten",
        "release",
    ]


def test_an_always_preceding_skill_gives_its_effect_but_not_an_implied_one():
    domain, problem = _setup(CableSkillLibrary, "cable")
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
    domain, problem = _setup(CableSkillLibrary, "cable")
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


def test_an_observation_of_the_skill_just_seen_that_cannot_start_again_carries_it_on():
    domain, problem = _setup(CableSkillLibrary, "cable")
    seen = [
        Observation(1, 2, "follower", "grasp"),
        Observation(3, 4, "follower", "force", "clip1", True),  # a push down onto clip1 ...
        Observation(5, 6, "follower", "force", "clip1", True),  # ... that bottoms later: the same push
        Observation(7, 8, "follower", "release"),
    ]
    steps = recognize(domain, problem, CableSkillLibrary, seen)
    inserts = [s for s in steps if s.skill.name == "insert" and s.observation is not None]
    assert len(inserts) == 1 and (inserts[0].observation.t_s, inserts[0].observation.end_s) == (3, 6)
    assert inserts[0].skill.args == ("cable", "clip1")
