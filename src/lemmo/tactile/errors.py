"""The error tactile synthesis and perception raise for bad input."""

from __future__ import annotations

from lemmo.errors import LemmoError


class TactileError(LemmoError):
    """Tactile input is unusable: wrong image size, missing reference, a bad load or configuration.

    `where` names the file/sensor/field, `problem` says what was found and what was expected.
    """

    def __init__(self, where: str, problem: str):
        self.where = where
        self.problem = problem
        super().__init__(f"{where}: {problem}")


class SegmentationFileError(LemmoError):
    """A segmentation file is missing or malformed."""
