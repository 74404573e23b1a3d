"""What a condition may call: the perception methods, the state helpers and the math functions, with the
interface described in words from these tables (for prompts and error messages)."""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable

from lemmo.conditions.sandbox.perception import SandboxPerception
from lemmo.conditions.sandbox.state import ConditionState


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
