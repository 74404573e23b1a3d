"""ROS bags in and out: `import_bag` (ROS 1, ROS 2 sqlite3/MCAP, through a mapping file) and `export_bag` (ROS 2).

The names load on first use (PEP 562), so importing this package imports neither `rosbags` nor the image codecs.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from lemmo.utils.lazy import lazy_names

if TYPE_CHECKING:
    from lemmo.interop.rosbag.errors import (
        BagError,
        BagWarning,
        DefinitionError,
        DisorderError,
        EncodingError,
        MappingError,
        MessageTypeError,
        MissingTopicError,
    )
    from lemmo.interop.rosbag.exporter import MAPPING_NAME, BagExport, export_bag
    from lemmo.interop.rosbag.importer import BagImport, import_bag
    from lemmo.interop.rosbag.mapping import BagMapping, load_mapping, mapping_from_dict, save_mapping
    from lemmo.interop.rosbag.messages import MessageFactory

_HOMES = {
    "BagError": "lemmo.interop.rosbag.errors",
    "BagWarning": "lemmo.interop.rosbag.errors",
    "DefinitionError": "lemmo.interop.rosbag.errors",
    "DisorderError": "lemmo.interop.rosbag.errors",
    "EncodingError": "lemmo.interop.rosbag.errors",
    "MappingError": "lemmo.interop.rosbag.errors",
    "MessageTypeError": "lemmo.interop.rosbag.errors",
    "MissingTopicError": "lemmo.interop.rosbag.errors",
    "MAPPING_NAME": "lemmo.interop.rosbag.exporter",
    "BagExport": "lemmo.interop.rosbag.exporter",
    "export_bag": "lemmo.interop.rosbag.exporter",
    "BagImport": "lemmo.interop.rosbag.importer",
    "import_bag": "lemmo.interop.rosbag.importer",
    "BagMapping": "lemmo.interop.rosbag.mapping",
    "load_mapping": "lemmo.interop.rosbag.mapping",
    "mapping_from_dict": "lemmo.interop.rosbag.mapping",
    "save_mapping": "lemmo.interop.rosbag.mapping",
    "MessageFactory": "lemmo.interop.rosbag.messages",
}
"""Each public name and the module of this package that defines it."""

__all__ = [
    "MAPPING_NAME",
    "BagError",
    "BagExport",
    "BagImport",
    "BagMapping",
    "BagWarning",
    "DefinitionError",
    "DisorderError",
    "EncodingError",
    "MappingError",
    "MessageFactory",
    "MessageTypeError",
    "MissingTopicError",
    "export_bag",
    "import_bag",
    "load_mapping",
    "mapping_from_dict",
    "save_mapping",
]


__getattr__, __dir__ = lazy_names(globals(), _HOMES)
