"""The planning side of a remote robot: a `RobotController` and `Perception` whose every call is a request to
`lemmo robot serve` (`--robot remote:HOST:PORT`).

An action's success condition goes with it as data (`lemmo.conditions.wire`) and is evaluated on the robot's side;
the samples it was evaluated on come back and are recorded into the executor's probe as if it had run here. While
it waits for a reply the client sends heartbeats, and a server silent for its link timeout is an error
(`RobotLinkError`), never a hang.
"""

from __future__ import annotations

import base64
import itertools
import time
from dataclasses import replace
from typing import Any

import numpy as np

from lemmo.errors import LemmoError
from lemmo.geometry import Pose
from lemmo.planning.monitor import Probe
from lemmo.robots.remote.protocol import (
    CONNECT_TIMEOUT_S,
    HEARTBEAT_S,
    ActionReply,
    Heartbeat,
    ImageReply,
    MotionParams,
    Opened,
    Reply,
    Request,
    decode,
    encode,
    pose_from_lists,
    pose_to_lists,
)
from lemmo.scene.io import scene_to_yaml
from lemmo.scene.model import Scene
from lemmo.skills.controller import ActionResult, Condition
from lemmo.skills.motion import GuardedMotions, GuardedMotionsTogether, MotionSpec
from lemmo.task import TaskOutcome

EXIT_LINK_LOST = 3
"""The exit status of a `lemmo` command whose robot link dropped (docs/robots.md)."""


class RobotLinkError(LemmoError):
    """The link to a remote robot dropped (or never came up): the robot side stops its motion when it hears nothing."""

    exit_code = EXIT_LINK_LOST


class RemoteRobotError(LemmoError):
    """The remote robot refused or failed a request (the server's error, with its type)."""


class RobotLink:
    """Requests to one `lemmo robot serve` over a ZeroMQ DEALER socket, each waited for with heartbeats."""

    def __init__(self, host: str, port: int):
        import zmq

        self._zmq = zmq
        self.address = f"{host}:{port}"
        self._context = zmq.Context()
        self._socket = self._context.socket(zmq.DEALER)
        self._socket.setsockopt(zmq.LINGER, 0)
        self._socket.connect(f"tcp://{host}:{port}")
        self._ids = itertools.count(1)
        self.link_timeout_s: float | None = None  # the server's, once it has said it

    def call(self, method: str, params: dict[str, Any] | None = None) -> Any:
        """Send one request and wait for its reply; RobotLinkError once the server is silent for its link timeout."""
        request = Request(id=next(self._ids), method=method, params=params or {})
        self._socket.send(encode(request))
        silent_limit = CONNECT_TIMEOUT_S if self.link_timeout_s is None else self.link_timeout_s
        heard = sent = time.monotonic()
        while True:
            if self._socket.poll(HEARTBEAT_S * 1000):
                message = decode(self._socket.recv())
                heard = time.monotonic()
                if isinstance(message, Reply) and message.id == request.id:
                    if message.error is not None:
                        raise RemoteRobotError(
                            f"robot at {self.address}: {method}: {message.error_type}: {message.error}"
                        )
                    return message.result
            now = time.monotonic()
            if now - heard > silent_limit:
                raise RobotLinkError(
                    f"robot at {self.address}: no word for {(now - heard) * 1000:.0f} ms during {method}"
                    + (
                        " (is `lemmo robot serve` running there?)"
                        if self.link_timeout_s is None
                        else ": the link dropped; the robot side stops its motion when it hears nothing"
                    )
                )
            if now - sent >= HEARTBEAT_S:
                self._socket.send(encode(Heartbeat()))
                sent = now

    def close(self) -> None:
        self._context.destroy(linger=0)


