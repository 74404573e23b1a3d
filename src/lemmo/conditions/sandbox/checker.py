"""The allow-list checker: parses a condition into one function definition and walks it, recording every construct
outside the allow-list (with its line, column and reason) and the numeric constants it uses."""

from __future__ import annotations

import ast
import inspect
from dataclasses import dataclass

from lemmo.conditions.sandbox.errors import ConditionRejected, SourceProblem
from lemmo.conditions.sandbox.interface import BARE_FUNCTIONS, MATH_FUNCTIONS, PERCEPTION_METHODS, STATE_HELPERS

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


@dataclass(frozen=True)
class Span:
    line: int
    col: int
    end_line: int
    end_col: int


class Checker:
    """Walks a parsed condition, records every violation of the allow-list and the numeric constants it uses."""

    def __init__(self) -> None:
        self.perception = "p"
        self.state: str | None = "s"
        self.params: set[str] = set()
        self.locals: set[str] = set()
        self.problems: list[SourceProblem] = []
        self.constants: list[tuple[float, Span, str | None]] = []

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
        if self.constants and self.constants[-1][1] == span_of(value):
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
            self.constants.append((sign * float(value), span_of(spanned), None))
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


def span_of(node: ast.AST) -> Span:
    return Span(node.lineno, node.col_offset, node.end_lineno, node.end_col_offset)


_EXPRESSION_TEMPLATE = ast.parse("def condition(p, s):\n    return False").body[0]


def parse_condition(source: str, name: str) -> tuple[ast.FunctionDef, bool]:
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
