"""The reasoner, planner and tactile-classifier registries: a package registers one through an entry point and lemmo
finds it, as it finds tasks and robots; finding and listing them imports no optional library."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

import lemmo.planning.registry as planners
import lemmo.reasoning.registry as reasoners
import lemmo.tactile.registry as classifiers
from lemmo.errors import LemmoError
from lemmo.registry import PluginWarning
from lemmo.utils.choice import ChoiceRegistry, ChoiceSpec
from support.distribution import install_distribution

THIRD_PARTY = """
from lemmo.planning.registry import PlannerSpec
from lemmo.reasoning.registry import ReasonerSpec
from lemmo.tactile.registry import ClassifierSpec

REASONER = ReasonerSpec(name="echo", description="a test reasoner", factory="lemmo_echo:reasoner", argument="WORD")
PLANNER = PlannerSpec(name="echo", description="a test planner", factory="lemmo_echo:planner", argument="WORD")
CLASSIFIER = ClassifierSpec(name="echo", description="a test classifier", factory="lemmo_echo:classifier")


def reasoner(word, options):
    return ("reasoner", word, options.conditions.value)


def planner(word, demo_plan, options):
    return ("planner", word, demo_plan, options.engine)


def classifier():
    return "classifier"
"""


@pytest.fixture
def echo_package(tmp_path, monkeypatch):
    """A package `lemmo_echo` registering a reasoner, a planner and a classifier 'echo', installed on sys.path."""
    install_distribution(
        tmp_path,
        "lemmo_echo",
        THIRD_PARTY,
        {
            reasoners.ENTRY_POINT_GROUP: {"echo": "lemmo_echo:REASONER"},
            planners.ENTRY_POINT_GROUP: {"echo": "lemmo_echo:PLANNER"},
            classifiers.ENTRY_POINT_GROUP: {"echo": "lemmo_echo:CLASSIFIER"},
        },
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    for registry in (reasoners, planners, classifiers):
        registry.refresh()
    yield
    monkeypatch.undo()
    for registry in (reasoners, planners, classifiers):
        registry.refresh()


def test_a_third_party_reasoner_planner_and_classifier_are_found_and_built(echo_package):
    from lemmo.planning import make_planner
    from lemmo.reasoning.reasoner import make_reasoner
    from lemmo.tactile.pipeline import classifier_by_name

    assert "echo" in reasoners.reasoner_names() and "symbolic" in reasoners.reasoner_names()
    assert make_reasoner("echo:hi", conditions=reasoners.ConditionStyle.PLAIN) == ("reasoner", "hi", "plain")
    assert make_planner("echo:hi", "a plan", engine="pyperplan") == ("planner", "hi", "a plan", "pyperplan")
    assert classifier_by_name("echo") == "classifier"
    with pytest.raises(reasoners.ReasonerError, match="registered reasoners: echo, llm, symbolic"):
        reasoners.get_reasoner("gpt")


def test_finding_and_listing_the_registries_imports_no_optional_library():
    script = (
        "import json, sys\n"
        "import lemmo.planning.registry as p, lemmo.reasoning.registry as r, lemmo.tactile.registry as t\n"
        "found = [r.parse_reasoner('llm:m')[0].name, p.parse_planner('llm:m')[0].name]\n"
        "found.append(t.get_classifier('timesformer').name)\n"
        "names = r.reasoner_names() + p.planner_names() + t.classifier_names()\n"
        "heavy = [m for m in ('openai', 'torch', 'transformers', 'unified_planning', 'mujoco') if m in sys.modules]\n"
        "print(json.dumps([found, heavy]))\n"
    )
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
    out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True).stdout
    found, heavy = json.loads(out)
    assert found == ["llm", "llm", "timesformer"] and heavy == []


BROKEN_CHOICES = """
from lemmo.tactile.registry import ClassifierSpec
from lemmo.utils.choice import ChoiceSpec

CLASSIFIER = ClassifierSpec(name="broken", description="x", factory="lemmo_broken_factory:build")
CHOICE = ChoiceSpec(name="broken", description="x", factory="lemmo_broken_factory:build")
"""


@pytest.fixture
def broken_choices(tmp_path, monkeypatch):
    """A package registering a tactile classifier and a test choice 'broken' whose factory's module imports a module
    that is missing (a dependency not installed)."""
    install_distribution(
        tmp_path,
        "lemmo_broken_choices",
        BROKEN_CHOICES,
        {
            classifiers.ENTRY_POINT_GROUP: {"broken": "lemmo_broken_choices:CLASSIFIER"},
            "lemmo.test_choices": {"broken": "lemmo_broken_choices:CHOICE"},
        },
    )
    (tmp_path / "lemmo_broken_factory.py").write_text("import lemmo_no_such_dependency\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    classifiers.refresh()
    yield
    monkeypatch.undo()
    classifiers.refresh()


def test_a_choice_whose_factory_does_not_import_is_named_when_it_is_built(broken_choices):
    from lemmo.tactile.pipeline import classifier_by_name

    with pytest.raises(
        LemmoError,
        match=r"^tactile classifier 'broken': its factory 'lemmo_broken_factory:build' does not import: "
        r"ModuleNotFoundError: No module named 'lemmo_no_such_dependency'$",
    ):
        classifier_by_name("broken")


def test_a_choice_whose_factory_does_not_import_is_skipped_with_a_warning_where_every_one_is_used(broken_choices):
    registry = ChoiceRegistry("lemmo.test_choices", "test choice", ChoiceSpec, LemmoError)
    assert registry.names() == ["broken"]
    with pytest.warns(PluginWarning, match=r"choice 'broken': its factory .* No module named .*; skipped"):
        assert registry.loadable() == []