class RemoteRobot(GuardedMotions):
    """`RobotController` and `Perception` of the robot a `lemmo robot serve` serves (it is its own `perception`)."""

    def __init__(self, link: RobotLink, opened: Opened):
        self.link = link
        self._robots = tuple(opened.robots)

    # --- perception ---

    def _perceive(self, what: str, robot: str | None = None) -> Any:
        return self.link.call("perceive", {"what": what, "robot": robot})

    def time_s(self) -> float:
        return self._perceive("time_s")

    def resistance_force_n(self, robot: str | None = None) -> float:
        return self._perceive("resistance_force_n", robot)

    def resistance_torque_nm(self, robot: str | None = None) -> float:
        return self._perceive("resistance_torque_nm", robot)

    def is_grasped(self, robot: str | None = None) -> bool:
        return self._perceive("is_grasped", robot)

    def gripper_width_m(self, robot: str | None = None) -> float:
        return self._perceive("gripper_width_m", robot)

    def ee_pose(self, robot: str | None = None) -> Pose:
        pose = self._perceive("ee_pose", robot)
        return pose_from_lists(pose["position_m"], pose["quat_wxyz"])

    # --- actions ---

    @property
    def robots(self) -> tuple[str, ...]:
        return self._robots

    @property
    def perception(self) -> RemoteRobot:
        return self

    def _act(self, method: str, params: dict[str, Any], until: Condition | None = None) -> ActionResult:
        reply = ActionReply.model_validate(self.link.call(method, params))
        if isinstance(until, Probe) and reply.samples is not None:
            until.take(**reply.samples.unpacked())
        return reply.result()

    def move_to(self, robot: str, pose: Pose, speed_m_s: float = 0.1, timeout_s: float = 10.0) -> ActionResult:
        position, quat = pose_to_lists(pose)
        params = {"robot": robot, "position_m": position, "quat_wxyz": quat, "speed_m_s": speed_m_s}
        return self._act("move_to", {**params, "timeout_s": timeout_s})

    def grasp(self, robot: str, force_n: float = 20.0, timeout_s: float = 3.0) -> ActionResult:
        return self._act("grasp", {"robot": robot, "force_n": force_n, "timeout_s": timeout_s})

    def release(self, robot: str, width_m: float = 0.04, timeout_s: float = 3.0) -> ActionResult:
        return self._act("release", {"robot": robot, "width_m": width_m, "timeout_s": timeout_s})

    def guarded(self, spec: MotionSpec) -> ActionResult:
        """Send the motion with its condition as data; the executor's probe, if `spec.until` is one, is not sent
        (the condition it watches is) and takes the samples the robot side evaluated."""
        until = spec.until
        sent = replace(spec, until=until.condition if isinstance(until, Probe) else until)
        params = MotionParams.of(sent)
        return self._act(params.request, params.model_dump(), until)


class RemoteTogetherRobot(RemoteRobot, GuardedMotionsTogether):
    """A remote robot whose server pushes several robots at once (`PushesTogether`)."""


class RemoteSession:
    """A session on a served robot for one scene: `robot`, and the server's camera image and world truth where
    the served robot has them."""

    def __init__(self, host: str, port: int, scene: Scene, seed: int = 0):
        self.link = RobotLink(host, port)
        try:
            opened = Opened.model_validate(self.link.call("open", {"scene_yaml": scene_to_yaml(scene), "seed": seed}))
        except LemmoError:
            self.link.close()
            raise
        self.link.link_timeout_s = opened.link_timeout_s
        self.served = opened.robot
        self.robot = (RemoteTogetherRobot if opened.pushes_together else RemoteRobot)(self.link, opened)

    def image(self) -> np.ndarray | None:
        reply = self.link.call("image")
        if reply is None:
            return None
        image = ImageReply.model_validate(reply)
        data = np.frombuffer(base64.b64decode(image.rgb_base64), dtype=np.uint8)
        return data.reshape(image.height_px, image.width_px, 3).copy()

    def outcome(self) -> TaskOutcome | None:
        reply = self.link.call("outcome")
        return None if reply is None else TaskOutcome.from_dict(reply)

    def close(self) -> None:
        try:
            self.link.call("close")
        except LemmoError:
            pass  # the server is gone: nothing of the session is left to close
        finally:
            self.link.close()

    def __enter__(self) -> RemoteSession:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
