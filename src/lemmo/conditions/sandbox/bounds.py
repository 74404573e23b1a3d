"""The bounds on a condition's source and syntax tree, which bound the work it does per sample."""

from __future__ import annotations

import ast

from lemmo.conditions.sandbox.errors import ConditionRejected, SourceProblem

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


def check_source_length(source: str, name: str) -> None:
    """Reject a source longer than `MAX_SOURCE_CHARS`."""
    if len(source) > MAX_SOURCE_CHARS:
        raise ConditionRejected(
            name,
            [
                SourceProblem(
                    1, 0, "source", f"{len(source)} characters, more than the {MAX_SOURCE_CHARS} a condition may have"
                )
            ],
        )


def check_size(fn: ast.FunctionDef, name: str) -> None:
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
