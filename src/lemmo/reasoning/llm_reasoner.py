"""The LLM reasoner: each stage is one prompt template (`reasoning/prompts/`) with a pydantic answer schema and a
`validate` check that rejects, with the reason, what no later stage could use: a domain that does not parse or
match the library, an unknown skill, an object not in the scene, condition source the sandbox refuses, thresholds
the condition does not have. The client's repair round then shows the model that reason.
"""

from __future__ import annotations

import hashlib
import inspect
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, Field

from lemmo.conditions.sandbox.errors import SandboxError
from lemmo.conditions.sandbox.interface import allowed_interface
from lemmo.errors import LemmoError
from lemmo.llm import LLMClient, LLMConfig, Message, system, user
from lemmo.llm.prompts import PromptLibrary
from lemmo.pddl.domain import Domain
from lemmo.pddl.errors import PddlError
from lemmo.pddl.grounded import GroundedSkill
from lemmo.pddl.problem import problem_from_scene
from lemmo.pddl.reader import parse_domain
from lemmo.pddl.validate import bind
from lemmo.reasoning.condition_source import ConditionSlot, version, with_thresholds
from lemmo.reasoning.demo_plan import ConditionVersion, DemoStep, StageUsage
from lemmo.reasoning.evidence import InitialCondition, SkillEvidence
from lemmo.reasoning.plots import signal_png
from lemmo.reasoning.registry import LLM, ReasonerOptions
from lemmo.reasoning.signals import ResistanceSignal
from lemmo.skills.library import SkillLibrary

PROMPTS = PromptLibrary(Path(__file__).parent / "prompts")
SYSTEM = "You are the reasoning stage of lemmo, which learns robot task plans from one multi-modal demonstration."


class DomainAnswer(BaseModel):
    pddl: str = Field(description="the whole PDDL domain text")


class SkillAtEvent(BaseModel):
    event: int | None = Field(default=None, description="the event's number (None without a demonstration)")
    skill: str
    target: str
    env_object: str | None = None
    reason: str = ""


class SkillSequenceAnswer(BaseModel):
    steps: list[SkillAtEvent]


class ConditionAnswer(BaseModel):
    signal: Literal["resistance_force_n", "resistance_torque_nm"]
    source: str
    rationale: str = ""


class ThresholdAnswer(BaseModel):
    thresholds: dict[str, float]
    rationale: str = ""


def prompt_hash(messages: list[Message]) -> str:
    """SHA-256 of the prompt's text and images, to tell which prompt produced a plan."""
    digest = hashlib.sha256()
    for m in messages:
        digest.update(m.role.encode() + b"\0" + m.text.encode() + b"\0" + "".join(m.image_urls).encode())
    return digest.hexdigest()


def library_source(library: type[SkillLibrary]) -> str:
    """The source of the modules that define the library and the skill-library classes it builds on, base first."""
    modules = []
    for klass in reversed(library.__mro__):
        module = inspect.getmodule(klass)
        if issubclass(klass, SkillLibrary) and module is not None and module not in modules:
            modules.append(module)
    return "\n\n".join(f"# --- {m.__name__} ---\n{inspect.getsource(m)}" for m in modules)


