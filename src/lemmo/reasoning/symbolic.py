"""The symbolic reasoner: no model. The domain from the library's declarations, the skill sequence by plan
recognition over abstract states (`recognition`), thresholds by change-point analysis (`thresholds`).

Without tactile statuses (ablations A and B) it sees only what the gripper and the hands' poses show: grasps,
releases, moves and turns; skills recognised only by their force are then inferred from the scene's goal, or
missed. Without a demonstration (D) the sequence is the plan for the demonstration scene's goal.
"""

from __future__ import annotations

from lemmo.pddl.domain import Domain
from lemmo.pddl.planner import solve
from lemmo.pddl.problem import problem_from_scene
from lemmo.pddl.skill_domain import domain_from_library
from lemmo.reasoning import recognition, thresholds
from lemmo.reasoning.condition_source import ConditionSlot, peak_drop_source, threshold_source, version, with_thresholds
from lemmo.reasoning.demo_plan import ConditionVersion, DemoStep, StageUsage
from lemmo.reasoning.evidence import InitialCondition, SkillEvidence
from lemmo.reasoning.registry import SYMBOLIC, ConditionStyle, ReasonerOptions
from lemmo.reasoning.signals import ResistanceSignal
from lemmo.skills.library import SkillLibrary


class SymbolicReasoner:
    """Plan recognition and change-point thresholds; `conditions` says how "force below" conditions are written:
    peak-then-drop (`ConditionStyle.STATEFUL`, the default) or the paper's plain threshold (`PLAIN`). It reads the
    statuses and the F/T at the key timestamps, no key frames."""

    name = SYMBOLIC.name
    model = None
    reads_images = SYMBOLIC.reads_images

    def __init__(self, conditions: ConditionStyle = ConditionStyle.STATEFUL):
        self.conditions = ConditionStyle(conditions)

    def translate(self, library: type[SkillLibrary]) -> Domain:
        return domain_from_library(library)

    def skill_sequence(self, evidence: SkillEvidence) -> list[DemoStep]:
        problem = problem_from_scene(evidence.scene, evidence.domain, evidence.library)
        if not evidence.has_demonstration:
            return [
                DemoStep(
                    skill=s.name, target=s.args[0], context=(s.args[1] if len(s.args) > 1 else None), observed=False
                )
                for s in solve(evidence.domain, problem)
            ]
        observed = evidence.observed
        steps = []
        for found in recognition.recognize(evidence.domain, problem, evidence.library, observed):
            obs = found.observation
            skill = found.skill
            steps.append(
                DemoStep(
                    skill=skill.name,
                    target=skill.args[0],
                    context=skill.args[1] if len(skill.args) > 1 else None,
                    robot=obs.robot if obs else None,
                    start_s=obs.t_s if obs else None,
                    end_s=obs.end_s if obs else None,
                    status=_status(evidence, obs),
                    resistance_along=obs.along if obs else None,
                    observed=obs is not None,
                )
            )
        return steps

    def initial_condition(self, library: type[SkillLibrary], domain: Domain, slot: ConditionSlot) -> InitialCondition:
        return InitialCondition(
            version(threshold_source(slot), slot.name), slot.signal, f"the library's default, {slot.default}"
        )

    def update_condition(
        self, slot: ConditionSlot, initial: InitialCondition, signal: ResistanceSignal
    ) -> ConditionVersion:
        if slot.rises:
            placed = thresholds.rise(signal.t_s, signal.values)
            (name,) = initial.version.thresholds
            return with_thresholds(initial.version, slot.name, {name: round(placed.threshold, 4)})
        if self.conditions is ConditionStyle.STATEFUL:
            peak_n, fraction = thresholds.peak_drop(signal.t_s, signal.values)
            return version(peak_drop_source(slot, round(peak_n, 4), round(fraction, 4)), slot.name)
        placed = thresholds.drop(signal.t_s, signal.values)
        (name,) = initial.version.thresholds
        return with_thresholds(initial.version, slot.name, {name: round(placed.threshold, 4)})

    def usage(self) -> dict[str, StageUsage]:
        return {}


def symbolic_reasoner(argument: str, options: ReasonerOptions) -> SymbolicReasoner:
    """The registered `symbolic` reasoner (it takes no argument) writing conditions in `options.conditions`."""
    return SymbolicReasoner(options.conditions)


def _status(evidence: SkillEvidence, obs: recognition.Observation | None) -> str | None:
    """The acting hand's tactile status in the abstract state in force when the observation starts."""
    if obs is None:
        return None
    current = [s for s in evidence.states if s.t_s <= obs.t_s + 1e-9]
    return current[-1].hands[obs.robot].status if current else None
