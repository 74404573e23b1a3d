"""A demonstration: its meta record and its streams, read lazily from an HDF5 file or built in memory."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import h5py

from lemmo.demonstration.meta import DemonstrationMeta
from lemmo.demonstration.streams import (
    CameraStream,
    GripperStream,
    ObjectPoseStream,
    PoseStream,
    Stream,
    StreamSet,
    TactileStream,
    WrenchStream,
)
from lemmo.errors import DemonstrationError


@dataclass
class Demonstration:
    """One multi-modal demonstration. Frames of a loaded file stay on disk until indexed; close() (or `with`) frees it."""

    meta: DemonstrationMeta
    streams: StreamSet = field(default_factory=StreamSet)
    path: Path | None = None
    _file: h5py.File | None = field(default=None, repr=False)

    @property
    def cameras(self) -> dict[str, CameraStream]:
        return self.streams.cameras

    @property
    def tactile(self) -> dict[str, TactileStream]:
        return self.streams.tactile

    @property
    def wrench(self) -> dict[str, WrenchStream]:
        return self.streams.wrench

    @property
    def gripper(self) -> dict[str, GripperStream]:
        return self.streams.gripper

    @property
    def ee_pose(self) -> dict[str, PoseStream]:
        return self.streams.ee_pose

    @property
    def objects(self) -> dict[str, ObjectPoseStream]:
        return self.streams.objects

    def add(self, stream: Stream) -> Demonstration:
        """Add a stream to its group, under its name.

        Args:
            stream: the stream added.

        Returns:
            This demonstration, so that adds chain.
        """
        self.streams.add(stream)
        return self

    @property
    def t_start_s(self) -> float:
        return min(float(s.t_s[0]) for s in self.streams.all() if len(s))

    @property
    def t_end_s(self) -> float:
        return max(float(s.t_s[-1]) for s in self.streams.all() if len(s))

    @property
    def duration_s(self) -> float:
        return self.t_end_s - self.t_start_s

    def require(self, group: str) -> None:
        """Check that the demonstration has at least one stream of `group`.

        Args:
            group: the stream group a step needs (e.g. 'tactile').

        Raises:
            DemonstrationError: no stream of `group` (naming the file and the group).
        """
        if not any(s.GROUP == group for s in self.streams.all()):
            where = str(self.path) if self.path else "(in memory)"
            raise DemonstrationError(where, group, f"no {group} stream; this step needs at least one ({group}/<name>)")

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None

    def __enter__(self) -> Demonstration:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
