"""Segmentation: per-sensor pattern streams to the object-status timeline of each robot and its events.

Per robot, the two fingers' pattern probabilities are put on a common time grid and averaged (a finger without data
there does not vote; contact on one finger is contact). The most probable pattern gives the object's status
(sourcing: grasped, uniform flow: under linear force, twisted flow: under torque, sinking: released). The status
sequence is then debounced: gaps shorter than `bridge_gap_s` are bridged, runs shorter than `min_run_s` join their
neighbour, and force or torque runs shorter than `min_load_run_s` are no change (the status before them carries
on). Every change of status is an event at the time the new status starts (a key timestamp); the status after
contact is 'contact_ended'. Where neither finger has data the timeline says 'gap'; a change across a gap is
reported at the gap's end and marked `after_gap`, since its exact time is unknown.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from pathlib import Path

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from lemmo.demonstration.limits import MAX_SAMPLES
from lemmo.tactile.errors import SegmentationFileError, TactileError
from lemmo.tactile.patterns import PATTERNS, Pattern, PatternStream
from lemmo.tactile.registry import DEFAULT_CLASSIFIER
from lemmo.utils.jsonio import read_json_model


class ObjectStatus(str, Enum):
    """The status of the object in a robot's hand, as the tactile sensors see it."""

    NO_CONTACT = "no_contact"
    GRASPED = "grasped"
    RELEASED = "released"
    UNDER_LINEAR_FORCE = "under_linear_force"
    UNDER_TORQUE = "under_torque"
    GAP = "gap"  # no usable tactile data


class EventStatus(str, Enum):
    """The status an event changes to."""

    GRASPED = "grasped"
    RELEASED = "released"
    UNDER_LINEAR_FORCE = "under_linear_force"
    UNDER_TORQUE = "under_torque"
    CONTACT_ENDED = "contact_ended"


STATUS_OF_PATTERN: dict[Pattern, ObjectStatus] = {
    Pattern.NO_CONTACT: ObjectStatus.NO_CONTACT,
    Pattern.SOURCING: ObjectStatus.GRASPED,
    Pattern.SINKING: ObjectStatus.RELEASED,
    Pattern.UNIFORM_FLOW: ObjectStatus.UNDER_LINEAR_FORCE,
    Pattern.TWISTED_FLOW: ObjectStatus.UNDER_TORQUE,
}
_EVENT_OF_STATUS = {
    ObjectStatus.NO_CONTACT: EventStatus.CONTACT_ENDED,
    ObjectStatus.GRASPED: EventStatus.GRASPED,
    ObjectStatus.RELEASED: EventStatus.RELEASED,
    ObjectStatus.UNDER_LINEAR_FORCE: EventStatus.UNDER_LINEAR_FORCE,
    ObjectStatus.UNDER_TORQUE: EventStatus.UNDER_TORQUE,
}


@dataclass(frozen=True)
class SegmentParams:
    """Debouncing and merging settings."""

    min_run_s: float = 0.15  # a status must hold this long to count
    min_load_run_s: float = 0.3  # a linear force or torque must hold this long to count: a contact that jolts
    # or settles turns the field for one change window (0.3 s) and is no load (nor is it in `lemmo.eval.tactile_truth`)
    bridge_gap_s: float = 0.2  # shorter gaps (a few blank frames) are bridged
    max_sample_age_s: float = 0.1  # a finger's frame farther than this from a grid time leaves it without data


class TactileEvent(BaseModel):
    """A change of the object's status in one robot's hand."""

    model_config = ConfigDict(extra="forbid")

    t_s: float
    robot: str
    status: EventStatus
    fingers: list[str] = Field(description="fingers whose own pattern shows the new status for most of its run")
    confidence: float = Field(ge=0.0, le=1.0, description="mean probability of the new status over its run")
    after_gap: bool = Field(default=False, description="the change happened during a gap; t_s is the gap's end")


class StatusInterval(BaseModel):
    """The object's status in one robot's hand over [start_s, end_s)."""

    model_config = ConfigDict(extra="forbid")

    robot: str
    status: ObjectStatus
    start_s: float
    end_s: float


class Segmentation(BaseModel):
    """Events, key timestamps and the object-status timeline of a demonstration's tactile streams."""

    model_config = ConfigDict(extra="forbid")

    classifier: str
    sensors: list[str]
    events: list[TactileEvent]
    timeline: list[StatusInterval]
    key_timestamps_s: list[float] = Field(description="times of the events, sorted, each once")


def load_segmentation(path: str | Path) -> Segmentation:
    """Read a segmentation (`lemmo segment --json`, a run folder's segmentation.json); TactileError names the file
    and each bad field."""
    return read_json_model(path, Segmentation, SegmentationFileError, "a segmentation (JSON)")


@dataclass
class _Run:
    status: ObjectStatus
    start: int  # grid index, inclusive
    end: int  # grid index, exclusive


MAX_GRID_POINTS = MAX_SAMPLES
"""Most points of the common time grid: as many as a demonstration's stream may have samples."""


