"""Simulator ground truth stored beside a simulated demonstration (`ground_truth/` in the file).

Only the simulator writes it and only evaluation reads it: `lemmo.demonstration.load` never exposes it, so the
pipeline cannot peek at what real sensors would not tell.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import h5py
import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from lemmo.errors import DemonstrationError

GROUP = "ground_truth"
RECORD = "record"  # dataset holding the JSON text
TACTILE_LOADS = "tactile_loads"  # group of (N, 7) float64 datasets, one per tactile stream '<robot>/<finger>'
LOAD_COLUMNS = ("t_s", "normal_force_n", "shear_u_n", "shear_v_n", "torsion_nm", "center_u_m", "center_v_m")


class Segment(BaseModel):
    """One skill as it was performed: which skill, by which robot, on which objects, and when."""

    model_config = ConfigDict(extra="forbid")

    skill: str
    robot: str
    start_s: float
    end_s: float
    target: str | None = None
    context: str | None = None


class PadLoadTrack(BaseModel):
    """The load on one gel pad at each tactile frame, as the simulator synthesised the image from (pad frame: u
    right, v down in the image, torsion right-handed about the pad normal; see `lemmo.sim.tactile`)."""

    model_config = ConfigDict(extra="forbid")

    t_s: list[float]
    normal_force_n: list[float]
    shear_u_n: list[float]
    shear_v_n: list[float]
    torsion_nm: list[float]
    center_u_m: list[float]
    center_v_m: list[float]

    @model_validator(mode="after")
    def _equal_lengths(self) -> PadLoadTrack:
        lengths = {name: len(getattr(self, name)) for name in LOAD_COLUMNS}
        if len(set(lengths.values())) > 1:
            raise ValueError(f"columns have unequal lengths {lengths}; expected one value per frame in each")
        return self

    def array(self) -> np.ndarray:
        """(N, 7) float64 in LOAD_COLUMNS order."""
        return np.column_stack([np.asarray(getattr(self, name), dtype=np.float64) for name in LOAD_COLUMNS]).reshape(
            -1, len(LOAD_COLUMNS)
        )

    @classmethod
    def from_array(cls, values: np.ndarray) -> PadLoadTrack:
        return cls(**{name: values[:, k].tolist() for k, name in enumerate(LOAD_COLUMNS)})


class GroundTruth(BaseModel):
    """Segment labels, the final state of each object (e.g. {'clip1': {'seated': True}}) and, for evaluating
    tactile perception, the load on each gel pad keyed by tactile stream '<robot>/<finger>'."""

    model_config = ConfigDict(extra="forbid")

    segments: list[Segment] = Field(default_factory=list)
    object_states: dict[str, dict[str, Any]] = Field(default_factory=dict)
    extra: dict[str, Any] = Field(default_factory=dict)
    tactile_loads: dict[str, PadLoadTrack] = Field(default_factory=dict)


def write_ground_truth(h5: h5py.File, truth: GroundTruth) -> None:
    """Store `truth` in an open file (the demonstration writer calls this): the JSON record, and the pad loads as
    numeric datasets `tactile_loads/<robot>/<finger>` (N, 7) beside it (compact; columns in attribute `columns`)."""
    if GROUP in h5:
        del h5[GROUP]
    group = h5.create_group(GROUP)
    group.create_dataset(RECORD, data=truth.model_dump_json(exclude={"tactile_loads"}))
    for name, track in truth.tactile_loads.items():
        dataset = group.create_dataset(f"{TACTILE_LOADS}/{name}", data=track.array())
        dataset.attrs["columns"] = ",".join(LOAD_COLUMNS)


def read_ground_truth(path: str | Path) -> GroundTruth | None:
    """The ground truth of a simulated demonstration, or None for a recording that has none. Evaluation only."""
    try:
        with h5py.File(path, "r") as h5:
            if GROUP not in h5:
                return None
            raw = h5[GROUP][RECORD][()]
            loads = {}
            if TACTILE_LOADS in h5[GROUP]:
                for robot, fingers in h5[GROUP][TACTILE_LOADS].items():
                    for finger, dataset in fingers.items():
                        loads[f"{robot}/{finger}"] = _load_track(path, f"{robot}/{finger}", dataset)
    except (OSError, KeyError) as err:
        raise DemonstrationError(path, f"{GROUP}/{RECORD}", f"cannot be read: {err}") from None
    try:
        truth = GroundTruth.model_validate(json.loads(raw))
    except (ValueError, ValidationError) as err:
        raise DemonstrationError(path, f"{GROUP}/{RECORD}", f"is not a valid ground-truth record: {err}") from None
    truth.tactile_loads = loads
    return truth


def _load_track(path: str | Path, name: str, dataset: h5py.Dataset) -> PadLoadTrack:
    """One stored pad-load dataset back as a track, its shape and columns checked."""
    where = f"{GROUP}/{TACTILE_LOADS}/{name}"
    columns = tuple(str(dataset.attrs.get("columns", "")).split(","))
    if dataset.ndim != 2 or dataset.shape[1] != len(LOAD_COLUMNS) or columns != LOAD_COLUMNS:
        raise DemonstrationError(
            path,
            where,
            f"shape {dataset.shape}, columns {columns}; expected (N, {len(LOAD_COLUMNS)}) with columns {LOAD_COLUMNS}",
        )
    return PadLoadTrack.from_array(np.asarray(dataset[()], dtype=np.float64))
