"""The reasoners, found by name through the entry-point group `lemmo.reasoners`, as tasks and robots are.

`--reasoner NAME[:ARGUMENT]` names one: `symbolic` or `llm:MODEL` ship with lemmo. Each registration is a
`ReasonerSpec` that says what the reasoner needs (the network, camera key frames, a model name) before anything
is built; its factory, called as `factory(argument, options)` with a `ReasonerOptions`, returns a `Reasoner`
(`lemmo.reasoning.reasoner`). Looking a reasoner up imports only this module: the factory's module (openai for
the LLM reasoner) is imported when the reasoner is built.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any, ClassVar

from lemmo.errors import LemmoError
from lemmo.utils.choice import ChoiceRegistry, ChoiceSpec

ENTRY_POINT_GROUP = "lemmo.reasoners"
DEFAULT_REASONER = "symbolic"


class ReasonerError(LemmoError):
    """A reasoner is not registered, its registration is broken, or its argument is missing or unexpected."""


class ConditionStyle(str, Enum):
    """How a reasoner writes a "force below" success condition (insert): `stateful`, lemmo's indicator (the
    resistance passed a peak, then fell by a fraction of it), or `plain`, the paper's threshold on the force."""

    STATEFUL = "stateful"
    PLAIN = "plain"


@dataclass(frozen=True, kw_only=True)
class ReasonerSpec(ChoiceSpec):
    """One registered reasoner and what it needs. `reads_images` is the one statement of whether its skill-sequence
    stage looks at camera key frames (a demonstration for it needs a camera stream); the shipped reasoners' classes
    take their `Reasoner.reads_images` from their spec."""

    kind: ClassVar[str] = "reasoner"

    needs_network: bool = False
    """It calls a remote service (an LLM endpoint) while reasoning."""
    reads_images: bool = False


@dataclass(frozen=True)
class ReasonerOptions:
    """What every reasoner factory is given besides its argument; a reasoner uses what applies to it.

    Args:
        conditions: how "force below" conditions are written (the symbolic reasoner's choice).
        llm_config: the LLM endpoint and model (`lemmo.llm.LLMConfig`); None: from the argument and the environment.
        llm_options: options for `LLMConfig.from_environment` where `llm_config` is None.
    """

    conditions: ConditionStyle = ConditionStyle.STATEFUL
    llm_config: Any = None
    llm_options: dict[str, Any] = field(default_factory=dict)


_REGISTRY = ChoiceRegistry(ENTRY_POINT_GROUP, "reasoner", ReasonerSpec, ReasonerError, check=ReasonerSpec.problem)

SYMBOLIC = ReasonerSpec(
    name="symbolic",
    description="No model: plan recognition over the PDDL domain, change-point thresholds on the F/T signal",
    factory="lemmo.reasoning.symbolic:symbolic_reasoner",
)
LLM = ReasonerSpec(
    name="llm",
    description="Any OpenAI-compatible chat model: key frames, the skill library's source and F/T plots in prompts",
    factory="lemmo.reasoning.llm_reasoner:llm_reasoner",
    argument="MODEL",
    example="llm:gpt-4o, llm:llava:13b",
    needs_network=True,
    reads_images=True,
)


refresh = _REGISTRY.refresh
"""Forget what was found, so that reasoners installed since (`pip install -e`) are found."""
reasoner_names = _REGISTRY.names
"""Every registered reasoner's name, sorted."""
get_reasoner = _REGISTRY.get
"""`get_reasoner(name)`: the reasoner registered as `name`; ReasonerError listing the registered ones otherwise."""
parse_reasoner = _REGISTRY.parse
"""`parse_reasoner(text)`: the registered reasoner and its argument ('' for none) of `NAME` or `NAME:ARGUMENT`;
ReasonerError naming the expected form otherwise."""
