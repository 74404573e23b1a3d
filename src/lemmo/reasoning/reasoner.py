"""The reasoner seam: the analyzer's stages behind one protocol, with a symbolic and an LLM implementation.

Stages: `translate` (skill library -> PDDL domain), `skill_sequence` (what the demonstrator did, from key frames
and abstract states), `initial_condition` and `update_condition` (a success condition per skill variant, then its
thresholds from the demonstrated F/T signal). `make_reasoner('symbolic' | 'llm:MODEL')` builds one.
"""

from __future__ import annotations

from typing import Protocol

from lemmo.llm import LLMConfig, parse_reasoner_spec
from lemmo.pddl.domain import Domain
from lemmo.reasoning.condition_source import ConditionSlot
from lemmo.reasoning.demo_plan import ConditionVersion, DemoStep, StageUsage
from lemmo.reasoning.evidence import InitialCondition, SkillEvidence
from lemmo.reasoning.signals import ResistanceSignal
from lemmo.skills.library import SkillLibrary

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


def make_reasoner(spec: str, *, stateful: bool = True, llm_config: LLMConfig | None = None, **llm_options) -> Reasoner:
    """'symbolic' or 'llm:MODEL'. `stateful` (default) gives the symbolic reasoner the peak-then-drop indicator
    for "force below" conditions (False: the paper's plain threshold); `llm_config` (or options for `LLMConfig.from_environment`) configures the LLM one."""
    parsed = parse_reasoner_spec(spec)
    if parsed.kind == "symbolic":
        from lemmo.reasoning.symbolic import SymbolicReasoner

        return SymbolicReasoner(stateful=stateful)
    from lemmo.reasoning.llm_reasoner import LLMReasoner

    config = llm_config or LLMConfig.from_environment(model=parsed.model, **llm_options)
    return LLMReasoner(config)
