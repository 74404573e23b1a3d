"""A demonstration file as a one-episode LeRobotDataset v3.0 (pyarrow, PyAV): `lemmo export lerobot FILE --out DIR`.

LeRobot has one frame rate for every feature, so each stream is sampled at the frame times t0 + k / fps, holding
its last sample at or before each time (no interpolation; before a stream's first sample, that sample). Camera and
tactile streams become H.264 videos, wrench, gripper and poses float32 features, the segmentation's events and
object status per-frame string annotations. Written into a temporary folder, renamed onto DIR when complete.
"""

from __future__ import annotations

import json
import math
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from lemmo.demonstration import Demonstration, load
from lemmo.demonstration.streams import CameraStream, GripperStream, PoseStream, Stream, TactileStream, WrenchStream
from lemmo.interop.lerobot import layout
from lemmo.interop.lerobot.errors import LeRobotError
from lemmo.interop.lerobot.mapping import LeRobotMapping, StreamMapping, save_mapping
from lemmo.interop.lerobot.mp4 import CODEC, PIX_FMT, Mp4Writer
from lemmo.tactile.segment import Segmentation

VECTOR_NAMES: dict[type[Stream], list[str]] = {
    WrenchStream: ["force_x_n", "force_y_n", "force_z_n", "torque_x_nm", "torque_y_nm", "torque_z_nm"],
    GripperStream: ["width_m", "command_width_m"],
    PoseStream: ["x_m", "y_m", "z_m", "qw", "qx", "qy", "qz"],
}
_IMAGE_STATS_FRAMES = 100  # frames sampled, evenly, for an image feature's statistics (lerobot samples too)


@dataclass
class LeRobotExport:
    out: Path
    fps: float
    frames: int
    videos: list[str] = field(default_factory=list)
    features: list[str] = field(default_factory=list)


def feature_key(stream: Stream) -> str:
    """The LeRobot feature of a stream: observation.images.<camera>, observation.images.tactile_<robot>_<finger>,
    observation.<group>.<name> (wrench, gripper, ee_pose, objects)."""
    if isinstance(stream, CameraStream):
        return f"observation.images.{stream.name}"
    if isinstance(stream, TactileStream):
        return f"observation.images.tactile_{stream.name.replace('/', '_')}"
    return f"observation.{stream.GROUP}.{stream.name.replace('/', '_')}"


def _names(stream: Stream) -> list[str]:
    return next(names for cls, names in VECTOR_NAMES.items() if isinstance(stream, cls))


def _vector(stream: Stream, rows: np.ndarray) -> np.ndarray:
    if isinstance(stream, WrenchStream):
        values = np.asarray(stream.wrench)
    elif isinstance(stream, GripperStream):
        values = np.column_stack([np.asarray(stream.width_m), np.asarray(stream.command_width_m)])
    else:
        values = np.asarray(stream.pose)
    return values[rows].astype(np.float32)


def _frame_rate(demo: Demonstration, fps: float | None) -> float:
    """`fps`, or the fastest image stream's rate (its median sample spacing), or the fastest stream's."""
    if fps is not None:
        if not fps > 0:
            raise LeRobotError(None, f"--fps: expected a positive rate, got {fps}")
        return float(fps)
    streams = [s for s in demo.streams.all() if len(s) > 1]
    images = [s for s in streams if isinstance(s, (CameraStream, TactileStream))]
    if not streams:
        raise LeRobotError(demo.path, "no stream with two samples or more; give --fps")
    rate = max(1.0 / float(np.median(np.diff(s.t_s))) for s in (images or streams))
    return float(round(rate, 3))


def _stats(values: np.ndarray) -> dict[str, Any]:
    return {
        "min": values.min(0).tolist(),
        "max": values.max(0).tolist(),
        "mean": values.mean(0).tolist(),
        "std": values.std(0).tolist(),
        "count": [len(values)],
    }


def _image_stats(samples: list[np.ndarray]) -> dict[str, Any]:
    """Per channel, of RGB values scaled to [0, 1], shaped (3, 1, 1) as lerobot stores them."""
    stats = _stats(np.stack(samples).reshape(-1, 3).astype(np.float64) / 255.0)
    return {k: [[[v]] for v in stats[k]] for k in ("min", "max", "mean", "std")} | {"count": [len(samples)]}


