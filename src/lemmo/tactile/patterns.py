"""The four marker-flow patterns of the paper (plus no contact), and a per-frame pattern stream of one sensor."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np
from pydantic import BaseModel


class Pattern(str, Enum):
    """What the markers do. Sourcing: outward (grasped); sinking: inward (released); uniform flow: parallel shift
    (under a linear force); twisted flow: rotation (under torque)."""

    NO_CONTACT = "no_contact"
    SOURCING = "sourcing"
    SINKING = "sinking"
    UNIFORM_FLOW = "uniform_flow"
    TWISTED_FLOW = "twisted_flow"


PATTERNS: tuple[Pattern, ...] = tuple(Pattern)  # the column order of PatternStream.probabilities


class PatternRun(BaseModel):
    """Consecutive frames with the same most probable pattern (None: a gap), over [start_s, end_s]."""

    pattern: Pattern | None
    start_s: float
    end_s: float
    frames: int
    mean_confidence: float | None


@dataclass
class PatternStream:
    """Per-frame pattern probabilities of one sensor; a row of NaN marks a gap (frame unusable or missing)."""

    t_s: np.ndarray  # (N,)
    probabilities: np.ndarray  # (N, len(PATTERNS))

    def __len__(self) -> int:
        return len(self.t_s)

    @property
    def valid(self) -> np.ndarray:
        return np.isfinite(self.probabilities).all(1)

    @property
    def labels(self) -> np.ndarray:
        """(N,) index into PATTERNS of the most probable pattern; -1 in a gap."""
        out = np.full(len(self.t_s), -1, dtype=np.int64)
        ok = self.valid
        out[ok] = np.argmax(self.probabilities[ok], axis=1)
        return out

    @property
    def confidence(self) -> np.ndarray:
        """(N,) probability of the most probable pattern; NaN in a gap."""
        out = np.full(len(self.t_s), np.nan)
        ok = self.valid
        out[ok] = np.max(self.probabilities[ok], axis=1)
        return out

    def patterns(self) -> list[Pattern | None]:
        """The most probable pattern of each frame, None in a gap."""
        return [PATTERNS[k] if k >= 0 else None for k in self.labels]

    def runs(self) -> list[PatternRun]:
        """The stream as runs of equal patterns, in time order."""
        labels, confidence = self.labels, self.confidence
        runs: list[PatternRun] = []
        start = 0
        for k in range(1, len(labels) + 1):
            if k == len(labels) or labels[k] != labels[start]:
                pattern = PATTERNS[labels[start]] if labels[start] >= 0 else None
                mean = float(np.mean(confidence[start:k])) if pattern is not None else None
                runs.append(
                    PatternRun(
                        pattern=pattern,
                        start_s=float(self.t_s[start]),
                        end_s=float(self.t_s[k - 1]),
                        frames=k - start,
                        mean_confidence=mean,
                    )
                )
                start = k
        return runs
