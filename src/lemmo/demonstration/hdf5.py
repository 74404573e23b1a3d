"""Demonstration files on disk (HDF5): atomic, streaming writes and lazy, validated reads. Layout: docs/formats.md."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Literal

import h5py
import numpy as np
from pydantic import ValidationError

from lemmo.demonstration import limits
from lemmo.demonstration.frames import LazyFrames
from lemmo.demonstration.ground_truth import GROUP as GROUND_TRUTH_GROUP
from lemmo.demonstration.ground_truth import GroundTruth, write_ground_truth
from lemmo.demonstration.meta import DemonstrationMeta
from lemmo.demonstration.model import Demonstration
from lemmo.demonstration.streams import STREAM_TYPES, FieldSpec, Stream, StreamSet, TactileStream, stream_type
from lemmo.demonstration.video import IMAGE_STORAGES, ImageStorage, VideoSink, open_video
from lemmo.errors import DemonstrationError
from lemmo.utils.atomic import atomic_path
from lemmo.utils.jsonio import validation_problems

FORMAT = "lemmo.demonstration"
SCHEMA_VERSION = 2  # 2: image fields may be video-coded; a file without video is written as version 1
SUPPORTED_VERSIONS = (1, 2)
EXTRAS_GROUP = "extras"  # free space for a lab's own data; lemmo ignores it
_FLUSH_SAMPLES = 256
_FLUSH_BYTES = 16 * 2**20  # image streams flush by size, so a buffer stays small whatever the resolution
_WORTH_COMPRESSING = 0.9  # an image stream is compressed when a frame shrinks below this fraction of its size


def _compression_options(compression: str) -> dict:
    """h5py dataset options for an image compression ('lzf' or 'gzip'; gzip at its fastest level)."""
    return {"compression": compression, **({"compression_opts": 1} if compression == "gzip" else {})}


def compresses(frame: np.ndarray, compression: str) -> bool:
    """Whether an image frame shrinks under `compression` (written once to an in-memory HDF5 file) enough to be worth
    the time it costs."""
    with h5py.File(f"probe-{id(frame)}", "w", driver="core", backing_store=False) as probe:
        stored = probe.create_dataset(
            "frame", data=frame[None], chunks=(1, *frame.shape), **_compression_options(compression)
        )
        return stored.id.get_storage_size() < _WORTH_COMPRESSING * frame.nbytes


ImageCompression = Literal["lzf", "gzip", "none"]


# ----------------------------------------------------------------------------------------------------------- reading


def load(path: str | Path) -> Demonstration:
    """Open a demonstration file, check it against the schema, and return it with frames left on disk.

    Ground truth, if any, is not read.

    Args:
        path: the demonstration file (HDF5).

    Returns:
        The demonstration; its image frames are read from the open file as they are asked for.

    Raises:
        DemonstrationError: no such file, not a readable HDF5 file, or one that does not meet the schema (naming
            the file, the HDF5 path and what was expected).
    """
    path = Path(path)
    if not path.is_file():
        raise DemonstrationError(path, "(file)", "no such file")
    try:
        h5 = h5py.File(path, "r")
    except OSError as err:
        raise DemonstrationError(path, "(file)", f"not a readable HDF5 file (truncated or corrupt?): {err}") from None
    try:
        demo = _read(path, h5)
    except DemonstrationError:
        h5.close()
        raise
    except (OSError, KeyError, ValueError, TypeError, RuntimeError, MemoryError) as err:  # damage inside the file
        h5.close()
        raise DemonstrationError(path, "(file)", f"cannot be read: {err}") from None
    return demo


def read_back(path: str | Path) -> None:
    """Load a demonstration file and read every stream's first and last sample (a frame decoded, where it is video).

    Raises:
        DemonstrationError: the file does not load, or a stream does not read.
    """
    with load(path) as demo:
        for stream in demo.streams.all():
            for array in stream.arrays().values():
                np.asarray(array[0]), np.asarray(array[len(array) - 1])


def _read(path: Path, h5: h5py.File) -> Demonstration:
    fmt = h5.attrs.get("format")
    if fmt != FORMAT:
        raise DemonstrationError(
            path, "/ (attribute 'format')", f"expected '{FORMAT}', got {fmt!r}: not a lemmo demonstration"
        )
    version = h5.attrs.get("version")
    version = version.item() if hasattr(version, "item") else version
    if not isinstance(version, int) or version not in SUPPORTED_VERSIONS:
        raise DemonstrationError(
            path,
            "/ (attribute 'version')",
            f"unknown schema version {version!r}; this lemmo reads {list(SUPPORTED_VERSIONS)}",
        )
    meta = _read_meta(path, h5)
    limits.check_rates(path, meta.rates_hz)
    streams = StreamSet()
    for group in h5:
        if group in (GROUND_TRUTH_GROUP, EXTRAS_GROUP, "meta"):
            continue
        if group not in STREAM_TYPES:
            raise DemonstrationError(
                path, f"/{group}", f"unexpected group; expected one of {sorted(STREAM_TYPES)}, 'meta', '{EXTRAS_GROUP}'"
            )
        for name, grp in _stream_groups(h5[group], STREAM_TYPES[group].NAME_PARTS):
            streams.add(_read_stream(path, STREAM_TYPES[group], name, grp))
    present = {s.path for s in streams.all()}
    for stream_path in meta.rates_hz:
        if stream_path not in present:
            raise DemonstrationError(
                path, f"/{stream_path}", "missing stream: meta.rates_hz lists it but the file has no such group"
            )
    return Demonstration(meta=meta, streams=streams, path=path, _file=h5)


def _read_meta(path: Path, h5: h5py.File) -> DemonstrationMeta:
    if "meta" not in h5:
        raise DemonstrationError(path, "/meta", "missing dataset: expected the meta record (JSON text)")
    raw = h5["meta"][()]
    try:
        return DemonstrationMeta.model_validate(json.loads(raw))
    except json.JSONDecodeError as err:
        raise DemonstrationError(path, "/meta", f"not valid JSON: {err}") from None
    except ValidationError as err:
        raise DemonstrationError(path, "/meta", validation_problems(err)) from None


def _stream_groups(group: h5py.Group, depth: int, prefix: str = ""):
    """(name, group) for each stream group `depth` levels below `group` ('leader/left' for tactile)."""
    for key, item in group.items():
        name = f"{prefix}{key}"
        if not isinstance(item, h5py.Group):
            found = "a dataset" if isinstance(item, h5py.Dataset) else "an unreadable link"
            raise DemonstrationError(
                group.file.filename, f"{group.name}/{key}", f"expected a stream group, found {found}"
            )
        if depth == 1:
            yield name, item
        else:
            yield from _stream_groups(item, depth - 1, prefix=f"{name}/")


def _read_stream(path: Path, cls: type[Stream], name: str, grp: h5py.Group) -> Stream:
    where = grp.name
    if "t_s" not in grp:
        raise DemonstrationError(path, f"{where}/t_s", "missing dataset: every stream needs its timestamps")
    limits.check_samples(path, f"{where}/t_s", grp["t_s"].shape, read_whole=True)
    limits.check_chunks(path, f"{where}/t_s", grp["t_s"].shape, grp["t_s"].chunks)
    t_s = _check_time(path, f"{where}/t_s", grp["t_s"])
    limits.check_times(path, f"{where}/t_s", t_s)
    fields: dict[str, Any] = {}
    for key, spec in cls.FIELDS.items():
        if key not in grp:
            raise DemonstrationError(path, f"{where}/{key}", f"missing dataset of stream {cls.GROUP}/{name}")
        video = spec.image and isinstance(grp[key], h5py.Group)  # video-coded: decoded a group of pictures at a time
        ds = open_video(path, grp[key], len(t_s)) if video else grp[key]
        chunks = None if video else ds.chunks
        _check_field(path, f"{where}/{key}", ds.dtype, ds.shape, spec, len(t_s))
        if spec.image:
            limits.check_frames(path, f"{where}/{key}", ds.shape, chunks)
        else:
            limits.check_chunks(path, f"{where}/{key}", ds.shape, chunks)
        # Small arrays are read now (and checked for NaN); images stay on disk.
        if not spec.image:
            fields[key] = _check_finite(path, f"{where}/{key}", ds[()])
        else:
            fields[key] = ds if video else LazyFrames(path, ds)
        if key == "pose":
            limits.check_quaternions(path, f"{where}/{key}", fields[key])
    kwargs = {k: str(v) for k, v in grp.attrs.items() if k in cls.__dataclass_fields__}
    stream = cls(name=name, t_s=t_s, **fields, **kwargs)
    if isinstance(stream, TactileStream) and "reference" in grp:
        ref = grp["reference"]
        if ref.dtype != np.uint8 or ref.shape != fields["frames"].shape[1:]:
            raise DemonstrationError(
                path,
                f"{where}/reference",
                f"expected uint8 {fields['frames'].shape[1:]} like one frame, got {ref.dtype} {ref.shape}",
            )
        limits.check_chunks(path, f"{where}/reference", ref.shape, ref.chunks)
        stream.reference = ref[()]
    return stream


def _check_time(path, where: str, ds) -> np.ndarray:
    t = np.asarray(ds[()])
    if t.ndim != 1 or t.dtype != np.float64:
        raise DemonstrationError(path, where, f"expected a 1-D float64 array of seconds, got {t.dtype} {t.shape}")
    if not np.isfinite(t).all():
        raise DemonstrationError(
            path, where, f"timestamps must be finite; first bad index {int(np.flatnonzero(~np.isfinite(t))[0])}"
        )
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        i = int(bad[0])
        raise DemonstrationError(
            path,
            where,
            f"timestamps not monotonic: t_s[{i + 1}] = {t[i + 1].item()} does not follow t_s[{i}] = {t[i].item()}",
        )
    return t


def _check_field(path, where: str, dtype, shape, spec: FieldSpec, n: int) -> None:
    if dtype.kind not in spec.dtype_kinds or (spec.dtype_kinds == "u" and dtype != np.uint8):
        expected = "uint8" if spec.dtype_kinds == "u" else "float"
        raise DemonstrationError(path, where, f"dtype mismatch: expected {expected}, got {dtype}")
    if len(shape) == 0 or shape[0] != n:
        raise DemonstrationError(
            path, where, f"shape mismatch: {shape} has {shape[0] if shape else 0} samples, t_s has {n}"
        )
    sample = shape[1:]
    if not any(
        len(sample) == len(ok) and all(o is None or o == s for o, s in zip(ok, sample)) for ok in spec.sample_shapes
    ):
        wanted = " or ".join(
            "(N, " + ", ".join("*" if o is None else str(o) for o in ok) + ")" for ok in spec.sample_shapes
        )
        raise DemonstrationError(path, where, f"shape mismatch: expected {wanted.replace(', )', ')')}, got {shape}")


def _check_finite(path, where: str, values: np.ndarray) -> np.ndarray:
    if not np.isfinite(values).all():
        row = int(np.flatnonzero(~np.isfinite(values.reshape(len(values), -1)).all(axis=1))[0])
        raise DemonstrationError(path, where, f"NaN or inf in sample {row}: {values[row].tolist()}")
    return values


# ----------------------------------------------------------------------------------------------------------- writing


class DemonstrationWriter:
    """Writes a demonstration sample by sample (memory bounded) into a temporary file, renamed on success.

    >>> with DemonstrationWriter("demo.h5", meta) as w:          # doctest: +SKIP
    ...     w.append("wrench/leader", t_s, wrench=np.zeros(6))
    ...     w.append("camera/top", t_s, frames=image)

    If the block raises, nothing appears under the final name. `images` says how image streams are stored: 'raw'
    (default: frame arrays, exact), 'video' (H.264, lossy, small) or 'lossless' (FFV1, exact);
    see `lemmo.demonstration.video`. Raw frames are compressed with `image_compression`: 'lzf' (default: ~100 MB/s,
    read by h5py everywhere), 'gzip' (slower, read by every HDF5 tool) or 'none'. A raw stream whose first frame does
    not compress (`compresses`: sensor noise, as in the simulated tactile images, which lzf shrank by 2 % at 3.6 ms a
    frame) is stored uncompressed.

    Args:
        path: the demonstration file written on success.
        meta: the demonstration's metadata, written when the file is finished.
        image_compression: how raw image frames are compressed ('lzf', 'gzip' or 'none').
        images: how image streams are stored ('raw', 'video' or 'lossless').
        verify: load the finished file back (the schema's checks, every stream's first and last sample) before it
            is renamed into place: a file that does not load raises DemonstrationError and `path` is left as it was.

    Raises:
        ValueError: `image_compression` or `images` is none of the names above.
    """

    def __init__(
        self,
        path: str | Path,
        meta: DemonstrationMeta,
        image_compression: ImageCompression = "lzf",
        images: ImageStorage = "raw",
        verify: bool = False,
    ):
        if image_compression not in ("lzf", "gzip", "none"):
            raise ValueError(f"image_compression must be 'lzf', 'gzip' or 'none', got {image_compression!r}")
        if images not in IMAGE_STORAGES:
            raise ValueError(f"images must be one of {list(IMAGE_STORAGES)}, got {images!r}")
        self.path = Path(path)
        self.meta = meta
        self.image_compression = image_compression
        self.images = images
        self.verify = verify
        self._atomic = atomic_path(self.path)
        self._tmp: Path | None = None
        self._h5: h5py.File | None = None
        self._buffers: dict[str, _StreamBuffer] = {}
        self._ground_truth: GroundTruth | None = None

    def __enter__(self) -> DemonstrationWriter:
        tmp = self._tmp = self._atomic.__enter__()
        self._h5 = h5py.File(tmp, "w")
        self._h5.attrs["format"] = FORMAT
        self._h5.attrs["version"] = 1
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        """Finish and close the file; it is renamed into place only if the block, the last flush and the close
        all succeeded (otherwise the temporary file is removed and the first error raised)."""
        error = exc
        if error is None:
            try:
                for buf in self._buffers.values():
                    buf.close()
                if any(buf.videos for buf in self._buffers.values()):
                    self._h5.attrs["version"] = SCHEMA_VERSION
                self._h5.create_dataset("meta", data=self.meta.model_dump_json())
                if self._ground_truth is not None:
                    write_ground_truth(self._h5, self._ground_truth)
            except BaseException as err:  # noqa: BLE001 - re-raised below, after the temporary file is removed
                error = err
        try:
            self._h5.close()
        except BaseException as err:  # noqa: BLE001 - as above
            error = error or err
        if error is None and self.verify:
            try:
                read_back(self._tmp)
            except DemonstrationError as err:
                error = DemonstrationError(self.path, err.where, f"{err.problem} (so it was not written)")
        if error is None:
            self._atomic.__exit__(None, None, None)
            return
        self._atomic.__exit__(type(error), error, error.__traceback__)
        if error is not exc:
            raise error

    def append(self, stream_path: str, t_s: float, **values: Any) -> None:
        """Add one sample to a stream.

        Args:
            stream_path: the stream ('camera/top', 'tactile/leader/left', 'wrench/leader', ...).
            t_s: the sample's time stamp (s).
            **values: the sample's fields by name (`wrench=`, `frames=`, ...), each one sample's value.

        Raises:
            KeyError: the path is in no stream group.
            DemonstrationError: the path or a field does not fit the stream's type.
        """
        self.extend(
            stream_path, np.array([t_s], dtype=np.float64), **{k: np.asarray(v)[None] for k, v in values.items()}
        )

    def extend(self, stream_path: str, t_s: np.ndarray, **values: np.ndarray) -> None:
        """Add a block of samples to a stream.

        Args:
            stream_path: the stream, as for `append`.
            t_s: the samples' time stamps (s), shape (N,).
            **values: the samples' fields by name, each of shape (N, ...).

        Raises:
            KeyError: the path is in no stream group.
            DemonstrationError: the path or a field does not fit the stream's type.
        """
        buf = self._buffers.get(stream_path)
        if buf is None:
            buf = self._buffers[stream_path] = _StreamBuffer(
                self._h5, stream_path, stream_type(stream_path), self.path, self.image_compression, self.images
            )
        buf.extend(np.asarray(t_s, dtype=np.float64).reshape(-1), values)

    def set_attr(self, stream_path: str, key: str, value: str) -> None:
        """A string attribute of a stream, e.g. set_attr('wrench/leader', 'frame', 'leader_wrist').

        Args:
            stream_path: the stream.
            key: the attribute's name.
            value: its value.
        """
        self._h5.require_group(stream_path).attrs[key] = value

    def set_reference(self, stream_path: str, image: np.ndarray) -> None:
        """The no-contact reference image of a tactile stream (replacing one set before).

        Args:
            stream_path: the tactile stream ('tactile/leader/left', ...).
            image: the reference image, stored as uint8.
        """
        grp = self._h5.require_group(stream_path)
        if "reference" in grp:
            del grp["reference"]
        grp.create_dataset("reference", data=np.asarray(image, dtype=np.uint8))

    def set_ground_truth(self, truth: GroundTruth) -> None:
        """Simulator ground truth, for evaluation only; written when the file is finished.

        Args:
            truth: the ground truth of the recorded world.
        """
        self._ground_truth = truth

    def write_stream(self, stream: Stream, chunk_samples: int = _FLUSH_SAMPLES) -> None:
        """Copy a whole stream (numpy- or h5py-backed), a chunk at a time.

        Args:
            stream: the stream copied, with its attributes (and a tactile stream's reference image).
            chunk_samples: samples read and written at a time.
        """
        for key, value in stream.attrs().items():
            self.set_attr(stream.path, key, value)
        if isinstance(stream, TactileStream) and stream.reference is not None:
            self.set_reference(stream.path, stream.reference)
        arrays = stream.arrays()
        for start in range(0, len(stream), chunk_samples):
            stop = min(start + chunk_samples, len(stream))
            self.extend(
                stream.path,
                np.asarray(stream.t_s[start:stop]),
                **{k: np.asarray(v[start:stop]) for k, v in arrays.items()},
            )


class _StreamBuffer:
    """Pending samples of one stream and the resizable datasets they are flushed into."""

    def __init__(
        self, h5: h5py.File, stream_path: str, cls: type[Stream], file_path: Path, compression: str, images: str
    ):
        if len(stream_path.split("/")) != cls.NAME_PARTS + 1:
            raise DemonstrationError(
                file_path,
                stream_path,
                f"a {cls.GROUP} stream path has {cls.NAME_PARTS} name part(s) after '{cls.GROUP}/'",
            )
        self.h5, self.path, self.cls, self.file_path, self.compression = h5, stream_path, cls, file_path, compression
        self.images = images
        self.videos: dict[str, VideoSink] = {}  # image fields stored as video
        self.pending_bytes = 0
        self.times: list[np.ndarray] = []
        self.values: dict[str, list[np.ndarray]] = {k: [] for k in cls.FIELDS}
        self.pending = 0
        self.last_t = -np.inf
        self.datasets: dict[str, h5py.Dataset] | None = None

    def extend(self, t_s: np.ndarray, values: dict[str, Any]) -> None:
        if set(values) != set(self.cls.FIELDS):
            raise DemonstrationError(
                self.file_path, self.path, f"expected fields {sorted(self.cls.FIELDS)}, got {sorted(values)}"
            )
        where = f"{self.path}/t_s"
        if not np.isfinite(t_s).all():
            raise DemonstrationError(
                self.file_path, where, f"timestamps must be finite, got {t_s[~np.isfinite(t_s)][:3]}"
            )
        if len(t_s) and (t_s[0] <= self.last_t or (len(t_s) > 1 and (t_s[1:] <= t_s[:-1]).any())):
            steps = np.diff(np.concatenate(([self.last_t], t_s)))
            i = int(np.flatnonzero(steps <= 0)[0])
            before = self.last_t if i == 0 else t_s[i - 1]
            raise DemonstrationError(
                self.file_path, where, f"timestamps not monotonic: {float(t_s[i])} after {float(before)}"
            )
        for key, value in values.items():
            value = np.asarray(value)
            if len(value) != len(t_s):
                raise DemonstrationError(
                    self.file_path,
                    f"{self.path}/{key}",
                    f"shape mismatch: {len(value)} samples for {len(t_s)} timestamps",
                )
            self.values[key].append(value)
            self.pending_bytes += value.nbytes
        self.last_t = float(t_s[-1]) if len(t_s) else self.last_t
        self.times.append(t_s)
        self.pending += len(t_s)
        if self.pending >= _FLUSH_SAMPLES or self.pending_bytes >= _FLUSH_BYTES:
            self.flush()

    def _create(self) -> dict[str, h5py.Dataset]:
        grp = self.h5.require_group(self.path)
        datasets = {"t_s": grp.create_dataset("t_s", shape=(0,), maxshape=(None,), dtype=np.float64, chunks=(4096,))}
        for key, spec in self.cls.FIELDS.items():
            first = self.values[key][0]
            sample = first.shape[1:]
            where = f"{self.path}/{key}"
            _check_field(self.file_path, where, first.dtype, (1, *sample), spec, 1)
            if spec.image and self.images != "raw":
                self.videos[key] = VideoSink(grp, key, sample, self.images)
                continue
            dtype = np.uint8 if spec.dtype_kinds == "u" else np.float64
            chunks = (1, *sample) if spec.image else (max(1, 16384 // max(1, int(np.prod(sample)))), *sample)
            compression = {}
            if spec.image and self.compression != "none" and compresses(first[0], self.compression):
                compression = _compression_options(self.compression)
            datasets[key] = grp.create_dataset(
                key, shape=(0, *sample), maxshape=(None, *sample), dtype=dtype, chunks=chunks, **compression
            )
        return datasets

    def flush(self) -> None:
        if not self.pending:
            return
        if self.datasets is None:
            self.datasets = self._create()
        times = np.concatenate(self.times)
        n0, n = self.datasets["t_s"].shape[0], len(times)
        for key, values in self.values.items():
            block = np.concatenate(values)
            where = f"{self.path}/{key}"
            video = self.videos.get(key)
            sample = video.sample_shape if video else self.datasets[key].shape[1:]
            if block.shape[1:] != sample:
                raise DemonstrationError(
                    self.file_path, where, f"shape mismatch: sample shape {block.shape[1:]} after {sample}"
                )
            if self.cls.FIELDS[key].dtype_kinds == "u":
                if block.dtype != np.uint8:
                    raise DemonstrationError(
                        self.file_path, where, f"dtype mismatch: expected uint8, got {block.dtype}"
                    )
            else:
                _check_finite(self.file_path, where, block.astype(np.float64))
                if key == "pose":
                    limits.check_quaternions(self.file_path, where, block)
            if video:
                video.append(block)
                continue
            ds = self.datasets[key]
            ds.resize((n0 + n, *ds.shape[1:]))
            ds[n0:] = block
        self.datasets["t_s"].resize((n0 + n,))
        self.datasets["t_s"][n0:] = times
        self.times.clear()
        for values in self.values.values():
            values.clear()
        self.pending = 0
        self.pending_bytes = 0

    def close(self) -> None:
        """Write what is pending and drain the video encoders."""
        self.flush()
        for video in self.videos.values():
            video.close()


def save(
    demo: Demonstration, path: str | Path, image_compression: ImageCompression = "lzf", images: ImageStorage = "raw"
) -> Path:
    """Write `demo` to `path` atomically (a crash never leaves a half-written file under that name).

    Args:
        demo: the demonstration written.
        path: the file written.
        image_compression: how raw image frames are compressed, as in `DemonstrationWriter`.
        images: how image streams are stored, as in `DemonstrationWriter` (a video-coded demonstration saved with
            'raw' is decoded, one saved with 'video' re-encoded).

    Returns:
        The path written.

    Raises:
        ValueError: `image_compression` or `images` is none of `DemonstrationWriter`'s names.
    """
    with DemonstrationWriter(path, demo.meta, image_compression=image_compression, images=images) as writer:
        for stream in demo.streams.all():
            writer.write_stream(stream)
    return Path(path)
