"""A tactile clip from a video file (OpenCV, else PyAV) or from a demonstration's tactile stream (`FILE.h5:tactile/...`)."""

from __future__ import annotations

import importlib.util
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from lemmo.demonstration.limits import frame_size_problem
from lemmo.tactile.errors import TactileError

H5_STREAM_PREFIX = "tactile/"


@dataclass
class TactileClip:
    """Frames (N, H, W, 3) RGB uint8 (or a lazily read dataset) at times `t_s` (N,), from `source`."""

    source: str
    t_s: np.ndarray
    frames: object
    fps: float
    reference: np.ndarray | None = None  # a recorded no-contact image, where the source has one

    @property
    def size_px(self) -> tuple[int, int]:
        """(width, height)."""
        shape = self.frames[0].shape
        return int(shape[1]), int(shape[0])


def _opencv_frames(path: Path) -> Iterator[np.ndarray]:
    """RGB frames of a video, in order, as OpenCV decodes them."""
    capture = cv2.VideoCapture(str(path))
    try:
        while capture.isOpened():
            ok, bgr = capture.read()
            if not ok:
                return
            yield cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
    finally:
        capture.release()


def _pyav_frames(path: Path) -> Iterator[np.ndarray]:
    """RGB frames of a video, in order, as PyAV (FFmpeg) decodes them."""
    import av

    with av.open(str(path)) as container:
        for frame in container.decode(container.streams.video[0]):
            yield frame.to_ndarray(format="rgb24")


def _opencv_size(path: Path) -> tuple[int, int]:
    """(height, width) of the video's frames as its header gives them (0 where it gives none)."""
    capture = cv2.VideoCapture(str(path))
    try:
        return int(capture.get(cv2.CAP_PROP_FRAME_HEIGHT)), int(capture.get(cv2.CAP_PROP_FRAME_WIDTH))
    finally:
        capture.release()


def _pyav_size(path: Path) -> tuple[int, int]:
    import av

    with av.open(str(path)) as container:
        context = container.streams.video[0].codec_context
        return (0, 0) if context is None else (int(context.height), int(context.width))


def _opencv_fps(path: Path) -> float:
    capture = cv2.VideoCapture(str(path))
    try:
        return float(capture.get(cv2.CAP_PROP_FPS))
    finally:
        capture.release()


def _pyav_fps(path: Path) -> float:
    import av

    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        return float(stream.average_rate or stream.guessed_rate or 0.0)


class VideoFrames:
    """The frames of a video file, decoded in order as they are asked for, so a long video need not fit in memory.

    Supports `len`, an index and a slice without step; going backwards decodes from the start again.
    """

    def __init__(
        self, path: Path, decode: Callable[[Path], Iterator[np.ndarray]], count: int, size_px: tuple[int, int]
    ):
        self.path, self._decode, self._count, self.size_px = path, decode, count, size_px
        self._frames: Iterator[np.ndarray] | None = None
        self._position = 0

    def __len__(self) -> int:
        return self._count

    def _read(self, start: int, stop: int) -> list[np.ndarray]:
        if self._frames is None or start < self._position:
            self._frames, self._position = self._decode(self.path), 0
        out = []
        for frame in self._frames:
            self._position += 1
            if frame.shape[:2] != self.size_px:
                raise TactileError(
                    str(self.path),
                    f"frame {self._position - 1} is {frame.shape[1]}x{frame.shape[0]} px, the first "
                    f"{self.size_px[1]}x{self.size_px[0]}; expected frames of one size",
                )
            if self._position > start:
                out.append(frame)
            if self._position >= stop:
                break
        return out

    def __getitem__(self, key: int | slice) -> np.ndarray:
        if isinstance(key, slice):
            start, stop, step = key.indices(self._count)
            if step != 1:
                raise TactileError(str(self.path), f"frames read with step {step}, expected consecutive frames")
            frames = self._read(start, stop) if stop > start else []
            return np.stack(frames) if frames else np.zeros((0, 0, 0, 3), np.uint8)
        index = key + self._count if key < 0 else key
        if not 0 <= index < self._count:
            raise IndexError(key)
        return self._read(index, index + 1)[0]


