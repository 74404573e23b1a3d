"""One episode of a LeRobotDataset v3.0 as a demonstration file: `lemmo import lerobot DIR --map MAPPING.yaml`.

The mapping says which feature becomes which stream. Each stream's samples are the episode's frames, stamped with
its `timestamp` column (plus the recording's start time when the data set was exported by lemmo, whose meta
record and tactile reference images travel in meta/). Videos are decoded in order and written as they come.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

from lemmo.demonstration import DemonstrationMeta, DemonstrationWriter
from lemmo.demonstration.streams import CameraStream, GripperStream, TactileStream, stream_type
from lemmo.demonstration.video import ImageStorage
from lemmo.interop.lerobot import layout
from lemmo.interop.lerobot.errors import LeRobotError
from lemmo.interop.lerobot.mapping import LeRobotMapping, StreamMapping, load_mapping
from lemmo.interop.lerobot.mp4 import read_frames

_FRAMES_PER_WRITE = 64


@dataclass
class LeRobotImport:
    out: Path
    episode: int
    frames: int
    fps: float
    streams: list[str]


def _read_parquet(path: Path) -> pa.Table:
    if not path.is_file():
        raise LeRobotError(path, "missing; expected a parquet file of the LeRobotDataset layout")
    try:
        return pq.read_table(path)
    except (pa.ArrowException, OSError) as err:
        raise LeRobotError(path, f"not a readable parquet file: {err}") from None


def _episode(root: Path, episode: int) -> dict[str, Any]:
    """The row of meta/episodes/*/*.parquet for `episode`."""
    files = sorted((root / "meta" / "episodes").glob("chunk-*/file-*.parquet"))
    if not files:
        raise LeRobotError(root / layout.EPISODES, "missing; expected the episodes metadata (meta/episodes/)")
    for path in files:
        table = _read_parquet(path)
        if "episode_index" not in table.column_names:
            raise LeRobotError(path, f"no column 'episode_index'; columns: {table.column_names}")
        rows = table.filter(pc.equal(table["episode_index"], episode)).to_pylist()
        if rows:
            return rows[0] | {"_file": path}
    raise LeRobotError(files[0].parent.parent, f"no episode {episode} in the episodes metadata")


def _need(row: dict[str, Any], key: str) -> Any:
    if row.get(key) is None:
        raise LeRobotError(row["_file"], f"column '{key}' missing for episode {row['episode_index']}")
    return row[key]


def _indices(info_path: Path, key: str, feature: dict[str, Any], entry: StreamMapping) -> list[int]:
    """Positions of the mapped names in a vector feature (all of them without `names`)."""
    size = int(np.prod(feature["shape"]))
    if entry.names is None:
        return list(range(size))
    names = feature.get("names")
    if isinstance(names, dict):  # older data sets: {"motors": [...]}
        names = next(iter(names.values()), None)
    if not isinstance(names, list):
        raise LeRobotError(info_path, f"features.{key}.names: none given, so the mapping's names cannot be found")
    missing = [n for n in entry.names if n not in names]
    if missing:
        raise LeRobotError(info_path, f"features.{key}: no value named {missing}; its names: {names}")
    return [names.index(n) for n in entry.names]


def _vector_column(table: pa.Table, key: str, n: int) -> np.ndarray:
    column = table[key].combine_chunks()
    if pa.types.is_list(column.type) or pa.types.is_fixed_size_list(column.type) or pa.types.is_large_list(column.type):
        values = np.asarray(column.flatten().to_numpy(zero_copy_only=False), dtype=np.float64)
        return values.reshape(n, -1)
    return np.asarray(column.to_numpy(zero_copy_only=False), dtype=np.float64).reshape(n, 1)


