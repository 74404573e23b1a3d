"""Scores of detected tactile events and patterns against the truth: detected events are matched one-to-one to true
events of the same robot and kind within +-`tolerance_s`; clips are counted in a confusion matrix."""

from __future__ import annotations

from dataclasses import dataclass

from pydantic import BaseModel, ConfigDict, Field

from lemmo.errors import LemmoError
from lemmo.tactile.patterns import PATTERNS, Pattern, PatternStream
from lemmo.tactile.segment import EventStatus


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
