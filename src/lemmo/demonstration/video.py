"""Image streams stored as video inside a demonstration file (PyAV): one encoded packet per frame, decoded a group of
pictures at a time, so frame *i* (or the frame shown at time *t*) is found exactly and a reader that iterates holds
only a few frames decoded.

'video' (what `lemmo record` writes): H.264 (libx264 at `X264_CRF`, no B-frames, so packets are in frame
order), a keyframe every `GOP_FRAMES` frames. 'lossless': FFV1, every frame a keyframe, bit-exact. Layout and
measurements: docs/formats.md.
"""

from __future__ import annotations

from collections import OrderedDict
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Literal

import av
import cv2
import h5py
import numpy as np

from lemmo.demonstration import limits
from lemmo.errors import DemonstrationError

ImageStorage = Literal["video", "lossless", "raw"]
IMAGE_STORAGES: tuple[str, ...] = ("video", "lossless", "raw")
PACKETS = "packets"  # (N,) variable-length uint8: the encoded frame i
KEYFRAMES = "keyframe"  # (N,) bool: decoding may start at frame i
GOP_FRAMES = 25  # frames per group of pictures: seeking decodes at most 24 frames it does not return
X264_CRF = 18  # quality (x264's own default: 23); chosen on the cap's tuning seeds, docs/formats.md
X264_PRESET = "veryfast"
X264_TUNE = "fastdecode"  # decoding is what `lemmo segment` waits for; see docs/formats.md for what it costs
# decoded groups kept per stream: a reader that iterates in chunks of up to 3 groups decodes each once
_CACHED_GROUPS = 4
_DECODERS = {"libx264": "h264", "ffv1": "ffv1"}  # encoder -> the decoder of its bit stream
_LUMA_PLANES = ("yuv420p", "yuv444p")
LUMA_TO_GREY = np.clip(np.round((np.arange(256) - 16) * 255 / 219), 0, 255).astype(np.uint8)
"""Limited-range BT.601 luma (what FFmpeg makes of RGB frames) to OpenCV's full-range RGB-to-grey weights."""


@dataclass(frozen=True)
class VideoFormat:
    """How one image stream is encoded: encoder, pixel format of the bit stream, encoder options."""

    encoder: str
    pix_fmt: str
    options: dict[str, str]
    lossless: bool

    @property
    def decoder(self) -> str:
        return _DECODERS[self.encoder]


def video_format(storage: ImageStorage, sample_shape: tuple[int, ...]) -> VideoFormat:
    """The encoding of a stream of `sample_shape` frames ((H, W) grey or (H, W, 3) RGB) for 'video' or 'lossless'."""
    grey = len(sample_shape) == 2
    if storage == "lossless":
        return VideoFormat("ffv1", "gray" if grey else "bgr0", {}, lossless=True)
    if storage != "video":
        raise ValueError(f"image storage {storage!r} is not a video; expected 'video' or 'lossless'")
    even = sample_shape[0] % 2 == 0 and sample_shape[1] % 2 == 0
    # Grey frames go through YUV too: x264's own grey mode is decoded with a different range (measured: a shift of
    # 4-6 levels), YUV keeps it within a level. 4:2:0 needs even sides.
    pix_fmt = "yuv420p" if even else "yuv444p"
    params = f"keyint={GOP_FRAMES}:min-keyint={GOP_FRAMES}:scenecut=0:bframes=0"
    # One thread per encoder: a recording runs one encoder per image stream beside the simulator, and x264's own
    # threads only added CPU time there.
    options = {"crf": str(X264_CRF), "preset": X264_PRESET, "tune": X264_TUNE, "threads": "1", "x264-params": params}
    return VideoFormat("libx264", pix_fmt, options, lossless=False)


def _input_format(sample_shape: tuple[int, ...]) -> str:
    return "gray" if len(sample_shape) == 2 else "rgb24"


