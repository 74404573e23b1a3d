"""A library's declarations become its domain; a domain is checked against the library it claims to model."""

from __future__ import annotations

import pytest

from lemmo.pddl.domain import Literal, Parameter
from lemmo.pddl.errors import PddlError
from lemmo.pddl.skill_domain import check_domain, domain_from_library
from lemmo.skills import SkillLibrary, skill
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.skills import CapSkillLibrary


def test_the_cable_domain_translates_each_skill():
    domain = domain_from_library(CableSkillLibrary)
    assert domain.name == "cable"
    assert [a.name for a in domain.actions] == ["grasp", "move_object", "release", "stretch", "insert"]
    insert = domain.action("insert")
    assert insert.parameters == (Parameter("target", "cable"), Parameter("context", "clip"))  # O_t, O_e
    assert Literal.parse("(inserted ?target ?context)") in insert.effect  # C_s
    assert [p.name for p in domain.predicates] == ["grasped", "holding", "placed", "at", "stretched", "inserted"]


def test_the_author_declared_cable_domain_does_not_require_stretching_before_insert():
    insert = domain_from_library(CableSkillLibrary).action("insert")
    assert Literal.parse("(stretched ?target)") not in insert.precondition  # learned from the demonstration instead


def test_the_cap_domain_translates_tighten_and_the_shared_skills():
    domain = domain_from_library(CapSkillLibrary)
    assert [a.name for a in domain.actions] == ["grasp", "move_object", "release", "tighten"]
    assert domain.action("grasp").parameters == (Parameter("target", "thing"),)
    assert domain.types == {"thing": "object", "cap": "thing", "bottle": "thing"}


class _Broken(SkillLibrary):
    NAME = "broken"
    PREDICATES = ("(ready ?o - thing)",)

    @skill(target="thing", pre=("(ready ?target",), effect=("(done ?target)",))
    def go(self, target, p):
        pass


def test_a_wrong_declaration_is_reported_with_its_skill():
    with pytest.raises(PddlError) as err:
        domain_from_library(_Broken)
    reasons = [(i.action, i.reason) for i in err.value.issues]
    assert ("go", "'(ready ?target' is not a literal like '(name ?x obj)' or '(not (name ?x))'") in reasons


def test_an_undeclared_predicate_in_a_library_is_reported():
    class _Undeclared(SkillLibrary):
        NAME = "undeclared"

        @skill(target="thing", effect=("(done ?target)",))
        def go(self, target, p):
            pass

    with pytest.raises(PddlError, match="action 'go': effect uses predicate 'done', which is not declared"):
        domain_from_library(_Undeclared)


def test_a_domain_of_another_library_does_not_match():
    with pytest.raises(PddlError) as err:
        check_domain(domain_from_library(CableSkillLibrary), CapSkillLibrary)
    text = str(err.value)
    assert "action 'stretch': names no skill of library 'cap'" in text
    assert "skill 'tighten' of library 'cap' has no action in the domain" in text
    assert "parameter ?target is a cable; skill 'move_object' takes a cap as its target" in text


def test_the_libraries_own_domain_matches_it():
    domain = domain_from_library(CapSkillLibrary)
    assert check_domain(domain, CapSkillLibrary) is domain
