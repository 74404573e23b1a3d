"""Robots are plugins: each is a `RobotSpec` registered under the entry-point group `lemmo.robots`, found by name.

lemmo's own robots register the same way a user's package does, in its pyproject:
`[project.entry-points."lemmo.robots"] myarm = "mypkg.robot:ROBOT"`. `sim` (the simulator, `lemmo.sim.plugin`) is
the default; `remote` runs a plan on a robot served by `lemmo robot serve` on another computer. `--robot` takes
`NAME` or `NAME:OPTIONS` (`remote:HOST:PORT`): OPTIONS is parsed here, once, into the robot's `lemmo.robots.options.RobotOptions` model,
and its `connect` gets the typed options. docs/robots.md says what an implementation must meet.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from lemmo.errors import LemmoError
from lemmo.registry import PluginRegistry
from lemmo.robots.spec import RobotSession, RobotSpec, Stoppable

if TYPE_CHECKING:
    from lemmo.robots.options import RobotOptions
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
    """The registered robot called `name`.

    Args:
        name: the robot's registered name (`sim`, `remote`, `ros2`, a user's).

    Returns:
        The robot's spec, loaded on first use.

    Raises:
        RobotError: no robot, or a broken one, is registered as `name` (naming the registered ones).
    """
    return _REGISTRY.get(name)


def robot_names() -> list[str]:
    """Every registered robot's name, sorted."""
    return _REGISTRY.names()


def parse_robot(text: str) -> tuple[RobotSpec, RobotOptions | None]:
    """The registered robot and its typed options, from `NAME` or `NAME:OPTIONS` as `--robot` takes it.

    Args:
        text: `NAME[:OPTIONS]`; OPTIONS is everything after the first colon.

    Returns:
        The robot's spec and its `options_model` parsed from OPTIONS (None for a robot that takes none).

    Raises:
        RobotError: the robot is not registered, takes no options and got some, or an option is wrong (naming
            the robot, the option and what was expected).
    """
    from pydantic import ValidationError

    name, _, options = text.partition(":")
    spec = get_robot(name)
    model = spec.options_model
    if model is None:
        if options:
            raise RobotError(f"--robot {text}: robot '{name}' takes no options, got '{options}'")
        return spec, None
    try:
        return spec, model.model_validate(model.fields_of(options))
    except ValidationError as err:
        problems = "; ".join(
            f"option '{'.'.join(map(str, e['loc'])) or '-'}': {e['msg']} (got {e['input']!r})"
            if e["type"] != "missing"
            else f"option '{'.'.join(map(str, e['loc']))}' is missing"
            for e in err.errors()
        )
        raise RobotError(
            f"--robot {text}: robot '{name}': {problems}; expected {name}:{model.SPELLING} (e.g. {model.EXAMPLE})"
        ) from None


def open_robot(text: str, scene: Scene, seed: int = 0, video: bool = False) -> RobotSession:
    """A session on the robot `text` names, for `scene`.

    Args:
        text: `NAME[:OPTIONS]`, as `--robot` takes it.
        scene: the scene the plan runs in.
        seed: the seed of a simulator's noise (a real robot ignores it).
        video: whether a simulator keeps camera frames (a real robot ignores it).

    Returns:
        The open session (a context manager; close it when the plan is done).

    Raises:
        RobotError: as `parse_robot` raises.
    """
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
