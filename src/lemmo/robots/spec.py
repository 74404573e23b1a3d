"""What a robot is, for lemmo: a `RobotSpec` names it and opens a `RobotSession` on it for one scene.

A session offers the `RobotController` a plan runs on (`lemmo.skills.controller`), and, where the robot has them,
a camera image of the scene (for a planner that looks) and the world's truth about the task's goals (a simulator
has it, a real robot has not). docs/robots.md states what a robot implementation must meet.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

if TYPE_CHECKING:
    import numpy as np

    from lemmo.robots.options import RobotOptions
    from lemmo.skills.controller import RobotController
    from lemmo.task import TaskOutcome


@runtime_checkable
class RobotSession(Protocol):
    """One robot, ready to run a plan in one scene; closed when the plan is done (a context manager)."""

    @property
    def robot(self) -> RobotController: ...

    def image(self) -> np.ndarray | None:
        """The scene camera's view now (RGB), or None where the robot has no camera lemmo reads."""
        ...

    def outcome(self) -> TaskOutcome | None:
        """The world's truth about the scene's goals now, or None where nothing knows it (a real robot)."""
        ...

    def close(self) -> None: ...

    def __enter__(self) -> RobotSession: ...

    def __exit__(self, *exc: object) -> None: ...


@runtime_checkable
class Stoppable(Protocol):
    """A controller whose running action can be stopped from another thread (`lemmo robot serve` needs it: it stops
    the motion when the link to the planning side drops). After `stop()` the running action ends promptly, the
    hand holding where it is, by raising `lemmo.skills.controller.MotionStopped`."""

    def stop(self) -> None: ...


@dataclass(frozen=True)
class RobotSpec:
    """One robot implementation: its name, what it is, its options and how a session on it is opened:
    `connect(scene, options, seed, video)`, `options` the robot's `options_model` parsed from `--robot
    NAME:OPTIONS` (None for a robot that takes none); `seed` draws a simulator's noise, `video` asks a simulator
    to keep camera frames; a real robot ignores both.

    Attributes:
        name: the NAME of `--robot NAME[:OPTIONS]`.
        description: what the robot is, for `lemmo robot list`.
        connect: opens a `RobotSession`.
        options: the OPTIONS the robot takes, in words ('' when it takes none).
        options_model: the `RobotOptions` model OPTIONS is parsed into (None: the robot refuses any).
    """

    name: str
    description: str
    connect: Callable[..., RobotSession]
    options: str = ""
    options_model: type[RobotOptions] | None = None
