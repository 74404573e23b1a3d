"""H.264 packets as lemmo encodes a video-coded stream, for tests that put a bit stream of another size in a file."""

from __future__ import annotations

import h5py
import numpy as np

from lemmo.demonstration.video import VideoSink


def h264_packets(side_px: int, frames: int) -> list[np.ndarray]:
    """The packets of `frames` black frames of `side_px` x `side_px` RGB, encoded for a 'video' stream."""
    with h5py.File("packets.h5", "w", driver="core", backing_store=False) as h5:
        sink = VideoSink(h5, "frames", (side_px, side_px, 3), "video")
        sink.append(np.zeros((frames, side_px, side_px, 3), np.uint8))
        sink.close()
        return [np.asarray(p) for p in h5["frames/packets"][()]]
