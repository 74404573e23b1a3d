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
"""

from __future__ import annotations

import ast
import functools
import inspect
import math
import textwrap
from collections import deque
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from types import SimpleNamespace, TracebackType
from typing import TYPE_CHECKING

from lemmo.errors import LemmoError

if TYPE_CHECKING:  # lemmo.skills imports these conditions: only the type, to keep the packages acyclic
    from lemmo.skills.controller import Perception

MAX_SOURCE_CHARS = 8_000
"""Longer sources are rejected: a success condition is a few lines."""
MAX_SYNTAX_NODES = 300
"""Largest syntax tree a condition may have (the library's stateful indicator has 47 nodes); it bounds the
operations run per sample."""
MAX_CALLS = 12
"""Most calls (perception readings, state helpers, math functions) a condition may make: a call costs 0.1-1 µs,
arithmetic 0.02 µs, so this and the node limit keep a sample within the 20 µs budget (bench/bench_sandbox.py
measures the costliest condition the limits let through)."""
MAX_SYNTAX_DEPTH = 24
"""Deepest nesting of the syntax tree (8 in the library's stateful indicator); deeper trees are rejected before
the checker or Python's compiler would recurse into them."""


class SandboxError(LemmoError):
    """A generated condition could not be used: rejected, failed while evaluated, or asked for a bad substitution."""


@dataclass(frozen=True)
class SourceProblem:
    """One reason a source was rejected, at a 1-based line and 0-based column of the source."""

    line: int
    column: int
    construct: str
    reason: str

    def __str__(self) -> str:
        return f"line {self.line}, column {self.column}: {self.construct}: {self.reason}"


class ConditionRejected(SandboxError):
    """The source uses something outside the allow-list (or does not parse); `problems` lists every violation."""

    def __init__(self, name: str, problems: list[SourceProblem]):
        self.name = name
        self.problems = tuple(problems)
        listed = "\n".join(f"  {p}" for p in self.problems)
        super().__init__(f"condition {name!r} rejected:\n{listed}")


class ConditionError(SandboxError):
    """An accepted condition failed while evaluated (an exception inside it, or a result that is not a bool)."""

    def __init__(self, name: str, problem: str, line: int | None = None):
        self.name = name
        self.problem = problem
        self.line = line
        where = f" (line {line})" if line is not None else ""
        super().__init__(f"condition {name!r} failed{where}: {problem}")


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


class SandboxPose:
    """The end-effector pose as a condition sees it: (x, y, z, qw, qx, qy, qz), metres, table frame.

    It supports indexing with a constant and unpacking, nothing else (no arithmetic that could grow it).
    """

    __slots__ = ("_values",)

    def __init__(self, values: tuple[float, ...]):
        self._values = values

    def __getitem__(self, index: int) -> float:
        return self._values[index]

    def __iter__(self) -> Iterator[float]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)


class SandboxPerception:
    """The perception interface as a condition sees it: every reading converted to a plain float, bool or pose."""

    __slots__ = ("_p",)

    def __init__(self, perception: Perception):
        self._p = perception

    def time_s(self) -> float:
        return float(self._p.time_s())

    def resistance_force_n(self, robot: str | None = None) -> float:
        return float(self._p.resistance_force_n(robot))

    def resistance_torque_nm(self, robot: str | None = None) -> float:
        return float(self._p.resistance_torque_nm(robot))

    def is_grasped(self, robot: str | None = None) -> bool:
        return bool(self._p.is_grasped(robot))

    def gripper_width_m(self, robot: str | None = None) -> float:
        return float(self._p.gripper_width_m(robot))

    def ee_pose(self, robot: str | None = None) -> SandboxPose:
        pose = self._p.ee_pose(robot)
        return SandboxPose((*pose.position_m.tolist(), *pose.quat_wxyz.tolist()))


def _public_methods(cls: type) -> dict[str, inspect.Signature]:
    return {
        name: inspect.signature(fn).replace(parameters=list(inspect.signature(fn).parameters.values())[1:])
        for name, fn in vars(cls).items()
        if callable(fn) and not name.startswith("_")
    }


PERCEPTION_METHODS = _public_methods(SandboxPerception)
STATE_HELPERS = _public_methods(ConditionState)
MATH_FUNCTIONS: dict[str, Callable[..., float]] = {
    "sqrt": math.sqrt,
    "exp": math.exp,
    "log": math.log,
    "fabs": math.fabs,
    "hypot": math.hypot,
}
BARE_FUNCTIONS: dict[str, Callable[..., float]] = {"abs": abs, "min": min, "max": max, **MATH_FUNCTIONS}
_ALLOWED_BINOPS = (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.FloorDiv, ast.Mod, ast.Pow)
_ALLOWED_COMPARE = (ast.Eq, ast.NotEq, ast.Lt, ast.LtE, ast.Gt, ast.GtE)
_ALLOWED_UNARY = (ast.Not, ast.USub, ast.UAdd)
_REASONS = {
    ast.Import: "conditions cannot import modules",
    ast.ImportFrom: "conditions cannot import modules",
    ast.While: "no loops: a condition runs once per F/T sample; keep history with s.<helper>(...)",
    ast.For: "no loops: a condition runs once per F/T sample; keep history with s.<helper>(...)",
}
_CONSTRUCT_NAMES = {
    ast.Import: "import",
    ast.ImportFrom: "import",
    ast.While: "while loop",
    ast.For: "for loop",
    ast.Lambda: "lambda",
    ast.ListComp: "list comprehension",
    ast.SetComp: "set comprehension",
    ast.DictComp: "dict comprehension",
    ast.GeneratorExp: "generator expression",
    ast.JoinedStr: "f-string",
    ast.FunctionDef: "nested function",
    ast.ClassDef: "class",
    ast.Global: "global",
    ast.Nonlocal: "nonlocal",
    ast.Try: "try",
    ast.With: "with",
    ast.Raise: "raise",
    ast.Delete: "del",
    ast.Assert: "assert",
    ast.Yield: "yield",
    ast.Await: "await",
    ast.NamedExpr: "walrus (:=)",
    ast.Starred: "starred argument",
    ast.List: "list",
    ast.Dict: "dict",
    ast.Set: "set",
    ast.Slice: "slice",
    ast.AsyncFunctionDef: "async function",
}


def allowed_interface() -> str:
    """What a condition may use, in words, generated from the allow-list itself (for prompts and error messages)."""
    lines = [
        "A success condition is `def name(p, s): ...` returning a bool (or one bool expression on p and s).",
        "p (perception of the running action):",
    ]
    lines += [f"  p.{n}{_describe(sig)}" for n, sig in PERCEPTION_METHODS.items()]
    lines.append("  p.ee_pose() gives (x, y, z, qw, qx, qy, qz): index it with a constant or unpack it.")
    lines.append("s (state, fresh for each action; the first argument is a string naming the quantity):")
    lines += [
        f"  s.{n}{_describe(sig)}: {' '.join(inspect.getdoc(getattr(ConditionState, n)).split())}"
        for n, sig in STATE_HELPERS.items()
    ]
    lines.append(f"functions: {', '.join(BARE_FUNCTIONS)}; also as math.{', math.'.join(MATH_FUNCTIONS)}")
    lines.append(
        "allowed: numbers, True/False, local variables, + - * / // % **, comparisons, and/or/not, "
        "if/else, return. No loops, imports, strings, other attributes or calls."
    )
    return "\n".join(lines)


def _describe(signature: inspect.Signature) -> str:
    """`(name, value, t_s, window_s=0.05) -> float`: the parameters a condition passes, without annotations."""
    params = ", ".join(
        p.name if p.default is inspect.Parameter.empty else f"{p.name}={p.default!r}"
        for p in signature.parameters.values()
    )
    return f"({params}) -> {signature.return_annotation}"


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


@dataclass(frozen=True)
class _Span:
    line: int
    col: int
    end_line: int
    end_col: int


class _Checker:
    """Walks a parsed condition, records every violation of the allow-list and the numeric constants it uses."""

    def __init__(self) -> None:
        self.perception = "p"
        self.state: str | None = "s"
        self.params: set[str] = set()
        self.locals: set[str] = set()
        self.problems: list[SourceProblem] = []
        self.constants: list[tuple[float, _Span, str | None]] = []

    def function(self, fn: ast.FunctionDef, is_expression: bool) -> int:
        """Check the whole definition; returns how many parameters it takes."""
        args = fn.args
        params = [a.arg for a in args.args]
        if fn.decorator_list:
            self.reject(fn.decorator_list[0], "decorator", "decorators are not allowed")
        if fn.returns is not None or any(a.annotation is not None for a in args.args):
            self.reject(fn, "annotation", "annotations are not allowed: write `def name(p, s):`")
        if (
            args.posonlyargs
            or args.vararg
            or args.kwonlyargs
            or args.kwarg
            or args.defaults
            or not 1 <= len(params) <= 2
        ):
            self.reject(fn, f"def {fn.name}", "takes exactly (p) or (p, s): the perception and the state")
        for ident in [fn.name, *params]:
            self.bad_identifier(fn, ident)
        params = params[:2] or ["p"]
        self.perception = params[0]
        self.state = params[1] if len(params) > 1 else None
        self.params = set(params)
        self.collect_locals(fn.body)
        self.statements(fn.body, docstring_allowed=not is_expression)
        return len(params)

    def reject(self, node: ast.AST, construct: str, reason: str) -> None:
        self.problems.append(
            SourceProblem(getattr(node, "lineno", 1), getattr(node, "col_offset", 0), construct, reason)
        )

    # names ------------------------------------------------------------------------------------------------------
    def bad_identifier(self, node: ast.AST, ident: str) -> bool:
        if ident.startswith("__"):
            self.reject(node, f"dunder name {ident}", "names with double underscores reach Python internals")
            return True
        if ident.startswith("_"):
            self.reject(node, f"private name {ident}", "names starting with an underscore are not allowed")
            return True
        return False

    def collect_locals(self, body: list[ast.stmt]) -> None:
        for node in body:
            for sub in ast.walk(node):
                if isinstance(sub, ast.Name) and isinstance(sub.ctx, ast.Store):
                    self.locals.add(sub.id)

    # statements -------------------------------------------------------------------------------------------------
    def statements(self, body: list[ast.stmt], docstring_allowed: bool = False) -> None:
        for i, node in enumerate(body):
            is_docstring = (
                docstring_allowed
                and i == 0
                and isinstance(node, ast.Expr)
                and isinstance(node.value, ast.Constant)
                and isinstance(node.value.value, str)
            )
            if not is_docstring:
                self.statement(node)

    def statement(self, node: ast.stmt) -> None:
        if isinstance(node, ast.Return):
            if node.value is None:
                self.reject(node, "return", "a condition must return a bool: write `return <expression>`")
            else:
                self.expr(node.value)
        elif isinstance(node, ast.Assign):
            for target in node.targets:
                self.target(target)
            if isinstance(node.value, ast.Tuple) and all(isinstance(t, ast.Tuple) for t in node.targets):
                for elt in node.value.elts:
                    self.expr(elt)
            else:
                self.expr(node.value)
            if len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
                self.name_constant(node.value, node.targets[0].id)
        elif isinstance(node, ast.AugAssign):
            self.target(node.target)
            if not isinstance(node.op, _ALLOWED_BINOPS):
                self.reject(node, f"operator {type(node.op).__name__}", "only + - * / // % ** are allowed")
            self.expr(node.value)
        elif isinstance(node, ast.If):
            self.expr(node.test)
            self.statements(node.body)
            self.statements(node.orelse)
        elif isinstance(node, ast.Expr) and self.is_state_call(node.value):
            self.expr(node.value)
        elif isinstance(node, ast.Expr):
            self.reject(node, "expression statement", "it has no effect; only s.<helper>(...) may stand alone")
        elif isinstance(node, ast.Pass):
            pass
        elif isinstance(node, ast.AnnAssign):
            self.reject(node, "annotated assignment", "annotations are not allowed: write `name = value`")
        else:
            self.reject(
                node,
                _CONSTRUCT_NAMES.get(type(node), type(node).__name__),
                _REASONS.get(type(node), "not allowed in a condition (allowed: assignment, if/else, return)"),
            )

    def target(self, node: ast.expr) -> None:
        if isinstance(node, ast.Tuple):
            for elt in node.elts:
                self.target(elt)
        elif isinstance(node, ast.Name):
            if self.bad_identifier(node, node.id):
                return
            if node.id in self.params or node.id in BARE_FUNCTIONS or node.id == "math":
                self.reject(node, f"assignment to {node.id}", "parameters and allowed functions cannot be rebound")
        else:
            self.reject(
                node,
                f"assignment to {_CONSTRUCT_NAMES.get(type(node), type(node).__name__)}",
                "only plain local names (or a tuple of them) can be assigned",
            )

    def name_constant(self, value: ast.expr, name: str) -> None:
        """Give the constant of `limit_n = 12.0` (or `= -12.0`), just recorded, the name `limit_n`."""
        if self.constants and self.constants[-1][1] == _span(value):
            self.constants[-1] = (self.constants[-1][0], self.constants[-1][1], name)

    # expressions ------------------------------------------------------------------------------------------------
    def is_state_call(self, node: ast.expr) -> bool:
        return (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and isinstance(node.func.value, ast.Name)
            and node.func.value.id == self.state
        )

    def expr(self, node: ast.expr) -> None:
        if isinstance(node, ast.Constant):
            self.constant(node, node)
        elif isinstance(node, ast.Name):
            if self.bad_identifier(node, node.id):
                return
            if node.id == "math":
                self.reject(node, "name math", "use math.<function>(...) directly")
            elif node.id in (self.perception, self.state):
                self.reject(node, f"name {node.id}", f"{node.id} may only be used as {node.id}.<method>(...)")
            elif node.id in BARE_FUNCTIONS:
                self.reject(node, f"name {node.id}", "functions may only be called")
            elif node.id not in self.locals:
                self.reject(node, f"name {node.id}", "unknown name: not a parameter, local or allowed function")
        elif isinstance(node, ast.UnaryOp):
            if not isinstance(node.op, _ALLOWED_UNARY):
                self.reject(node, f"operator {type(node.op).__name__}", "only not, - and + are allowed")
            if isinstance(node.op, ast.USub) and isinstance(node.operand, ast.Constant):
                self.constant(node.operand, node)
            else:
                self.expr(node.operand)
        elif isinstance(node, ast.BinOp):
            if not isinstance(node.op, _ALLOWED_BINOPS):
                self.reject(node, f"operator {type(node.op).__name__}", "only + - * / // % ** are allowed")
            self.expr(node.left)
            self.expr(node.right)
        elif isinstance(node, ast.BoolOp):
            for value in node.values:
                self.expr(value)
        elif isinstance(node, ast.Compare):
            for op in node.ops:
                if not isinstance(op, _ALLOWED_COMPARE):
                    self.reject(node, f"comparison {type(op).__name__}", "only == != < <= > >= are allowed")
            self.expr(node.left)
            for comparator in node.comparators:
                self.expr(comparator)
        elif isinstance(node, ast.IfExp):
            self.expr(node.test)
            self.expr(node.body)
            self.expr(node.orelse)
        elif isinstance(node, ast.Subscript):
            self.subscript(node)
        elif isinstance(node, ast.Call):
            self.call(node)
        elif isinstance(node, ast.Attribute):
            if not self.bad_identifier(node, node.attr):
                self.reject(
                    node,
                    f"attribute .{node.attr}",
                    "attributes are only allowed as p.<method>(...), s.<helper>(...) or math.<function>(...)",
                )
            self.hidden_names_inside(node.value)
        elif isinstance(node, ast.Tuple):
            self.reject(node, "tuple", "tuples may only be unpacked in an assignment (`a, b = x, y`)")
        else:
            self.reject(node, _CONSTRUCT_NAMES.get(type(node), type(node).__name__), "not allowed in a condition")

    def hidden_names_inside(self, node: ast.expr) -> None:
        """Report dunder and private names inside an already rejected attribute walk (`().__class__.__bases__`)."""
        for sub in ast.walk(node):
            ident = sub.attr if isinstance(sub, ast.Attribute) else sub.id if isinstance(sub, ast.Name) else None
            if ident is not None and ident.startswith("_"):
                self.bad_identifier(sub, ident)

    def constant(self, node: ast.Constant, spanned: ast.expr) -> None:
        value = node.value
        if isinstance(value, bool) or value is None:
            return
        if isinstance(value, int | float):
            sign = -1.0 if spanned is not node else 1.0
            self.constants.append((sign * float(value), _span(spanned), None))
        elif isinstance(value, str):
            self.reject(
                node,
                "string",
                "strings are only allowed as a robot name in p.<method>(...) or a quantity name in s.<helper>(...)",
            )
        else:
            self.reject(node, f"{type(value).__name__} constant", "only numbers, True, False and None are allowed")

    def subscript(self, node: ast.Subscript) -> None:
        index = node.slice
        if isinstance(index, ast.UnaryOp) and isinstance(index.op, ast.USub):
            index = index.operand
        if not (isinstance(index, ast.Constant) and type(index.value) is int):
            self.reject(node, "subscript", "only indexing with an integer constant (pose[2]) is allowed")
        self.expr(node.value)

    def call(self, node: ast.Call) -> None:
        func = node.func
        for arg in node.args:
            if isinstance(arg, ast.Starred):
                self.reject(arg, "starred argument", "*args are not allowed")
                return
        for kw in node.keywords:
            if kw.arg is None:
                self.reject(kw.value, "**kwargs", "keyword unpacking is not allowed")
                return
        if isinstance(func, ast.Name):
            if self.bad_identifier(func, func.id):
                return
            if func.id not in BARE_FUNCTIONS:
                self.reject(
                    func, f"call to {func.id}", f"not an allowed function (allowed: {', '.join(BARE_FUNCTIONS)})"
                )
                return
            if node.keywords:
                self.reject(node, f"keyword argument to {func.id}", "pass arguments by position")
            for arg in node.args:
                self.expr(arg)
            return
        if not (isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name)):
            self.expr(func)  # reports the attribute walk or the odd callee
            return
        owner, method = func.value.id, func.attr
        if self.bad_identifier(func, method) or self.bad_identifier(func.value, owner):
            return
        if owner == self.perception:
            self.method_call(node, owner, method, PERCEPTION_METHODS, literal_param="robot")
        elif owner == self.state:
            self.method_call(node, owner, method, STATE_HELPERS, literal_param="name")
        elif owner == "math":
            if method not in MATH_FUNCTIONS:
                self.reject(func, f"math.{method}", f"not allowed (allowed: math.{', math.'.join(MATH_FUNCTIONS)})")
            for arg in node.args:
                self.expr(arg)
            if node.keywords:
                self.reject(node, f"keyword argument to math.{method}", "pass arguments by position")
        else:
            self.reject(
                func,
                f"attribute .{method}",
                "calls are only allowed as p.<method>(...), s.<helper>(...) or math.<function>(...)",
            )

    def method_call(
        self, node: ast.Call, owner: str, method: str, table: dict[str, inspect.Signature], literal_param: str
    ) -> None:
        """`owner.method(...)` with arguments that fit its signature; `literal_param` must be a string literal."""
        if method not in table:
            self.reject(node.func, f"{owner}.{method}", f"no such method (allowed: {', '.join(table)})")
            return
        signature = table[method]
        try:
            bound = signature.bind(*node.args, **{kw.arg: kw.value for kw in node.keywords})
        except TypeError as exc:
            self.reject(node, f"{owner}.{method}{signature}", f"bad arguments: {exc}")
            return
        for param, arg in bound.arguments.items():
            if param == literal_param:
                if not (isinstance(arg, ast.Constant) and (isinstance(arg.value, str) or arg.value is None)):
                    self.reject(arg, f"{owner}.{method} argument {param}", "must be a string literal")
            else:
                self.expr(arg)


