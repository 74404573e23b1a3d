"""The state helpers a condition reaches as `s`: running peak, drop from peak, rate of change, held for a duration."""

from __future__ import annotations

from collections import deque


class ConditionState:
    """Per-execution memory of a condition, keyed by a quantity name the condition picks (`"f"`, `"tau"`, ...).

    Helpers update only when they are evaluated, so call them on every sample (assign them before any `if`).
    """

    def __init__(self) -> None:
        self._peak: dict[str, float] = {}
        self._trough: dict[str, float] = {}
        self._first: dict[str, float] = {}
        self._samples: dict[str, deque[tuple[float, float]]] = {}
        self._true_since: dict[str, float] = {}

    def peak(self, name: str, value: float) -> float:
        """The running maximum of `value` since the action started."""
        best = self._peak.get(name)
        if best is None or value > best:
            self._peak[name] = best = value
        return best

    def trough(self, name: str, value: float) -> float:
        """The running minimum of `value` since the action started."""
        best = self._trough.get(name)
        if best is None or value < best:
            self._trough[name] = best = value
        return best

    def first(self, name: str, value: float) -> float:
        """The value `value` had at the first sample of the action (a baseline to measure changes from)."""
        return self._first.setdefault(name, value)

    def dropped_from_peak(self, name: str, value: float, fraction: float) -> bool:
        """True when `value` has fallen by at least `fraction` (0..1) below its positive running peak (same store
        as `peak(name, ...)`): the force rises while a cable is pressed into a clip and drops once it snaps in."""
        if not 0.0 < fraction < 1.0:
            raise ValueError(f"dropped_from_peak fraction must lie strictly between 0 and 1, got {fraction}")
        top = self.peak(name, value)
        return top > 0.0 and value <= (1.0 - fraction) * top

    def rate(self, name: str, value: float, t_s: float, window_s: float = 0.05) -> float:
        """d(value)/dt in units per second, the finite difference across the last `window_s` seconds (wider
        windows smooth sensor noise); 0 until the samples seen span `window_s`."""
        samples = self._samples.get(name)
        if samples is None:
            samples = self._samples[name] = deque()
        if samples and t_s < samples[-1][0]:
            raise ValueError(f"time went backwards in rate {name!r}: {t_s} s after {samples[-1][0]} s")
        samples.append((t_s, value))
        while len(samples) > 2 and samples[1][0] <= t_s - window_s:
            samples.popleft()
        t0, v0 = samples[0]
        return 0.0 if t_s - t0 < window_s or t_s <= t0 else (value - v0) / (t_s - t0)

    def held(self, name: str, cond: bool, duration_s: float, t_s: float) -> bool:
        """True once `cond` has been true on every evaluation for at least `duration_s` seconds up to `t_s`."""
        if not cond:
            self._true_since.pop(name, None)
            return False
        since = self._true_since.setdefault(name, t_s)
        return t_s - since >= duration_s
