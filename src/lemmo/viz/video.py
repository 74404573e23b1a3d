"""Image streams a demonstration file stores as H.264, made playable by Rerun: the stored packets put into an MP4
container in memory (remuxed, not re-encoded), which `lemmo.viz.recording` logs as one `AssetVideo`."""

from __future__ import annotations

import io
from fractions import Fraction

import av
import numpy as np

from lemmo.demonstration.streams import Stream
from lemmo.demonstration.video import VideoFrames

MP4_TIME_BASE = Fraction(1, 1_000_000)
"""Presentation times in the MP4 in microseconds: a frame's time since the stream's first, rounded to 1 us."""


def is_h264(stream: Stream) -> bool:
    """Whether the stream's frames are stored as H.264 (what Rerun's viewer plays); FFV1 and raw frames are not."""
    return isinstance(stream.frames, VideoFrames) and stream.frames.codec == "h264"


def mp4_of(frames: VideoFrames, t_s: np.ndarray) -> bytes:
    """The stored H.264 packets of `frames` in an MP4 container, frame i presented at `t_s[i] - t_s[0]`.

    Args:
        frames: a video-coded image field stored as H.264.
        t_s: the stream's timestamps, one per frame, increasing.

    Returns:
        The MP4 file's bytes; the packets are copied, not decoded.
    """
    pts = np.round((np.asarray(t_s, np.float64) - float(t_s[0])) / float(MP4_TIME_BASE)).astype(np.int64)
    keyframes = np.zeros(len(frames), dtype=bool)
    keyframes[frames.group_starts] = True
    buffer = io.BytesIO()
    with av.open(buffer, mode="w", format="mp4") as container:
        video = container.add_stream("h264")
        video.width, video.height = frames.shape[2], frames.shape[1]
        video.time_base = MP4_TIME_BASE
        if frames.extradata:
            video.codec_context.extradata = frames.extradata
        for i, row in enumerate(frames.packets[()]):
            packet = av.Packet(row.tobytes())
            packet.stream, packet.time_base = video, MP4_TIME_BASE
            packet.pts = packet.dts = int(pts[i])
            packet.is_keyframe = bool(keyframes[i])
            container.mux(packet)
    return buffer.getvalue()
