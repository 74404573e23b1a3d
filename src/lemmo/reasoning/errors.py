"""Errors of the reasoning stages: bad analyzer input, and answers no reasoner stage can accept."""

from __future__ import annotations

from lemmo.errors import LemmoError


class ReasoningError(LemmoError):
    """The analyzer got input it cannot reason about (a missing stream, an unknown option), or a stage failed."""
