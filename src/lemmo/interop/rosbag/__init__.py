"""ROS bags in and out: `import_bag` (ROS 1, ROS 2 sqlite3/MCAP, through a mapping file) and `export_bag` (ROS 2).

The names load on first use (PEP 562), so importing this package imports neither `rosbags` nor the image codecs.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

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
    "BagError": "errors",
    "BagWarning": "errors",
    "DefinitionError": "errors",
    "DisorderError": "errors",
    "EncodingError": "errors",
    "MappingError": "errors",
    "MessageTypeError": "errors",
    "MissingTopicError": "errors",
    "MAPPING_NAME": "exporter",
    "BagExport": "exporter",
    "export_bag": "exporter",
    "BagImport": "importer",
    "import_bag": "importer",
    "BagMapping": "mapping",
    "load_mapping": "mapping",
    "mapping_from_dict": "mapping",
    "save_mapping": "mapping",
    "MessageFactory": "messages",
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


def __getattr__(name: str) -> object:
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{_HOMES[name]}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
