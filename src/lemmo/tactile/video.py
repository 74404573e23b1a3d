"""A tactile clip from a video file (OpenCV, else PyAV) or from a demonstration's tactile stream (`FILE.h5:tactile/...`)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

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


def _read_opencv(path: Path) -> tuple[list[np.ndarray], float] | None:
    capture = cv2.VideoCapture(str(path))
    try:
        if not capture.isOpened():
            return None
        fps = float(capture.get(cv2.CAP_PROP_FPS))
        frames = []
        while True:
            ok, bgr = capture.read()
            if not ok:
                break
            frames.append(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB))
    finally:
        capture.release()
    return (frames, fps) if frames else None


def _read_pyav(path: Path) -> tuple[list[np.ndarray], float] | None:
    try:
        import av
    except ImportError:
        return None
    try:
        with av.open(str(path)) as container:
            stream = container.streams.video[0]
            frames = [frame.to_ndarray(format="rgb24") for frame in container.decode(stream)]
            fps = float(stream.average_rate or stream.guessed_rate or 0.0)
    except (av.FFmpegError, IndexError, ValueError):
        return None
    return (frames, fps) if frames else None


def read_video(path: str | Path) -> TactileClip:
    """Every frame of a video OpenCV (or else PyAV) decodes, timed by its frame rate."""
    path = Path(path)
    if not path.is_file():
        raise TactileError(
            str(path), "no such file; expected a video (e.g. .avi, .mp4) or FILE.h5:tactile/<robot>/<finger>"
        )
    decoded = _read_opencv(path) or _read_pyav(path)
    if decoded is None:
        raise TactileError(
            str(path), "OpenCV (and PyAV) cannot decode a frame of it; expected a video such as .avi or .mp4"
        )
    frames, fps = decoded
    if not fps > 0:
        raise TactileError(str(path), f"frame rate {fps}, expected a positive frame rate in the video's header")
    return TactileClip(str(path), np.arange(len(frames)) / fps, np.stack(frames), fps)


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