class VideoSink:
    """Encodes the frames of one image field into `<stream>/<field>/packets` and `keyframe` as they are appended."""

    def __init__(self, group: h5py.Group, key: str, sample_shape: tuple[int, ...], storage: ImageStorage):
        self.sample_shape = tuple(sample_shape)
        self.format = video_format(storage, self.sample_shape)
        self.grp = group.create_group(key)
        height, width = self.sample_shape[:2]
        self.grp.attrs.update(
            codec=self.format.decoder,
            pix_fmt=self.format.pix_fmt,
            width_px=width,
            height_px=height,
            channels=1 if len(self.sample_shape) == 2 else 3,
            lossless=self.format.lossless,
        )
        self.packets = self.grp.create_dataset(
            PACKETS, shape=(0,), maxshape=(None,), dtype=h5py.vlen_dtype(np.uint8), chunks=(64,)
        )
        self.keyframes = self.grp.create_dataset(KEYFRAMES, shape=(0,), maxshape=(None,), dtype=bool, chunks=(4096,))
        self.codec = av.CodecContext.create(self.format.encoder, "w")
        self.codec.width, self.codec.height, self.codec.pix_fmt = width, height, self.format.pix_fmt
        self.codec.time_base = Fraction(1, 1000)
        self.codec.options = dict(self.format.options)
        self.codec.open()
        self.sent = 0
        self.stored = 0

    def append(self, frames: np.ndarray) -> None:
        """Encode a block of frames (n, *sample_shape) uint8; packets are stored as the encoder gives them back."""
        out = []
        for image in frames:
            frame = av.VideoFrame.from_ndarray(np.ascontiguousarray(image), format=_input_format(self.sample_shape))
            frame = frame.reformat(format=self.format.pix_fmt)
            frame.pts = self.sent
            self.sent += 1
            out += self.codec.encode(frame)
        self._store(out)

    def close(self) -> None:
        """Drain the encoder; afterwards the stream has one packet per appended frame."""
        self._store(self.codec.encode(None))
        if self.codec.extradata:
            self.grp.attrs["extradata"] = np.void(bytes(self.codec.extradata))

    def _store(self, packets: list[av.Packet]) -> None:
        if not packets:
            return
        n0 = self.stored
        self.packets.resize((n0 + len(packets),))
        self.keyframes.resize((n0 + len(packets),))
        data = np.empty(len(packets), dtype=object)
        for i, packet in enumerate(packets):
            if packet.pts != n0 + i:  # no B-frames: the encoder returns frames in order, one packet each
                raise RuntimeError(f"{self.format.encoder} returned frame {packet.pts} where {n0 + i} was expected")
            data[i] = np.frombuffer(bytes(packet), dtype=np.uint8)
        if len({len(d) for d in data}) > 1:
            self.packets[n0:] = data  # one write: h5py takes a ragged object array as variable-length rows
        else:  # rows of one length would be taken as a 2-D array
            for i, row in enumerate(data):
                self.packets[n0 + i] = row
        self.keyframes[n0:] = [packet.is_keyframe for packet in packets]
        self.stored += len(packets)


