"""One episode of a LeRobotDataset v3.0 as a demonstration file: `lemmo import lerobot DIR --map MAPPING.yaml`.

The mapping says which feature becomes which stream. Each stream's samples are the episode's frames, stamped with
its `timestamp` column (plus the recording's start time when the data set was exported by lemmo, whose meta
record and tactile reference images travel in meta/). Videos are decoded in order and written as they come.

A data set is input lemmo did not write: every path it names stays inside DIR (`layout.inside`), every size it
claims (rows in a parquet footer, the bytes of its columns, a video's or a PNG's frame size) is checked against
`lemmo.demonstration.limits` before anything that size is read, and the demonstration written is loaded back
before it replaces a file of that name.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

from lemmo.demonstration import DemonstrationMeta, DemonstrationWriter
from lemmo.demonstration.limits import (
    FRAME_BLOCK_BYTES,
    MAX_SAMPLES,
    MAX_TABLE_BYTES,
)
from lemmo.demonstration.streams import CameraStream, GripperStream, TactileStream, stream_type
from lemmo.demonstration.video import ImageStorage
from lemmo.errors import DemonstrationError, field_part
from lemmo.interop.lerobot import layout
from lemmo.interop.lerobot.errors import LeRobotError
from lemmo.interop.lerobot.mapping import LeRobotMapping, StreamMapping, load_mapping
from lemmo.interop.lerobot.mp4 import frame_size, read_frames

_FRAMES_PER_WRITE = 64  # frames decoded before they are written, fewer where they would pass FRAME_BLOCK_BYTES
_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_NAMES_SHOWN = 20  # column names an error lists


@dataclass
class LeRobotImport:
    out: Path
    episode: int
    frames: int
    fps: float
    streams: list[str]


def _listed(names: list[str]) -> str:
    shown = ", ".join(field_part(n) for n in names[:_NAMES_SHOWN])
    return f"{shown}, ... ({len(names)} in all)" if len(names) > _NAMES_SHOWN else shown


def _leaf_columns(schema: pa.Schema) -> dict[str, range]:
    """The parquet leaf columns of each top-level column (a list column is one leaf, a struct one per field)."""

    def leaves(kind: pa.DataType) -> int:
        return sum(leaves(kind.field(i).type) for i in range(kind.num_fields)) if kind.num_fields else 1

    out, first = {}, 0
    for name, kind in zip(schema.names, schema.types, strict=True):
        n = leaves(kind)
        out[name] = range(first, first + n)
        first += n
    return out


def _row_groups(meta: pq.FileMetaData, episode: int | None) -> list[int]:
    """The row groups that may hold `episode` by their `episode_index` statistics (all where there are none)."""
    groups = []
    for i in range(meta.num_row_groups):
        group = meta.row_group(i)
        stats = next(
            (
                group.column(j).statistics
                for j in range(group.num_columns)
                if group.column(j).path_in_schema == "episode_index"
            ),
            None,
        )
        known = episode is not None and stats is not None and stats.has_min_max
        if not known or (isinstance(stats.min, int) and stats.min <= episode <= stats.max):
            groups.append(i)
    return groups


def _read_parquet(path: Path, columns: list[str] | None = None, episode: int | None = None) -> pa.Table:
    """`columns` (default all) of a parquet file, only of the row groups that may hold `episode`: rows and bytes
    counted from the file's footer, against MAX_SAMPLES and MAX_TABLE_BYTES, before anything is read."""
    if not path.is_file():
        raise LeRobotError(path, "missing; expected a parquet file of the LeRobotDataset layout")
    try:
        file = pq.ParquetFile(path)
        meta = file.metadata
        groups = _row_groups(meta, episode)
        rows = sum(meta.row_group(i).num_rows for i in groups)
        if rows > MAX_SAMPLES:
            held = "" if episode is None else f" in the row groups that may hold episode {episode}"
            raise LeRobotError(path, f"claims {rows} rows{held}; lemmo reads at most {MAX_SAMPLES}")
        leaves = _leaf_columns(file.schema_arrow)
        wanted = [j for name in (columns or leaves) for j in leaves.get(name, ())]
        if sum(len(r) for r in leaves.values()) != meta.num_columns:
            wanted = list(range(meta.num_columns))
        claimed = sum(meta.row_group(i).column(j).total_uncompressed_size for i in groups for j in wanted)
        if claimed > MAX_TABLE_BYTES:
            raise LeRobotError(path, f"its columns claim {claimed} bytes; an import reads at most {MAX_TABLE_BYTES}")
        return file.read_row_groups(groups, columns=columns)
    except (pa.ArrowException, OSError) as err:
        raise LeRobotError(path, f"not a readable parquet file: {_reason(err)}") from None


