"""A robot on another computer (`--robot remote:HOST:PORT`), served there by `lemmo robot serve --robot NAME`.

The control loop, and with it the success condition, runs on the robot's side (`server`); the planning side
(`client`) sends each action with its condition as data and gets the result and the condition's samples back.
Needs the `robot` extra (pyzmq).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import Field

from lemmo.robots.options import RobotOptions
from lemmo.robots.spec import RobotSpec
from lemmo.scene.model import Scene


class RemoteOptions(RobotOptions):
    """Where `lemmo robot serve` listens, and the keys to use with it: `--robot remote:HOST:PORT[,KEYS_DIR]` (HOST may
    hold colons, PORT follows the last colon before the first comma; KEYS_DIR is the folder holding `client.key_secret`
    and `server.key`, as `lemmo robot keygen` wrote them, for a server run with `--keys`).

    Attributes:
        host: the serving computer's name or address.
        port: its TCP port.
        keys_dir: the client's key folder, or None for a server without keys (loopback only).
    """

    SPELLING = "HOST:PORT[,KEYS_DIR]"
    EXAMPLE = "remote:192.168.1.20:5555,~/.lemmo/robot-keys"

    host: str = Field(min_length=1)
    port: int = Field(gt=0, lt=65536)
    keys_dir: str | None = Field(None, min_length=1)

    @classmethod
    def fields_of(cls, text: str) -> dict[str, Any]:
        if not text:
            return {}
        address, comma, keys_dir = text.partition(",")
        host, _, port = address.rpartition(":")
        fields = {"host": host, "port": int(port) if port.isdigit() else port}
        return {**fields, "keys_dir": keys_dir} if comma else fields

    def __str__(self) -> str:
        return f"{self.host}:{self.port}" + ("" if self.keys_dir is None else f",{self.keys_dir}")


def _zmq_needed() -> None:
    try:
        import zmq  # noqa: F401
    except ImportError:
        from lemmo.robots import RobotError

        raise RobotError("the remote robot needs pyzmq: pip install 'lemmo[robot]'") from None


def connect(scene: Scene, options: RemoteOptions, seed: int = 0, video: bool = False):
    """A session on the robot served at `options`, with its keys if it names them (`video` is the served robot's
    affair: not kept)."""
    _zmq_needed()
    from lemmo.robots.remote.client import RemoteSession
    from lemmo.robots.remote.keys import client_keys

    keys = None if options.keys_dir is None else client_keys(options.keys_dir)
    return RemoteSession(options.host, options.port, scene, seed, keys)


ROBOT = RobotSpec(
    name="remote",
    description="A robot served by `lemmo robot serve` on another computer; the control loop and the success "
    "condition run there, on every F/T sample",
    connect=connect,
    options="HOST:PORT of the computer running `lemmo robot serve --robot NAME --port PORT`, and ,KEYS_DIR if it "
    "runs with --keys",
    options_model=RemoteOptions,
)


def serve(
    spec: RobotSpec,
    options: RobotOptions | None,
    port: int,
    host: str = "127.0.0.1",
    link_timeout_s: float | None = None,
    say=None,
    keys_dir: str | Path | None = None,
    insecure: bool = False,
):
    """A server for the robot `spec` (with its typed `options`, as `lemmo.robots.parse_robot` gives them).

    Args:
        spec: the served robot.
        options: its options.
        port: the TCP port to listen on.
        host: the interface: loopback by default; any other needs `keys_dir` or `insecure`.
        link_timeout_s: stop a motion when the planning side is silent this long (default LINK_TIMEOUT_S).
        say: where the server's notes go (one line each).
        keys_dir: the folder `lemmo robot keygen` wrote: only the holder of its client key is served.
        insecure: listen beyond loopback without keys.

    Returns:
        The `RobotServer`; `serve_forever()` runs it.

    Raises:
        LemmoError: pyzmq is missing, the keys cannot be read, or the server cannot listen as asked.
    """
    _zmq_needed()
    from lemmo.robots.remote.keys import server_keys
    from lemmo.robots.remote.protocol import LINK_TIMEOUT_S
    from lemmo.robots.remote.server import RobotServer

    return RobotServer(
        lambda scene, seed: spec.connect(scene, options, seed, False),
        spec.name if options is None else f"{spec.name}:{options}",
        port,
        host,
        LINK_TIMEOUT_S if link_timeout_s is None else link_timeout_s,
        say or (lambda line: None),
        keys=None if keys_dir is None else server_keys(keys_dir),
        insecure=insecure,
    )
