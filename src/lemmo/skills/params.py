"""The allowed values of a skill's parameters P: each parameter's type, and the range its unit allows.

A skill's parameters are a dataclass of typed fields whose names end in their unit (`speed_m_s`, `force_n`, ...).
The unit declares the range: `UNIT_RANGES` below gives each unit's, from the robots' motion limits or the quantity's
own meaning. A field narrows (or, for a unit not listed, declares) its own with
`dataclasses.field(default=..., metadata={RANGE: Range(...)})`, as the hand's opening widths do. A parameter
whose unit is not listed and that declares no range is checked for its type only (a number must be finite).

`param_problem` is what a plan file, a planner's answer and a run of the skill are checked with, so that a string,
a list, NaN, 10**4000 or a 1e-300 m/s speed is refused, naming the parameter, the value and the range, before
anything moves. docs/bad_input.md ("Plan parameters") lists the ranges.
"""

from __future__ import annotations

import dataclasses
import math
import reprlib
import typing
from dataclasses import dataclass
from functools import cache
from typing import Any

RANGE = "range"
"""The `dataclasses.field` metadata key of a parameter's own `Range`."""
MAX_VALUE_CHARS = 40
"""The most characters of a refused value an error message quotes."""


@dataclass(frozen=True)
class Range:
    """The values a numeric parameter may take: `low` to `high` in `unit`, `low` itself excluded where `low_open`.

    Attributes:
        low: the smallest value (excluded where `low_open`).
        high: the largest value, included.
        unit: the unit written after the range ('m/s').
        why: where the bounds come from, for the docs.
        low_open: whether `low` itself is refused (a duration of 0 s).
    """

    low: float
    high: float
    unit: str
    why: str
    low_open: bool = False

    def contains(self, value: float) -> bool:
        """Whether `value` lies in the range."""
        above = value > self.low if self.low_open else value >= self.low
        return above and value <= self.high

    def __str__(self) -> str:
        return f"{'(' if self.low_open else '['}{self.low:g}, {self.high:g}] {self.unit}"


# The Franka arm and hand the shipped robots model (the simulator's hands are Franka Hands; docs/robots.md):
FRANKA_SPEED_M_S = 1.7  # the arm's Cartesian translation speed limit (libfranka's limits for the Panda)
FRANKA_TURN_RAD_S = 2.5  # its Cartesian rotation speed limit
FRANKA_WRIST_TORQUE_NM = 12.0  # the torque limit of its wrist joints (5 to 7), which turn the hand
FRANKA_HAND_FORCE_N = 70.0  # the Franka Hand's continuous grasp force (`lemmo.sim.robot.HandSpec`)
FRANKA_HAND_WIDTH_M = 0.08  # the Franka Hand's widest opening
WORKSPACE_M = 1.5  # longer than any distance within the reach box (the simulator's spans 0.75 x 1.4 x 0.5 m)
SLOWEST_M_S = 1e-4  # a slower set-point moves 6 cm in the longest time budget below: the hand would hardly move
SLOWEST_RAD_S = 1e-3  # likewise for a turn: 0.6 rad in the longest time budget
LONGEST_S = 600.0  # one action's time budget: ten minutes, far beyond any contact action (the skills' are 10-20 s)

UNIT_RANGES: dict[str, Range] = {
    "_m_s": Range(SLOWEST_M_S, FRANKA_SPEED_M_S, "m/s", "a set-point speed: the arm's limit, and fast enough to end"),
    "_rad_s": Range(SLOWEST_RAD_S, FRANKA_TURN_RAD_S, "rad/s", "a turn rate: the arm's limit, and fast enough to end"),
    "_s": Range(0.0, LONGEST_S, "s", "a time budget: positive, at most ten minutes", low_open=True),
    "_nm": Range(0.0, FRANKA_WRIST_TORQUE_NM, "N*m", "a torque (limit): what the wrist joints can apply"),
    "_n": Range(0.0, FRANKA_HAND_FORCE_N, "N", "a force (limit): what the hand holds against, at most its grasp"),
    "_rad": Range(0.0, 2 * math.pi, "rad", "an angle budget: at most one full turn per stroke"),
    "_deg": Range(-90.0, 90.0, "deg", "an inclination: at most straight up or down"),
    "_m": Range(0.0, WORKSPACE_M, "m", "a distance, height or offset: non-negative, within the workspace"),
}
"""Unit suffix -> the range of every parameter named with it; the longest matching suffix counts (`_m_s` before
`_s` and `_m`)."""

HAND_OPENING = Range(0.0, FRANKA_HAND_WIDTH_M, "m", "a finger opening: at most the hand's widest")
"""The range of a parameter that is the hand's opening (`ReleaseParams.width_m`, the cable's `open_width_m`)."""


def param_range(params_type: type, name: str) -> Range | None:
    """The range a parameter of `params_type` declares: its field's own, else its unit's (None: neither).

    Args:
        params_type: a skill's parameter dataclass.
        name: one of its fields.

    Returns:
        The range, or None for a parameter of no listed unit that declares none.
    """
    return _ranges(params_type).get(name)


@cache
def _ranges(params_type: type) -> dict[str, Range]:
    found: dict[str, Range] = {}
    for f in dataclasses.fields(params_type):
        own = f.metadata.get(RANGE)
        unit = max((s for s in UNIT_RANGES if f.name.endswith(s)), key=len, default=None)
        chosen = own if own is not None else UNIT_RANGES.get(unit) if unit else None
        if chosen is not None:
            found[f.name] = chosen
    return found


@cache
def _types(params_type: type) -> dict[str, Any]:
    return typing.get_type_hints(params_type)


def shown(value: object) -> str:
    """`value` as an error message quotes it: its repr, strings, lists and mappings cut short and a huge integer
    by its length (a 4000-digit number or a 100 MB string is not printed whole)."""
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10**MAX_VALUE_CHARS:
        return f"an integer of about {math.floor(abs(value).bit_length() * math.log10(2)) + 1} digits"
    return _SHORT.repr(value)


_SHORT = reprlib.Repr()
_SHORT.maxstring = _SHORT.maxother = _SHORT.maxlong = MAX_VALUE_CHARS
_SHORT.maxlist = _SHORT.maxdict = 4


def param_problem(params_type: type, name: str, value: object) -> str | None:
    """What is wrong with `value` for the parameter `name` of `params_type` (None: nothing).

    Args:
        params_type: a skill's parameter dataclass.
        name: the parameter (one of its fields; the caller checks the name).
        value: the value given (from a plan file, a planner's answer, or a caller).

    Returns:
        'expected ... , got ...', naming the type or range the value misses, or None when it is allowed.
    """
    expected = _types(params_type).get(name)
    allowed = param_range(params_type, name)
    if expected in (float, int):
        where = f"a number in {allowed}" if allowed else "a finite number"
        if expected is int:
            where = where.replace("a number", "an integer")
        if (
            isinstance(value, bool)
            or not isinstance(value, int | float)
            or (expected is int and isinstance(value, float))
        ):
            return f"expected {where}, got {type(value).__name__} {shown(value)}"
        if not _finite(value) or (allowed is not None and not allowed.contains(value)):
            return f"expected {where}, got {shown(value)}"
        return None
    if expected is bool and not isinstance(value, bool):
        return f"expected true or false, got {type(value).__name__} {shown(value)}"
    if expected is str and not isinstance(value, str):
        return f"expected a string, got {type(value).__name__} {shown(value)}"
    return None


def _finite(value: float) -> bool:
    try:
        return math.isfinite(value)
    except OverflowError:  # an integer too large for a float (10**4000)
        return False
