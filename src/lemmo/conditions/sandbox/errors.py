"""The errors of the condition sandbox: a rejected source (with every problem in it) and a failed evaluation."""

from __future__ import annotations

from dataclasses import dataclass

from lemmo.errors import LemmoError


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
    """The source uses something outside the allow-list (or does not parse); `problems` lists every violation.

    Args:
        name: the condition's name.
        problems: every violation found, with its line, column and reason.
    """

    def __init__(self, name: str, problems: list[SourceProblem]):
        self.name = name
        self.problems = tuple(problems)
        listed = "\n".join(f"  {p}" for p in self.problems)
        super().__init__(f"condition {name!r} rejected:\n{listed}")


class ConditionError(SandboxError):
    """An accepted condition failed while evaluated (an exception inside it, or a result that is not a bool).

    Args:
        name: the condition's name.
        problem: what went wrong (the exception, or the result returned).
        line: the line of the condition's source where it went wrong (None: not known).
    """

    def __init__(self, name: str, problem: str, line: int | None = None):
        self.name = name
        self.problem = problem
        self.line = line
        where = f" (line {line})" if line is not None else ""
        super().__init__(f"condition {name!r} failed{where}: {problem}")


class ConditionTooLarge(SandboxError):
    """A composite condition (`any_of`, `all_of`, `engaged`) holds more work per sample than its bounds allow, or
    nests deeper: refused when it is built, before it is evaluated once."""
