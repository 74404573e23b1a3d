"""The compiled-condition runtime: a checked condition rewritten to float arithmetic, compiled once, and run with
only the perception view, the state helpers and the math functions in reach; its constants can be substituted."""

from __future__ import annotations

import ast
import functools
import math
import textwrap
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import SimpleNamespace, TracebackType
from typing import TYPE_CHECKING

from lemmo.conditions.sandbox.bounds import ConditionSize, check_size, check_source_length
from lemmo.conditions.sandbox.checker import Checker, Span, parse_condition
from lemmo.conditions.sandbox.errors import ConditionError, ConditionRejected, SandboxError, SourceProblem
from lemmo.conditions.sandbox.interface import BARE_FUNCTIONS, MATH_FUNCTIONS
from lemmo.conditions.sandbox.perception import SandboxPerception
from lemmo.conditions.sandbox.state import ConditionState

if TYPE_CHECKING:  # lemmo.skills imports these conditions: only the type, to keep the packages acyclic
    from lemmo.skills.controller import Perception


@dataclass(frozen=True)
class NumericConstant:
    """A number written in the condition (a threshold, a fraction, a duration), in source order.

    `name` is the local variable it is assigned to (`limit_n = 12.0`), else None; `with_constants` takes either
    the position in `CompiledCondition.constants` or that name.
    """

    position: int
    value: float
    line: int
    column: int
    name: str | None


def _float_arithmetic(fn: ast.FunctionDef) -> None:
    """Make the left operand of every arithmetic operator a float (`0.0 + x`), so its result is a float: booleans
    are integers, and `((a > b) + (c > d)) ** ...` would otherwise build integers of millions of digits."""
    for node in ast.walk(fn):
        if isinstance(node, ast.BinOp):
            node.left = ast.copy_location(ast.BinOp(ast.Constant(0.0), ast.Add(), node.left), node.left)
        elif isinstance(node, ast.AugAssign):
            node.value = ast.copy_location(ast.BinOp(ast.Constant(0.0), ast.Add(), node.value), node.value)


def _float_literals(fn: ast.FunctionDef) -> None:
    """Turn integer literals outside indices into floats, so no arithmetic in a condition works on big ints."""
    indices = {id(n.slice) for n in ast.walk(fn) if isinstance(n, ast.Subscript)}
    indices |= {
        id(n.slice.operand) for n in ast.walk(fn) if isinstance(n, ast.Subscript) and isinstance(n.slice, ast.UnaryOp)
    }
    for node in ast.walk(fn):
        if isinstance(node, ast.Constant) and type(node.value) is int and id(node) not in indices:
            node.value = float(node.value)


def _sandbox_globals() -> dict[str, object]:
    return {"__builtins__": {}, "math": SimpleNamespace(**MATH_FUNCTIONS), **BARE_FUNCTIONS}


def compile_condition(source: str, name: str = "condition") -> CompiledCondition:
    """Check `source` against the allow-list and compile it once.

    Args:
        source: one `def NAME(p, s): ...` (its name wins over `name`) or one expression on `p` and `s`.
        name: the condition's name where `source` is an expression.

    Returns:
        The compiled condition, with fresh state.

    Raises:
        ConditionRejected: `source` is not text, does not parse or compile, or uses something outside the
            allow-list (listing every violation with its line, column and reason).
    """
    if not isinstance(source, str):
        raise ConditionRejected(
            name, [SourceProblem(1, 0, "source", f"expected the condition as text, got {type(source).__name__}")]
        )
    return CompiledCondition(*_checked_and_compiled(textwrap.dedent(source), name))


@functools.lru_cache(maxsize=256)
def _checked_and_compiled(source: str, name: str) -> tuple:
    """The checked, compiled pieces of a condition: kept for sources seen before (a robot server gets the same
    condition with every action), each `CompiledCondition` built on them keeps its own state."""
    check_source_length(source, name)
    fn, is_expression = parse_condition(source, name)
    size = check_size(fn, name)
    name = fn.name
    checker = Checker()
    arity = checker.function(fn, is_expression)
    if checker.problems:
        raise ConditionRejected(name, checker.problems)
    constants = tuple(
        NumericConstant(i, value, span.line, span.col, local)
        for i, (value, span, local) in enumerate(checker.constants)
    )
    spans = tuple(span for _, span, _ in checker.constants)
    _float_literals(fn)
    _float_arithmetic(fn)
    module = ast.fix_missing_locations(ast.Module(body=[fn], type_ignores=[]))
    try:
        code = compile(module, filename=f"<condition {name}>", mode="exec")
    except (SyntaxError, ValueError, RecursionError, MemoryError) as exc:
        raise ConditionRejected(name, [SourceProblem(1, 0, "source", f"cannot be compiled: {exc}")]) from None
    namespace = _sandbox_globals()
    exec(code, namespace)  # the checked definition only: binds the function, runs none of its body
    return name, source, constants, spans, namespace[name], arity, size


