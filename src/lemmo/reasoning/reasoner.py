"""The reasoner seam: the analyzer's stages behind one protocol, with a symbolic and an LLM implementation.

Stages: `translate` (skill library -> PDDL domain), `skill_sequence` (what the demonstrator did, from key frames
and abstract states), `initial_condition` and `update_condition` (a success condition per skill variant, then its
thresholds from the demonstrated F/T signal). `make_reasoner('symbolic' | 'llm:MODEL' | another registered
reasoner)` builds one (`lemmo.reasoning.registry`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

from lemmo.pddl.domain import Domain
from lemmo.reasoning.condition_source import ConditionSlot
from lemmo.reasoning.demo_plan import ConditionVersion, DemoStep, StageUsage
from lemmo.reasoning.evidence import InitialCondition, SkillEvidence
from lemmo.reasoning.registry import ConditionStyle, ReasonerOptions, parse_reasoner
from lemmo.reasoning.signals import ResistanceSignal
from lemmo.skills.library import SkillLibrary

if TYPE_CHECKING:
    from lemmo.llm import LLMConfig

__all__ = ["STAGES", "InitialCondition", "Reasoner", "SkillEvidence", "make_reasoner"]

STAGES = ("translate", "skills", "conditions")


class Reasoner(Protocol):
    """One implementation per way of reasoning; every stage's answer is checked before it is returned."""

    name: str
    model: str | None
    reads_images: bool
    """Whether the skill-sequence stage looks at the key frames (a demonstration for it needs a camera stream)."""

    def translate(self, library: type[SkillLibrary]) -> Domain: ...

    def skill_sequence(self, evidence: SkillEvidence) -> list[DemoStep]: ...

    def initial_condition(
        self, library: type[SkillLibrary], domain: Domain, slot: ConditionSlot
    ) -> InitialCondition: ...

    def update_condition(
        self, slot: ConditionSlot, initial: InitialCondition, signal: ResistanceSignal
    ) -> ConditionVersion: ...

    def usage(self) -> dict[str, StageUsage]:
        """Requests, tokens, images, cache hits and prompt hashes per stage (durations are the analyzer's)."""
        ...


def make_reasoner(
    spec: str,
    *,
    conditions: ConditionStyle = ConditionStyle.STATEFUL,
    llm_config: LLMConfig | None = None,
    **llm_options,
) -> Reasoner:
    """The registered reasoner `spec` names (`symbolic`, `llm:MODEL`, ...), built by its factory.

    Args:
        spec: `NAME` or `NAME:ARGUMENT` of a registered reasoner (`lemmo.reasoning.registry`).
        conditions: how the symbolic reasoner writes "force below" conditions: the peak-then-drop indicator
            (`stateful`, the default) or the paper's plain threshold (`plain`).
        llm_config: the LLM reasoner's endpoint and model; None: from the model in `spec` and the environment.
        **llm_options: options for `LLMConfig.from_environment` where `llm_config` is None.

    Returns:
        The reasoner.

    Raises:
        ReasonerError: `spec` names no registered reasoner, or its argument is missing or unexpected.
    """
    registered, argument = parse_reasoner(spec)
    return registered.load()(argument, ReasonerOptions(conditions, llm_config, llm_options))
