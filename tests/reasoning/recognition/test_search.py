"""Gap filling on observations alone: a gap is filled by the shortest skill sequence, an observation of the skill
just seen carries it on."""

from __future__ import annotations

from lemmo.reasoning.recognition.observing import Observation
from lemmo.reasoning.recognition.search import recognize
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.skills import CapSkillLibrary
from support.recognition import domain_and_problem


def test_a_missing_observation_is_filled_by_the_shortest_sequence():
    domain, problem = domain_and_problem(CableSkillLibrary, "cable")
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
    domain, problem = domain_and_problem(CapSkillLibrary, "cap")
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


def test_an_observation_of_the_skill_just_seen_that_cannot_start_again_carries_it_on():
    domain, problem = domain_and_problem(CableSkillLibrary, "cable")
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
