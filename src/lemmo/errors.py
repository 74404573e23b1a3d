"""Errors raised for bad input. Each names the file, the field and what was expected."""

from __future__ import annotations

from pathlib import Path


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
