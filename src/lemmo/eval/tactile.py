"""Measured tactile quality on held-out simulated demonstrations (`lemmo tactile eval`).

The truth comes from the pad loads the simulator synthesised the tactile images from (`GroundTruth.tactile_loads`),
never from the images: thresholds on the physical load (normal force, shear, torsion) give

- per sensor and frame, the true marker-flow pattern of the clip centred on the frame (for the clip-level
  confusion matrix): the normal force rising or falling across the window is sourcing or sinking; otherwise
  torsion is twisted flow, shear uniform flow, a held contact sourcing, nothing no contact;
- per robot (fingers merged: contact on one finger is contact, the larger load of the two counts), the true
  events in the vocabulary of `lemmo.tactile.segment`: grasped when contact starts, under_linear_force /
  under_torque while the shear / torsion (averaged over `min_hold_s`) is held above its threshold (with
  hysteresis) for at least `min_load_s`, grasped again when it falls back or a pull is let go (falls to a
  fraction of its peak), released when the normal force starts falling to zero and contact_ended when it gets
  there. Contacts and statuses held for less than `min_hold_s` (contact chatter, a one-frame spike as the fingers
  settle) are none.

Detected events are matched one-to-one to true events of the same robot and kind within +-`tolerance_s`.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from lemmo.demonstration.ground_truth import PadLoadTrack, read_ground_truth
from lemmo.errors import LemmoError
from lemmo.registry import simulated_task, simulated_task_names
from lemmo.tactile.patterns import PATTERNS, Pattern, PatternStream
from lemmo.tactile.segment import EventStatus

POOLED = "all"  # the report's totals over every task (the default classifier is the better one here)
CLASSIFIERS = ("analytic", "timesformer")
# Never used to train the shipped TimeSformer (trained on synthetic episodes only, `lemmo tactile dataset --seed 0`)
# nor to set the analytic thresholds (set on the simulator recordings of seed 0, seeds 1-3 and 11-18 of the cable and
# 1-2 and 11-16 of the cap; seeds 101-103 measured the classifier while it was being changed, so they are no clean
# held-out seeds; 301-305 and 401-405 are further held-out sets, docs/tactile.md).
HELD_OUT_SEEDS = (201, 202, 203)


@dataclass(frozen=True)
class TruthParams:
    """Thresholds on the physical pad load that define the true patterns and events.

    The simulated pads carry exactly zero torsion and shear on a bare grip; `shear_n` (1 N, a tenth of the cable's
    stretch tension, about the cable dragging in the leader's hand as it is carried) and `torsion_nm` (5 mN*m,
    below a cap running down its thread, 6-12 mN*m, and above the 2-3 mN*m the leader's pads carry while it
    carries the cable) are what counts as the object being under a linear force or a torque.

    A force or torque status ends where its load falls below `off_fraction` of the threshold; a linear force also
    where the shear falls to less than `let_go_fraction` of its peak in the status (the pull was let go: what is
    left, a seated cable's residual pull of about 1 N, is the grip's own load, and a new pull needs the threshold on
    top of it). The load is averaged over `min_hold_s` (a cable chattering in the pads counts by what
    it carries on average), and a force or torque held for less than `min_load_s` (a cable bent for a moment as it
    is lowered onto a clip) is no status.
    """

    contact_n: float = 1.0  # normal force of a contact
    shear_n: float = 1.0  # shear of a linear force (per pad)
    torsion_nm: float = 0.005  # torsion of a torque (per pad)
    release_fraction: float = 0.5  # within the clip window the normal force halves: sinking (doubles: sourcing)
    off_fraction: float = 0.7  # a force or torque status ends below this fraction of its threshold
    falling_fraction: float = 0.05  # a release starts where the normal force falls by more than this per frame
    min_hold_s: float = 0.15  # statuses (and contacts) held for less are none
    window_s: float = 0.3  # the clip a frame's true pattern is about, centred on the frame
    let_go_fraction: float = 0.3  # a linear force ends where the shear falls below this fraction of its peak
    min_load_s: float = 0.3  # a force or torque status held for less (no whole clip sees it held) is none


class TrueEvent(BaseModel):
    """An event the pad loads say happened."""

    model_config = ConfigDict(extra="forbid")

    t_s: float
    robot: str
    status: EventStatus


# ------------------------------------------------------------------------------------------------- truth


def _columns(track: PadLoadTrack) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(t_s, normal N, |shear| N, |torsion| N*m) of one pad."""
    a = track.array()
    return a[:, 0], np.maximum(a[:, 1], 0.0), np.hypot(a[:, 2], a[:, 3]), np.abs(a[:, 4])


