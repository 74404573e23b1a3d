"""Sandbox for generated success conditions: source text is checked against an allow-list, compiled once, and run
with only the perception interface, a few math functions and small state helpers in reach.

A condition is one function `def is_inserted(p, s): ...` or one expression on `p` and `s`. `p` is the Perception of
the running action; `s` is a `ConditionState`, fresh for every action execution, whose helpers (running peak, drop
from peak, rate of change, held-for-a-duration) give the stateful indicators a plain threshold lacks. Anything
outside the allow-list (imports, attribute walks, dunder names, loops, strings, lambdas, ...) is rejected with the
line, the column and the reason, so a reasoner can repair its answer.

Evaluation cannot run away: there are no loops, every arithmetic operation works on floats (integer literals
outside an index become floats, and the left operand of every operator is made a float, so a sum of booleans
cannot grow into a huge integer), values from the perception are plain floats, bools and a 7-item pose that
supports only indexing and unpacking, and the syntax tree is bounded in size and depth, so the work per sample
is bounded (bench/bench_sandbox.py times the costliest condition the limits let through).

The parts: `checker` (the allow-list), `interface` (what a condition may call), `state` and `perception` (the
helpers and the readings it reaches), `bounds` (the size limits) and `compiled` (the compiled-condition runtime).
"""

from lemmo.conditions.sandbox.bounds import MAX_CALLS, MAX_SOURCE_CHARS, MAX_SYNTAX_DEPTH, MAX_SYNTAX_NODES
from lemmo.conditions.sandbox.compiled import CompiledCondition, NumericConstant, compile_condition
from lemmo.conditions.sandbox.errors import ConditionError, ConditionRejected, SandboxError, SourceProblem
from lemmo.conditions.sandbox.interface import (
    BARE_FUNCTIONS,
    MATH_FUNCTIONS,
    PERCEPTION_METHODS,
    STATE_HELPERS,
    allowed_interface,
)
from lemmo.conditions.sandbox.perception import SandboxPerception, SandboxPose
from lemmo.conditions.sandbox.state import ConditionState

__all__ = [
    "BARE_FUNCTIONS",
    "MATH_FUNCTIONS",
    "MAX_CALLS",
    "MAX_SOURCE_CHARS",
    "MAX_SYNTAX_DEPTH",
    "MAX_SYNTAX_NODES",
    "PERCEPTION_METHODS",
    "STATE_HELPERS",
    "CompiledCondition",
    "ConditionError",
    "ConditionRejected",
    "ConditionState",
    "NumericConstant",
    "SandboxError",
    "SandboxPerception",
    "SandboxPose",
    "SourceProblem",
    "allowed_interface",
    "compile_condition",
]