def _reason(err: Exception) -> str:
    return " ".join(str(err).split())[:300]


def _check_integer_column(path: Path, table: pa.Table | pa.Schema, column: str) -> None:
    kind = table.field(column).type
    if not pa.types.is_integer(kind):
        raise LeRobotError(path, f"column '{column}': {kind} values; expected integers")


def _episode(root: Path, episode: int) -> dict[str, Any]:
    """The row of meta/episodes/*/*.parquet for `episode`."""
    files = sorted((root / "meta" / "episodes").glob("chunk-*/file-*.parquet"))
    if not files:
        raise LeRobotError(root / layout.EPISODES, "missing; expected the episodes metadata (meta/episodes/)")
    for path in files:
        path = layout.inside(root, path.relative_to(root).as_posix(), root, "meta/episodes")
        table = _read_parquet(path, episode=episode)
        if "episode_index" not in table.column_names:
            raise LeRobotError(path, f"no column 'episode_index'; columns: {_listed(table.column_names)}")
        _check_integer_column(path, table, "episode_index")
        try:
            rows = table.filter(pc.equal(table["episode_index"], episode)).slice(0, 1).to_pylist()
        except (pa.ArrowException, UnicodeDecodeError) as err:  # damage the footer did not show
            raise LeRobotError(path, f"not a readable parquet file: {_reason(err)}") from None
        if rows:
            return rows[0] | {"_file": path}
    raise LeRobotError(files[0].parent.parent, f"no episode {episode} in the episodes metadata")


def _need(row: dict[str, Any], key: str) -> Any:
    if row.get(key) is None:
        raise LeRobotError(row["_file"], f"column '{key}' missing for episode {row['episode_index']}")
    return row[key]


def _index(row: dict[str, Any], key: str) -> int:
    value = _need(row, key)
    if not isinstance(value, int) or isinstance(value, bool) or not 0 <= value < 2**31:
        raise LeRobotError(
            row["_file"], f"column '{key}': {layout.short(value)} for episode {row['episode_index']}; expected an index"
        )
    return value


def _seconds(row: dict[str, Any], key: str) -> float:
    value = _need(row, key)
    if not layout.is_number(value):
        raise LeRobotError(
            row["_file"], f"column '{key}': {layout.short(value)} for episode {row['episode_index']}; expected seconds"
        )
    return float(value)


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
        raise LeRobotError(info_path, f"features.{key}: no value named {missing}; its names: {_listed(names)}")
    return [names.index(n) for n in entry.names]


def _numeric(kind: pa.DataType) -> bool:
    return pa.types.is_integer(kind) or pa.types.is_floating(kind)


def _vector_column(path: Path, table: pa.Table, key: str, n: int, size: int) -> np.ndarray:
    """The (n, size) values of a numeric column, or of a column of numeric lists `size` long."""
    column = table[key].combine_chunks()
    kind = column.type
    if pa.types.is_list(kind) or pa.types.is_fixed_size_list(kind) or pa.types.is_large_list(kind):
        if not _numeric(kind.value_type):
            raise LeRobotError(path, f"column '{key}': lists of {kind.value_type}; expected numbers")
        lengths = pc.list_value_length(column)
        extremes = pc.min_max(lengths)
        if lengths.null_count or not extremes["min"].as_py() == extremes["max"].as_py() == size:
            raise LeRobotError(path, f"column '{key}': rows of other than {size} values (features.{key}.shape)")
        values = column.flatten()
    elif _numeric(kind) and size == 1:
        values = column
    else:
        raise LeRobotError(path, f"column '{key}': {kind} values; expected numbers ({size} a row)")
    if values.null_count:
        raise LeRobotError(path, f"column '{key}': missing values; expected {size} numbers a row")
    return np.asarray(values.to_numpy(zero_copy_only=False), dtype=np.float64).reshape(n, size)


