"""Threshold placement on a demonstrated resistance signal by change-point analysis, with a margin.

- A *rise* (a condition "signal > threshold": the cable pulls back once taut, the cap's torque climbs once it
  seats): the signal is split where a two-level fit changes level (least squares over the smoothed samples); the
  threshold sits at `1 - margin` of the way from the level before the change to the level the demonstrator ended
  at (the last 5 % of the segment), so execution stops just before where the demonstrator stopped.
- A *peak then drop* (a condition "signal < threshold" once the cable snapped in): the threshold sits `margin` of
  the way from the level after the drop to the peak.
- The stateful indicator for the same drop: the running peak must pass `peak_fraction` of the demonstrated peak,
  and the signal must then fall by `drop_margin` of the demonstrated relative drop (kept within MIN_DROP_FRACTION and
  MAX_DROP_FRACTION).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lemmo.reasoning.errors import ReasoningError

SMOOTH_S = 0.03
RISE_MARGIN = 0.05
DROP_MARGIN = 0.25
# of the demonstrated peak: clips of one kind differ (lip stiffness x interference spans 2.3x over the simulator's
# ranges) and a demonstrator's push may feel twice what the executing follower feels at the same clip: executed U
# pushes peaked at 0.18-1.2 of the default demonstration's 4.35 N (bench/bench_reasoning.py and Table I's trials)
PEAK_FRACTION = 0.2
# of the demonstrated relative drop: the cable seats near the end of the fall (a U clip's falls smoothly), so the
# indicator waits for most of it; at 0.5 it stopped U pushes up to 2 mm above the seat (bench/bench_reasoning.py)
DROP_FRACTION_MARGIN = 0.7
# The drop fraction stays within these: a demonstrated push that shows little drop (the snap hidden under the cable's
# tension) still waits for a clear one, and one that fell to nothing does not ask every push to (in execution the
# tension keeps part of the force). Replayed on felt pushes from the push's start (bench/bench_reasoning.py), with
# the insert's engage gate: executed U pushes fell by only 46-47 % at the seat on 3 of 17 clips, so at 0.55-0.6 one
# or two missed; 0.45 stopped one U push early.
MIN_DROP_FRACTION = 0.45
MAX_DROP_FRACTION = 0.5


@dataclass(frozen=True)
class Placement:
    """A placed threshold and the change point it rests on (levels in the signal's unit)."""

    threshold: float
    change_t_s: float
    level_before: float
    level_after: float
    peak: float


def smoothed(t_s: np.ndarray, values: np.ndarray, window_s: float = SMOOTH_S) -> np.ndarray:
    """Moving average over `window_s` (edges averaged over what is there)."""
    if len(values) < 2:
        return np.asarray(values, dtype=float)
    n = max(1, int(round(window_s / float(np.median(np.diff(t_s))))))
    kernel = np.ones(n)
    return np.convolve(values, kernel, "same") / np.convolve(np.ones(len(values)), kernel, "same")


def split_index(values: np.ndarray) -> int:
    """The index where a two-level (piecewise-constant) least-squares fit changes level."""
    n = len(values)
    if n < 4:
        return n // 2
    csum, csq = np.cumsum(values), np.cumsum(values**2)
    k = np.arange(1, n)
    left = csq[:-1] - csum[:-1] ** 2 / k
    right = (csq[-1] - csq[:-1]) - (csum[-1] - csum[:-1]) ** 2 / (n - k)
    return int(np.argmin(left + right)) + 1


def _check(t_s: np.ndarray, values: np.ndarray, what: str) -> None:
    if len(values) < 4 or len(t_s) != len(values):
        raise ReasoningError(f"{what}: the signal has {len(values)} samples; a threshold needs at least 4")


def rise(t_s: np.ndarray, values: np.ndarray, margin: float = RISE_MARGIN) -> Placement:
    """Threshold for "signal > threshold" (see the module docstring)."""
    _check(t_s, values, "rise threshold")
    f = smoothed(t_s, values)
    i = split_index(f)
    before = float(np.median(f[:i]))
    tail = max(2, len(f) // 20)
    final = float(np.median(f[-tail:]))
    return Placement(before + (1.0 - margin) * (final - before), float(t_s[i]), before, final, float(f.max()))


def drop(t_s: np.ndarray, values: np.ndarray, margin: float = DROP_MARGIN) -> Placement:
    """Threshold for "signal < threshold" after a peak (see the module docstring)."""
    _check(t_s, values, "drop threshold")
    f = smoothed(t_s, values)
    top = int(np.argmax(f))
    after_part = f[top:]
    after = float(after_part.min()) if len(after_part) < 4 else float(np.median(after_part[split_index(after_part) :]))
    peak = float(f[top])
    return Placement(after + margin * (peak - after), float(t_s[top]), float(np.median(f[: max(top, 1)])), after, peak)


def peak_drop(
    t_s: np.ndarray, values: np.ndarray, peak_fraction: float = PEAK_FRACTION, drop_margin: float = DROP_FRACTION_MARGIN
) -> tuple[float, float]:
    """(peak level, drop fraction) for the stateful indicator "peak passed, then fell by the fraction"."""
    placed = drop(t_s, values)
    if placed.peak <= 0.0:
        raise ReasoningError(f"peak-drop indicator: the signal never rises above 0 (peak {placed.peak:.3g})")
    relative = (placed.peak - placed.level_after) / placed.peak
    return peak_fraction * placed.peak, float(np.clip(drop_margin * relative, MIN_DROP_FRACTION, MAX_DROP_FRACTION))