def _load_change(t: np.ndarray, normal: np.ndarray, params: TruthParams) -> tuple[np.ndarray, np.ndarray]:
    """Per frame, whether the normal force halves (sinking) or doubles (sourcing) across the clip window."""
    before = np.interp(t - params.window_s / 2, t, normal)
    after = np.interp(t + params.window_s / 2, t, normal)
    sinking = (before >= params.contact_n) & (after < params.release_fraction * before)
    sourcing = ~sinking & (after >= params.contact_n) & (before < params.release_fraction * after)
    return sinking, sourcing


def true_patterns(track: PadLoadTrack, params: TruthParams = TruthParams()) -> list[Pattern]:
    """The true pattern of the clip centred on each frame of one pad's load track."""
    t, normal, shear, torsion = _columns(track)
    sinking, sourcing = _load_change(t, normal, params)
    out = []
    for k in range(len(t)):
        if sinking[k]:
            out.append(Pattern.SINKING)
        elif sourcing[k]:
            out.append(Pattern.SOURCING)
        elif normal[k] < params.contact_n:
            out.append(Pattern.NO_CONTACT)
        elif torsion[k] >= params.torsion_nm and torsion[k] / params.torsion_nm >= shear[k] / params.shear_n:
            out.append(Pattern.TWISTED_FLOW)
        elif shear[k] >= params.shear_n:
            out.append(Pattern.UNIFORM_FLOW)
        else:
            out.append(Pattern.SOURCING)
    return out


def _runs(values: np.ndarray) -> list[tuple[int, int, int]]:
    """(value, start, end) runs of an integer sequence (none for an empty one)."""
    if not len(values):
        return []
    edges = np.flatnonzero(np.diff(values)) + 1
    starts = np.r_[0, edges]
    ends = np.r_[edges, len(values)]
    return [(int(values[s]), int(s), int(e)) for s, e in zip(starts, ends)]


def _drop_short(values: np.ndarray, min_len: int) -> np.ndarray:
    """Runs shorter than `min_len` take the value of their longer neighbour, shortest first."""
    values = values.copy()
    while True:
        runs = _runs(values)
        short = [k for k, (_, s, e) in enumerate(runs) if e - s < min_len]
        if len(runs) < 2 or not short:
            return values
        k = min(short, key=lambda i: runs[i][2] - runs[i][1])
        neighbours = [j for j in (k - 1, k + 1) if 0 <= j < len(runs)]
        j = max(neighbours, key=lambda i: runs[i][2] - runs[i][1])
        values[runs[k][1] : runs[k][2]] = runs[j][0]


_GRASPED, _LINEAR, _TORQUE = 0, 1, 2
_LEVEL_EVENT = {
    _GRASPED: EventStatus.GRASPED,
    _LINEAR: EventStatus.UNDER_LINEAR_FORCE,
    _TORQUE: EventStatus.UNDER_TORQUE,
}