def import_lerobot(
    root: str | Path, mapping: str | Path | None, out: str | Path, images: ImageStorage = "video"
) -> LeRobotImport:
    """Write episode `mapping.episode` of the data set at `root` as the demonstration file `out` (atomically).

    Args:
        root: the data set's folder; every file read lies inside it.
        mapping: the mapping YAML (default: the data set's meta/lemmo_mapping.yaml).
        out: the demonstration file written; an existing one is replaced only by a file that loads.
        images: how image streams are stored, as in `DemonstrationWriter`.

    Returns:
        What was written.

    Raises:
        LeRobotError: naming the file and field of the data set (or the mapping) lemmo cannot read, or that makes
            a demonstration lemmo cannot load.
    """
    root = Path(root)
    info = layout.read_info(root)
    info_path = root / layout.INFO
    mapping_path = Path(mapping) if mapping is not None else layout.inside(root, layout.MAPPING, root, "mapping")
    plan = load_mapping(mapping_path)
    features = info["features"]
    for path, entry in plan.streams.items():
        if entry.feature not in features:
            raise LeRobotError(
                info_path,
                f"features: no feature {field_part(entry.feature)!r} (mapped to {path}); features: "
                f"{_listed(sorted(features))}",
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
    data_file = layout.fill(
        info.get("data_path", layout.DATA_PATH),
        info_path,
        "data_path",
        chunk_index=_index(row, "data/chunk_index"),
        file_index=_index(row, "data/file_index"),
    )
    data_path = layout.inside(root, data_file, info_path, "data_path")
    table = _episode_rows(data_path, plan)
    n = table.num_rows
    t0, meta = _exported_meta(root)
    try:
        t_s = t0 + np.asarray(table["timestamp"].to_numpy(zero_copy_only=False), dtype=np.float64)
    except pa.ArrowException as err:
        raise LeRobotError(data_path, f"not a readable parquet file: {_reason(err)}") from None
    meta = _meta(meta, plan, row, fps)
    try:
        with DemonstrationWriter(out, meta, images=images, verify=True) as writer:
            for path, entry in plan.streams.items():
                feature = features[entry.feature]
                if entry.frame is not None:
                    writer.set_attr(path, "frame", entry.frame)
                if stream_type(path) in (CameraStream, TactileStream):
                    _import_video(root, info, row, path, entry, t_s, fps, writer, mapping_path)
                    continue
                size = int(np.prod(feature["shape"]))
                values = _vector_column(data_path, table, entry.feature, n, size)
                values = values[:, _indices(info_path, entry.feature, feature, entry)]
                writer.extend(path, t_s, **_fields(info_path, path, entry.feature, values))
    except DemonstrationError as err:
        raise LeRobotError(root, f"makes no demonstration lemmo can load: {err}") from None
    except pa.ArrowException as err:  # values damaged in a way the footer did not show
        raise LeRobotError(data_path, f"not a readable parquet file: {_reason(err)}") from None
    return LeRobotImport(out=Path(out), episode=plan.episode, frames=n, fps=fps, streams=list(plan.streams))


def _episode_rows(data_path: Path, plan: LeRobotMapping) -> pa.Table:
    """The episode's rows of its data file, in frame order: the frame columns and the mapped vector features."""
    if not data_path.is_file():
        raise LeRobotError(data_path, "missing; expected a parquet file of the LeRobotDataset layout")
    try:
        schema = pq.read_schema(data_path)
    except (pa.ArrowException, OSError) as err:
        raise LeRobotError(data_path, f"not a readable parquet file: {_reason(err)}") from None
    columns = ["episode_index", "frame_index", "timestamp"]
    for column in columns:
        if column not in schema.names:
            raise LeRobotError(data_path, f"no column '{column}'; columns: {_listed(schema.names)}")
    _check_integer_column(data_path, schema, "episode_index")
    _check_integer_column(data_path, schema, "frame_index")
    if not _numeric(schema.field("timestamp").type):
        raise LeRobotError(data_path, f"column 'timestamp': {schema.field('timestamp').type} values; expected seconds")
    for path, entry in plan.streams.items():
        if stream_type(path) in (CameraStream, TactileStream):
            continue
        if entry.feature not in schema.names:
            raise LeRobotError(data_path, f"no column {field_part(entry.feature)!r} (the feature mapped to {path})")
        columns.append(entry.feature)
    table = _read_parquet(data_path, list(dict.fromkeys(columns)), episode=plan.episode)
    try:
        table = table.filter(pc.equal(table["episode_index"], plan.episode))
        table = table.take(pc.sort_indices(table["frame_index"]))
    except pa.ArrowException as err:  # damage the footer did not show
        raise LeRobotError(data_path, f"not a readable parquet file: {_reason(err)}") from None
    if table.num_rows == 0:
        raise LeRobotError(data_path, f"no frame of episode {plan.episode}")
    if table["timestamp"].null_count:
        raise LeRobotError(data_path, f"column 'timestamp': missing values in episode {plan.episode}")
    return table


def _exported_meta(root: Path) -> tuple[float, DemonstrationMeta | None]:
    """lemmo's own meta record of a data set lemmo exported: (t_start_s, meta), or (0, None) for another data set."""
    exported = layout.inside(root, layout.LEMMO_META, root, "meta record")
    if not exported.is_file():
        return 0.0, None
    record = layout.read_json(exported, "lemmo's meta record")
    try:
        t0, meta = record["t_start_s"], DemonstrationMeta.model_validate(record["meta"])
    except (ValueError, KeyError, TypeError) as err:  # ValidationError is a ValueError
        raise LeRobotError(exported, f"expected lemmo's meta record and t_start_s: {err}") from None
    if not layout.is_number(t0):
        raise LeRobotError(exported, f"t_start_s: expected seconds, got {t0!r}")
    return float(t0), meta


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


def _reference(
    root: Path, entry: StreamMapping, size_px: tuple[int, int], channels: int, mapping: Path, stream: str
) -> np.ndarray:
    """The tactile reference PNG of a mapping: its size read from its header and required to be the video's."""
    path = layout.inside(root, entry.reference, mapping, f"streams.{stream}.reference")
    head = b""
    if path.is_file():
        with path.open("rb") as file:
            head = file.read(24)
    if len(head) < 24 or not head.startswith(_PNG_SIGNATURE) or head[12:16] != b"IHDR":
        raise LeRobotError(path, "not a PNG image; expected the tactile reference (PNG)")
    width, height = struct.unpack(">II", head[16:24])
    if (height, width) != size_px:
        raise LeRobotError(path, f"{width}x{height} px; expected the video's frames, {size_px[1]}x{size_px[0]} px")
    reference = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if reference is None or reference.dtype != np.uint8 or reference.ndim not in (2, 3):
        raise LeRobotError(path, "not a readable 8-bit PNG; expected the tactile reference")
    if reference.ndim == 3:
        if reference.shape[2] != 3:
            raise LeRobotError(path, f"{reference.shape[2]} channels; expected a grey or RGB reference")
        reference = cv2.cvtColor(reference, cv2.COLOR_BGR2RGB)
    if (1 if reference.ndim == 2 else 3) != channels:
        raise LeRobotError(
            path,
            f"{'grey' if reference.ndim == 2 else 'RGB'}; the stream's frames are read "
            f"{'grey' if channels == 1 else 'RGB'} (the mapping's `channels`)",
        )
    return reference


def _import_video(root, info, row, path, entry, t_s, fps, writer, mapping_path) -> None:
    key = entry.feature
    info_path = root / layout.INFO
    video_file = layout.fill(
        info.get("video_path", layout.VIDEO_PATH),
        info_path,
        "video_path",
        video_key=key,
        chunk_index=_index(row, f"videos/{key}/chunk_index"),
        file_index=_index(row, f"videos/{key}/file_index"),
    )
    video = layout.inside(root, video_file, info_path, "video_path")
    from_s = _seconds(row, f"videos/{key}/from_timestamp")
    channels = 1 if entry.channels == 1 else 3
    size_px = frame_size(video, channels)
    if entry.reference is not None:
        writer.set_reference(path, _reference(root, entry, size_px, channels, mapping_path, path))
    per_write = max(1, min(_FRAMES_PER_WRITE, FRAME_BLOCK_BYTES // (size_px[0] * size_px[1] * channels)))
    block: list[np.ndarray] = []
    done = 0
    for image in read_frames(video, from_s, len(t_s), fps, grey=channels == 1, size_px=size_px):
        block.append(image)
        if len(block) == per_write:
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
    if not isinstance(tasks, list) or not all(isinstance(t, str) for t in tasks):
        raise LeRobotError(row["_file"], f"column 'tasks': {tasks!r:.80}; expected a list of task texts")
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