def _span(node: ast.AST) -> _Span:
    return _Span(node.lineno, node.col_offset, node.end_lineno, node.end_col_offset)


_EXPRESSION_TEMPLATE = ast.parse("def condition(p, s):\n    return False").body[0]


def _parse(source: str, name: str) -> tuple[ast.FunctionDef, bool]:
    """The condition as one function definition, and whether the source was a bare expression."""
    try:
        module = ast.parse(source, filename=f"<condition {name}>", mode="exec")
    except SyntaxError as exc:
        raise ConditionRejected(
            name, [SourceProblem(exc.lineno or 1, (exc.offset or 1) - 1, "syntax error", exc.msg)]
        ) from None
    except (ValueError, RecursionError, MemoryError) as exc:
        raise ConditionRejected(name, [SourceProblem(1, 0, "source", f"cannot be parsed: {exc}")]) from None
    body = module.body
    if len(body) == 1 and isinstance(body[0], ast.FunctionDef):
        return body[0], False
    if len(body) == 1 and isinstance(body[0], ast.Expr):
        fn = ast.FunctionDef(
            name=name,
            args=_EXPRESSION_TEMPLATE.args,
            body=[ast.Return(body[0].value)],
            decorator_list=[],
            returns=None,
            type_comment=None,
        )
        for field in _EXPRESSION_TEMPLATE._fields:  # fields newer Pythons add (type_params)
            if not hasattr(fn, field):
                setattr(fn, field, getattr(_EXPRESSION_TEMPLATE, field))
        return ast.copy_location(fn, body[0]), True
    problems = [
        SourceProblem(node.lineno, node.col_offset, "import", _REASONS[ast.Import])
        for node in body
        if isinstance(node, ast.Import | ast.ImportFrom)
    ]
    if not problems:
        kinds = ", ".join(_CONSTRUCT_NAMES.get(type(node), type(node).__name__) for node in body) or "nothing"
        problems.append(
            SourceProblem(
                body[0].lineno if body else 1,
                0,
                "source",
                f"a condition is one function definition or one expression, found: {kinds}",
            )
        )
    raise ConditionRejected(name, problems)


