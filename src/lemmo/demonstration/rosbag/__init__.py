"""ROS bags in and out: `import_bag` (ROS 1, ROS 2 sqlite3/MCAP, through a mapping file) and `export_bag` (ROS 2)."""

from lemmo.demonstration.rosbag.errors import (
    BagError,
    BagWarning,
    DefinitionError,
    DisorderError,
    EncodingError,
    MappingError,
    MessageTypeError,
    MissingTopicError,
)
from lemmo.demonstration.rosbag.exporter import MAPPING_NAME, BagExport, export_bag
from lemmo.demonstration.rosbag.importer import BagImport, import_bag
from lemmo.demonstration.rosbag.mapping import BagMapping, load_mapping, mapping_from_dict, save_mapping
from lemmo.demonstration.rosbag.messages import MessageFactory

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
