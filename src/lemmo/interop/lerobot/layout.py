"""The LeRobotDataset v3.0 layout as lerobot documents it: paths, the default per-frame columns, and the checks of
`meta/info.json` a reader makes before it trusts the rest. One lemmo demonstration is one episode."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from lemmo.interop.lerobot.errors import LeRobotError

CODEBASE_VERSION = "v3.0"
INFO = "meta/info.json"
STATS = "meta/stats.json"
TASKS = "meta/tasks.parquet"
EPISODES = "meta/episodes/chunk-000/file-000.parquet"
DATA = "data/chunk-000/file-000.parquet"
DATA_PATH = "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
VIDEO_PATH = "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4"
CHUNKS_SIZE = 1000  # lerobot's defaults for when files roll over; one demonstration stays far below them
DATA_FILES_SIZE_MB = 100
VIDEO_FILES_SIZE_MB = 500
LEMMO_META = "meta/lemmo_meta.json"  # the demonstration's own meta record (calibration, scene), for the way back
MAPPING = "meta/lemmo_mapping.yaml"  # the mapping that imports the export back
# Columns lerobot adds to every frame (its DEFAULT_FEATURES).
DEFAULT_FEATURES: dict[str, dict[str, Any]] = {
    "timestamp": {"dtype": "float32", "shape": [1], "names": None},
    "frame_index": {"dtype": "int64", "shape": [1], "names": None},
    "episode_index": {"dtype": "int64", "shape": [1], "names": None},
    "index": {"dtype": "int64", "shape": [1], "names": None},
    "task_index": {"dtype": "int64", "shape": [1], "names": None},
}


def video_path(key: str) -> str:
    return VIDEO_PATH.format(video_key=key, chunk_index=0, file_index=0)


def read_info(root: Path) -> dict[str, Any]:
    """`meta/info.json` of the data set at `root`, checked: a v3.0 data set with `fps` and `features`."""
    path = root / INFO
    if not root.is_dir():
        raise LeRobotError(root, "no such folder; expected a LeRobotDataset (meta/info.json, data/, videos/)")
    if not path.is_file():
        raise LeRobotError(path, f"missing; expected the info record of a LeRobotDataset {CODEBASE_VERSION}")
    try:
        info = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise LeRobotError(path, f"not valid JSON: {err}") from None
    if not isinstance(info, dict):
        raise LeRobotError(path, f"expected a JSON object, got {type(info).__name__}")
    version = info.get("codebase_version")
    if version != CODEBASE_VERSION:
        raise LeRobotError(
            path, f"codebase_version: unknown version {version!r}; this lemmo reads {CODEBASE_VERSION!r}"
        )
    fps = info.get("fps")
    if not isinstance(fps, (int, float)) or isinstance(fps, bool) or fps <= 0:
        raise LeRobotError(path, f"fps: expected a positive number, got {fps!r}")
    features = info.get("features")
    if not isinstance(features, dict) or not features:
        raise LeRobotError(path, "features: expected an object of features (dtype, shape, names)")
    for key, feature in features.items():
        if not isinstance(feature, dict) or "dtype" not in feature or "shape" not in feature:
            raise LeRobotError(path, f"features.{key}: expected dtype and shape, got {feature!r}")
    return info