def _levels(shear: np.ndarray, torsion: np.ndarray, params: TruthParams) -> np.ndarray:
    """Per frame of a contact: grasped, linear force or torque, with hysteresis (the larger ratio wins).

    A status ends below `off_fraction` of its threshold; a linear force also where the shear falls to less than
    `let_go_fraction` of its peak in the status, the shear left then being the grip's own (a baseline, lowered as
    the shear falls further), so that a new one needs the threshold above it. (A torque has no such residual: a
    cap's seating torque falls off to nothing, through 8 times the threshold 0.1 s before.)
    """
    out = np.empty(len(shear), dtype=np.int64)
    state, peak = _GRASPED, 0.0
    base = {_LINEAR: 0.0, _TORQUE: 0.0}
    scale = {_LINEAR: params.shear_n, _TORQUE: params.torsion_nm}
    for k in range(len(shear)):
        raw = {_LINEAR: float(shear[k]), _TORQUE: float(torsion[k])}
        for key in base:
            base[key] = min(base[key], raw[key])
        if state != _GRASPED:
            load = raw[state] - base[state]
            peak = max(peak, load)
            if state == _LINEAR and load < params.let_go_fraction * peak:  # let go: what is left is the grip's own
                base[state] = raw[state]
                state = _GRASPED
        s, q = ((raw[key] - base[key]) / scale[key] for key in (_LINEAR, _TORQUE))
        on = {_LINEAR: s >= 1.0, _TORQUE: q >= 1.0}
        holding = state != _GRASPED and (s if state == _LINEAR else q) >= params.off_fraction
        if any(on.values()):
            new = _TORQUE if q >= s and on[_TORQUE] else _LINEAR if on[_LINEAR] else _TORQUE
            if new != state:
                peak = raw[new] - base[new]
            state = new
        elif not holding:
            state = _GRASPED
        out[k] = state
    return out


def _held_load(values: np.ndarray, frames: int) -> np.ndarray:
    """The load a status holds: the running mean over `frames` frames (odd, ends padded with the end values), so that
    a contact chattering from frame to frame (a cable rolling in the pads) counts by what it carries on average and
    a one-frame jolt by a fraction of itself."""
    if frames <= 1 or len(values) < frames:
        return values
    half = frames // 2
    padded = np.concatenate([values[:1].repeat(half), values, values[-1:].repeat(half)])
    return np.convolve(padded, np.full(frames, 1.0 / frames), mode="valid")


def _drop_short_loads(levels: np.ndarray, min_load_len: int) -> np.ndarray:
    """Force and torque statuses shorter than `min_load_len`, shortest first, take the status of their longer force
    or torque neighbour (a torque jolt inside a pull), or else are grasped."""
    levels = levels.copy()
    while True:
        runs = _runs(levels)
        short = [k for k, (value, s, e) in enumerate(runs) if value != _GRASPED and e - s < min_load_len]
        if not short:
            return levels
        k = min(short, key=lambda i: runs[i][2] - runs[i][1])
        loads = [j for j in (k - 1, k + 1) if 0 <= j < len(runs) and runs[j][0] != _GRASPED]
        value = runs[max(loads, key=lambda i: runs[i][2] - runs[i][1])][0] if loads else _GRASPED
        levels[runs[k][1] : runs[k][2]] = value


@dataclass(frozen=True)
class _Contact:
    """One contact of a robot's merged fingers: frames [start, end), the release from `fall`, and the status level
    of each held frame [start, fall)."""

    start: int
    fall: int
    end: int
    levels: np.ndarray


