"""Demonstrations: the multi-modal recording format (HDF5), its model, reading and writing."""

from lemmo.demonstration.hdf5 import FORMAT, SCHEMA_VERSION, DemonstrationWriter, load, save
from lemmo.demonstration.meta import CameraCalibration, DemonstrationMeta
from lemmo.demonstration.model import Demonstration
from lemmo.demonstration.streams import (
    CameraStream,
    GripperStream,
    ObjectPoseStream,
    PoseStream,
    Stream,
    TactileStream,
    WrenchStream,
)

__all__ = [
    "FORMAT",
    "SCHEMA_VERSION",
    "CameraCalibration",
    "CameraStream",
    "Demonstration",
    "DemonstrationMeta",
    "DemonstrationWriter",
    "GripperStream",
    "ObjectPoseStream",
    "PoseStream",
    "Stream",
    "TactileStream",
    "WrenchStream",
    "load",
    "save",
]
