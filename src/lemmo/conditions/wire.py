"""Success conditions as data, to send with an action to a robot that evaluates them beside its control loop.

A sandboxed condition travels as its source and its numeric constants; the robot side compiles the source through
the sandbox again (no other code is run) and checks that it finds the same constants. lemmo's built-in conditions
travel as their kind and fields and are rebuilt from lemmo's own classes. Any other callable cannot travel:
`ConditionWireError` says which. A composite that arrives is held to the composite bounds
(`lemmo.conditions.sandbox.bounds`): its shape before anything in it is compiled, its summed size as it is rebuilt.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

from lemmo.conditions.builtin import AllOf, AnyOf, Engaged, ForceAbove, ForceBelow, TorqueAbove, Travelled
from lemmo.conditions.sandbox.bounds import MAX_COMPOSITE_DEPTH, MAX_COMPOSITE_NODES, MAX_SOURCE_CHARS, MAX_SYNTAX_NODES
from lemmo.conditions.sandbox.compiled import CompiledCondition, compile_condition
from lemmo.conditions.sandbox.errors import ConditionTooLarge, SandboxError

Condition = Callable[..., bool]


class ConditionWireError(SandboxError):
    """A condition cannot be sent to a robot (a plain Python callable), or what arrived is not the one sent."""


class _Wire(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


MAX_NAME_CHARS = 200
"""A condition's name on the wire is at most this long (the sandbox keeps what it compiled, name included, for the
sources it saw last: long names would make that cache large)."""


class SandboxWire(_Wire):
    """A sandboxed condition: its source and, to check the robot side compiled the same one, its constants."""

    kind: Literal["sandbox"] = "sandbox"
    name: str = Field(max_length=MAX_NAME_CHARS)
    source: str = Field(max_length=MAX_SOURCE_CHARS)
    constants: list[float] = Field(max_length=MAX_SYNTAX_NODES)


class ThresholdWire(_Wire):
    kind: Literal["force_above", "force_below", "torque_above"]
    threshold: float
    robot: str | None = None


class TravelledWire(_Wire):
    kind: Literal["travelled"] = "travelled"
    distance_m: float
    robot: str | None = None


class CombinedWire(_Wire):
    kind: Literal["any_of", "all_of"]
    conditions: list[ConditionWire]


class EngagedWire(_Wire):
    kind: Literal["engaged"] = "engaged"
    condition: ConditionWire
    engage_n: float
    bump_m: float


ConditionWire = Annotated[
    SandboxWire | ThresholdWire | TravelledWire | CombinedWire | EngagedWire, Field(discriminator="kind")
]
CombinedWire.model_rebuild()
EngagedWire.model_rebuild()

_THRESHOLDS = {"force_above": ForceAbove, "force_below": ForceBelow, "torque_above": TorqueAbove}


def to_wire(condition: Condition) -> ConditionWire:
    """`condition` as data; ConditionWireError for a callable that is neither sandboxed nor built in."""
    if isinstance(condition, CompiledCondition):
        return SandboxWire(
            name=condition.name, source=condition.source, constants=[c.value for c in condition.constants]
        )
    for kind, cls in _THRESHOLDS.items():
        if type(condition) is cls:
            return ThresholdWire(kind=kind, threshold=condition.threshold, robot=condition.robot)
    if type(condition) is Travelled:
        return TravelledWire(distance_m=condition.distance_m, robot=condition.robot)
    if type(condition) in (AnyOf, AllOf):
        kind = "any_of" if type(condition) is AnyOf else "all_of"
        return CombinedWire(kind=kind, conditions=[to_wire(c) for c in condition.conditions])
    if type(condition) is Engaged:
        return EngagedWire(condition=to_wire(condition.condition), engage_n=condition.engage_n, bump_m=condition.bump_m)
    raise ConditionWireError(
        f"condition {condition!s} ({type(condition).__name__}) cannot be sent to a robot: only sandboxed conditions "
        f"(lemmo.conditions.compile_condition) and lemmo's built-in ones travel"
    )


def from_wire(wire: ConditionWire) -> Condition:
    """The condition `to_wire` described, rebuilt: a sandboxed one compiled through the sandbox again.

    Args:
        wire: the condition as it arrived.

    Returns:
        The condition.

    Raises:
        ConditionTooLarge: a composite over the composite bounds (refused before anything in it is compiled).
        ConditionRejected: a sandboxed source outside the allow-list.
        ConditionWireError: a sandboxed source compiled with other constants than were sent.
    """
    _check_shape(wire)
    return _rebuilt(wire)


def _check_shape(wire: ConditionWire) -> None:
    """Count the conditions in `wire` and how deeply composites nest, without recursion: each counts at least one
    node, so more than `MAX_COMPOSITE_NODES` of them, or deeper nesting than the bound, is refused at once."""
    count, stack = 0, [(wire, 0)]
    while stack:
        node, depth = stack.pop()
        count += 1
        inner = (
            node.conditions
            if isinstance(node, CombinedWire)
            else [node.condition]
            if isinstance(node, EngagedWire)
            else []
        )
        if inner and depth + 1 > MAX_COMPOSITE_DEPTH:
            raise ConditionTooLarge(
                f"{node.kind}: composites nested more than MAX_COMPOSITE_DEPTH = {MAX_COMPOSITE_DEPTH} deep"
            )
        if count + len(stack) + len(inner) > MAX_COMPOSITE_NODES:
            raise ConditionTooLarge(
                f"{wire.kind}: more than MAX_COMPOSITE_NODES = {MAX_COMPOSITE_NODES} conditions in one composite"
            )
        stack.extend((c, depth + 1) for c in inner)


def _rebuilt(wire: ConditionWire) -> Condition:
    if isinstance(wire, SandboxWire):
        compiled = compile_condition(wire.source, wire.name)
        found = [c.value for c in compiled.constants]
        if found != wire.constants:
            raise ConditionWireError(
                f"condition {wire.name!r}: compiled with the constants {found}, but {wire.constants} were sent"
            )
        return compiled
    if isinstance(wire, ThresholdWire):
        return _THRESHOLDS[wire.kind](wire.threshold, wire.robot)
    if isinstance(wire, TravelledWire):
        return Travelled(wire.distance_m, wire.robot)
    if isinstance(wire, CombinedWire):
        return (AnyOf if wire.kind == "any_of" else AllOf)(tuple(_rebuilt(c) for c in wire.conditions))
    return Engaged(_rebuilt(wire.condition), wire.engage_n, wire.bump_m)
