"""LeRobotDataset v3.0 folders: a demonstration exported as one episode, and an episode imported back."""

from lemmo.interop.lerobot.errors import LeRobotError
from lemmo.interop.lerobot.exporter import LeRobotExport, export_lerobot
from lemmo.interop.lerobot.importer import LeRobotImport, import_lerobot
from lemmo.interop.lerobot.mapping import LeRobotMapping, load_mapping

__all__ = [
    "LeRobotError",
    "LeRobotExport",
    "LeRobotImport",
    "LeRobotMapping",
    "export_lerobot",
    "import_lerobot",
    "load_mapping",
]
