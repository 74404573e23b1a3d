"""`lemmo robot serve` on a free loopback port, in a thread of the test process: the simulator (`served_sim`, with
CURVE keys, as a robot is served on a network) and an instant stand-in robot (`served_instant`, for the tests of
what the server accepts, which need no physics)."""

from __future__ import annotations

import socket
import threading
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest

from lemmo.geometry import Pose
from lemmo.skills.controller import ActionResult, Outcome


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="session")
def robot_keys(tmp_path_factory) -> Path:
    """A key folder from `lemmo robot keygen`, shared by the tests' servers and clients."""
    pytest.importorskip("zmq")
    from lemmo.robots.remote.keys import generate

    folder = tmp_path_factory.mktemp("robot-keys")
    generate(folder)
    return folder


@contextmanager
def serving(server):
    """`server.serve_forever()` in a thread until the block ends."""
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield server
    finally:
        server.shutdown()
        thread.join(timeout=10)


@pytest.fixture
def served_sim(robot_keys):
    """(port, server) of the simulator served on loopback with `robot_keys`; clients open it as
    `remote:127.0.0.1:PORT,KEYS` (`remote_sim`). The link timeout is generous, as the test machine's cores are
    shared (a 50 ms silence there is a scheduler's, not a dropped link)."""
    from lemmo.robots import get_robot
    from lemmo.robots.remote import serve

    port = free_port()
    with serving(serve(get_robot("sim"), None, port, "127.0.0.1", link_timeout_s=2.0, keys_dir=robot_keys)) as server:
        yield port, server


@pytest.fixture
def remote_sim(served_sim, robot_keys) -> str:
    """The `--robot` value of `served_sim`."""
    return f"remote:127.0.0.1:{served_sim[0]},{robot_keys}"


class InstantRobot:
    """A stand-in served robot: one hand `arm` whose every action succeeds at once, moving it where it was sent."""

    robots = ("arm",)

    def __init__(self) -> None:
        self.pose = Pose(np.array([0.4, 0.0, 0.3]), np.array([0.0, 1.0, 0.0, 0.0]))
        self.moves = 0

    @property
    def perception(self) -> InstantRobot:
        return self

    def time_s(self) -> float:
        return 0.0

    def resistance_force_n(self, robot=None) -> float:
        return 0.0

    def resistance_torque_nm(self, robot=None) -> float:
        return 0.0

    def is_grasped(self, robot=None) -> bool:
        return False

    def gripper_width_m(self, robot=None) -> float:
        return 0.08

    def ee_pose(self, robot=None) -> Pose:
        return self.pose

    def move_to(self, robot, pose, speed_m_s=0.1, timeout_s=10.0) -> ActionResult:
        self.pose = pose
        self.moves += 1
        return ActionResult(Outcome.SUCCESS, "arrived", 0.0, 0.0, 0.0)

    def grasp(self, robot, force_n=20.0, timeout_s=3.0) -> ActionResult:
        return ActionResult(Outcome.SUCCESS, "grasped", 0.0, 0.0, 0.0)

    def release(self, robot, width_m=0.04, timeout_s=3.0) -> ActionResult:
        return ActionResult(Outcome.SUCCESS, "released", 0.0, 0.0, 0.0)


class InstantSession:
    """A session on an `InstantRobot`, whatever the scene."""

    def __init__(self, scene, seed):
        self.robot = InstantRobot()

    def image(self):
        return None

    def outcome(self):
        return None

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


@pytest.fixture
def served_instant(robot_keys):
    """(port, server) of an `InstantSession` robot served on loopback with `robot_keys`."""
    from lemmo.robots.remote.keys import server_keys
    from lemmo.robots.remote.server import RobotServer

    port = free_port()
    server = RobotServer(InstantSession, "instant", port, "127.0.0.1", 2.0, keys=server_keys(robot_keys))
    with serving(server):
        yield port, server


class FakeServer:
    """A ROUTER on loopback that answers each request with what `respond(request)` returns: a list of raw frames
    to send back (heartbeats, replies, anything), for the tests of what the planning side accepts."""

    def __init__(self, respond):
        import zmq

        self.respond = respond
        self.port = free_port()
        self._context = zmq.Context()
        self._socket = self._context.socket(zmq.ROUTER)
        self._socket.setsockopt(zmq.LINGER, 0)
        self._socket.bind(f"tcp://127.0.0.1:{self.port}")
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._serve, daemon=True)
        self._thread.start()

    def _serve(self) -> None:
        import json

        while not self._stop.is_set():
            if not self._socket.poll(10):
                continue
            identity, payload = self._socket.recv_multipart()
            message = json.loads(payload)
            if message.get("kind") == "request":
                for frame in self.respond(message):
                    self._socket.send_multipart([identity, frame])

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=5)
        self._context.destroy(linger=0)


def reply(request: dict, result=None, **fields) -> bytes:
    """The raw reply to `request` with `result` (and any other fields, e.g. a wrong `id`)."""
    import json

    return json.dumps({"kind": "reply", "id": request["id"], "result": result, **fields}).encode()


def opened(link_timeout_s=1.0, robots=("arm",)) -> dict:
    """What a server's `open` answers, with the link timeout it announces."""
    return {
        "robots": list(robots),
        "pushes_together": False,
        "link_timeout_s": link_timeout_s,
        "robot": "fake",
        "session": "0" * 32,
    }
