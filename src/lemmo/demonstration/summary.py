"""A summary of a demonstration file: streams, rates, durations, shapes and sizes (what `lemmo inspect` prints)."""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
from pydantic import BaseModel

from lemmo.demonstration.ground_truth import GROUP as GROUND_TRUTH_GROUP
from lemmo.demonstration.hdf5 import load
from lemmo.errors import DemonstrationError


class StreamSummary(BaseModel):
    path: str
    kind: str
    samples: int
    rate_hz: float | None  # measured: samples per second over the stream's span
    nominal_rate_hz: float | None  # as the recording's meta states it
    t_start_s: float | None
    duration_s: float
    fields: dict[str, dict]  # field -> {"shape": per-sample shape, "dtype": ..., "codec": video-coded fields only}
    stored_bytes: int


class DemonstrationSummary(BaseModel):
    file: str
    file_bytes: int
    schema_version: int
    task: str
    task_description: str
    source: str
    robots: list[str]
    objects: list[str]
    duration_s: float
    has_ground_truth: bool
    streams: list[StreamSummary]


def _stored_bytes(ds) -> int:
    if isinstance(ds, h5py.Group):  # a video-coded image field: its packets and keyframe flags
        return sum(_stored_bytes(item) for item in ds.values())
    if not isinstance(ds, h5py.Dataset):
        return int(np.asarray(ds).nbytes)
    try:
        stored = int(ds.id.get_storage_size())
    except (OSError, RuntimeError) as err:  # a damaged chunk index
        raise DemonstrationError(ds.file.filename, ds.name, f"storage cannot be read (damaged file?): {err}") from None
    if h5py.check_vlen_dtype(ds.dtype) is not None:  # data in the file's heap
        stored += sum(len(packet) for packet in ds[()])
    return stored


def _field(stored, value) -> dict:
    """Per-sample shape and dtype of a field, and for a video-coded one its codec."""
    field = {"shape": list(value.shape[1:]), "dtype": str(value.dtype)}
    if isinstance(stored, h5py.Group):
        field["codec"] = str(stored.attrs["codec"])
    return field


def summarize(path: str | Path) -> DemonstrationSummary:
    """Read a demonstration's structure (frames are not decoded) and describe every stream."""
    path = Path(path)
    with load(path) as demo:
        h5 = demo._file
        streams = []
        for s in demo.streams.all():
            n = len(s)
            span = float(s.t_s[-1] - s.t_s[0]) if n else 0.0
            arrays = {k: h5[f"{s.path}/{k}"] for k in s.FIELDS}
            fields = {k: _field(a, getattr(s, k)) for k, a in arrays.items()}
            streams.append(
                StreamSummary(
                    path=s.path,
                    kind=s.GROUP,
                    samples=n,
                    rate_hz=(n - 1) / span if n > 1 and span > 0 else None,
                    nominal_rate_hz=demo.meta.rates_hz.get(s.path),
                    t_start_s=float(s.t_s[0]) if n else None,
                    duration_s=span,
                    fields=fields,
                    stored_bytes=sum(_stored_bytes(a) for a in arrays.values()) + _stored_bytes(h5[f"{s.path}/t_s"]),
                )
            )
        scene = demo.meta.scene
        return DemonstrationSummary(
            file=str(path),
            file_bytes=path.stat().st_size,
            schema_version=int(h5.attrs["version"]),
            task=demo.meta.task,
            task_description=demo.meta.task_description,
            source=demo.meta.source,
            robots=demo.meta.robots,
            objects=[o.name for o in scene.objects] if scene else sorted(demo.meta.object_descriptions),
            duration_s=demo.duration_s if streams else 0.0,
            has_ground_truth=GROUND_TRUTH_GROUP in h5,
            streams=streams,
        )
