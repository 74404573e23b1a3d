"""Skill kinds: each skill's signature comes from its declared effects and default success conditions."""

from __future__ import annotations

from lemmo.reasoning.recognition.kinds import skill_kinds
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.skills import CapSkillLibrary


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
