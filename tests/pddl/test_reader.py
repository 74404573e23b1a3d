"""Domain text a reasoner wrote: parsed with the `pddl` package, and rejected by name, line and reason when wrong."""

from __future__ import annotations

import pytest

from lemmo.pddl.errors import PddlError
from lemmo.pddl.reader import parse_domain, read_domain
from lemmo.pddl.skill_domain import domain_from_library
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.skills import CapSkillLibrary

LLM_DOMAIN = """\
(define (domain cable)
  (:requirements :strips :typing :negative-preconditions)
  (:types cable clip - thing thing)
  (:predicates (grasped ?o - thing) (holding) (placed ?o - thing) (at ?o - thing ?e - thing)
               (stretched ?c - cable) (inserted ?c - cable ?k - clip))
  (:action move_object
    :parameters (?c - cable ?k - clip)
    :precondition (and (not (grasped ?c)) (not (placed ?c)))
    :effect (and (at ?c ?k) (placed ?c)))
  (:action grasp
    :parameters (?c - cable)
    :precondition (not (holding))
    :effect (and (grasped ?c) (holding)))
  (:action release
    :parameters (?c - cable)
    :precondition (grasped ?c)
    :effect (and (not (grasped ?c)) (not (holding)) (not (stretched ?c))))
  (:action stretch
    :parameters (?c - cable)
    :precondition (and (grasped ?c))
    :effect (and (stretched ?c)))
  (:action insert
    :parameters (?c - cable ?k - clip)
    :precondition (and (at ?c ?k) (grasped ?c) (stretched ?c))
    :effect (and (inserted ?c ?k) (not (at ?c ?k)) (not (placed ?c))))
)
"""


def _issues(text, library=CableSkillLibrary):
    with pytest.raises(PddlError) as err:
        parse_domain(text, library, source="llm.pddl")
    return err.value


@pytest.mark.parametrize("library", [CableSkillLibrary, CapSkillLibrary])
def test_a_library_domain_survives_text_and_back(library):
    domain = domain_from_library(library)
    assert parse_domain(domain.to_pddl(), library) == domain


def test_a_reasoners_domain_with_its_own_variable_names_is_accepted():
    domain = parse_domain(LLM_DOMAIN, CableSkillLibrary)
    assert [a.name for a in domain.actions] == ["move_object", "grasp", "release", "stretch", "insert"]  # text order
    assert str(domain.action("insert").precondition[-1]) == "(stretched ?c)"


def test_an_action_that_names_no_skill_is_rejected_by_name_and_line():
    text = LLM_DOMAIN.replace("(:action stretch", "(:action tension")
    err = _issues(text)
    (issue,) = [i for i in err.issues if i.action == "tension"]
    assert issue.line == 18
    assert "names no skill of library 'cable'" in issue.reason
    assert "llm.pddl" in str(err) and "line 18: action 'tension'" in str(err)


def test_an_untyped_parameter_is_rejected_by_name_and_line():
    err = _issues(
        LLM_DOMAIN.replace(
            ":parameters (?c - cable)\n    :precondition (and (grasped ?c))",
            ":parameters (?c)\n    :precondition (and (grasped ?c))",
        )
    )
    (issue,) = err.issues
    assert (issue.action, issue.line) == ("stretch", 18)
    assert issue.reason == "parameter ?c has no type; write '?c - TYPE'"


def test_an_undeclared_predicate_is_rejected_by_name_and_line():
    err = _issues(
        LLM_DOMAIN.replace("(and (at ?c ?k) (grasped ?c) (stretched ?c))", "(and (at ?c ?k) (grasped ?c) (taut ?c))")
    )
    (issue,) = err.issues
    assert (issue.action, issue.line) == ("insert", 24)
    assert "uses predicate 'taut', which is not declared" in issue.reason