def import_lerobot(
    root: str | Path, mapping: str | Path | None, out: str | Path, images: ImageStorage = "video"
) -> LeRobotImport:
    """Write episode `mapping.episode` of the data set at `root` as the demonstration file `out` (atomically)."""
    root = Path(root)
    info = layout.read_info(root)
    info_path = root / layout.INFO
    plan = load_mapping(mapping if mapping is not None else root / layout.MAPPING)
    features = info["features"]
    for path, entry in plan.streams.items():
        if entry.feature not in features:
            raise LeRobotError(
                info_path, f"features: no feature '{entry.feature}' (mapped to {path}); features: {sorted(features)}"
            )
        if features[entry.feature]["dtype"] == "image":
            raise LeRobotError(
                info_path,
                f"features.{entry.feature}: an image feature (PNG frames); this lemmo "
                "reads camera and tactile streams from video features",
            )
        is_video = features[entry.feature]["dtype"] == "video"
        if is_video != (stream_type(path) in (CameraStream, TactileStream)):
            raise LeRobotError(
                info_path,
                f"features.{entry.feature}: a {features[entry.feature]['dtype']} feature cannot become {path}",
            )
    fps = float(info["fps"])
    row = _episode(root, plan.episode)
    data_path = root / info.get("data_path", layout.DATA_PATH).format(
        chunk_index=_need(row, "data/chunk_index"), file_index=_need(row, "data/file_index")
    )
    table = _read_parquet(data_path)
    for column in ("episode_index", "frame_index", "timestamp"):
        if column not in table.column_names:
            raise LeRobotError(data_path, f"no column '{column}'; columns: {table.column_names}")
    table = table.filter(pc.equal(table["episode_index"], plan.episode))
    table = table.take(pc.sort_indices(table["frame_index"]))
    n = table.num_rows
    if n == 0:
        raise LeRobotError(data_path, f"no frame of episode {plan.episode}")
    exported = root / layout.LEMMO_META
    t0, meta = 0.0, None
    if exported.is_file():
        try:
            record = json.loads(exported.read_text(encoding="utf-8"))
            t0, meta = float(record["t_start_s"]), DemonstrationMeta.model_validate(record["meta"])
        except (ValueError, KeyError, TypeError) as err:  # ValidationError is a ValueError
            raise LeRobotError(exported, f"expected lemmo's meta record and t_start_s: {err}") from None
    t_s = t0 + np.asarray(table["timestamp"].to_numpy(), dtype=np.float64)
    meta = _meta(meta, plan, row, fps)
    with DemonstrationWriter(out, meta, images=images) as writer:
        for path, entry in plan.streams.items():
            feature = features[entry.feature]
            if entry.frame is not None:
                writer.set_attr(path, "frame", entry.frame)
            if stream_type(path) in (CameraStream, TactileStream):
                _import_video(root, info, row, path, entry, t_s, fps, t0, writer)
                continue
            if entry.feature not in table.column_names:
                raise LeRobotError(data_path, f"no column '{entry.feature}' (the feature mapped to {path})")
            values = _vector_column(table, entry.feature, n)[:, _indices(info_path, entry.feature, feature, entry)]
            writer.extend(path, t_s, **_fields(info_path, path, entry.feature, values))
    return LeRobotImport(out=Path(out), episode=plan.episode, frames=n, fps=fps, streams=list(plan.streams))


def _fields(info_path: Path, path: str, key: str, values: np.ndarray) -> dict[str, np.ndarray]:
    cls = stream_type(path)
    if cls is GripperStream:
        if values.shape[1] != 2:
            raise LeRobotError(
                info_path,
                f"features.{key}: {values.shape[1]} values for {path}; expected 2 "
                "(width_m, command_width_m): pick them with `names:`",
            )
        return {"width_m": values[:, 0], "command_width_m": values[:, 1]}
    ((name, spec),) = cls.FIELDS.items()
    size = spec.sample_shapes[0][0]
    if values.shape[1] != size:
        raise LeRobotError(
            info_path, f"features.{key}: {values.shape[1]} values for {path}; expected {size}: pick them with `names:`"
        )
    return {name: values}


def _import_video(root, info, row, path, entry, t_s, fps, t0, writer) -> None:
    key = entry.feature
    video = root / info.get("video_path", layout.VIDEO_PATH).format(
        video_key=key,
        chunk_index=_need(row, f"videos/{key}/chunk_index"),
        file_index=_need(row, f"videos/{key}/file_index"),
    )
    from_s = float(_need(row, f"videos/{key}/from_timestamp"))
    if entry.reference is not None:
        reference = cv2.imread(str(root / entry.reference), cv2.IMREAD_UNCHANGED)
        if reference is None:
            raise LeRobotError(root / entry.reference, "not a readable image; expected the tactile reference (PNG)")
        writer.set_reference(path, reference if reference.ndim == 2 else cv2.cvtColor(reference, cv2.COLOR_BGR2RGB))
    block: list[np.ndarray] = []
    done = 0
    for image in read_frames(video, from_s, len(t_s), fps, grey=entry.channels == 1):
        block.append(image)
        if len(block) == _FRAMES_PER_WRITE:
            writer.extend(path, t_s[done : done + len(block)], frames=np.stack(block))
            done += len(block)
            block = []
    if block:
        writer.extend(path, t_s[done : done + len(block)], frames=np.stack(block))


def _meta(exported: DemonstrationMeta | None, plan: LeRobotMapping, row: dict[str, Any], fps: float):
    """The exported meta record (rates set to the data set's) or a new one from the mapping and the episode's task."""
    rates = dict.fromkeys(plan.streams, fps)
    if exported is not None:
        return exported.model_copy(
            update={
                "rates_hz": rates,
                "sensors": {k: v for k, v in exported.sensors.items() if k in rates},
                "cameras": {k: v for k, v in exported.cameras.items() if f"camera/{k}" in rates},
            }
        )
    tasks = row.get("tasks") or []
    robots = sorted(
        {p.split("/")[1] for p in plan.streams if p.split("/")[0] in ("wrench", "gripper", "ee_pose", "tactile")}
    )
    return DemonstrationMeta(
        task=plan.task,
        task_description=tasks[0] if tasks else "",
        robots=robots,
        rates_hz=rates,
        source="lerobot dataset",
    )