class CompiledCondition:
    """A checked, compiled success condition: `cond(perception) -> bool`, with fresh state after `reset()`.

    Call `reset()` at the start of every action execution; the stateful helpers remember samples until then.
    Built by `compile_condition`, not by hand.

    Args:
        name: the condition's name.
        source: its checked source text.
        constants: its numeric constants, in source order.
        spans: where each constant stands in `source`.
        function: the compiled function, called with the perception (and the state when `arity` is 2).
        arity: how many arguments the function takes (1: `p`, 2: `p, s`).
        size: its syntax nodes and calls (what a composite holding it counts).
    """

    def __init__(
        self,
        name: str,
        source: str,
        constants: tuple[NumericConstant, ...],
        spans: tuple[Span, ...],
        function: Callable[..., object],
        arity: int,
        size: ConditionSize,
    ):
        self.name = name
        self.source = source
        self.constants = constants
        self._spans = spans
        self._function = function
        self._arity = arity
        self.size = size
        self._raw: Perception | None = None
        self._view: SandboxPerception | None = None
        self.state = ConditionState()

    def reset(self) -> None:
        """Forget every sample: the next call starts a new action execution."""
        self.state = ConditionState()

    def __call__(self, perception: Perception) -> bool:
        if perception is not self._raw:
            self._raw, self._view = perception, SandboxPerception(perception)
        try:
            result = self._function(self._view, self.state) if self._arity == 2 else self._function(self._view)
        except Exception as exc:  # noqa: BLE001 - every failure inside generated code becomes a named error
            raise ConditionError(
                self.name, f"{type(exc).__name__}: {exc}", _condition_line(exc.__traceback__, self.name)
            ) from exc
        if result is True or result is False:
            return result
        raise ConditionError(self.name, f"returned {result!r} ({type(result).__name__}), expected True or False")

    def with_constants(self, values: Mapping[int | str, float]) -> CompiledCondition:
        """A new condition with constants replaced; the source keeps its layout and comments, and is checked and
        compiled again.

        Args:
            values: the new values, keyed by position in `constants` or by the local they are assigned to.

        Returns:
            The new compiled condition (this one is unchanged).

        Raises:
            SandboxError: a value is not a finite number, or a key names no constant.
            ConditionRejected: the source with the new values is rejected.
        """
        replacements: dict[int, float] = {}
        for key, value in values.items():
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
                raise SandboxError(f"condition {self.name!r}: constant {key!r} must be a finite number, got {value!r}")
            for position in self._positions(key):
                replacements[position] = float(value)
        lines = self.source.encode("utf-8").split(b"\n")
        for position in sorted(replacements, key=lambda i: (self._spans[i].line, self._spans[i].col), reverse=True):
            span, value = self._spans[position], replacements[position]
            text = repr(value) if value >= 0 else f"({value!r})"
            first, last = lines[span.line - 1], lines[span.end_line - 1]
            merged = first[: span.col] + text.encode() + last[span.end_col :]
            lines[span.line - 1 : span.end_line] = [merged]
        return compile_condition(b"\n".join(lines).decode("utf-8"), self.name)

    def _positions(self, key: int | str) -> list[int]:
        if isinstance(key, int) and not isinstance(key, bool):
            if 0 <= key < len(self.constants):
                return [key]
            raise SandboxError(f"condition {self.name!r} has constants 0..{len(self.constants) - 1}, no {key}")
        matches = [c.position for c in self.constants if c.name == key]
        if not matches:
            named = sorted({c.name for c in self.constants if c.name})
            raise SandboxError(f"condition {self.name!r} has no constant named {key!r} (named: {named or 'none'})")
        return matches

    def __repr__(self) -> str:
        return f"CompiledCondition({self.name!r}, constants={[c.value for c in self.constants]})"

    def __str__(self) -> str:
        """The name with its named constants, as a person reads it in a log: `insert_U(peak_n=0.869, drop_fraction=0.5)`."""
        named = ", ".join(f"{c.name}={c.value:g}" for c in self.constants if c.name)
        return f"{self.name}({named})" if named else self.name


def _condition_line(tb: TracebackType | None, name: str) -> int | None:
    """The line of the condition's source where an exception was raised (None if it came from elsewhere)."""
    line = None
    while tb is not None:
        if tb.tb_frame.f_code.co_filename == f"<condition {name}>":
            line = tb.tb_lineno
        tb = tb.tb_next
    return line
