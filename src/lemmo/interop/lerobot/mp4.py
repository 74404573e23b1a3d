"""MP4 videos of a LeRobot data set (PyAV): written a frame at a time at the data set's rate, read back in order."""

from __future__ import annotations

from collections.abc import Iterator
from fractions import Fraction
from pathlib import Path

import av
import numpy as np

from lemmo.demonstration.limits import MAX_SAMPLES, frame_size_problem
from lemmo.demonstration.video import GOP_FRAMES, X264_CRF, X264_PRESET
from lemmo.interop.lerobot.errors import LeRobotError

CODEC = "h264"  # what `video.codec` says; lerobot decodes it like its default AV1
PIX_FMT = "yuv420p"


class Mp4Writer:
    """H.264 in MP4, frame k stamped k / fps: the frames of one video feature, RGB or grey (stored as RGB)."""

    def __init__(self, path: Path, fps: float, width_px: int, height_px: int):
        if width_px % 2 or height_px % 2:
            raise LeRobotError(path, f"frames are {width_px} x {height_px} px; {PIX_FMT} video needs even sides")
        path.parent.mkdir(parents=True, exist_ok=True)
        self.container = av.open(str(path), "w")
        rate = Fraction(fps).limit_denominator(1000)
        self.stream = self.container.add_stream("libx264", rate=rate)
        self.stream.width, self.stream.height, self.stream.pix_fmt = width_px, height_px, PIX_FMT
        self.stream.codec_context.time_base = 1 / rate
        self.stream.options = {"crf": str(X264_CRF), "preset": X264_PRESET, "g": str(GOP_FRAMES), "bf": "0"}
        self.frames = 0

    def append(self, image: np.ndarray) -> None:
        image = np.ascontiguousarray(image)
        frame = av.VideoFrame.from_ndarray(image, format="gray" if image.ndim == 2 else "rgb24")
        frame = frame.reformat(format=PIX_FMT)
        frame.pts = self.frames
        self.frames += 1
        self.container.mux(self.stream.encode(frame))

    def close(self) -> None:
        self.container.mux(self.stream.encode(None))
        self.container.close()


def frame_size(path: Path, channels: int) -> tuple[int, int]:
    """(height, width) of the MP4's frames as its header claims them, checked against the frame limits before a
    frame is decoded."""
    if not path.is_file():
        raise LeRobotError(path, "missing; expected the video of a video feature (info.json's video_path)")
    try:
        with av.open(str(path)) as container:
            if not container.streams.video:
                raise LeRobotError(path, "holds no video stream")
            context = container.streams.video[0].codec_context
            if context is None:
                raise LeRobotError(path, "its video stream has a codec PyAV cannot decode")
            height, width = int(context.height), int(context.width)
    except av.FFmpegError as err:
        raise LeRobotError(path, f"cannot be decoded (expected an MP4 video PyAV reads): {err}") from None
    problem = frame_size_problem((height, width, channels))
    if problem is not None:
        raise LeRobotError(path, f"its header claims {problem}")
    return height, width


def read_frames(
    path: Path, from_s: float, count: int, fps: float, grey: bool, size_px: tuple[int, int]
) -> Iterator[np.ndarray]:
    """`count` frames of the MP4 at `path` from time `from_s` on (an episode's frames in a shared file), in order,
    each of `size_px` (height, width: `frame_size`); at most MAX_SAMPLES frames before `from_s` are skipped."""
    taken = skipped = 0
    half_frame_s = 0.5 / fps
    try:
        with av.open(str(path)) as container:
            if not container.streams.video:
                raise LeRobotError(path, "holds no video stream")
            for frame in container.decode(video=0):
                if (frame.height, frame.width) != size_px:
                    raise LeRobotError(
                        path,
                        f"frame {taken + skipped} is {frame.height}x{frame.width} px, the header's "
                        f"{size_px[0]}x{size_px[1]}; expected frames of one size",
                    )
                if frame.time is not None and frame.time < from_s - half_frame_s:
                    skipped += 1
                    if skipped > MAX_SAMPLES:
                        raise LeRobotError(path, f"more than {MAX_SAMPLES} frames before the episode's {from_s:.3f} s")
                    continue
                yield frame.to_ndarray(format="gray" if grey else "rgb24")
                taken += 1
                if taken == count:
                    return
    except av.FFmpegError as err:
        raise LeRobotError(path, f"cannot be decoded (expected an MP4 video PyAV reads): {err}") from None
    raise LeRobotError(path, f"holds {taken} frames from {from_s:.3f} s on, the episode has {count}")
