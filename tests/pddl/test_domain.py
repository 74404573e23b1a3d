"""The domain model: literals and declarations from text, learned preconditions, PDDL out."""

from __future__ import annotations

import pytest
from pddl.parser.domain import DomainParser

from lemmo.pddl.domain import Action, Atom, Domain, Literal, Parameter, Predicate
from lemmo.pddl.errors import PddlError


@pytest.fixture
def domain():
    insert = Action(
        "insert",
        (Parameter("target", "cable"), Parameter("context", "clip")),
        (Literal.parse("(at ?target ?context)"),),
        (Literal.parse("(inserted ?target ?context)"), Literal.parse("(not (at ?target ?context))")),
    )
    return Domain(
        "demo",
        {"thing": "object", "cable": "thing", "clip": "thing"},
        (
            Predicate.parse("(at ?o - thing ?e - thing)"),
            Predicate.parse("(stretched ?c - cable)"),
            Predicate.parse("(inserted ?c - cable ?k - clip)"),
        ),
        (insert,),
    )


def test_literals_parse_positive_and_negated():
    assert Literal.parse("(stretched ?target)") == Literal(Atom("stretched", ("?target",)))
    assert Literal.parse(" (not (grasped  ?target)) ") == Literal(Atom("grasped", ("?target",)), positive=False)
    assert Literal.parse("(holding)").atom.args == ()
    assert str(Literal.parse("(not (at ?t ?c))")) == "(not (at ?t ?c))"
    with pytest.raises(PddlError, match="is not a literal"):
        Literal.parse("(or (a) (b))")


def test_a_fact_is_a_positive_ground_atom():
    assert Atom.parse("(inserted cable clip1)") == Atom("inserted", ("cable", "clip1"))
    with pytest.raises(PddlError, match="is negated"):
        Atom.parse("(not (inserted cable clip1))")


def test_predicate_declarations_need_every_argument_typed():
    pred = Predicate.parse("(at ?o ?p - thing ?e - clip)")
    assert pred.parameters == (Parameter("o", "thing"), Parameter("p", "thing"), Parameter("e", "clip"))
    assert Predicate.parse("(holding)").arity == 0
    with pytest.raises(PddlError, match="every argument needs a type"):
        Predicate.parse("(at ?o ?e)")


def test_grounding_replaces_variables_and_keeps_objects():
    lit = Literal.parse("(not (at ?target clip2))").ground({"target": "cable"})
    assert lit == Literal(Atom("at", ("cable", "clip2")), positive=False)


def test_a_learned_precondition_is_added_once_and_re_emitted(domain):
    learned = domain.with_precondition("insert", "(stretched ?target)")
    assert learned.action("insert").precondition[-1] == Literal.parse("(stretched ?target)")
    assert learned.with_precondition("insert", "(stretched ?target)") == learned
    assert domain.action("insert").precondition == (Literal.parse("(at ?target ?context)"),)  # the original is kept
    assert ":precondition (and (at ?target ?context) (stretched ?target))" in learned.to_pddl()
    with pytest.raises(PddlError, match="no action 'stretch'"):
        domain.with_precondition("stretch", "(grasped ?target)")


def test_requirements_follow_what_the_domain_uses(domain):
    assert domain.requirements == (":strips", ":typing")
    negated = domain.with_precondition("insert", "(not (stretched ?target))")
    assert negated.requirements == (":strips", ":typing", ":negative-preconditions")


def test_subtypes_follow_the_hierarchy(domain):
    assert domain.is_subtype("cable", "thing")
    assert domain.is_subtype("cable", "object")
    assert domain.is_subtype("clip", "clip")
    assert not domain.is_subtype("thing", "cable")
    assert not domain.is_subtype("cable", "clip")


def test_the_text_parses_with_the_pddl_package(domain):
    parsed = DomainParser()(domain.to_pddl())
    assert parsed.name == "demo"
    assert {a.name for a in parsed.actions} == {"insert"}
    assert dict(parsed.types) == {"thing": None, "cable": "thing", "clip": "thing"}


def test_a_precondition_for_one_variant_is_an_implication_on_the_contextual_objects_kind(domain):
    learned = domain.with_precondition("insert", "(stretched ?target)", "C")
    insert = learned.action("insert")
    assert insert.precondition == domain.action("insert").precondition  # every grounding's are unchanged
    assert "(imply (kind-C ?context) (stretched ?target))" in learned.to_pddl()
    assert learned.predicate("kind-C") == Predicate("kind-C", (Parameter("o", "clip"),))
    assert learned.requirements == (":strips", ":typing", ":disjunctive-preconditions")
    assert learned.with_precondition("insert", "(stretched ?target)", "C") == learned
    DomainParser()(learned.to_pddl())  # the pddl package reads it


def test_a_skill_without_a_contextual_object_has_no_variants(domain):
    stretch = Action("stretch", (Parameter("target", "cable"),), (), (Literal.parse("(stretched ?target)"),))
    with_stretch = Domain(domain.name, domain.types, domain.predicates, (*domain.actions, stretch))
    with pytest.raises(PddlError, match="no contextual object"):
        with_stretch.with_precondition("stretch", "(at ?target ?target)", "C")