def _robot_contacts(
    robot: str, fingers: dict[str, PadLoadTrack], params: TruthParams
) -> tuple[np.ndarray, list[_Contact]]:
    """The time grid of a robot's first finger and its contacts, fingers merged (the larger load counts)."""
    if not fingers:
        raise LemmoError(f"ground truth of robot {robot}: no pad-load track; expected one per finger")
    tracks = [_columns(track) for track in fingers.values()]
    t = tracks[0][0]
    if len(t) < 2:
        return t, []
    on_grid = [
        [np.interp(t, tt, column) for column in (normal, shear, torsion)] for tt, normal, shear, torsion in tracks
    ]
    normal, shear, torsion = (np.max([f[c] for f in on_grid], axis=0) for c in range(3))
    period = float(np.median(np.diff(t)))
    min_len = max(int(round(params.min_hold_s / period)), 1)
    min_load_len = max(int(round(params.min_load_s / period)), 1)
    held = 2 * (min_len // 2) + 1
    shear, torsion = _held_load(shear, held), _held_load(torsion, held)
    contact = _drop_short((normal >= params.contact_n).astype(np.int64), min_len)
    contacts = []
    for value, start, end in _runs(contact):
        if not value:
            continue
        fall = end  # still in contact as the recording ends: held to the end
        if end < len(t):
            fall = end - 1
            while fall > start and normal[fall - 1] > (1.0 + params.falling_fraction) * normal[fall]:
                fall -= 1  # back to where the normal force started falling
        # The statuses while the contact is held (the release is a status of its own, so a load let go less than
        # `min_hold_s` before the release leaves no grasp between them)
        levels = _drop_short_loads(_levels(shear[start:fall], torsion[start:fall], params), min_load_len)
        contacts.append(_Contact(start, fall, end, _drop_short(levels, min_len)))
    return t, contacts


def true_events(robot: str, fingers: dict[str, PadLoadTrack], params: TruthParams = TruthParams()) -> list[TrueEvent]:
    """The true events of one robot from its fingers' pad loads (keyed by finger), fingers merged."""
    t, contacts = _robot_contacts(robot, fingers, params)
    events = []
    for c in contacts:
        if c.start > 0:  # a contact already there as the recording starts was grasped before it: no event
            events.append(TrueEvent(t_s=float(t[c.start]), robot=robot, status=EventStatus.GRASPED))
        for level, s, _ in _runs(c.levels):
            if s > 0 or (level != _GRASPED and c.start > 0):
                events.append(TrueEvent(t_s=float(t[c.start + s]), robot=robot, status=_LEVEL_EVENT[level]))
        if c.end == len(t):
            continue
        events.append(TrueEvent(t_s=float(t[c.fall]), robot=robot, status=EventStatus.RELEASED))
        events.append(TrueEvent(t_s=float(t[c.end]), robot=robot, status=EventStatus.CONTACT_ENDED))
    return events


_PATTERN_OF_LEVEL = {_GRASPED: Pattern.SOURCING, _LINEAR: Pattern.UNIFORM_FLOW, _TORQUE: Pattern.TWISTED_FLOW}


def event_patterns(loads: dict[str, PadLoadTrack], params: TruthParams = TruthParams()) -> dict[str, list[Pattern]]:
    """Per sensor and frame, the pattern of the status the true events put the object in (labels for a learned
    classifier, so that its statuses are the events' own; keyed '<robot>/<finger>' as `loads`).

    Near a contact the robot's events count, the sensor's own normal force halving or doubling across the clip
    window is sinking or sourcing (as in `true_patterns`); otherwise the robot's status (fingers merged, as for the
    events): grasped, under linear force, under torque as sourcing, uniform and twisted flow, the release (normal
    force falling to nothing) as sinking; no contact where the sensor or its robot has none (a touch too short to
    count is none).
    """
    by_robot: dict[str, dict[str, PadLoadTrack]] = {}
    for name, track in loads.items():
        robot, _, finger = name.partition("/")
        by_robot.setdefault(robot, {})[finger] = track
    out = {}
    for robot, fingers in by_robot.items():
        t, contacts = _robot_contacts(robot, fingers, params)
        status = np.full(len(t), PATTERNS.index(Pattern.NO_CONTACT))
        counted = np.zeros(len(t), bool)
        for c in contacts:
            status[c.start : c.fall] = [PATTERNS.index(_PATTERN_OF_LEVEL[int(v)]) for v in c.levels]
            status[c.fall : c.end] = PATTERNS.index(Pattern.SINKING)
            near = (t >= t[c.start] - params.window_s / 2) & (t <= t[min(c.end, len(t) - 1)] + params.window_s / 2)
            counted |= near
        for finger, track in fingers.items():
            own_t, normal, _, _ = _columns(track)
            sinking, sourcing = _load_change(own_t, normal, params)
            k = np.clip(np.searchsorted(t, own_t), 0, max(len(t) - 1, 0))
            labels = []
            for i in range(len(own_t)):
                if len(t) and counted[k[i]] and sinking[i]:
                    labels.append(Pattern.SINKING)
                elif len(t) and counted[k[i]] and sourcing[i]:
                    labels.append(Pattern.SOURCING)
                elif normal[i] < params.contact_n or not len(t):
                    labels.append(Pattern.NO_CONTACT)
                else:
                    labels.append(PATTERNS[int(status[k[i]])])
            out[f"{robot}/{finger}"] = labels
    return out


def demonstration_truth(
    loads: dict[str, PadLoadTrack], params: TruthParams = TruthParams()
) -> tuple[list[TrueEvent], dict[str, list[Pattern]]]:
    """True events of every robot and true patterns of every sensor, from pad loads keyed '<robot>/<finger>'."""
    by_robot: dict[str, dict[str, PadLoadTrack]] = {}
    for name, track in loads.items():
        robot, _, finger = name.partition("/")
        by_robot.setdefault(robot, {})[finger] = track
    events = [e for robot in sorted(by_robot) for e in true_events(robot, by_robot[robot], params)]
    events.sort(key=lambda e: (e.t_s, e.robot))
    return events, {name: true_patterns(track, params) for name, track in loads.items()}


# ------------------------------------------------------------------------------------------------ scores


class EventScore(BaseModel):
    """Event detection counts and rates (precision and recall are 1 where nothing was to be found or found)."""

    model_config = ConfigDict(extra="forbid")

    true_events: int
    detected: int
    tp: int
    fp: int
    fn: int
    precision: float
    recall: float
    f1: float

    @classmethod
    def of(cls, tp: int, fp: int, fn: int) -> EventScore:
        precision = tp / (tp + fp) if tp + fp else 1.0
        recall = tp / (tp + fn) if tp + fn else 1.0
        f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
        return cls(
            true_events=tp + fn, detected=tp + fp, tp=tp, fp=fp, fn=fn, precision=precision, recall=recall, f1=f1
        )

    def __add__(self, other: EventScore) -> EventScore:
        return EventScore.of(self.tp + other.tp, self.fp + other.fp, self.fn + other.fn)


class EventMiss(BaseModel):
    """A true event nothing matched (fn) or a detection no true event matched (fp)."""

    model_config = ConfigDict(extra="forbid")

    kind: str  # 'fn' or 'fp'
    t_s: float
    robot: str
    status: EventStatus


@dataclass(frozen=True)
class Matching:
    """Matched (truth, detection) index pairs and the unmatched ones, over lists of (t_s, robot, status)."""

    pairs: list[tuple[int, int]]
    missed: list[int]  # true events without a detection
    spurious: list[int]  # detections without a true event

    def score(self) -> EventScore:
        return EventScore.of(len(self.pairs), len(self.spurious), len(self.missed))


def match_events(
    truth: list[tuple[float, str, str]], detected: list[tuple[float, str, str]], tolerance_s: float = 0.3
) -> Matching:
    """One-to-one matching of (t_s, robot, status) events of the same robot and status within +-`tolerance_s`.

    Per robot and status, in time order, each true event takes the earliest unmatched detection within the window
    (for events on a line this greedy matching is a maximum matching).
    """
    pairs = []
    keys = {(r, s) for _, r, s in truth} | {(r, s) for _, r, s in detected}
    for key in sorted(keys):
        ts = sorted((i for i, e in enumerate(truth) if e[1:] == key), key=lambda i: truth[i][0])
        ds = sorted((j for j, e in enumerate(detected) if e[1:] == key), key=lambda j: detected[j][0])
        d = 0
        for i in ts:
            while d < len(ds) and detected[ds[d]][0] < truth[i][0] - tolerance_s:
                d += 1  # too early for this and every later true event
            if d < len(ds) and detected[ds[d]][0] <= truth[i][0] + tolerance_s:
                pairs.append((i, ds[d]))
                d += 1
    matched_t, matched_d = {i for i, _ in pairs}, {j for _, j in pairs}
    return Matching(
        pairs=sorted(pairs),
        missed=[i for i in range(len(truth)) if i not in matched_t],
        spurious=[j for j in range(len(detected)) if j not in matched_d],
    )


class Confusion(BaseModel):
    """Clip-level confusion matrix: counts[true][predicted] over PATTERNS; clips in a gap are counted apart."""

    model_config = ConfigDict(extra="forbid")

    labels: list[str] = Field(default_factory=lambda: [p.value for p in PATTERNS])
    counts: list[list[int]] = Field(default_factory=lambda: [[0] * len(PATTERNS) for _ in PATTERNS])
    unclassified: int = 0  # clips whose frame the classifier could not use (a gap)

    @property
    def accuracy(self) -> float:
        total = sum(map(sum, self.counts))
        return sum(self.counts[k][k] for k in range(len(self.labels))) / total if total else 1.0

    def add(self, truth: list[Pattern], predicted: PatternStream) -> None:
        if len(truth) != len(predicted):
            raise LemmoError(
                f"confusion: {len(truth)} true patterns for {len(predicted)} classified frames; expected one each"
            )
        for true, k in zip(truth, predicted.labels):
            if k < 0:
                self.unclassified += 1
            else:
                self.counts[PATTERNS.index(true)][int(k)] += 1

    def __add__(self, other: Confusion) -> Confusion:
        counts = [[a + b for a, b in zip(ra, rb)] for ra, rb in zip(self.counts, other.counts)]
        return Confusion(counts=counts, unclassified=self.unclassified + other.unclassified)


# ---------------------------------------------------------------------------------------------- the report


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
        raise LemmoError(f"{path}: ground_truth/tactile_loads: missing; expected the pad loads of a simulated recording "
                         "(record it again with this version of lemmo)")  # fmt: skip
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
        task=task, seed=seed, classifier=classifier, file=str(path), duration_s=duration, events=matching.score(),
        by_status=by_status, clip_accuracy=confusion.accuracy, confusion=confusion, misses=sorted(misses, key=lambda m: m.t_s),
    )  # fmt: skip


