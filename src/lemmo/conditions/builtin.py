"""Threshold success conditions on the perception interface: the naive defaults library authors write.

Each is a small frozen dataclass, so a condition prints as what it tests (`f_r > 10 N`) in logs and prompts, and
compares equal to another with the same threshold. A reasoner replaces them with learned ones through
`SkillLibrary.set_condition`; any callable on a `Perception` will do. `Engaged` gates a condition on a contact.
A threshold condition declares what it reads (`signal`, a Perception method), which way it fires (`rises`) and its
`threshold`: that is what the reasoners learn from, so a library's own threshold condition needs only these three
to be learned too (`ThresholdCondition`). `AnyOf`, `AllOf` and `Engaged` are composites: each states its `size`
(nodes and calls summed over what it holds, `lemmo.conditions.sandbox.bounds`) and is refused when it is built
over the composite bounds.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, ClassVar, Protocol, runtime_checkable

import numpy as np

from lemmo.conditions.sandbox.bounds import ConditionSize, composite_size

if TYPE_CHECKING:  # lemmo.skills imports these conditions: only the type, to keep the packages acyclic
    from lemmo.skills.controller import Perception


FORCE_SIGNAL = "resistance_force_n"
TORQUE_SIGNAL = "resistance_torque_nm"


@runtime_checkable
class ThresholdCondition(Protocol):
    """A success condition `signal() > threshold` (`rises`) or `signal() < threshold` on one Perception signal."""

    signal: ClassVar[str]
    rises: ClassVar[bool]

    @property
    def threshold(self) -> float: ...

    def __call__(self, perception: Perception) -> bool: ...


@dataclass(frozen=True)
class ForceAbove:
    """Holds once the resistance force exceeds `threshold_n` (e.g. a stretched cable pulls back)."""

    threshold_n: float
    robot: str | None = None
    signal: ClassVar[str] = FORCE_SIGNAL
    rises: ClassVar[bool] = True

    @property
    def threshold(self) -> float:
        return self.threshold_n

    def __call__(self, perception: Perception) -> bool:
        return perception.resistance_force_n(self.robot) > self.threshold_n

    def __str__(self) -> str:
        return f"f_r > {self.threshold_n:g} N"


@dataclass(frozen=True)
class ForceBelow:
    """Holds while the resistance force is under `threshold_n` (e.g. it drops once a cable snaps into a clip)."""

    threshold_n: float
    robot: str | None = None
    signal: ClassVar[str] = FORCE_SIGNAL
    rises: ClassVar[bool] = False

    @property
    def threshold(self) -> float:
        return self.threshold_n

    def __call__(self, perception: Perception) -> bool:
        return perception.resistance_force_n(self.robot) < self.threshold_n

    def __str__(self) -> str:
        return f"f_r < {self.threshold_n:g} N"


@dataclass(frozen=True)
class TorqueAbove:
    """Holds once the resistance torque exceeds `threshold_nm` (e.g. a cap seats on its thread)."""

    threshold_nm: float
    robot: str | None = None
    signal: ClassVar[str] = TORQUE_SIGNAL
    rises: ClassVar[bool] = True

    @property
    def threshold(self) -> float:
        return self.threshold_nm

    def __call__(self, perception: Perception) -> bool:
        return perception.resistance_torque_nm(self.robot) > self.threshold_nm

    def __str__(self) -> str:
        return f"tau_r > {self.threshold_nm:g} N*m"


@dataclass(frozen=True)
class Travelled:
    """Holds once the hand has moved `distance_m` from where it was when first consulted (e.g. a push on after a
    snap). Stateful: `reset` (called before every action) forgets the start."""

    distance_m: float
    robot: str | None = None
    _start: list = field(default_factory=lambda: [None], compare=False, repr=False)
    size: ClassVar[ConditionSize] = ConditionSize(nodes=1, calls=2)  # the pose reading and the distance

    def reset(self) -> None:
        self._start[0] = None

    def __call__(self, perception: Perception) -> bool:
        here = np.asarray(perception.ee_pose(self.robot).position_m, dtype=float)
        if self._start[0] is None:
            self._start[0] = here
        return float(np.linalg.norm(here - self._start[0])) >= self.distance_m

    def __str__(self) -> str:
        return f"moved > {self.distance_m * 1000:g} mm"


@dataclass(frozen=True)
class _Combined:
    """Conditions combined sample by sample. Every one is consulted on every sample, so stateful ones keep their
    state; `reset` resets each. Refused (`ConditionTooLarge`) over the composite bounds."""

    conditions: tuple
    size: ConditionSize = field(init=False, compare=False, repr=False)

    def __post_init__(self) -> None:
        kind = "any_of" if isinstance(self, AnyOf) else "all_of"
        object.__setattr__(self, "size", composite_size(kind, tuple(self.conditions)))

    def reset(self) -> None:
        for condition in self.conditions:
            inner = getattr(condition, "reset", None)
            if callable(inner):
                inner()

    def __call__(self, perception: Perception) -> bool:
        return self._combine([bool(condition(perception)) for condition in self.conditions])

    def __str__(self) -> str:
        return self._joiner.join(str(c) for c in self.conditions)


@dataclass(frozen=True)
class AnyOf(_Combined):
    """Holds once any of `conditions` holds (e.g. pushed on far enough, or pressed home)."""

    _combine = staticmethod(any)
    _joiner = " or "


@dataclass(frozen=True)
class AllOf(_Combined):
    """Holds once all of `conditions` hold on one sample (e.g. moved far enough that the hand's own start-up no
    longer shows in the force, and pulled back)."""

    _combine = staticmethod(all)
    _joiner = " and "


@dataclass(frozen=True)
class Engaged:
    """`condition`, consulted only once the resistance has exceeded `engage_n` during the action (then it is latched).

    A hold within `bump_m` of the hand's travel from where the gate opened is a bump before the contact that matters,
    not its change: the gate re-arms (the condition starts afresh) and opens again on the next rise past `engage_n`.
    Once per action, so a condition that holds wherever it is consulted still stops the motion there.
    """

    condition: Callable[[Perception], bool]
    engage_n: float
    bump_m: float = 0.0
    _state: dict = field(default_factory=dict, compare=False, repr=False)
    size: ConditionSize = field(init=False, compare=False, repr=False)

    def __post_init__(self) -> None:
        # itself, its force reading and its pose reading
        object.__setattr__(self, "size", composite_size("engaged", (self.condition,), ConditionSize(1, 3)))

    def reset(self) -> None:
        self._state.clear()
        inner = getattr(self.condition, "reset", None)
        if callable(inner):
            inner()

    @property
    def consulted(self) -> bool:
        """Whether `condition` is consulted now (the resistance passed `engage_n` earlier in the action)."""
        return "opened_at" in self._state

    def __call__(self, perception: Perception) -> bool:
        state = self._state
        if "opened_at" not in state:
            if perception.resistance_force_n() <= self.engage_n:
                return False
            state["opened_at"] = np.asarray(perception.ee_pose().position_m, dtype=float)
        held = bool(self.condition(perception))
        if held and not state.get("rearmed") and self._travelled_m(perception) < self.bump_m:
            self.reset()
            state["rearmed"] = True
            return False
        return held

    def _travelled_m(self, perception: Perception) -> float:
        """How far the hand has moved since the gate opened."""
        return float(np.linalg.norm(perception.ee_pose().position_m - self._state["opened_at"]))

    def __str__(self) -> str:
        return f"{self.condition} (once f_r > {self.engage_n:g} N)"
