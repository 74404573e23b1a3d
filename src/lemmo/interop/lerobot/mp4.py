"""MP4 videos of a LeRobot data set (PyAV): written a frame at a time at the data set's rate, read back in order."""

from __future__ import annotations

from collections.abc import Iterator
from fractions import Fraction
from pathlib import Path

import av
import numpy as np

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


def read_frames(path: Path, from_s: float, count: int, fps: float, grey: bool) -> Iterator[np.ndarray]:
    """`count` frames of the MP4 at `path` from time `from_s` on (an episode's frames in a shared file), in order."""
    if not path.is_file():
        raise LeRobotError(path, "missing; expected the video of a video feature (info.json's video_path)")
    taken = 0
    half_frame_s = 0.5 / fps
    try:
        with av.open(str(path)) as container:
            if not container.streams.video:
                raise LeRobotError(path, "holds no video stream")
            for frame in container.decode(video=0):
                if frame.time is not None and frame.time < from_s - half_frame_s:
                    continue
                yield frame.to_ndarray(format="gray" if grey else "rgb24")
                taken += 1
                if taken == count:
                    return
    except av.FFmpegError as err:
        raise LeRobotError(path, f"cannot be decoded (expected an MP4 video PyAV reads): {err}") from None
    raise LeRobotError(path, f"holds {taken} frames from {from_s:.3f} s on, the episode has {count}")