def test_wrong_arity_free_variables_and_wrong_argument_types_are_rejected():
    text = (
        LLM_DOMAIN.replace("(and (stretched ?c)))", "(and (stretched ?c ?c)))")
        .replace("(and (inserted ?c ?k) (not", "(and (inserted ?c ?x) (not")
        .replace("(and (at ?c ?k) (placed ?c)))", "(and (at ?c ?k) (placed ?c) (stretched ?k)))")
    )
    reasons = {(i.action, i.reason) for i in _issues(text).issues}
    assert ("stretch", "effect (stretched ?c ?c) gives 2 argument(s); 'stretched' takes 1") in reasons
    assert ("insert", "effect (inserted ?c ?x) uses '?x', which is not a parameter of the action") in reasons
    assert ("move_object", "effect (stretched ?k): ?k is a clip, 'stretched' expects a cable there") in reasons


def test_parameters_that_do_not_fit_the_skill_are_rejected():
    err = _issues(
        LLM_DOMAIN.replace(
            ":parameters (?c - cable ?k - clip)\n    :precondition (and (at",
            ":parameters (?c - cable)\n    :precondition (and (at",
        )
    )
    assert any(
        i.action == "insert"
        and "has 1 parameter(s); skill 'insert' takes target (cable) and context (clip)" in i.reason
        for i in err.issues
    )


def test_disjunctions_and_quantifiers_are_not_taken():
    text = LLM_DOMAIN.replace(":requirements :strips", ":requirements :strips :disjunctive-preconditions").replace(
        "(and (grasped ?c))", "(or (grasped ?c) (holding))"
    )
    (issue,) = _issues(text).issues
    assert (issue.action, issue.line) == ("stretch", 20)
    assert "precondition uses 'or'; lemmo domains take a conjunction of literals" in issue.reason


def test_a_syntax_error_names_its_line_and_action():
    # one ')' too many closes the domain after stretch: the parser stumbles on the next action
    (issue,) = _issues(LLM_DOMAIN.replace(":effect (and (stretched ?c)))", ":effect (and (stretched ?c))))")).issues
    assert (issue.action, issue.line) == ("insert", 22)
    assert issue.reason == "does not parse: unexpected '(' at column 3, expected one of <END-OF-FILE>"
    (issue,) = _issues(LLM_DOMAIN.replace("(:action grasp\n", "(:action grasp\n    :parameterz (?c - cable)\n")).issues
    assert (issue.action, issue.line) == ("grasp", 11)


def test_the_builtin_object_type_in_a_parameter_list_gets_an_explanation():
    (issue,) = _issues(LLM_DOMAIN.replace("(grasped ?o - thing)", "(grasped ?o - object)")).issues
    assert issue.line == 4
    assert "declare a root type (lemmo's is 'thing')" in issue.reason


def test_a_domain_file_is_read_and_checked(tmp_path):
    path = tmp_path / "cable.pddl"
    path.write_text(LLM_DOMAIN)
    assert read_domain(path, CableSkillLibrary).name == "cable"
    with pytest.raises(PddlError, match="missing.pddl: no such file"):
        read_domain(tmp_path / "missing.pddl")


def test_a_precondition_for_one_variant_survives_text_and_back():
    domain = domain_from_library(CableSkillLibrary).with_precondition("insert", "(stretched ?target)", "C")
    assert parse_domain(domain.to_pddl(), CableSkillLibrary) == domain


def test_an_implication_other_than_on_a_kind_is_not_taken():
    text = LLM_DOMAIN.replace(
        ":precondition (and (at ?c ?k) (grasped ?c) (stretched ?c))",
        ":precondition (and (at ?c ?k) (grasped ?c) (imply (placed ?c) (stretched ?c)))",
    ).replace(":negative-preconditions)", ":negative-preconditions :disjunctive-preconditions)")
    (issue,) = _issues(text).issues
    assert "'imply'" in issue.reason and "kind-VARIANT" in issue.reason and issue.action == "insert"
