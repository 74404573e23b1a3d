"""The timed streams of a demonstration. Each has its own `t_s` (float64 seconds, strictly increasing).

Array fields may be numpy arrays or h5py datasets (read lazily): both index, slice and report `shape` and `dtype`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

ArrayLike = Any  # np.ndarray or h5py.Dataset


@dataclass(frozen=True)
class FieldSpec:
    """One per-sample array of a stream: its dtype kind and the shape of one sample (None: any size)."""

    dtype_kinds: str  # numpy dtype kinds accepted: 'u' (uint8), 'f' (float)
    sample_shapes: tuple[tuple[int | None, ...], ...]  # accepted shapes of one sample
    image: bool = False  # stored chunked per frame and compressed


@dataclass
class Stream:
    """Base of every stream: a name inside its group and the sample times."""

    GROUP: ClassVar[str]
    FIELDS: ClassVar[dict[str, FieldSpec]]
    NAME_PARTS: ClassVar[int] = 1  # how many path components the name has ('leader/left' has 2)

    name: str
    t_s: np.ndarray

    @property
    def path(self) -> str:
        return f"{self.GROUP}/{self.name}"

    def __len__(self) -> int:
        return len(self.t_s)

    def index_at(self, t_s: float) -> int:
        """The sample shown at time `t_s`: the last one stamped at or before it (the first, before the stream starts).

        With video-coded frames, `frames[stream.index_at(t)]` decodes exactly that frame.

        Args:
            t_s: the time (s, on the demonstration's clock).

        Returns:
            The sample's index.
        """
        return max(0, int(np.searchsorted(self.t_s, t_s, side="right")) - 1)

    def arrays(self) -> dict[str, ArrayLike]:
        return {k: getattr(self, k) for k in self.FIELDS}

    def attrs(self) -> dict[str, str]:
        """String attributes stored on the stream's group (e.g. the wrench frame)."""
        return {}


_IMAGE_RGB = FieldSpec("u", ((None, None, 3),), image=True)


@dataclass
class CameraStream(Stream):
    """RGB frames of a third-person camera, (N, H, W, 3) uint8; calibration in meta.cameras[name]."""

    GROUP: ClassVar[str] = "camera"
    FIELDS: ClassVar[dict[str, FieldSpec]] = {"frames": _IMAGE_RGB}

    frames: ArrayLike = None


@dataclass
class TactileStream(Stream):
    """Marker images of one fingertip sensor, (N, H, W) or (N, H, W, 3) uint8, named '<robot>/<finger>'.

    `reference` is the no-contact image the marker field is measured against, if the recording has one.
    """

    GROUP: ClassVar[str] = "tactile"
    FIELDS: ClassVar[dict[str, FieldSpec]] = {"frames": FieldSpec("u", ((None, None), (None, None, 3)), image=True)}
    NAME_PARTS: ClassVar[int] = 2

    frames: ArrayLike = None
    reference: np.ndarray | None = None

    @property
    def robot(self) -> str:
        return self.name.split("/")[0]

    @property
    def finger(self) -> str:
        return self.name.split("/")[1]

    @property
    def grey_frames(self) -> ArrayLike:
        """The frames as a marker tracker reads them: grey where the storage gives grey cheaply (a video-coded
        stream decodes its luma), otherwise the frames as stored (the tracker converts each)."""
        as_grey = getattr(self.frames, "as_grey", None)
        return as_grey() if as_grey is not None else self.frames


@dataclass
class WrenchStream(Stream):
    """Wrist force/torque of one robot, (N, 6): force (N) then torque (N*m), in the sensor frame `frame`."""

    GROUP: ClassVar[str] = "wrench"
    FIELDS: ClassVar[dict[str, FieldSpec]] = {"wrench": FieldSpec("f", ((6,),))}

    wrench: ArrayLike = None
    frame: str = "sensor"

    @property
    def force_n(self) -> np.ndarray:
        return np.asarray(self.wrench)[:, :3]

    @property
    def torque_nm(self) -> np.ndarray:
        return np.asarray(self.wrench)[:, 3:]

    def attrs(self) -> dict[str, str]:
        return {"frame": self.frame}


@dataclass
class GripperStream(Stream):
    """Gripper opening of one robot: measured width and commanded width, metres."""

    GROUP: ClassVar[str] = "gripper"
    FIELDS: ClassVar[dict[str, FieldSpec]] = {
        "width_m": FieldSpec("f", ((),)),
        "command_width_m": FieldSpec("f", ((),)),
    }

    width_m: ArrayLike = None
    command_width_m: ArrayLike = None


@dataclass
class PoseStream(Stream):
    """Poses over time, (N, 7): position (m) then unit quaternion (w, x, y, z), in frame `frame`."""

    GROUP: ClassVar[str] = "ee_pose"
    FIELDS: ClassVar[dict[str, FieldSpec]] = {"pose": FieldSpec("f", ((7,),))}

    pose: ArrayLike = None
    frame: str = "table"

    def attrs(self) -> dict[str, str]:
        return {"frame": self.frame}


@dataclass
class ObjectPoseStream(PoseStream):
    """Tracked poses of a scene object (motion capture, tags): stored under objects/<name>/pose."""

    GROUP: ClassVar[str] = "objects"


STREAM_TYPES: dict[str, type[Stream]] = {
    cls.GROUP: cls for cls in (CameraStream, TactileStream, WrenchStream, GripperStream, PoseStream, ObjectPoseStream)
}


def stream_type(path: str) -> type[Stream]:
    """The stream class for a path such as 'wrench/leader'; KeyError naming the known groups otherwise."""
    group = path.split("/", 1)[0]
    if group not in STREAM_TYPES:
        raise KeyError(f"'{path}' is in no stream group; groups: {sorted(STREAM_TYPES)}")
    return STREAM_TYPES[group]


@dataclass
class StreamSet:
    """Every stream of a demonstration, by group. Keys are stream names ('top', 'leader/left', 'leader')."""

    cameras: dict[str, CameraStream] = field(default_factory=dict)
    tactile: dict[str, TactileStream] = field(default_factory=dict)
    wrench: dict[str, WrenchStream] = field(default_factory=dict)
    gripper: dict[str, GripperStream] = field(default_factory=dict)
    ee_pose: dict[str, PoseStream] = field(default_factory=dict)
    objects: dict[str, ObjectPoseStream] = field(default_factory=dict)

    _BY_GROUP: ClassVar[dict[str, str]] = {
        "camera": "cameras",
        "tactile": "tactile",
        "wrench": "wrench",
        "gripper": "gripper",
        "ee_pose": "ee_pose",
        "objects": "objects",
    }

    def add(self, stream: Stream) -> None:
        getattr(self, self._BY_GROUP[stream.GROUP])[stream.name] = stream

    def all(self) -> list[Stream]:
        """All streams, grouped in file order."""
        return [s for attr in self._BY_GROUP.values() for s in getattr(self, attr).values()]

    def get(self, path: str) -> Stream:
        for s in self.all():
            if s.path == path:
                return s
        raise KeyError(f"no stream '{path}'; streams: {[s.path for s in self.all()]}")