def _annotations(seg: Segmentation, t_s: np.ndarray, t0: float, fps: float) -> dict[str, list[str]]:
    """Per robot: `annotation.<robot>.event` (the events at the frame nearest each, comma-separated, '' elsewhere) and
    `annotation.<robot>.status` (the object status of the timeline at each frame, '' outside it)."""
    columns: dict[str, list[str]] = {}
    robots = sorted({e.robot for e in seg.events} | {i.robot for i in seg.timeline})
    for robot in robots:
        events = [""] * len(t_s)
        for e in (e for e in seg.events if e.robot == robot):
            k = min(len(t_s) - 1, max(0, int(round((e.t_s - t0) * fps))))
            events[k] = f"{events[k]},{e.status.value}" if events[k] else e.status.value
        status = [""] * len(t_s)
        for interval in (i for i in seg.timeline if i.robot == robot):
            for k in np.flatnonzero((t_s >= interval.start_s) & (t_s < interval.end_s)):
                status[k] = interval.status.value
        columns[f"annotation.{robot}.event"] = events
        columns[f"annotation.{robot}.status"] = status
    return columns


def _tasks_table(task: str) -> pa.Table:
    """meta/tasks.parquet: the task text as the (pandas) index, its task_index as the column, as lerobot writes it."""
    table = pa.table({"task_index": pa.array([0], pa.int64()), "task": pa.array([task], pa.string())})
    pandas = {
        "index_columns": ["task"],
        "column_indexes": [
            {
                "name": None,
                "field_name": None,
                "pandas_type": "unicode",
                "numpy_type": "object",
                "metadata": {"encoding": "UTF-8"},
            }
        ],
        "columns": [
            {
                "name": "task_index",
                "field_name": "task_index",
                "pandas_type": "int64",
                "numpy_type": "int64",
                "metadata": None,
            },
            {"name": "task", "field_name": "task", "pandas_type": "unicode", "numpy_type": "object", "metadata": None},
        ],
        "creator": {"library": "pyarrow", "version": pa.__version__},
        "pandas_version": "2.2.3",
    }
    return table.replace_schema_metadata({b"pandas": json.dumps(pandas).encode()})


def export_lerobot(
    file: str | Path, out: str | Path, fps: float | None = None, segmentation: Segmentation | None = None
) -> LeRobotExport:
    """Write the demonstration at `file` as a LeRobotDataset v3.0 folder `out` (which must not exist)."""
    out = Path(out)
    if out.exists():
        raise LeRobotError(out, "already exists; expected a new folder for the data set")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent))
    try:
        with load(file) as demo:
            result = _write(demo, tmp, _frame_rate(demo, fps), segmentation)
        tmp.rename(out)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)
    result.out = out
    return result


def _write(demo: Demonstration, root: Path, fps: float, seg: Segmentation | None) -> LeRobotExport:
    t0 = demo.t_start_s
    n = int(math.floor(demo.duration_s * fps + 1e-9)) + 1
    frame_t_s = t0 + np.arange(n) / fps
    columns: dict[str, pa.Array] = {}
    features: dict[str, dict[str, Any]] = {}
    stats: dict[str, dict[str, Any]] = {}
    mapping: dict[str, StreamMapping] = {}
    videos = []
    for stream in demo.streams.all():
        if not len(stream):
            continue
        key = feature_key(stream)
        rows = np.array([stream.index_at(t) for t in frame_t_s])
        if isinstance(stream, (CameraStream, TactileStream)):
            features[key], stats[key], entry = _write_video(stream, rows, root / layout.video_path(key), fps, root)
            videos.append(key)
        else:
            values = _vector(stream, rows)
            names = _names(stream)
            columns[key] = pa.FixedSizeListArray.from_arrays(pa.array(values.reshape(-1)), len(names))
            features[key] = {"dtype": "float32", "shape": [len(names)], "names": names}
            stats[key] = _stats(values)
            entry = StreamMapping(feature=key, frame=getattr(stream, "frame", None))
        mapping[stream.path] = entry
    if not mapping:
        raise LeRobotError(demo.path, "no stream with samples; nothing to export")
    for name, values in (_annotations(seg, frame_t_s, t0, fps) if seg is not None else {}).items():
        columns[name] = pa.array(values, pa.string())
        features[name] = {"dtype": "string", "shape": [1], "names": None}
    index = np.arange(n, dtype=np.int64)
    defaults = {
        "timestamp": pa.array((index / fps).astype(np.float32)),
        "frame_index": pa.array(index),
        "episode_index": pa.array(np.zeros(n, np.int64)),
        "index": pa.array(index),
        "task_index": pa.array(np.zeros(n, np.int64)),
    }
    for name, values in defaults.items():
        stats[name] = _stats(values.to_numpy().reshape(n, 1).astype(np.float64))
    (root / layout.DATA).parent.mkdir(parents=True)
    pq.write_table(pa.table(columns | defaults), root / layout.DATA)
    features |= layout.DEFAULT_FEATURES
    task = demo.meta.task_description or demo.meta.task
    pq.write_table(_tasks_table(task), root / layout.TASKS)
    _write_episode(root, n, fps, task, videos)
    info = {
        "codebase_version": layout.CODEBASE_VERSION,
        "robot_type": "+".join(demo.meta.robots) or None,
        "total_episodes": 1,
        "total_frames": n,
        "total_tasks": 1,
        "chunks_size": layout.CHUNKS_SIZE,
        "data_files_size_in_mb": layout.DATA_FILES_SIZE_MB,
        "video_files_size_in_mb": layout.VIDEO_FILES_SIZE_MB,
        "fps": int(fps) if fps.is_integer() else fps,  # lerobot's fps is an int
        "splits": {"train": "0:1"},
        "data_path": layout.DATA_PATH,
        "video_path": layout.VIDEO_PATH if videos else None,
        "features": features,
    }
    (root / layout.INFO).write_text(json.dumps(info, indent=2), encoding="utf-8")
    (root / layout.STATS).write_text(json.dumps(stats, indent=2), encoding="utf-8")
    lemmo_meta = {"t_start_s": t0, "meta": demo.meta.model_dump(mode="json")}
    (root / layout.LEMMO_META).write_text(json.dumps(lemmo_meta, indent=2), encoding="utf-8")
    save_mapping(LeRobotMapping(task=demo.meta.task, streams=mapping), root / layout.MAPPING)
    return LeRobotExport(out=root, fps=fps, frames=n, videos=videos, features=sorted(features))


