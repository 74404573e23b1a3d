"""The LeRobotDataset v3.0 layout as lerobot documents it: paths, the default per-frame columns, and the checks of
`meta/info.json` a reader makes before it trusts the rest. One lemmo demonstration is one episode.

Every path a data set names (the `data_path` and `video_path` templates filled in, a mapping's `reference`, the
feature keys a template puts in a path) is taken relative to the data set's folder and must stay inside it: no
absolute path, no '..', no symlink that leads out (`inside`).
"""

from __future__ import annotations

import json
import math
import re
import string
from pathlib import Path, PurePosixPath
from typing import Any

from lemmo.demonstration.limits import MAX_METADATA_BYTES, MAX_RATE_HZ
from lemmo.errors import field_part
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


def inside(root: Path, relative: object, source: Path, field: str) -> Path:
    """`root / relative` for a path the data set names (`field` of the file `source`), refused unless it lies within
    `root`: relative, without '..', and inside `root` still with every symlink resolved.

    Raises:
        LeRobotError: naming `source` and `field`, for a path that is not a string or leads out of `root`.
    """
    if not isinstance(relative, str) or not relative or "\x00" in relative:
        raise LeRobotError(source, f"{field}: expected a relative path inside the data set, got {short(relative)}")
    pure = PurePosixPath(relative)
    if pure.is_absolute() or ".." in pure.parts or "\\" in relative:
        raise LeRobotError(
            source, f"{field}: {short(relative)} leads out of the data set; expected a relative path without '..'"
        )
    path = root / pure
    try:
        real, top = path.resolve(), root.resolve()
    except (OSError, RuntimeError) as err:  # a symlink loop
        raise LeRobotError(path, f"cannot be resolved ({field}): {err}") from None
    if not real.is_relative_to(top):
        raise LeRobotError(path, f"{field}: a symlink to {real}, outside the data set {top}")
    return path


_INDEX_SPEC = re.compile(r"0?[1-9]?d?")  # lerobot's own `{chunk_index:03d}`: a width of at most 9 digits


def fill(template: object, source: Path, field: str, **values: int | str) -> str:
    """A path template of info.json (`data_path`, `video_path`) with `values` put in: only the named fields, an
    integer with at most a zero-padded width (`:03d`), a string as it is; nothing else str.format would do.

    Raises:
        LeRobotError: naming `source` and `field`, for a template that is not a string or asks for anything else.
    """
    if not isinstance(template, str) or len(template) > 4096:
        raise LeRobotError(source, f"{field}: expected a path template (a string), got {short(template)}")
    try:
        parts = list(string.Formatter().parse(template))
    except ValueError as err:
        raise LeRobotError(source, f"{field}: {short(template)} is not a path template: {err}") from None
    out = []
    for literal, name, spec, conversion in parts:
        out.append(literal)
        if name is None:
            continue
        if name not in values or conversion is not None:
            raise LeRobotError(
                source,
                f"{field}: {short(template)} asks for {{{name[:80]}}}; a template names only {sorted(values)}",
            )
        value = values[name]
        if spec and not (isinstance(value, int) and _INDEX_SPEC.fullmatch(spec)):
            raise LeRobotError(
                source,
                f"{field}: {short(template)} formats {{{name}}} as {short(spec)}; expected a width such as ':03d'",
            )
        out.append(format(value, spec))
    return "".join(out)


def short(value: object) -> str:
    """`value` as an error quotes it: its repr, cut to 80 characters."""
    text = repr(value)
    return text if len(text) <= 80 else f"{text[:77]}..."


def read_json(path: Path, what: str) -> Any:
    """A JSON record of the data set, read whole (at most MAX_METADATA_BYTES)."""
    if not path.is_file():
        raise LeRobotError(path, f"missing; expected {what}")
    size = path.stat().st_size
    if size > MAX_METADATA_BYTES:
        raise LeRobotError(path, f"{size} bytes; {what} has at most {MAX_METADATA_BYTES}")
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, RecursionError) as err:  # not JSON, not UTF-8, too deep
        reason = "nested too deep" if isinstance(err, RecursionError) else " ".join(str(err).split())[:300]
        raise LeRobotError(path, f"not valid JSON: {reason}") from None


def read_info(root: Path) -> dict[str, Any]:
    """`meta/info.json` of the data set at `root`, checked: a v3.0 data set with `fps` and `features`, each feature
    a `dtype` name and a `shape` of positive integers."""
    if not root.is_dir():
        raise LeRobotError(root, "no such folder; expected a LeRobotDataset (meta/info.json, data/, videos/)")
    path = inside(root, INFO, root, "meta/info.json")
    info = read_json(path, f"the info record of a LeRobotDataset {CODEBASE_VERSION}")
    if not isinstance(info, dict):
        raise LeRobotError(path, f"expected a JSON object, got {type(info).__name__}")
    version = info.get("codebase_version")
    if version != CODEBASE_VERSION:
        raise LeRobotError(
            path, f"codebase_version: unknown version {short(version)}; this lemmo reads {CODEBASE_VERSION!r}"
        )
    fps = info.get("fps")
    if not is_number(fps) or not 0 < fps <= MAX_RATE_HZ:
        raise LeRobotError(path, f"fps: expected a positive number of at most {MAX_RATE_HZ:g}, got {short(fps)}")
    features = info.get("features")
    if not isinstance(features, dict) or not features:
        raise LeRobotError(path, "features: expected an object of features (dtype, shape, names)")
    for key, feature in features.items():
        where = f"features.{field_part(key)}"
        if not isinstance(feature, dict) or "dtype" not in feature or "shape" not in feature:
            raise LeRobotError(path, f"{where}: expected dtype and shape, got {short(feature)}")
        if not isinstance(feature["dtype"], str):
            raise LeRobotError(
                path, f"{where}.dtype: expected a type name such as 'float32', got {short(feature['dtype'])}"
            )
        shape = feature["shape"]
        if not isinstance(shape, list) or not all(
            isinstance(d, int) and not isinstance(d, bool) and 0 < d < 2**31 for d in shape
        ):
            raise LeRobotError(path, f"{where}.shape: expected a list of positive integers, got {short(shape)}")
        names = feature.get("names")
        if names is not None and not isinstance(names, (list, dict)):
            raise LeRobotError(path, f"{where}.names: expected a list of names, got {short(names)}")
    return info


def is_number(value: object) -> bool:
    """A finite JSON or parquet number (not a bool, not a string of digits)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    return -(2**63) <= value < 2**63 if isinstance(value, int) else math.isfinite(value)
