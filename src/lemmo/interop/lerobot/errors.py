"""The error of a LeRobot data set that lemmo cannot read or write: the file and what was expected."""

from __future__ import annotations

from pathlib import Path

from lemmo.errors import LemmoError


class LeRobotError(LemmoError):
    """A LeRobot data set, or its mapping, is not what lemmo expects: names the file and the problem."""

    def __init__(self, path: str | Path | None, problem: str):
        self.path, self.problem = path, problem
        super().__init__(f"{path}: {problem}" if path is not None else problem)
