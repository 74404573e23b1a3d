"""Measured tactile quality on held-out simulated demonstrations (`lemmo tactile eval`): each classifier segments
each held-out recording, and its events and clip patterns are scored (`tactile_scores`) against the truth its pad
loads imply (`tactile_truth`). The truth's and the scores' public names are importable from here too.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Iterable
from dataclasses import asdict
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field

from lemmo.demonstration.ground_truth import read_ground_truth
from lemmo.errors import LemmoError
from lemmo.eval.tactile_scores import Confusion, EventMiss, EventScore, Matching, match_events
from lemmo.eval.tactile_truth import (
    TrueEvent,
    TruthParams,
    demonstration_truth,
    event_patterns,
    true_events,
    true_patterns,
)
from lemmo.registry import simulated_task, simulated_task_names
from lemmo.tactile.registry import classifier_names, get_classifier, loadable_classifier_names
from lemmo.tactile.segment import EventStatus

POOLED = "all"  # the report's totals over every task (the default classifier is the better one here)
# Never used to train the shipped TimeSformer nor to set the analytic thresholds (docs/tactile.md, "Measured
# quality", names the seeds that were, and the further held-out sets).
HELD_OUT_SEEDS = (201, 202, 203)

__all__ = [
    "HELD_OUT_SEEDS",
    "POOLED",
    "Confusion",
    "DemoResult",
    "EventMiss",
    "EventScore",
    "Matching",
    "TactileEvalReport",
    "TaskResult",
    "TrueEvent",
    "TruthParams",
    "demonstration_truth",
    "evaluate_demonstration",
    "evaluate_tactile",
    "event_patterns",
    "held_out_demonstration",
    "match_events",
    "summarise",
    "true_events",
    "true_patterns",
]


class DemoResult(BaseModel):
    """One classifier on one demonstration."""

    model_config = ConfigDict(extra="forbid")

    task: str
    seed: int
    classifier: str
    file: str
    duration_s: float
    events: EventScore
    by_status: dict[str, EventScore]
    clip_accuracy: float
    confusion: Confusion
    misses: list[EventMiss] = Field(description="true events not detected (fn) and detections not true (fp)")


class TaskResult(BaseModel):
    """One classifier on all held-out demonstrations of one task."""

    model_config = ConfigDict(extra="forbid")

    task: str
    classifier: str
    seeds: list[int]
    events: EventScore
    by_status: dict[str, EventScore]
    clip_accuracy: float
    confusion: Confusion


class TactileEvalReport(BaseModel):
    """What `lemmo tactile eval` measured."""

    model_config = ConfigDict(extra="forbid")

    tolerance_s: float
    truth: dict[str, float] = Field(description="the TruthParams the true patterns and events come from")
    results: list[TaskResult]
    demos: list[DemoResult]
    best_classifier: dict[str, str] = Field(
        description="per task and over all ('all'), the classifier with the higher event F1"
    )


def evaluate_demonstration(
    path: str | Path,
    task: str,
    seed: int,
    classifier: str,
    tolerance_s: float = 0.3,
    params: TruthParams = TruthParams(),
    checkpoint: str | Path | None = None,
) -> DemoResult:
    """Segment the demonstration at `path` with `classifier` (the TimeSformer from `checkpoint`, default the
    shipped one) and score it against its pad-load ground truth."""
    from lemmo.demonstration import load
    from lemmo.tactile.pipeline import demonstration_patterns
    from lemmo.tactile.segment import segment

    truth = read_ground_truth(path)
    if truth is None or not truth.tactile_loads:
        raise LemmoError(
            f"{path}: ground_truth/tactile_loads: missing; expected the pad loads of a simulated recording "
            "(record it again with this version of lemmo)"
        )
    true_ev, true_pat = demonstration_truth(truth.tactile_loads, params)
    with load(path) as demo:
        streams = demonstration_patterns(demo, classifier, checkpoint)
        duration = max(float(s.t_s[-1]) - float(s.t_s[0]) for s in demo.tactile.values())
    missing = sorted(set(streams) ^ set(true_pat))
    if missing:
        raise LemmoError(f"{path}: tactile streams {missing} are not both in the recording and in its ground truth")
    seg = segment(streams, classifier)
    confusion = Confusion()
    for name in sorted(streams):
        confusion.add(true_pat[name], streams[name])
    t_list = [(e.t_s, e.robot, e.status.value) for e in true_ev]
    d_list = [(e.t_s, e.robot, e.status.value) for e in seg.events]
    matching = match_events(t_list, d_list, tolerance_s)
    by_status = {}
    for status in EventStatus:
        m = match_events(
            [e for e in t_list if e[2] == status.value], [e for e in d_list if e[2] == status.value], tolerance_s
        )
        by_status[status.value] = m.score()
    misses = [EventMiss(kind="fn", t_s=t_list[i][0], robot=t_list[i][1], status=t_list[i][2]) for i in matching.missed]
    misses += [
        EventMiss(kind="fp", t_s=d_list[j][0], robot=d_list[j][1], status=d_list[j][2]) for j in matching.spurious
    ]
    return DemoResult(
        task=task,
        seed=seed,
        classifier=classifier,
        file=str(path),
        duration_s=duration,
        events=matching.score(),
        by_status=by_status,
        clip_accuracy=confusion.accuracy,
        confusion=confusion,
        misses=sorted(misses, key=lambda m: m.t_s),
    )


def summarise(demos: list[DemoResult], tolerance_s: float, params: TruthParams) -> TactileEvalReport:
    """Per task (and, over several tasks, pooled as 'all') and classifier totals over the demonstrations, and the
    better classifier of each."""
    results = []
    for task in (*sorted({d.task for d in demos}), POOLED):
        for classifier in classifier_names():
            mine = [d for d in demos if task in (d.task, POOLED) and d.classifier == classifier]
            if not mine or (task == POOLED and len({d.task for d in mine}) < 2):
                continue
            results.append(_totals(task, classifier, mine))
    best = {}
    for task in (*sorted({d.task for d in demos}), POOLED):
        scored = [r for r in results if r.task == task]
        if scored:
            best[task] = max(scored, key=lambda r: (r.events.f1, r.clip_accuracy)).classifier
    return TactileEvalReport(
        tolerance_s=tolerance_s, truth=asdict(params), results=results, demos=demos, best_classifier=best
    )


def _totals(task: str, classifier: str, mine: list[DemoResult]) -> TaskResult:
    """One classifier's totals over the demonstrations `mine` (of `task`, or of every task when it is 'all')."""
    events = sum((d.events for d in mine[1:]), mine[0].events)
    by_status = {s: sum((d.by_status[s] for d in mine[1:]), mine[0].by_status[s]) for s in mine[0].by_status}
    confusion = sum((d.confusion for d in mine[1:]), mine[0].confusion)
    return TaskResult(
        task=task,
        classifier=classifier,
        seeds=sorted({d.seed for d in mine}),
        events=events,
        by_status=by_status,
        clip_accuracy=confusion.accuracy,
        confusion=confusion,
    )