def _check_size(fn: ast.FunctionDef, name: str) -> None:
    """Reject a syntax tree larger or deeper than the limits, walking it without recursion."""
    nodes, calls, deepest = 0, 0, (0, fn)
    stack = [(fn, 1)]
    while stack:
        node, depth = stack.pop()
        nodes += 1
        calls += isinstance(node, ast.Call)
        if depth > deepest[0]:
            deepest = (depth, node)
        stack.extend((child, depth + 1) for child in ast.iter_child_nodes(node))
    problems = []
    if nodes > MAX_SYNTAX_NODES:
        problems.append(
            SourceProblem(
                fn.lineno, fn.col_offset, "source", f"{nodes} syntax nodes, more than the {MAX_SYNTAX_NODES} allowed"
            )
        )
    if calls > MAX_CALLS:
        problems.append(
            SourceProblem(
                fn.lineno, fn.col_offset, "source", f"{calls} calls, more than the {MAX_CALLS} a condition may make"
            )
        )
    if deepest[0] > MAX_SYNTAX_DEPTH:
        node = deepest[1]
        problems.append(
            SourceProblem(
                getattr(node, "lineno", fn.lineno),
                getattr(node, "col_offset", 0),
                "nesting",
                f"{deepest[0]} levels deep, more than the {MAX_SYNTAX_DEPTH} allowed: split it into local variables",
            )
        )
    if problems:
        raise ConditionRejected(name, problems)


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

    `source` is one `def NAME(p, s): ...` (its name wins over `name`) or one expression on `p` and `s` (called
    `name`). Raises `ConditionRejected` listing every violation with its line, column and reason.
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
    if len(source) > MAX_SOURCE_CHARS:
        raise ConditionRejected(
            name,
            [
                SourceProblem(
                    1, 0, "source", f"{len(source)} characters, more than the {MAX_SOURCE_CHARS} a condition may have"
                )
            ],
        )
    fn, is_expression = _parse(source, name)
    _check_size(fn, name)
    name = fn.name
    checker = _Checker()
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
    return name, source, constants, spans, namespace[name], arity


class CompiledCondition:
    """A checked, compiled success condition: `cond(perception) -> bool`, with fresh state after `reset()`.

    Call `reset()` at the start of every action execution; the stateful helpers remember samples until then.
    """

    def __init__(
        self,
        name: str,
        source: str,
        constants: tuple[NumericConstant, ...],
        spans: tuple[_Span, ...],
        function: Callable[..., object],
        arity: int,
    ):
        self.name = name
        self.source = source
        self.constants = constants
        self._spans = spans
        self._function = function
        self._arity = arity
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
        """A new condition with constants replaced, by position in `constants` or by the local they are assigned
        to; the source keeps its layout and comments, and is checked and compiled again."""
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