class VideoFrames:
    """The frames of a video-coded image field, read like an array ((N, H, W[, 3]) uint8): index, slice, `shape`.

    Frames are decoded a group of pictures at a time (from a keyframe to the next) and the last
    `_CACHED_GROUPS` groups are kept, so iterating in order decodes every frame once and holds at most a few
    seconds of frames. A packet that cannot be decoded raises DemonstrationError naming the file, the frame and
    the codec. `grey` reads a colour stream as (N, H, W) grey frames (`as_grey`).
    """

    dtype = np.dtype(np.uint8)

    def __init__(self, file_path: Path | str, grp: h5py.Group, count: int, grey: bool = False):
        self.file_path, self.where, self.grp, self.grey = file_path, grp.name, grp, grey
        self.packets = grp[PACKETS]
        self.codec = str(grp.attrs["codec"])
        self.channels = int(grp.attrs["channels"])
        height, width = int(grp.attrs["height_px"]), int(grp.attrs["width_px"])
        self.lossless = bool(grp.attrs.get("lossless", False))
        self.extradata = bytes(grp.attrs["extradata"].tobytes()) if "extradata" in grp.attrs else None
        keyframes = np.asarray(grp[KEYFRAMES][()], dtype=bool)
        self.group_starts = np.flatnonzero(keyframes)
        self.shape = (count, height, width) if self.channels == 1 or grey else (count, height, width, 3)
        self._groups: OrderedDict[int, np.ndarray] = OrderedDict()
        self._pending: dict[int, Future] = {}  # groups ahead of the reader, decoding on the worker
        self._worker: ThreadPoolExecutor | None = None

    def as_grey(self) -> VideoFrames:
        """The same frames as grey images, the way a marker tracker reads them. An H.264 colour stream gives its
        luma plane (rescaled to full range) without a colour conversion: three times less work a frame than RGB and
        then grey, and within rounding of OpenCV's RGB-to-grey of the RGB frames (docs/formats.md)."""
        return self if self.channels == 1 else VideoFrames(self.file_path, self.grp, len(self), grey=True)

    @property
    def frames_held(self) -> int:
        """How many decoded frames are held in memory now (at most `_CACHED_GROUPS` groups kept and as many ahead)."""
        return sum(len(g) for g in self._groups.values()) + sum(
            len(p.result()) for p in self._pending.values() if p.done() and p.exception() is None
        )

    @property
    def ndim(self) -> int:
        return len(self.shape)

    def __len__(self) -> int:
        return self.shape[0]

    def __array__(self, dtype=None, copy=None) -> np.ndarray:
        frames = self[:]
        return frames if dtype is None else frames.astype(dtype)

    def __getitem__(self, index) -> np.ndarray:
        if isinstance(index, (int, np.integer)):
            i = int(index) + (len(self) if index < 0 else 0)
            if not 0 <= i < len(self):
                raise IndexError(f"{self.where}: frame {int(index)} of {len(self)}")
            start = self._group_start(i)
            return self._group(start)[i - start]
        if isinstance(index, slice):
            start, stop, step = index.indices(len(self))
            if step == 1:
                return self._range(start, max(start, stop))
            indices = range(start, stop, step)
        else:
            indices = [int(i) + (len(self) if i < 0 else 0) for i in np.asarray(index).reshape(-1)]
        out = np.empty((len(indices), *self.shape[1:]), dtype=np.uint8)
        for j, i in enumerate(indices):
            out[j] = self[i]
        return out

    def _range(self, start: int, stop: int) -> np.ndarray:
        """Frames start..stop-1, copied out of the groups that hold them; the groups of the next as many frames
        are then decoded on the worker thread, so a reader that iterates in chunks analyses one while the next
        decodes."""
        out = np.empty((stop - start, *self.shape[1:]), dtype=np.uint8)
        i = start
        while i < stop:
            first = self._group_start(i)
            group = self._group(first)
            n = min(stop, first + len(group)) - i
            out[i - start : i - start + n] = group[i - first : i - first + n]
            i += n
        self._prefetch(stop, stop - start)
        return out

    def _group_start(self, i: int) -> int:
        return int(self.group_starts[np.searchsorted(self.group_starts, i, side="right") - 1])

    def _group_stop(self, start: int) -> int:
        nxt = np.searchsorted(self.group_starts, start, side="right")
        return int(self.group_starts[nxt]) if nxt < len(self.group_starts) else len(self)

    def _group(self, start: int) -> np.ndarray:
        """The decoded group from keyframe `start`; the next group is then decoded on a worker thread (FFmpeg and
        OpenCV release the interpreter lock), so a reader that iterates analyses one group while the next decodes."""
        if start in self._groups:
            self._groups.move_to_end(start)
            frames = self._groups[start]
        else:
            pending = self._pending.pop(start, None)
            frames = pending.result() if pending is not None else self._decode(start, self._group_stop(start))
            self._groups[start] = frames
            while len(self._groups) > _CACHED_GROUPS:
                self._groups.popitem(last=False)
        self._prefetch(self._group_stop(start), 1)
        return frames

    def _prefetch(self, first: int, count: int) -> None:
        """Queue the groups holding frames first..first+count-1 for decoding on the worker thread (at most
        `_CACHED_GROUPS` pending); groups pending behind `first` are dropped."""
        if first >= len(self):
            return
        start = self._group_start(first)
        for behind in [g for g in self._pending if g < start]:
            self._pending.pop(behind).cancel()
        while start < min(len(self), first + count) and len(self._pending) < _CACHED_GROUPS:
            if start not in self._groups and start not in self._pending:
                if self._worker is None:
                    self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="lemmo-video")
                self._pending[start] = self._worker.submit(self._decode, start, self._group_stop(start))
            start = self._group_stop(start)

    def _image(self, frame: av.VideoFrame) -> np.ndarray:
        """A decoded picture as uint8 grey or RGB (4:2:0 of even sides to RGB by OpenCV, faster than FFmpeg's
        conversion; lemmo stores odd sides as 4:4:4, a damaged stream may decode to anything)."""
        if self.grey and self.channels == 3:
            if frame.format.name in _LUMA_PLANES:
                plane = frame.planes[0]
                luma = np.frombuffer(plane, np.uint8).reshape(-1, plane.line_size)[: self.shape[1], : self.shape[2]]
                return cv2.LUT(luma, LUMA_TO_GREY)
            return cv2.cvtColor(frame.reformat(format="rgb24").to_ndarray(), cv2.COLOR_RGB2GRAY)
        if frame.format.name == "yuv420p" and self.channels == 3 and frame.width % 2 == frame.height % 2 == 0:
            return cv2.cvtColor(frame.to_ndarray(), cv2.COLOR_YUV2RGB_I420)
        return frame.reformat(format="gray" if self.channels == 1 else "rgb24").to_ndarray()

    def _sized(self, frame: av.VideoFrame, i: int) -> av.VideoFrame:
        """A decoded picture of the size the attributes give, checked before it is converted and kept (a bit stream
        may claim any size)."""
        if (frame.height, frame.width) != self.shape[1:3]:
            raise DemonstrationError(
                self.file_path,
                f"{self.where}/{PACKETS}",
                f"frame {i} decodes to {frame.height}x{frame.width} px, the attributes say "
                f"{self.shape[1]}x{self.shape[2]}",
            )
        return frame

    def _decode(self, start: int, stop: int) -> np.ndarray:
        decoded: list[np.ndarray] = []
        i = start
        try:
            codec = av.CodecContext.create(self.codec, "r")
            codec.width, codec.height = self.shape[2], self.shape[1]  # FFV1 takes the size from outside its bit stream
            # H.264 on one thread: readers decode several streams at once (a worker each), and FFmpeg's frame threads
            # took 2-4x the CPU of a single-threaded decode. FFV1 (6 ms a frame) gains from them (docs/formats.md).
            codec.thread_type = "AUTO" if self.lossless else "NONE"
            if self.extradata:
                codec.extradata = self.extradata
            for i, packet in enumerate(self.packets[start:stop], start):
                data = packet.tobytes()
                if not data:
                    raise DemonstrationError(self.file_path, f"{self.where}/{PACKETS}", f"frame {i} is empty")
                decoded += [self._image(self._sized(f, i)) for f in codec.decode(av.Packet(data))]
            decoded += [self._image(self._sized(f, i)) for f in codec.decode(None)]
        except (av.FFmpegError, ValueError) as err:
            raise DemonstrationError(
                self.file_path,
                f"{self.where}/{PACKETS}",
                f"frames {start}-{stop - 1} (a group of pictures) cannot be decoded as {self.codec}, "
                f"stopped at frame {i}: {err}",
            ) from None
        if len(decoded) != stop - start:
            raise DemonstrationError(
                self.file_path,
                f"{self.where}/{PACKETS}",
                f"frames {start}-{stop - 1} decoded to {len(decoded)} images as {self.codec}, expected {stop - start}",
            )
        if any(image.shape != self.shape[1:] for image in decoded):
            raise DemonstrationError(
                self.file_path,
                f"{self.where}/{PACKETS}",
                f"decoded frames are {decoded[0].shape}, the attributes say {self.shape[1:]}",
            )
        return np.stack(decoded)


