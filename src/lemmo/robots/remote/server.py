"""`lemmo robot serve`: a registered robot served to a planning computer, the control loop on the robot's side.

One ZeroMQ ROUTER socket takes requests; a worker thread runs them on the robot session, one at a time, so the
socket loop stays free to exchange heartbeats. An action's success condition arrives as data
(`lemmo.conditions.wire`), is rebuilt (a sandboxed one compiled through the sandbox), and is evaluated here on
every F/T sample inside a `Probe`, whose samples go back with the result. While a request runs, the planning side
must be heard from at least every `link_timeout_s`: when it falls silent, the running motion is stopped
(`Stoppable.stop`) and its reply dropped; the server then waits for the next session.
"""

from __future__ import annotations

import base64
import queue
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import yaml

from lemmo.conditions.wire import from_wire
from lemmo.errors import LemmoError
from lemmo.planning.monitor import ActionTrace, Probe
from lemmo.robots.remote.protocol import (
    HEARTBEAT_S,
    LINK_TIMEOUT_S,
    ActionReply,
    ConditionSamples,
    GraspParams,
    Heartbeat,
    ImageReply,
    MotionParams,
    MoveToParams,
    Opened,
    OpenParams,
    PerceiveParams,
    ReleaseParams,
    Reply,
    Request,
    decode,
    encode,
    pose_from_lists,
)
from lemmo.robots.spec import RobotSession, Stoppable
from lemmo.scene.io import scene_from_dict
from lemmo.skills.controller import MotionStopped, PushesTogether

SWITCH_INTERVAL_S = 0.0005
"""While serving, the interpreter switches threads this often (Python's default is 5 ms): the socket loop, woken
by every heartbeat, gets it promptly from the worker running an action, and hands it back as promptly."""
MOTIONS = frozenset({"move_to", "grasp", "release", "push", "twist"})

Connect = Callable[..., RobotSession]
"""(scene, seed) -> a session on the served robot."""


@dataclass(frozen=True)
class LinkLoss:
    """A motion stopped because the planning side fell silent: when it was last heard, when the stop was asked
    for and when the motion had stopped (time.monotonic seconds), and what was running."""

    method: str
    last_heard_s: float
    stop_requested_s: float
    stopped_s: float

    @property
    def stopped_after_silence_s(self) -> float:
        return self.stopped_s - self.last_heard_s


@dataclass
class _Running:
    identity: bytes
    request: Request
    last_heard_s: float
    lost_at_s: float | None = None


@dataclass
class ServerLog:
    """What the server did, for `lemmo robot serve`'s output and for tests."""

    link_losses: list[LinkLoss] = field(default_factory=list)
    served: int = 0


