"""Deprecated path of the ROS bag interchange: use `lemmo.interop.rosbag` (the same names).

Importing this module warns (`DeprecationWarning`) and forwards every public name of `lemmo.interop.rosbag`.
"""

from __future__ import annotations

import warnings

warnings.warn(
    "lemmo.demonstration.rosbag is deprecated: import from lemmo.interop.rosbag (the same names)",
    DeprecationWarning,
    stacklevel=2,
)

NEW_PATH = "lemmo.interop.rosbag"


def __getattr__(name: str) -> object:
    from lemmo.interop import rosbag

    if name not in rosbag.__all__:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r} (nor has {NEW_PATH})")
    return getattr(rosbag, name)


def __dir__() -> list[str]:
    from lemmo.interop import rosbag

    return sorted(rosbag.__all__)
