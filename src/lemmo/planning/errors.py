"""Errors of planning and execution: a bad plan file, a plan that does not fit its scene, no valid plan found."""

from __future__ import annotations

from lemmo.errors import LemmoError


class PlanError(LemmoError):
    """A plan file is missing or malformed, or does not fit the scene it is run in."""


class PlanningFailed(LemmoError):
    """No valid plan was found: the planner found none, or every answer of the LLM planner stayed invalid."""

    def __init__(self, message: str, reasons: tuple[str, ...] = ()):
        self.reasons = tuple(reasons)
        listed = "".join(f"\n  round {i + 1}: {r}" for i, r in enumerate(self.reasons))
        super().__init__(message + listed)