def summarise(demos: list[DemoResult], tolerance_s: float, params: TruthParams) -> TactileEvalReport:
    """Per task (and, over several tasks, pooled as 'all') and classifier totals over the demonstrations, and the
    better classifier of each."""
    results = []
    for task in (*sorted({d.task for d in demos}), POOLED):
        for classifier in CLASSIFIERS:
            mine = [d for d in demos if task in (d.task, POOLED) and d.classifier == classifier]
            if not mine or (task == POOLED and len({d.task for d in mine}) < 2):
                continue
            events = sum((d.events for d in mine[1:]), mine[0].events)
            by_status = {s: sum((d.by_status[s] for d in mine[1:]), mine[0].by_status[s]) for s in mine[0].by_status}
            confusion = sum((d.confusion for d in mine[1:]), mine[0].confusion)
            results.append(TaskResult(task=task, classifier=classifier, seeds=sorted({d.seed for d in mine}), events=events,
                                      by_status=by_status, clip_accuracy=confusion.accuracy, confusion=confusion))  # fmt: skip
    best = {}
    for task in (*sorted({d.task for d in demos}), POOLED):
        scored = [r for r in results if r.task == task]
        if scored:
            best[task] = max(scored, key=lambda r: (r.events.f1, r.clip_accuracy)).classifier
    return TactileEvalReport(
        tolerance_s=tolerance_s, truth=asdict(params), results=results, demos=demos, best_classifier=best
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
    classifiers: Iterable[str] = CLASSIFIERS,
    seeds: Iterable[int] = HELD_OUT_SEEDS,
    demos_dir: str | Path | None = None,
    tolerance_s: float = 0.3,
    params: TruthParams = TruthParams(),
    progress: Callable[[str], None] | None = None,
    checkpoint: str | Path | None = None,
) -> TactileEvalReport:
    """Record (or reuse from `demos_dir`) each task's held-out demonstrations and score each classifier on them.

    `progress(description)` is called before each step (recording or segmenting one demonstration); `checkpoint`
    is the TimeSformer's (default: the shipped one). Without
    `demos_dir` the recordings go to a temporary folder that is removed afterwards.
    """
    tasks, classifiers, seeds = list(tasks or simulated_task_names()), list(classifiers), list(seeds)
    for classifier in classifiers:
        if classifier not in CLASSIFIERS:
            raise LemmoError(f"--classifier {classifier!r}: expected one of {list(CLASSIFIERS)}")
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
