"""Prompt templates: filled with string.Template, loud about missing templates and variables."""

from __future__ import annotations

import pytest

from lemmo.llm import LLMError
from lemmo.llm.prompts import PromptLibrary, render


@pytest.fixture
def library(tmp_path):
    (tmp_path / "skills").mkdir()
    (tmp_path / "skills" / "system.md").write_text("Task: $task\nSkills: ${skills}. Costs $$5.\n")
    (tmp_path / "broken.md").write_text("Bad $ placeholder\n")
    return PromptLibrary(tmp_path)


def test_a_template_is_filled_with_its_variables(library):
    assert library.render("skills/system", task="route the cable", skills="grasp, insert") == (
        "Task: route the cable\nSkills: grasp, insert. Costs $5.\n"
    )
    assert library.names() == ["broken", "skills/system"]


def test_missing_and_unused_variables_are_errors_naming_them(library):
    with pytest.raises(LLMError, match=r"missing \['skills'\], not used \['tsk'\]"):
        library.render("skills/system", task="t", tsk="typo")


@pytest.mark.parametrize(
    "name,message",
    [
        ("nope", "no prompt template 'nope'.*have: broken, skills/system"),
        ("../secrets", "bad prompt name"),
        ("broken", "malformed"),
    ],
)
def test_bad_templates_are_errors(library, name, message):
    with pytest.raises(LLMError, match=message):
        library.render(name)


def test_the_packaged_templates_render():
    assert "previous answer was rejected: skill is unknown" in render("repair", problem="skill is unknown")
    assert '{"type": "object"}' in render("json_answer", schema='{"type": "object"}')
