"""The bounds on a condition's source and syntax tree, which bound the work it does per sample, and on a composite
condition (`any_of`, `all_of`, `engaged` over others): its nodes and calls summed over all it holds."""

from __future__ import annotations

import ast
from dataclasses import dataclass

from lemmo.conditions.sandbox.errors import ConditionRejected, ConditionTooLarge, SourceProblem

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


MAX_COMPOSITE_NODES = MAX_SYNTAX_NODES + 32
"""Most syntax nodes summed over a composite condition (`any_of`, `all_of`, `engaged`; each counts one node for
itself, a built-in condition one): one of the largest sandboxed conditions and the few built-in conditions and
composites around it (the libraries wrap one learned condition in an `engaged`, or an `all_of` with a travel)."""
MAX_COMPOSITE_CALLS = MAX_CALLS + 8
"""Most calls summed over a composite condition (each counts one for itself, a built-in condition the readings it
makes): one of the largest sandboxed conditions and eight more, so a sample of the costliest composite allowed
costs about what the costliest single condition does (bench/bench_sandbox.py times both)."""
MAX_COMPOSITE_DEPTH = 8
"""Deepest nesting of composites in a composite (the library's deepest, an `engaged` over an `all_of`, is 2)."""


@dataclass(frozen=True)
class ConditionSize:
    """The work one evaluation of a condition does, as the bounds count it.

    Attributes:
        nodes: syntax nodes (a sandboxed condition's tree; one per built-in or composite), summed over a composite.
        calls: calls made (perception readings, helpers, the composite's own), summed over a composite.
        depth: how deeply composites nest in it (0: not a composite).
    """

    nodes: int
    calls: int
    depth: int = 0


BUILT_IN_SIZE = ConditionSize(nodes=1, calls=1)
"""A built-in threshold condition (one perception reading), and any condition that states no `size`."""


def size_of(condition: object) -> ConditionSize:
    """What `condition` counts: its `size` (a sandboxed or composite condition states it), else `BUILT_IN_SIZE`."""
    size = getattr(condition, "size", None)
    return size if isinstance(size, ConditionSize) else BUILT_IN_SIZE


def composite_size(kind: str, parts: tuple, own: ConditionSize = ConditionSize(1, 1)) -> ConditionSize:
    """The size of the composite `kind` over `parts`: `own` plus theirs, one level deeper than the deepest.

    Args:
        kind: the composite, as the error names it (`any_of`, `all_of`, `engaged`).
        parts: the conditions it combines (each already within the bounds).
        own: what the composite itself counts.

    Returns:
        Its size.

    Raises:
        ConditionTooLarge: the summed nodes, calls or the nesting is over its bound (naming the bound).
    """
    sizes = [size_of(part) for part in parts]
    size = ConditionSize(
        own.nodes + sum(s.nodes for s in sizes),
        own.calls + sum(s.calls for s in sizes),
        1 + max((s.depth for s in sizes), default=0),
    )
    what = f"{kind} of {len(parts)} condition{'s' if len(parts) != 1 else ''}"
    if size.depth > MAX_COMPOSITE_DEPTH:
        raise ConditionTooLarge(
            f"{what}: composites nested {size.depth} deep, more than MAX_COMPOSITE_DEPTH = {MAX_COMPOSITE_DEPTH}"
        )
    if size.calls > MAX_COMPOSITE_CALLS:
        raise ConditionTooLarge(
            f"{what}: {size.calls} calls per sample summed over it, more than MAX_COMPOSITE_CALLS = "
            f"{MAX_COMPOSITE_CALLS}"
        )
    if size.nodes > MAX_COMPOSITE_NODES:
        raise ConditionTooLarge(
            f"{what}: {size.nodes} syntax nodes summed over it, more than MAX_COMPOSITE_NODES = {MAX_COMPOSITE_NODES}"
        )
    return size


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


def check_size(fn: ast.FunctionDef, name: str) -> ConditionSize:
    """Reject a syntax tree larger or deeper than the limits, walking it without recursion.

    Returns:
        Its nodes and calls.

    Raises:
        ConditionRejected: over a limit (naming it).
    """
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
    return ConditionSize(nodes, calls)