def _count(decode: Callable[[Path], Iterator[np.ndarray]], path: Path) -> tuple[int, tuple[int, int]]:
    """Frames a decoder gets out of a video (0 where it cannot open or decode it) and the (height, width) of the
    first; a frame over the frame limits (`lemmo.demonstration.limits`) is a TactileError."""
    count, size = 0, (0, 0)
    try:
        for frame in decode(path):
            if not count:
                size = frame.shape[:2]
                _check_size(path, (*size, 3), "its first frame is")
            count += 1
    except _decoder_failures():
        return 0, size
    return count, size


def _decoder_failures() -> tuple[type[BaseException], ...]:
    """What OpenCV and PyAV raise for a file they cannot open or decode."""
    failures: tuple[type[BaseException], ...] = (OSError, ValueError, IndexError, cv2.error)
    if importlib.util.find_spec("av") is not None:
        import av

        failures += (av.FFmpegError,)
    return failures


def _check_size(path: Path, sample_shape: tuple[int, ...], claim: str) -> None:
    problem = frame_size_problem(sample_shape)
    if problem is not None:
        raise TactileError(str(path), f"{claim} {problem}")


def read_video(path: str | Path) -> TactileClip:
    """A video OpenCV (or else PyAV) decodes, timed by its frame rate; frames decoded as they are read. The frame size
    its header gives is checked against the frame limits before a frame is decoded."""
    path = Path(path)
    if not path.is_file():
        raise TactileError(
            str(path), "no such file; expected a video (e.g. .avi, .mp4) or FILE.h5:tactile/<robot>/<finger>"
        )
    decoders = [(_opencv_frames, _opencv_fps, _opencv_size)]
    if importlib.util.find_spec("av") is not None:
        decoders.append((_pyav_frames, _pyav_fps, _pyav_size))
    for decode, fps_of, size_of in decoders:
        try:
            header = size_of(path)
        except _decoder_failures():  # a header this decoder cannot read: the next decoder is tried
            continue
        if min(header) > 0:  # a size the header gives (OpenCV gives 0, PyAV -1 where it has none)
            _check_size(path, (*header, 3), "its header claims")
        count, size = _count(decode, path)
        if count:
            fps = fps_of(path)
            if not fps > 0:
                raise TactileError(str(path), f"frame rate {fps}, expected a positive frame rate in the video's header")
            return TactileClip(str(path), np.arange(count) / fps, VideoFrames(path, decode, count, size), fps)
    raise TactileError(
        str(path), "OpenCV (and PyAV) cannot decode a frame of it; expected a video such as .avi or .mp4"
    )


def read_h5_stream(path: str | Path, stream: str, demo) -> TactileClip:
    """The tactile stream `tactile/<robot>/<finger>` of a loaded demonstration (frames left on disk)."""
    name = stream.removeprefix(H5_STREAM_PREFIX)
    if not stream.startswith(H5_STREAM_PREFIX) or name not in demo.tactile:
        have = ", ".join(f"tactile/{n}" for n in sorted(demo.tactile)) or "none"
        raise TactileError(f"{path}:{stream}", f"no such tactile stream; expected one of {have}")
    tactile = demo.tactile[name]
    t_s = np.asarray(tactile.t_s, dtype=np.float64)
    fps = float(1.0 / np.median(np.diff(t_s))) if len(t_s) > 1 else 0.0
    reference = None if tactile.reference is None else np.asarray(tactile.reference)
    return TactileClip(f"{path}:{stream}", t_s, tactile.frames, fps, reference)


def split_source(spec: str) -> tuple[Path, str | None]:
    """'FILE.h5:tactile/<robot>/<finger>' -> (FILE.h5, 'tactile/<robot>/<finger>'); a video path -> (path, None)."""
    head, sep, tail = spec.rpartition(":")
    if sep and head.endswith((".h5", ".hdf5")):
        return Path(head), tail
    return Path(spec), None