def held_out_demonstration(task: str, seed: int, demos_dir: Path) -> Path:
    """The recording of `task` with `seed` in `demos_dir`, recorded there first if it is not yet (a cache by seed)."""
    if task not in simulated_task_names():
        raise LemmoError(f"--task {task!r}: expected one of {simulated_task_names()}")
    path = Path(demos_dir) / f"{task}_seed{seed}.h5"
    if path.exists():
        truth = read_ground_truth(path)
        if truth is not None and truth.tactile_loads:
            return path
    from lemmo.scene import default_scene_path, load_scene

    simulated_task(task).simulator.record(load_scene(default_scene_path(task)), path, seed=seed)
    return path


def evaluate_tactile(
    tasks: Iterable[str] | None = None,
    classifiers: Iterable[str] | None = None,
    seeds: Iterable[int] = HELD_OUT_SEEDS,
    demos_dir: str | Path | None = None,
    tolerance_s: float = 0.3,
    params: TruthParams = TruthParams(),
    progress: Callable[[str], None] | None = None,
    checkpoint: str | Path | None = None,
) -> TactileEvalReport:
    """Record (or reuse from `demos_dir`) each task's held-out demonstrations and score each classifier on them
    (None: every registered one).

    `progress(description)` is called before each step (recording or segmenting one demonstration); `checkpoint`
    is the TimeSformer's (default: the shipped one). Without
    `demos_dir` the recordings go to a temporary folder that is removed afterwards.
    """
    classifiers = loadable_classifier_names() if classifiers is None else list(classifiers)
    tasks, seeds = list(tasks or simulated_task_names()), list(seeds)
    for classifier in classifiers:
        get_classifier(classifier)  # an unknown name is refused before anything is recorded
    with tempfile.TemporaryDirectory(prefix="lemmo-tactile-eval-") as scratch:
        folder = Path(demos_dir) if demos_dir is not None else Path(scratch)
        folder.mkdir(parents=True, exist_ok=True)
        demos = []
        for task in tasks:
            for seed in seeds:
                if progress:
                    progress(f"{task} seed {seed}: recording (or reusing)")
                path = held_out_demonstration(task, seed, folder)
                for classifier in classifiers:
                    if progress:
                        progress(f"{task} seed {seed}: {classifier}")
                    demos.append(evaluate_demonstration(path, task, seed, classifier, tolerance_s, params, checkpoint))
    return summarise(demos, tolerance_s, params)