class RobotServer:
    """Serves sessions opened by `connect(scene, seed)` on tcp://HOST:PORT until `shutdown()`."""

    def __init__(
        self,
        connect: Connect,
        name: str,
        port: int,
        host: str = "*",
        link_timeout_s: float = LINK_TIMEOUT_S,
        say: Callable[[str], None] = lambda line: None,
    ):
        import zmq

        self._zmq = zmq
        self.connect = connect
        self.name = name
        self.link_timeout_s = link_timeout_s
        self.say = say
        self.log = ServerLog()
        self.session: RobotSession | None = None
        self._context = zmq.Context()
        self._socket = self._context.socket(zmq.ROUTER)
        self._socket.setsockopt(zmq.LINGER, 0)
        try:
            self._socket.bind(f"tcp://{host}:{port}")
        except zmq.ZMQError as err:
            self._context.destroy(linger=0)
            raise LemmoError(f"lemmo robot serve: cannot listen on {host}:{port}: {err}") from None
        self.port = port
        self._done = self._context.socket(zmq.PAIR)  # the worker says "reply ready" through it
        self._done.bind(f"inproc://done-{id(self)}")
        self._jobs: queue.Queue[Request | None] = queue.Queue()
        self._replies: queue.Queue[Reply] = queue.Queue()
        self._stopping = threading.Event()
        self._worker = threading.Thread(target=self._work, name="robot-worker", daemon=True)

    # ----------------------------------------------------------------------------------------- socket loop

    def serve_forever(self) -> None:
        """Answer requests until `shutdown()` (from another thread) or a KeyboardInterrupt."""
        zmq = self._zmq
        switch_interval_s = sys.getswitchinterval()
        sys.setswitchinterval(SWITCH_INTERVAL_S)
        self._worker.start()
        poller = zmq.Poller()
        poller.register(self._socket, zmq.POLLIN)
        poller.register(self._done, zmq.POLLIN)
        running: _Running | None = None
        last_beat = 0.0
        try:
            while not self._stopping.is_set():
                events = dict(poller.poll(HEARTBEAT_S * 1000))
                now = time.monotonic()
                if self._socket in events:
                    identity, payload = self._socket.recv_multipart()
                    running = self._on_message(identity, payload, running, now)
                if self._done in events:
                    self._done.recv()
                    reply = self._replies.get()
                    if running is not None and running.lost_at_s is None:
                        self._socket.send_multipart([running.identity, encode(reply)])
                    running = None
                if running is not None and running.lost_at_s is None:
                    if now - running.last_heard_s > self.link_timeout_s:
                        self._lost(running, now)
                    elif now - last_beat >= HEARTBEAT_S:
                        self._socket.send_multipart([running.identity, encode(Heartbeat())])
                        last_beat = now
        finally:
            if running is not None and running.request.method in MOTIONS:
                self._stop_motion()  # a server that stops leaves no motion running
            self._jobs.put(None)
            self._worker.join(timeout=5.0)
            self._close_session()
            self._context.destroy(linger=0)
            sys.setswitchinterval(switch_interval_s)

    def shutdown(self) -> None:
        self._stopping.set()

    def _on_message(self, identity: bytes, payload: bytes, running: _Running | None, now: float) -> _Running | None:
        try:
            message = decode(payload)
        except ValueError as err:
            self.say(f"ignored a message that is not lemmo's: {err}")
            return running
        if running is not None and running.identity == identity:
            running.last_heard_s = now
        if not isinstance(message, Request):
            return running
        if running is not None:
            busy = Reply(id=message.id, error=f"busy with {running.request.method}", error_type="RobotBusy")
            self._socket.send_multipart([identity, encode(busy)])
            return running
        self._jobs.put(message)
        return _Running(identity, message, now)

    def _stop_motion(self) -> None:
        robot = self.session.robot if self.session is not None else None
        if isinstance(robot, Stoppable):
            robot.stop()

    def _lost(self, running: _Running, now: float) -> None:
        """The planning side fell silent: stop the motion, wait for it to end, drop its reply."""
        running.lost_at_s = now
        method = running.request.method
        if method not in MOTIONS:
            self.say(f"link lost during {method}: its reply is dropped")
            return
        self._stop_motion()
        self._done.poll(timeout=None)  # the worker finishes the stopped motion
        stopped = time.monotonic()
        self.log.link_losses.append(LinkLoss(method, running.last_heard_s, now, stopped))
        self.say(
            f"link lost during {method}: heard nothing for {(now - running.last_heard_s) * 1000:.0f} ms, the motion "
            f"stopped {(stopped - running.last_heard_s) * 1000:.0f} ms after the last message"
        )

    # ------------------------------------------------------------------------------------------------ worker

    def _work(self) -> None:
        done = self._context.socket(self._zmq.PAIR)
        done.connect(f"inproc://done-{id(self)}")
        try:
            while (request := self._jobs.get()) is not None:
                self._replies.put(self._answer(request))
                done.send(b"")
        finally:
            done.close(linger=0)

    def _answer(self, request: Request) -> Reply:
        try:
            result = self._call(request.method, request.params)
        except MotionStopped as err:
            return Reply(id=request.id, error=str(err), error_type="MotionStopped")
        except (LemmoError, ValueError, KeyError) as err:
            return Reply(id=request.id, error=str(err), error_type=type(err).__name__)
        self.log.served += 1
        return Reply(id=request.id, result=result)

    def _robot(self):
        if self.session is None:
            raise LemmoError("no session is open: the planning side opens one first")
        return self.session.robot

    def _call(self, method: str, params: dict):
        handler = {
            "open": self._open,
            "close": self._close,
            "perceive": self._perceive,
            "outcome": self._outcome,
            "image": self._image,
            "move_to": self._move_to,
            "grasp": self._grasp,
            "release": self._release,
            "push": self._motion,
            "twist": self._motion,
        }.get(method)
        if handler is None:
            raise LemmoError(f"no request '{method}'")
        return handler(params)

    def _open(self, params: dict) -> dict:
        p = OpenParams.model_validate(params)
        self._close_session()
        scene = scene_from_dict(yaml.safe_load(p.scene_yaml), "the scene the planning side sent")
        self.session = self.connect(scene, p.seed)
        robot = self.session.robot
        self.say(f"session opened: {scene.task} scene, robots {', '.join(robot.robots)}")
        return Opened(
            robots=list(robot.robots),
            pushes_together=isinstance(robot, PushesTogether),
            link_timeout_s=self.link_timeout_s,
            robot=self.name,
        ).model_dump()

    def _close(self, params: dict) -> None:
        self._close_session()

    def _perceive(self, params: dict):
        p = PerceiveParams.model_validate(params)
        read = getattr(self._robot().perception, p.what)
        value = read() if p.what == "time_s" else read(p.robot)
        if p.what == "ee_pose":
            return {"position_m": value.position_m.tolist(), "quat_wxyz": value.quat_wxyz.tolist()}
        return bool(value) if p.what == "is_grasped" else float(value)

    def _outcome(self, params: dict) -> dict | None:
        self._robot()
        outcome = self.session.outcome()
        return None if outcome is None else outcome.to_dict()

    def _image(self, params: dict) -> dict | None:
        self._robot()
        image = self.session.image()
        if image is None:
            return None
        image = np.ascontiguousarray(image, dtype=np.uint8)
        encoded = base64.b64encode(image.tobytes()).decode()
        return ImageReply(height_px=image.shape[0], width_px=image.shape[1], rgb_base64=encoded).model_dump()

    def _move_to(self, params: dict) -> dict:
        p = MoveToParams.model_validate(params)
        pose = pose_from_lists(p.position_m, p.quat_wxyz)
        return ActionReply.of(self._robot().move_to(p.robot, pose, p.speed_m_s, p.timeout_s)).model_dump()

    def _grasp(self, params: dict) -> dict:
        p = GraspParams.model_validate(params)
        return ActionReply.of(self._robot().grasp(p.robot, p.force_n, p.timeout_s)).model_dump()

    def _release(self, params: dict) -> dict:
        p = ReleaseParams.model_validate(params)
        return ActionReply.of(self._robot().release(p.robot, p.width_m, p.timeout_s)).model_dump()

    def _motion(self, params: dict) -> dict:
        """A guarded motion (`push` or `twist`), run by the served robot's own engine on this side."""
        p = MotionParams.model_validate(params)
        robot = self._robot()
        if p.kind == "push_together" and not isinstance(robot, PushesTogether):
            raise LemmoError(f"robot '{self.name}' cannot push several robots at once")
        probe = self._probe(p.kind, p.robots, p.until)
        result = p.spec(probe).perform(robot)
        return ActionReply.of(result, _samples(probe.trace)).model_dump()

    def _probe(self, kind: str, robots: list[str], until) -> Probe:
        """The condition rebuilt from its wire form, in a probe that records every evaluation (as the executor's
        monitor does on the planning side)."""
        return Probe(from_wire(until), ActionTrace(kind, tuple(robots), self._robot().perception.time_s()))

    def _close_session(self) -> None:
        if self.session is not None:
            self.session.close()
            self.session = None


def _samples(trace: ActionTrace) -> ConditionSamples:
    return ConditionSamples.of(
        trace.t_s, trace.force_n, trace.torque_nm, trace.value, trace.consulted_from_s, trace.error
    )
