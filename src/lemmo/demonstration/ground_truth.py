"""Simulator ground truth stored beside a simulated demonstration (`ground_truth/` in the file).

Only the simulator writes it and only evaluation reads it: `lemmo.demonstration.load` never exposes it, so the
pipeline cannot peek at what real sensors would not tell.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import h5py
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from lemmo.errors import DemonstrationError

GROUP = "ground_truth"
RECORD = "record"  # dataset holding the JSON text


class Segment(BaseModel):
    """One skill as it was performed: which skill, by which robot, on which objects, and when."""

    model_config = ConfigDict(extra="forbid")

    skill: str
    robot: str
    start_s: float
    end_s: float
    target: str | None = None
    context: str | None = None


class GroundTruth(BaseModel):
    """Segment labels and the final state of each object (e.g. {'clip1': {'seated': True}})."""

    model_config = ConfigDict(extra="forbid")

    segments: list[Segment] = Field(default_factory=list)
    object_states: dict[str, dict[str, Any]] = Field(default_factory=dict)
    extra: dict[str, Any] = Field(default_factory=dict)


def write_ground_truth(h5: h5py.File, truth: GroundTruth) -> None:
    """Store `truth` in an open file (the demonstration writer calls this)."""
    if GROUP in h5:
        del h5[GROUP]
    h5.create_group(GROUP).create_dataset(RECORD, data=truth.model_dump_json())


def read_ground_truth(path: str | Path) -> GroundTruth | None:
    """The ground truth of a simulated demonstration, or None for a recording that has none. Evaluation only."""
    try:
        with h5py.File(path, "r") as h5:
            if GROUP not in h5:
                return None
            raw = h5[GROUP][RECORD][()]
    except (OSError, KeyError) as err:
        raise DemonstrationError(path, f"{GROUP}/{RECORD}", f"cannot be read: {err}") from None
    try:
        return GroundTruth.model_validate(json.loads(raw))
    except (ValueError, ValidationError) as err:
        raise DemonstrationError(path, f"{GROUP}/{RECORD}", f"is not a valid ground-truth record: {err}") from None
