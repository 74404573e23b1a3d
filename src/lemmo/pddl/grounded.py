"""A plan: a sequence of grounded skills, written one per line as PDDL action terms, e.g. `(insert cable clip1)`."""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from lemmo.pddl.errors import Issue, PddlError

_STEP = re.compile(r"^\(\s*([A-Za-z][\w\-]*)((?:\s+[A-Za-z][\w\-]*)*)\s*\)$")


@dataclass(frozen=True)
class GroundedSkill:
    """One plan step: a skill name and its object arguments (target, then contextual object)."""

    name: str
    args: tuple[str, ...] = ()

    def to_pddl(self) -> str:
        return "(" + " ".join([self.name, *self.args]) + ")"

    def __str__(self) -> str:
        return self.to_pddl()

    @classmethod
    def parse(cls, text: str) -> GroundedSkill:
        match = _STEP.match(text.strip())
        if not match:
            raise PddlError(Issue(f"'{text.strip()}' is not a grounded skill like '(insert cable clip1)'"))
        return cls(match.group(1), tuple(match.group(2).split()))


def plan_to_text(plan: Iterable[GroundedSkill]) -> str:
    """One grounded skill per line."""
    return "".join(f"{step.to_pddl()}\n" for step in plan)


def parse_plan(text: str, source: str | Path | None = None) -> tuple[GroundedSkill, ...]:
    """Steps from text, one per line; blank lines and ';' comments (as planners write them) are skipped."""
    steps, issues = [], []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split(";", 1)[0].strip()
        if not line:
            continue
        try:
            steps.append(GroundedSkill.parse(line))
        except PddlError as err:
            issues.append(Issue(err.issues[0].reason, number))
    if issues:
        raise PddlError(issues, source)
    return tuple(steps)


def read_plan(path: str | Path) -> tuple[GroundedSkill, ...]:
    path = Path(path)
    if not path.is_file():
        raise PddlError(Issue("no such file"), path)
    return parse_plan(path.read_text(encoding="utf-8"), path)
