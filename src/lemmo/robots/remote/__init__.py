"""A robot on another computer (`--robot remote:HOST:PORT`), served there by `lemmo robot serve --robot NAME`.

The control loop, and with it the success condition, runs on the robot's side (`server`); the planning side
(`client`) sends each action with its condition as data and gets the result and the condition's samples back.
Needs the `robot` extra (pyzmq).
"""

from __future__ import annotations

from typing import Any

from pydantic import Field

from lemmo.robots.options import RobotOptions
from lemmo.robots.spec import RobotSpec
from lemmo.scene.model import Scene


class RemoteOptions(RobotOptions):
    """Where `lemmo robot serve` listens: `--robot remote:HOST:PORT` (HOST may hold colons, PORT follows the last).

    Attributes:
        host: the serving computer's name or address.
        port: its TCP port.
    """

    SPELLING = "HOST:PORT"
    EXAMPLE = "remote:192.168.1.20:5555"

    host: str = Field(min_length=1)
    port: int = Field(gt=0, lt=65536)

    @classmethod
    def fields_of(cls, text: str) -> dict[str, Any]:
        if not text:
            return {}
        host, _, port = text.rpartition(":")
        return {"host": host, "port": int(port) if port.isdigit() else port}

    def __str__(self) -> str:
        return f"{self.host}:{self.port}"


def _zmq_needed() -> None:
    try:
        import zmq  # noqa: F401
    except ImportError:
        from lemmo.robots import RobotError

        raise RobotError("the remote robot needs pyzmq: pip install 'lemmo[robot]'") from None


def connect(scene: Scene, options: RemoteOptions, seed: int = 0, video: bool = False):
    """A session on the robot served at `options` (`video` is the served robot's affair: not kept)."""
    _zmq_needed()
    from lemmo.robots.remote.client import RemoteSession

    return RemoteSession(options.host, options.port, scene, seed)


ROBOT = RobotSpec(
    name="remote",
    description="A robot served by `lemmo robot serve` on another computer; the control loop and the success "
    "condition run there, on every F/T sample",
    connect=connect,
    options="HOST:PORT of the computer running `lemmo robot serve --robot NAME --port PORT`",
    options_model=RemoteOptions,
)


def serve(
    spec: RobotSpec,
    options: RobotOptions | None,
    port: int,
    host: str = "*",
    link_timeout_s: float | None = None,
    say=None,
):
    """A server for the robot `spec` (with its typed `options`, as `lemmo.robots.parse_robot` gives them) on
    HOST:PORT; `serve_forever()` runs it."""
    _zmq_needed()
    from lemmo.robots.remote.protocol import LINK_TIMEOUT_S
    from lemmo.robots.remote.server import RobotServer

    return RobotServer(
        lambda scene, seed: spec.connect(scene, options, seed, False),
        spec.name if options is None else f"{spec.name}:{options}",
        port,
        host,
        LINK_TIMEOUT_S if link_timeout_s is None else link_timeout_s,
        say or (lambda line: None),
    )