def _grid(streams: list[PatternStream]) -> np.ndarray:
    """A common time grid at the fastest median frame period, over the union of the streams' spans."""
    periods = [float(np.median(np.diff(s.t_s))) for s in streams if len(s) > 1]
    period = min(periods) if periods else 1.0 / 30.0
    t0 = min(float(s.t_s[0]) for s in streams if len(s))
    t1 = max(float(s.t_s[-1]) for s in streams if len(s))
    points = (t1 - t0) / period + 1
    if points > MAX_GRID_POINTS:
        raise TactileError(
            "tactile streams",
            f"a common grid at their fastest frame period ({period:g} s) over {t1 - t0:g} s has {points:.3g} points; "
            f"segmentation resamples onto at most {MAX_GRID_POINTS}",
        )
    return t0 + period * np.arange(int(round((t1 - t0) / period)) + 1)


def _on_grid(stream: PatternStream, grid: np.ndarray, max_age_s: float) -> np.ndarray:
    """(G, P) probabilities of the nearest frame to each grid time; NaN where none is within `max_age_s`."""
    out = np.full((len(grid), len(PATTERNS)), np.nan)
    if len(stream) == 0:
        return out
    idx = np.clip(np.searchsorted(stream.t_s, grid), 1, max(len(stream) - 1, 1))
    if len(stream) == 1:
        idx = np.zeros_like(idx)
    else:
        left_closer = np.abs(stream.t_s[idx - 1] - grid) <= np.abs(stream.t_s[idx] - grid)
        idx = np.where(left_closer, idx - 1, idx)
    near = np.abs(stream.t_s[idx] - grid) <= max_age_s
    out[near] = stream.probabilities[idx[near]]
    return out


def _merge_fingers(per_finger: list[np.ndarray]) -> np.ndarray:
    """(G, P) merged probabilities: mean over the fingers with data; no contact only if no finger has contact."""
    stack = np.stack(per_finger)  # (F, G, P)
    has = np.isfinite(stack).all(2)  # (F, G)
    n = has.sum(0)
    merged = np.where(has[..., None], stack, 0.0).sum(0) / np.maximum(n, 1)[:, None]
    no_contact = PATTERNS.index(Pattern.NO_CONTACT)
    votes = np.where(has, np.argmax(np.nan_to_num(stack, nan=-1.0), axis=2), no_contact)
    contact_somewhere = (votes != no_contact).any(0)
    merged[contact_somewhere, no_contact] = 0.0
    merged /= np.maximum(merged.sum(1, keepdims=True), 1e-12)
    merged[n == 0] = np.nan
    return merged


def _agrees(probabilities: np.ndarray, column: int) -> bool:
    """Whether a finger's own most probable pattern is `column` in at least half of its frames with data."""
    has = np.isfinite(probabilities).all(1)
    return bool(has.any()) and float(np.mean(np.argmax(probabilities[has], axis=1) == column)) >= 0.5


def _runs(statuses: list[ObjectStatus]) -> list[_Run]:
    runs: list[_Run] = []
    for k, status in enumerate(statuses):
        if runs and runs[-1].status is status:
            runs[-1].end = k + 1
        else:
            runs.append(_Run(status, k, k + 1))
    return runs


def _coalesce(runs: list[_Run]) -> list[_Run]:
    out: list[_Run] = []
    for run in runs:
        if out and out[-1].status is run.status:
            out[-1].end = run.end
        else:
            out.append(_Run(run.status, run.start, run.end))
    return out


def _debounce(runs: list[_Run], period_s: float, params: SegmentParams) -> list[_Run]:
    """Bridge short gaps, then let short runs join a neighbour, shortest first, until every run is long enough."""
    bridged = []
    for k, run in enumerate(runs):
        short_gap = run.status is ObjectStatus.GAP and (run.end - run.start) * period_s < params.bridge_gap_s
        if short_gap and 0 < k < len(runs) - 1:
            bridged.append(_Run(bridged[-1].status, run.start, run.end))  # the status before carries on
        else:
            bridged.append(run)
    runs = _coalesce(bridged)
    min_len = params.min_run_s / period_s
    while len(runs) > 1:
        candidates = [k for k, r in enumerate(runs) if r.status is not ObjectStatus.GAP and r.end - r.start < min_len]
        if not candidates:
            break
        k = min(candidates, key=lambda i: runs[i].end - runs[i].start)
        neighbours = [j for j in (k - 1, k + 1) if 0 <= j < len(runs) and runs[j].status is not ObjectStatus.GAP]
        if not neighbours:
            runs[k] = _Run(ObjectStatus.GAP, runs[k].start, runs[k].end)  # an isolated flicker between gaps
        else:
            j = max(neighbours, key=lambda i: runs[i].end - runs[i].start)
            runs[k] = _Run(runs[j].status, runs[k].start, runs[k].end)
        runs = _coalesce(runs)
    return _drop_short_loads(runs, params.min_load_run_s / period_s)


_LOADS = (ObjectStatus.UNDER_LINEAR_FORCE, ObjectStatus.UNDER_TORQUE)
_HELD = (ObjectStatus.GRASPED, *_LOADS)


