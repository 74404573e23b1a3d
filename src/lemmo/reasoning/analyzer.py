"""The analyzer: one demonstration -> DemoTaskPlan, through the reasoner's stages.

segmentation (`lemmo.tactile`) -> key timestamps -> key frames and abstract states -> translate -> skill sequence
-> learned preconditions -> success conditions (initial, then updated on each skill's demonstrated F/T segment).
Ablations, as the paper's control groups: A key frames without status, B uniformly sampled frames without status,
C no F/T update (conditions keep their initial thresholds), D no demonstration (library and task description only;
the scene is the one the demonstration was recorded in).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from functools import partial
from pathlib import Path

from lemmo.demonstration import Demonstration, load
from lemmo.pddl.domain import Domain
from lemmo.pddl.problem import problem_from_scene
from lemmo.reasoning import recognition
from lemmo.reasoning.arming import learned_arming
from lemmo.reasoning.condition_source import ConditionSlot, slots
from lemmo.reasoning.demo_plan import (
    DemoStep,
    DemoTaskPlan,
    LearnedCondition,
    LearnedPrecondition,
    Provenance,
    StageUsage,
    UnexplainedSpan,
)
from lemmo.reasoning.errors import ReasoningError
from lemmo.reasoning.frames import key_frames, uniform_times
from lemmo.reasoning.observed_state import observe
from lemmo.reasoning.reasoner import Reasoner, SkillEvidence
from lemmo.reasoning.signals import resistance, track
from lemmo.skills.library import SkillLibrary
from lemmo.skills.loading import load_library
from lemmo.tactile import pipeline
from lemmo.tactile.segment import Segmentation

ABLATIONS = ("none", "A", "B", "C", "D")
Progress = Callable[[str], None]


@contextmanager
def _opened(demo: str | Path | Demonstration) -> Iterator[Demonstration]:
    if isinstance(demo, Demonstration):
        yield demo
        return
    with load(demo) as loaded:
        yield loaded


def analyze(
    demo: str | Path | Demonstration,
    library: str | type[SkillLibrary],
    reasoner: Reasoner,
    ablation: str = "none",
    segmentation: Segmentation | None = None,
    progress: Progress | None = None,
) -> DemoTaskPlan:
    """Learn the demonstration task plan. `segmentation` skips the tactile stage (it is computed otherwise)."""
    if ablation not in ABLATIONS:
        raise ReasoningError(f"ablation: '{ablation}' is unknown; expected one of {', '.join(ABLATIONS)}")
    say = progress or (lambda message: None)
    lib = load_library(library) if isinstance(library, str) else library
    durations: dict[str, float] = {}
    with _opened(demo) as d:
        where = str(d.path) if d.path else "(in memory)"
        scene = d.meta.scene
        if scene is None:
            raise ReasoningError(
                f"{where}: meta.scene: missing; the analyzer needs the scene the demonstration was recorded in"
            )

        started = time.perf_counter()
        say(f"translate: library '{lib.NAME}' -> PDDL domain ({reasoner.name})")
        domain = reasoner.translate(lib)
        durations["translate"] = time.perf_counter() - started

        started = time.perf_counter()
        evidence = _evidence(d, lib, domain, ablation, segmentation, say, reasoner.reads_images)
        say(
            f"skills: {len(evidence.states[1:])} key state(s), {len(evidence.frames)} frame(s) to the {reasoner.name} reasoner"
        )
        steps = reasoner.skill_sequence(evidence)
        learned = []
        unexplained: list[UnexplainedSpan] = []
        if ablation != "D":
            problem = problem_from_scene(scene, domain, lib)
            unexplained = _unexplained(evidence, steps, problem)
            for span in unexplained:
                say(f"skills: unexplained: {span.line()}")
            sequence = [s.grounded() for s in steps]
            learned = recognition.learned_preconditions(
                domain, problem, sequence, partial(recognition.step_variant, lib, scene)
            )
            for pre in learned:
                domain = domain.with_precondition(pre.action, pre.literal, pre.variant)
        durations["skills"] = time.perf_counter() - started
        say(f"skills: {' '.join(s.to_pddl() for s in steps)}; learned {[_said(p) for p in learned]}")

        started = time.perf_counter()
        conditions = [_condition(d, lib, domain, reasoner, slot, steps, ablation, say) for slot in slots(lib)]
        durations["conditions"] = time.perf_counter() - started

    used = reasoner.usage()
    stages = {
        name: used.get(name, StageUsage()).model_copy(update={"duration_s": round(durations[name], 4)})
        for name in durations
    }
    return DemoTaskPlan(
        task=scene.task,
        task_description=d.meta.task_description or scene.description,
        library=library if isinstance(library, str) else lib.NAME,
        domain_pddl=domain.to_pddl(),
        learned_preconditions=learned,
        steps=steps,
        conditions=conditions,
        unexplained=unexplained,
        provenance=Provenance(
            reasoner=reasoner.name,
            model=reasoner.model,
            ablation=ablation,
            demonstration=None if ablation == "D" else where,
            stages=stages,
        ),
    )


def _unexplained(evidence: SkillEvidence, steps: list[DemoStep], problem) -> list[UnexplainedSpan]:
    """The demonstrated spans no step of `steps` explains (`recognition.unexplained_spans`)."""
    e = evidence
    return recognition.unexplained_spans(
        e.observed, steps, e.library, e.domain, problem, e.states, e.end_s, e.tracks, e.scene
    )


def _said(pre: LearnedPrecondition) -> str:
    return f"{pre.action}{f' [{pre.variant}]' if pre.variant else ''}: {pre.literal}"


def _evidence(
    d: Demonstration,
    lib: type[SkillLibrary],
    domain: Domain,
    ablation: str,
    segmentation: Segmentation | None,
    say: Progress,
    reads_images: bool,
) -> SkillEvidence:
    scene = d.meta.scene
    base = dict(
        library=lib,
        domain=domain,
        scene=scene,
        task_description=d.meta.task_description or scene.description,
        object_descriptions=d.meta.object_descriptions
        or {o.name: o.description for o in scene.objects if o.description},
    )
    if ablation == "D":
        return SkillEvidence(**base)
    if segmentation is None:
        say("segment: tactile streams -> events and key timestamps")
        segmentation = pipeline.segment_demonstration(d)
    else:
        _check_segmentation(d, segmentation)
    keys = segmentation.key_timestamps_s
    say(f"segment: {len(segmentation.events)} event(s), {len(keys)} key timestamp(s)")
    with_status = ablation in ("none", "C")
    times = keys if ablation != "B" else uniform_times(d.t_start_s, d.t_end_s, max(len(keys), 1))
    states = observe(d, [d.t_start_s, *times], segmentation if with_status else None)
    frames = key_frames(d, times, [s.statuses() for s in states[1:]]) if reads_images else []
    return SkillEvidence(**base, frames=frames, states=states, end_s=d.t_end_s, tracks=partial(track, d))


def _check_segmentation(d: Demonstration, segmentation: Segmentation) -> None:
    """ReasoningError unless `segmentation` can be this demonstration's: its sensors are the demonstration's tactile
    streams and its key timestamps lie within the recording."""
    where = str(d.path) if d.path else "(in memory)"
    if set(segmentation.sensors) != set(d.tactile):
        raise ReasoningError(
            f"segmentation: sensors {sorted(segmentation.sensors)}, but {where} has the tactile "
            f"streams {sorted(d.tactile)}: it is the segmentation of another demonstration"
        )
    outside = [t for t in segmentation.key_timestamps_s if not d.t_start_s - 1e-6 <= t <= d.t_end_s + 1e-6]
    if outside:
        raise ReasoningError(
            f"segmentation: key timestamps {outside[:3]} s lie outside {where}'s recording "
            f"({d.t_start_s:.3f}-{d.t_end_s:.3f} s): it is the segmentation of another demonstration"
        )


def _of_slot(scene, slot: ConditionSlot, step: DemoStep) -> bool:
    """Whether `step` runs the slot's skill, and its variant (the contextual object's kind) where the slot has one."""
    if step.skill != slot.skill:
        return False
    return not slot.variant or (getattr(scene.object(step.context), "kind", "") if step.context else "") == slot.variant


def _segment_step(lib: type[SkillLibrary], scene, slot: ConditionSlot, steps: list[DemoStep]) -> DemoStep | None:
    """The observed step of the slot's skill (and variant: the contextual object's kind) that ended on its condition:
    the first such step, or its last repetition on the same objects with only grasps and releases in between
    (a stroke that ended without the condition is done again after a regrasp, as a cap is tightened)."""
    kinds = recognition.skill_kinds(lib)
    chosen: DemoStep | None = None
    between: set[str] = set()
    for step in steps:
        if not (_of_slot(scene, slot, step) and step.start_s is not None and step.end_s is not None):
            between |= kinds.get(step.skill, {"other"}) if chosen is not None else set()
            continue
        if chosen is None:
            chosen = step
        elif (step.target, step.context) == (chosen.target, chosen.context) and between <= {"grasp", "release"}:
            chosen = step
        else:
            break
        between = set()
    return chosen


def _held_segment(lib: type[SkillLibrary], scene, slot: ConditionSlot, steps: list[DemoStep]) -> DemoStep | None:
    """The first inferred step of the slot's skill (and variant) that needs its target held, given the span of the
    latest observed grasp of that target before it: the hold it must have run in (without tactile statuses a hold
    is one observation from the grasp to the release, and a skill seen by its force alone is inferred)."""
    kinds = recognition.skill_kinds(lib)
    held = f"({lib.HELD_PREDICATE} ?target)"
    if held not in lib.spec(slot.skill).precondition:
        return None
    for i, step in enumerate(steps):
        if step.observed or not _of_slot(scene, slot, step):
            continue
        hold = next(
            (
                s
                for s in reversed(steps[:i])
                if s.observed and "grasp" in kinds.get(s.skill, set()) and s.target == step.target
            ),
            None,
        )
        if hold is not None and hold.start_s is not None and hold.end_s is not None:
            return step.model_copy(update={"robot": hold.robot, "start_s": hold.start_s, "end_s": hold.end_s})
    return None


def _condition(
    d: Demonstration,
    lib: type[SkillLibrary],
    domain: Domain,
    reasoner: Reasoner,
    slot: ConditionSlot,
    steps: list[DemoStep],
    ablation: str,
    say: Progress,
) -> LearnedCondition:
    initial = reasoner.initial_condition(lib, domain, slot)
    learned = LearnedCondition(
        skill=slot.skill,
        variant=slot.variant,
        signal=initial.signal,
        initial=initial.version,
        rationale=initial.rationale,
    )
    if ablation in ("C", "D"):
        return learned
    step = _segment_step(lib, d.meta.scene, slot, steps) or _held_segment(lib, d.meta.scene, slot, steps)
    if step is None:
        say(f"conditions: {slot.name}: no demonstrated segment; the initial condition stays")
        return learned.model_copy(
            update={"rationale": f"{initial.rationale}; not seen in the demonstration, not updated"}
        )
    kind = "torque" if initial.signal == "resistance_torque_nm" else "force"
    robots = [step.robot] if step.robot else sorted(d.wrench)
    along = step.resistance_along
    read = [resistance(d, r, step.start_s, step.end_s, kind, along) for r in robots]
    signals = [s for s in read if s is not None]
    if not signals:
        say(f"conditions: {slot.name}: the hand did not move in its segment; the initial condition stays")
        return learned
    signal = max(signals, key=lambda s: float(s.values.max() - s.values.min()))
    updated = reasoner.update_condition(slot, initial, signal)
    say(f"conditions: {slot.name}: {initial.version.thresholds} -> {updated.thresholds}")
    arming = learned_arming(d, signal, updated, slot.name) if slot.rises else None
    if arming is not None:
        say(f"conditions: {slot.name}: armed at {arming.distance_m} m / {arming.angle_rad} rad ({arming.evidence})")
    return learned.model_copy(update={"updated": updated, "arming": arming})
