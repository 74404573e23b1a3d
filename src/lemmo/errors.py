"""Errors raised for bad input. Each names the file, the field and what was expected."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TypeVar

T = TypeVar("T")

MAX_PROBLEMS = 10
"""Problems an error message lists; the rest are counted ("... and 19990 more"), so that a file with thousands of
bad fields gets a message of a line, not megabytes."""


def field_part(part: object) -> str:
    """One key of a field path as an error names it: as written, or quoted where it holds a line break or another
    character that does not print (a hostile key must not break the one-line message)."""
    text = str(part)
    return text if text.isprintable() else repr(text)


def field_path(loc: tuple | list, top: str = "(top level)") -> str:
    """A validation error's location ('streams.camera/top.topic'), `top` for the document itself."""
    return ".".join(field_part(p) for p in loc) or top


def join_problems(problems: Sequence[T], describe: Callable[[T], str] = str, limit: int = MAX_PROBLEMS) -> str:
    """The first `limit` problems described and joined by '; ', and how many more there are (those are not
    described: a list of 20 000 costs no more than one of 10).

    Args:
        problems: the problems, in the order found.
        describe: one problem's message.
        limit: how many are written out.

    Returns:
        'a; b; c', or 'a; b; ... and K more' when there are more than `limit`.
    """
    more = len(problems) - limit
    return "; ".join(describe(p) for p in problems[:limit]) + (f"; ... and {more} more" if more > 0 else "")


class LemmoError(Exception):
    """Base class of every error lemmo raises for bad input or a failed step; the CLI prints it without a traceback."""


class DemonstrationError(LemmoError):
    """A demonstration file is missing, malformed or inconsistent."""

    def __init__(self, path: str | Path, where: str, problem: str):
        self.path = str(path)
        self.where = where
        self.problem = problem
        super().__init__(f"{self.path}: {where}: {problem}")


class SceneError(LemmoError):
    """A scene file is missing or does not match the scene schema."""

    def __init__(self, path: str | Path | None, problem: str):
        self.path = None if path is None else str(path)
        self.problem = problem
        super().__init__(f"{self.path}: {problem}" if self.path else problem)
