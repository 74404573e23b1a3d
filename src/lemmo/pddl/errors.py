"""Errors for PDDL text, domains that do not match their skill library, problems, and rejected plans."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from lemmo.errors import LemmoError


@dataclass(frozen=True)
class Issue:
    """One thing wrong: the reason, and where it is (line of the text, action) when that is known."""

    reason: str
    line: int | None = None
    action: str | None = None

    def __str__(self) -> str:
        where = []
        if self.line is not None:
            where.append(f"line {self.line}")
        if self.action is not None:
            where.append(f"action '{self.action}'")
        return (": ".join(where) + ": " if where else "") + self.reason


class PddlError(LemmoError):
    """PDDL that does not parse, uses what lemmo's domains do not support, or does not match the skill library."""

    def __init__(self, issues: Issue | Sequence[Issue], source: str | Path | None = None):
        self.issues = (issues,) if isinstance(issues, Issue) else tuple(issues)
        self.source = None if source is None else str(source)
        head = f"{self.source}: " if self.source else ""
        if len(self.issues) == 1:
            super().__init__(head + str(self.issues[0]))
        else:
            super().__init__(head + f"{len(self.issues)} problems:\n" + "\n".join(f"  {i}" for i in self.issues))