def _write_video(stream: Stream, rows: np.ndarray, path: Path, fps: float, root: Path):
    """Encode the frames at `rows` into `path`; returns the feature, its statistics and the stream's mapping."""
    shape = stream.frames.shape[1:]
    height, width = shape[:2]
    writer = Mp4Writer(path, fps, width, height)
    sampled = set(np.linspace(0, len(rows) - 1, min(len(rows), _IMAGE_STATS_FRAMES)).astype(int).tolist())
    samples = []
    try:
        for k, row in enumerate(rows):
            image = np.asarray(stream.frames[int(row)])
            writer.append(image)
            if k in sampled:
                samples.append(image if image.ndim == 3 else np.repeat(image[..., None], 3, axis=-1))
    finally:
        writer.close()
    feature = {
        "dtype": "video",
        "shape": [height, width, 3],
        "names": ["height", "width", "channels"],
        "info": {
            "video.height": height,
            "video.width": width,
            "video.codec": CODEC,
            "video.pix_fmt": PIX_FMT,
            "video.is_depth_map": False,
            "video.fps": fps,
            "video.channels": 3,
            "has_audio": False,
        },
    }
    entry = StreamMapping(feature=feature_key(stream), channels=1 if len(shape) == 2 else 3)
    if isinstance(stream, TactileStream) and stream.reference is not None:
        reference = Path("meta") / "lemmo_references" / f"{feature_key(stream)}.png"
        (root / reference).parent.mkdir(parents=True, exist_ok=True)
        image = stream.reference if stream.reference.ndim == 2 else cv2.cvtColor(stream.reference, cv2.COLOR_RGB2BGR)
        cv2.imwrite(str(root / reference), image)
        entry.reference = reference.as_posix()
    return feature, _image_stats(samples), entry


def _write_episode(root: Path, n: int, fps: float, task: str, videos: list[str]) -> None:
    """meta/episodes/chunk-000/file-000.parquet: where the one episode's rows and video frames are."""
    row: dict[str, pa.Array] = {
        "episode_index": pa.array([0], pa.int64()),
        "tasks": pa.array([[task]], pa.list_(pa.string())),
        "length": pa.array([n], pa.int64()),
        "data/chunk_index": pa.array([0], pa.int64()),
        "data/file_index": pa.array([0], pa.int64()),
        "dataset_from_index": pa.array([0], pa.int64()),
        "dataset_to_index": pa.array([n], pa.int64()),
    }
    for key in videos:
        row |= {
            f"videos/{key}/chunk_index": pa.array([0], pa.int64()),
            f"videos/{key}/file_index": pa.array([0], pa.int64()),
            f"videos/{key}/from_timestamp": pa.array([0.0], pa.float64()),
            f"videos/{key}/to_timestamp": pa.array([n / fps], pa.float64()),
        }
    row |= {
        "meta/episodes/chunk_index": pa.array([0], pa.int64()),
        "meta/episodes/file_index": pa.array([0], pa.int64()),
    }
    (root / layout.EPISODES).parent.mkdir(parents=True)
    pq.write_table(pa.table(row), root / layout.EPISODES)