def _drop_short_loads(runs: list[_Run], min_len: float) -> list[_Run]:
    """Force and torque runs shorter than `min_len` grid steps, shortest first, are no change of status: the status
    before them carries on (a grasp, or the pull a torque jolt happened in; at a contact's start: a grasp)."""
    while True:
        short = [k for k, r in enumerate(runs) if r.status in _LOADS and r.end - r.start < min_len]
        if not short:
            return runs
        k = min(short, key=lambda i: runs[i].end - runs[i].start)
        before = runs[k - 1].status if k > 0 else ObjectStatus.GAP
        status = before if before in _HELD else ObjectStatus.GRASPED
        runs[k] = _Run(status, runs[k].start, runs[k].end)
        runs = _coalesce(runs)


def segment_robot(
    robot: str, fingers: dict[str, PatternStream], params: SegmentParams = SegmentParams()
) -> tuple[list[TactileEvent], list[StatusInterval]]:
    """Events and timeline of one robot from the pattern streams of its fingers (keyed by finger name)."""
    if not fingers:
        raise TactileError(f"robot {robot}", "no tactile stream; expected one per finger")
    streams = list(fingers.values())
    if all(len(s) == 0 for s in streams):
        raise TactileError(f"robot {robot}", "every tactile stream is empty")
    grid = _grid(streams)
    period = float(grid[1] - grid[0]) if len(grid) > 1 else 1.0 / 30.0
    per_finger = [_on_grid(s, grid, params.max_sample_age_s) for s in streams]
    merged = _merge_fingers(per_finger)
    labels = np.where(np.isfinite(merged).all(1), np.argmax(np.nan_to_num(merged, nan=-1.0), axis=1), -1)
    statuses = [STATUS_OF_PATTERN[PATTERNS[k]] if k >= 0 else ObjectStatus.GAP for k in labels]
    runs = _debounce(_runs(statuses), period, params)

    def time_at(index: int) -> float:  # to the microsecond, so that key timestamps are the events' times
        return round(float(grid[index]) if index < len(grid) else float(grid[-1] + period), 6)

    timeline = [
        StatusInterval(robot=robot, status=r.status, start_s=time_at(r.start), end_s=time_at(r.end)) for r in runs
    ]
    events = []
    names = list(fingers)
    for k, run in enumerate(runs):
        if run.status is ObjectStatus.GAP or k == 0:
            continue
        previous = runs[k - 1]
        after_gap = previous.status is ObjectStatus.GAP
        if after_gap:
            before = next((r for r in reversed(runs[: k - 1]) if r.status is not ObjectStatus.GAP), None)
            if before is None or before.status is run.status:
                continue  # nothing known before the gap, or nothing changed across it
        column = next(PATTERNS.index(p) for p, s in STATUS_OF_PATTERN.items() if s is run.status)
        agree = [names[i] for i, own in enumerate(per_finger) if _agrees(own[run.start : run.end], column)]
        confidence = float(np.nanmean(merged[run.start : run.end, column]))
        events.append(
            TactileEvent(
                t_s=time_at(run.start),
                robot=robot,
                status=_EVENT_OF_STATUS[run.status],
                fingers=agree,
                confidence=min(max(confidence, 0.0), 1.0),
                after_gap=after_gap,
            )
        )
    return events, timeline


def segment(
    streams: dict[str, PatternStream], classifier: str = DEFAULT_CLASSIFIER, params: SegmentParams = SegmentParams()
) -> Segmentation:
    """Segmentation of pattern streams keyed '<robot>/<finger>'."""
    by_robot: dict[str, dict[str, PatternStream]] = {}
    for name, stream in streams.items():
        parts = name.split("/")
        if len(parts) != 2 or not all(parts):
            raise TactileError(f"tactile stream '{name}'", "expected a name '<robot>/<finger>'")
        by_robot.setdefault(parts[0], {})[parts[1]] = stream
    if not by_robot:
        raise TactileError("tactile streams", "none given; segmentation needs at least one '<robot>/<finger>' stream")
    events: list[TactileEvent] = []
    timeline: list[StatusInterval] = []
    for robot in sorted(by_robot):
        robot_events, robot_timeline = segment_robot(robot, by_robot[robot], params)
        events += robot_events
        timeline += robot_timeline
    events.sort(key=lambda e: (e.t_s, e.robot))
    return Segmentation(
        classifier=classifier,
        sensors=sorted(streams),
        events=events,
        timeline=timeline,
        key_timestamps_s=sorted({e.t_s for e in events}),
    )


def score_events(
    detected: list[tuple[float, str]], truth: list[tuple[float, str]], tolerance_s: float = 0.3
) -> tuple[float, float]:
    """(precision, recall) of detected (t_s, status) events: a detection is right when a true event of the same
    status, not yet matched, lies within `tolerance_s` (the nearest is taken)."""
    used: set[int] = set()
    hits = 0
    for t, status in detected:
        near = [k for k, (tt, ts) in enumerate(truth) if k not in used and ts == status and abs(tt - t) <= tolerance_s]
        if near:
            used.add(min(near, key=lambda k: abs(truth[k][0] - t)))
            hits += 1
    precision = hits / len(detected) if detected else 1.0
    recall = hits / len(truth) if truth else 1.0
    return precision, recall