def open_video(file_path: Path | str, grp: h5py.Group, count: int) -> VideoFrames:
    """Check a video-coded field against the schema (one packet and flag per timestamp, a keyframe first, a codec this
    lemmo decodes, its first frame decodable) and return it, read lazily."""
    where = grp.name
    for key in (PACKETS, KEYFRAMES):
        if key not in grp or not isinstance(grp[key], h5py.Dataset):
            raise DemonstrationError(file_path, f"{where}/{key}", "missing dataset of a video-coded image field")
    missing = [a for a in ("codec", "channels", "width_px", "height_px") if a not in grp.attrs]
    if missing:
        raise DemonstrationError(file_path, where, f"missing attribute(s) {missing} of a video-coded image field")
    codec = str(grp.attrs["codec"])
    if codec not in _DECODERS.values() or codec not in av.codecs_available:
        raise DemonstrationError(
            file_path, f"{where} (attribute 'codec')", f"expected one of {sorted(_DECODERS.values())}, got {codec!r}"
        )
    if int(grp.attrs["channels"]) not in (1, 3):
        raise DemonstrationError(
            file_path, f"{where} (attribute 'channels')", f"expected 1 or 3, got {grp.attrs['channels']!r}"
        )
    for key in (PACKETS, KEYFRAMES):
        if grp[key].shape != (count,):
            raise DemonstrationError(
                file_path, f"{where}/{key}", f"shape mismatch: {grp[key].shape}, expected ({count},) like t_s"
            )
    if not grp[KEYFRAMES][0]:
        raise DemonstrationError(file_path, f"{where}/{KEYFRAMES}", "frame 0 is not a keyframe; decoding starts there")
    frames = VideoFrames(file_path, grp, count)
    limits.check_frames(file_path, where, frames.shape, None)
    frame_bytes = int(np.prod(frames.shape[1:], dtype=np.int64))
    limits.check_video_groups(file_path, f"{where}/{KEYFRAMES}", frames.group_starts, count, frame_bytes)
    frames[0]  # a stream that does not decode is refused on load, not in the middle of an analysis
    return frames
