"""A robot on another computer (`--robot remote:HOST:PORT`), served there by `lemmo robot serve --robot NAME`.

The control loop, and with it the success condition, runs on the robot's side (`server`); the planning side
(`client`) sends each action with its condition as data and gets the result and the condition's samples back.
Needs the `robot` extra (pyzmq).
"""

from __future__ import annotations

from lemmo.robots.spec import RobotSpec
from lemmo.scene.model import Scene


def _address(options: str) -> tuple[str, int]:
    from lemmo.robots import RobotError

    host, _, port = options.rpartition(":")
    if not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise RobotError(f"--robot remote:{options}: expected remote:HOST:PORT (e.g. remote:192.168.1.20:5555)")
    return host, int(port)


def _zmq_needed() -> None:
    try:
        import zmq  # noqa: F401
    except ImportError:
        from lemmo.robots import RobotError

        raise RobotError("the remote robot needs pyzmq: pip install 'lemmo[robot]'") from None


def connect(scene: Scene, options: str, seed: int = 0, video: bool = False):
    """A session on the robot served at `options` = HOST:PORT (`video` is the served robot's affair: not kept)."""
    host, port = _address(options)
    _zmq_needed()
    from lemmo.robots.remote.client import RemoteSession

    return RemoteSession(host, port, scene, seed)


ROBOT = RobotSpec(
    name="remote",
    description="A robot served by `lemmo robot serve` on another computer; the control loop and the success "
    "condition run there, on every F/T sample",
    connect=connect,
    options="HOST:PORT of the computer running `lemmo robot serve --robot NAME --port PORT`",
)


def serve(spec: RobotSpec, options: str, port: int, host: str = "*", link_timeout_s: float | None = None, say=None):
    """A server for the robot `spec` (with its `options`) on HOST:PORT; `serve_forever()` runs it."""
    _zmq_needed()
    from lemmo.robots.remote.protocol import LINK_TIMEOUT_S
    from lemmo.robots.remote.server import RobotServer

    return RobotServer(
        lambda scene, seed: spec.connect(scene, options, seed, False),
        f"{spec.name}:{options}" if options else spec.name,
        port,
        host,
        LINK_TIMEOUT_S if link_timeout_s is None else link_timeout_s,
        say or (lambda line: None),
    )
