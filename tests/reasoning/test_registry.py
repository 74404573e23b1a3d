"""The reasoner registry: `symbolic` and `llm:MODEL` are found by name and say what they need; the reasoner classes
take what they read from their registration; `make_reasoner` builds the one a name gives."""

from __future__ import annotations

import pytest

from lemmo.reasoning.reasoner import make_reasoner
from lemmo.reasoning.registry import ConditionStyle, ReasonerError, get_reasoner, parse_reasoner, reasoner_names


def test_the_shipped_reasoners_say_what_they_need():
    assert {"symbolic", "llm"} <= set(reasoner_names())
    symbolic, llm = get_reasoner("symbolic"), get_reasoner("llm")
    assert (symbolic.needs_network, symbolic.reads_images, symbolic.argument) == (False, False, "")
    assert (llm.needs_network, llm.reads_images, llm.argument) == (True, True, "MODEL")


def test_a_reasoner_class_reads_images_as_its_registration_says():
    """The evaluation records the camera only for a reasoner that looks at key frames: one statement of it."""
    from lemmo.reasoning.llm_reasoner import LLMReasoner
    from lemmo.reasoning.symbolic import SymbolicReasoner

    assert SymbolicReasoner.reads_images is get_reasoner("symbolic").reads_images is False
    assert LLMReasoner.reads_images is get_reasoner("llm").reads_images is True


@pytest.mark.parametrize(
    "text,model", [("llm:gpt-4o", "gpt-4o"), ("llm:llava:13b", "llava:13b"), (" llm:qwen2-vl ", "qwen2-vl")]
)
def test_the_model_is_everything_after_the_first_colon(text, model):
    spec, argument = parse_reasoner(text)
    assert spec.name == "llm" and argument == model


@pytest.mark.parametrize(
    "text,message",
    [
        ("gpt-4o", "reasoner 'gpt-4o' is not registered; registered reasoners: .*llm, symbolic"),
        ("llm", r"bad reasoner 'llm': expected 'llm:MODEL' \(e.g. llm:gpt-4o"),
        ("llm:", "expected 'llm:MODEL'"),
        ("symbolic:x", "'symbolic' takes no argument"),
        ("", "reasoner '' is not registered"),
    ],
)
def test_a_bad_reasoner_names_what_is_expected(text, message):
    with pytest.raises(ReasonerError, match=message):
        make_reasoner(text)


def test_make_reasoner_builds_the_symbolic_reasoner_in_the_condition_style_asked():
    assert make_reasoner("symbolic").conditions is ConditionStyle.STATEFUL
    assert make_reasoner("symbolic", conditions=ConditionStyle.PLAIN).conditions is ConditionStyle.PLAIN


def test_make_reasoner_builds_the_llm_reasoner_on_the_model_named(monkeypatch):
    monkeypatch.delenv("LEMMO_LLM_MODEL", raising=False)
    reasoner = make_reasoner("llm:llava:13b")
    assert reasoner.name == "llm" and reasoner.model == "llava:13b"


def test_the_condition_style_is_a_typed_option():
    assert [s.value for s in ConditionStyle] == ["stateful", "plain"]
    assert ConditionStyle("plain") is ConditionStyle.PLAIN
    with pytest.raises(ValueError):
        ConditionStyle("true")