class LLMReasoner:
    """The stages as prompts to an OpenAI-compatible endpoint (any model that reads images)."""

    name = LLM.name
    reads_images = LLM.reads_images

    def __init__(self, config: LLMConfig, client: LLMClient | None = None):
        self.model = config.model
        self.client = client or LLMClient(config)
        self._hashes: dict[str, list[str]] = {}

    def _ask(self, stage: str, messages: list[Message], schema, validate):
        self._hashes.setdefault(stage, []).append(prompt_hash(messages))
        return self.client.ask(stage, messages, schema, validate)

    # --- translate ---

    def translate(self, library: type[SkillLibrary]) -> Domain:
        text = PROMPTS.render("translate", library=library.NAME, source=library_source(library))
        parsed: dict[str, Domain] = {}

        def validate(answer: DomainAnswer) -> str | None:
            try:
                parsed["domain"] = parse_domain(answer.pddl, library, source="the domain you wrote")
            except PddlError as err:
                return str(err)
            return None

        self._ask("translate", [system(SYSTEM), user(text)], DomainAnswer, validate)
        return parsed["domain"]

    # --- skill sequence ---

    def skill_sequence(self, evidence: SkillEvidence) -> list[DemoStep]:
        scene = evidence.scene
        objects = "\n".join(
            f"- {o.name} ({o.type}{f', {o.kind}' if getattr(o, 'kind', None) else ''})"
            f"{': ' + evidence.object_descriptions[o.name] if o.name in evidence.object_descriptions else ''}"
            for o in scene.objects
        )
        frames = evidence.frames
        if frames:
            lines = [
                f"The demonstration was segmented into {len(frames)} events; image k below is the camera frame "
                "at event k, with the scene objects labelled on it."
            ]
            for k, frame in enumerate(frames, start=1):
                status = (
                    "statuses: " + ", ".join(f"{r}: {s}" for r, s in sorted(frame.statuses.items()))
                    if frame.statuses is not None
                    else "status not available"
                )
                lines.append(f"- event {k} at t = {frame.t_s:.2f} s; {status}")
            evidence_text = "\n".join(lines)
        else:
            evidence_text = (
                "No demonstration is available: give the skill sequence that performs the task in this scene."
            )
        text = PROMPTS.render(
            "skills",
            task=evidence.task_description or scene.description,
            objects=objects,
            domain=evidence.domain.to_pddl(),
            evidence=evidence_text,
        )
        problem = problem_from_scene(scene, evidence.domain, evidence.library)

        def validate(answer: SkillSequenceAnswer) -> str | None:
            problems = []
            names = {o.name for o in scene.objects}
            for i, step in enumerate(answer.steps, start=1):
                if evidence.domain.action(step.skill) is None:
                    problems.append(
                        f"step {i}: unknown skill '{step.skill}' (skills: "
                        f"{', '.join(a.name for a in evidence.domain.actions)})"
                    )
                    continue
                for role, obj in (("target", step.target), ("env_object", step.env_object)):
                    if obj is not None and obj not in names:
                        problems.append(
                            f"step {i}: {role} '{obj}' is not an object of the scene ({', '.join(sorted(names))})"
                        )
                args = (step.target, *([step.env_object] if step.env_object else []))
                bound = bind(evidence.domain, problem, GroundedSkill(step.skill, args))
                if isinstance(bound, str) and not problems:
                    problems.append(f"step {i} ({step.skill}): {bound}")
                if frames and (step.event is None or not 1 <= step.event <= len(frames)):
                    problems.append(f"step {i}: event {step.event} is not one of the events 1..{len(frames)}")
            if not answer.steps:
                problems.append("no steps")
            return "; ".join(problems) or None

        images = [f.image for f in frames]
        answer = self._ask("skills", [system(SYSTEM), user(text, *images)], SkillSequenceAnswer, validate)
        steps = []
        for step in answer.steps:
            frame = frames[step.event - 1] if frames and step.event else None
            nxt = frames[step.event].t_s if frame and step.event < len(frames) else evidence.end_s
            steps.append(
                DemoStep(
                    skill=step.skill,
                    target=step.target,
                    context=step.env_object,
                    start_s=frame.t_s if frame else None,
                    end_s=nxt if frame else None,
                    status=", ".join(f"{r}: {s}" for r, s in sorted(frame.statuses.items()))
                    if frame and frame.statuses
                    else None,
                )
            )
        return steps

    # --- conditions ---

    def initial_condition(self, library: type[SkillLibrary], domain: Domain, slot: ConditionSlot) -> InitialCondition:
        spec = library.spec(slot.skill)
        text = PROMPTS.render(
            "condition_initial",
            skill=slot.skill,
            variant=f" (variant {slot.variant})" if slot.variant else "",
            domain=domain.to_pddl(),
            doc=spec.doc or "(none)",
            default=str(slot.default),
            interface=allowed_interface(),
        )
        checked: dict[str, ConditionVersion] = {}

        def validate(answer: ConditionAnswer) -> str | None:
            try:
                checked["version"] = version(answer.source, slot.name)
            except SandboxError as err:
                return f"the sandbox rejects the condition: {err}"
            if answer.signal + "(" not in answer.source:
                return f"the condition does not read the signal it names: p.{answer.signal}()"
            if not checked["version"].thresholds:
                return "assign each numeric threshold to a named local (e.g. threshold_n = 10.0), so it can be updated"
            return None

        answer = self._ask("conditions", [system(SYSTEM), user(text)], ConditionAnswer, validate)
        return InitialCondition(checked["version"], answer.signal, answer.rationale)

    def update_condition(
        self, slot: ConditionSlot, initial: InitialCondition, signal: ResistanceSignal
    ) -> ConditionVersion:
        variant = f" (variant {slot.variant})" if slot.variant else ""
        text = PROMPTS.render(
            "condition_update",
            signal=signal.name,
            skill=slot.skill,
            variant=variant,
            source=initial.version.source,
            names=", ".join(sorted(initial.version.thresholds)),
        )
        plot = signal_png(signal, f"{slot.skill}{variant}: {signal.name}", initial.version.thresholds)
        updated: dict[str, ConditionVersion] = {}

        def validate(answer: ThresholdAnswer) -> str | None:
            try:
                updated["version"] = with_thresholds(initial.version, slot.name, answer.thresholds)
            except LemmoError as err:
                return str(err)
            return None

        self._ask("conditions", [system(SYSTEM), user(text, plot)], ThresholdAnswer, validate)
        return updated["version"]

    def usage(self) -> dict[str, StageUsage]:
        out = {}
        for stage, used in self.client.ledger.stages.items():
            out[stage] = StageUsage(
                requests=used.requests,
                prompt_tokens=used.prompt_tokens,
                completion_tokens=used.completion_tokens,
                images=used.images,
                cache_hits=used.cache_hits,
                prompt_hashes=self._hashes.get(stage, []),
            )
        return out


def llm_reasoner(model: str, options: ReasonerOptions) -> LLMReasoner:
    """The registered `llm:MODEL` reasoner: on `options.llm_config`, else on `model` and the environment.

    Raises:
        LLMConfigError: the configuration from the environment is incomplete or malformed.
    """
    config = options.llm_config or LLMConfig.from_environment(model=model, **options.llm_options)
    return LLMReasoner(config)
