"""Robots are plugins: each is a `RobotSpec` registered under the entry-point group `lemmo.robots`, found by name.

lemmo's own robots register the same way a user's package does, in its pyproject:
`[project.entry-points."lemmo.robots"] myarm = "mypkg.robot:ROBOT"`. `sim` (the simulator, `lemmo.sim.plugin`) is
the default; `remote` runs a plan on a robot served by `lemmo robot serve` on another computer. `--robot` takes
`NAME` or `NAME:OPTIONS` (`remote:HOST:PORT`). docs/robots.md says what an implementation must meet.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from lemmo.errors import LemmoError
from lemmo.registry import PluginRegistry
from lemmo.robots.spec import RobotSession, RobotSpec, Stoppable

if TYPE_CHECKING:
    from lemmo.scene.model import Scene

ENTRY_POINT_GROUP = "lemmo.robots"
DEFAULT_ROBOT = "sim"  # what `lemmo execute` and `lemmo demo` run on when no robot is named


class RobotError(LemmoError):
    """A robot is not registered, its registration is broken, or its options are wrong."""


_REGISTRY = PluginRegistry(ENTRY_POINT_GROUP, "robot", RobotSpec, RobotError)


def refresh() -> None:
    """Forget what was found, so that robots installed since (`pip install -e`) are found."""
    _REGISTRY.refresh()


def get_robot(name: str) -> RobotSpec:
    """The registered robot called `name`; RobotError naming the registered ones otherwise."""
    return _REGISTRY.get(name)


def robot_names() -> list[str]:
    """Every registered robot's name, sorted."""
    return _REGISTRY.names()


def parse_robot(text: str) -> tuple[RobotSpec, str]:
    """`NAME` or `NAME:OPTIONS` (as `--robot` takes it): the registered robot and its options ('' for none)."""
    name, _, options = text.partition(":")
    spec = get_robot(name)
    if options and not spec.options:
        raise RobotError(f"--robot {text}: robot '{name}' takes no options, got '{options}'")
    return spec, options


def open_robot(text: str, scene: Scene, seed: int = 0, video: bool = False) -> RobotSession:
    """A session on the robot `text` names (`NAME[:OPTIONS]`) for `scene`."""
    spec, options = parse_robot(text)
    return spec.connect(scene, options, seed, video)


__all__ = [
    "DEFAULT_ROBOT",
    "ENTRY_POINT_GROUP",
    "RobotError",
    "RobotSession",
    "RobotSpec",
    "Stoppable",
    "get_robot",
    "open_robot",
    "parse_robot",
    "refresh",
    "robot_names",
]
