"""A loopback rosbridge (v2 JSON protocol over a websocket, the `websockets` library) in front of a kinematic
stand-in of the arms a ros2 configuration names.

Each arm's TCP follows the last PoseStamped target first-order (an impedance controller's settling, a fifth of the
way per 2 ms step); the environment is a flat surface at `surface_z_m` pushing the hand up with `stiffness_n_m`
per metre it is pressed below it, and a torsion spring turning the hand back to its start orientation with
`torsion_nm_rad` per radian (the wrench the environment applies to the hand, in the frame the arm's
`wrench_in` names). The
fingers answer franka_msgs Move/Grasp or control_msgs GripperCommand goals, closing on an object of
`object_width_m` (None: on nothing). Its clock steps 2 ms per tick, and every tick publishes each arm's pose and
wrench stamped with it (500 Hz of robot time); the fingers' JointState every 10 ticks.
"""

from __future__ import annotations

import json
import threading
import time

import numpy as np
from scipy.spatial.transform import Rotation
from websockets.exceptions import ConnectionClosed
from websockets.sync.server import serve

from lemmo.geometry import Pose
from lemmo.robots.ros2.config import FrankaGripper, Ros2Config

STEP_S = 0.002  # robot time per tick
TICK_WALL_S = 0.001  # wall time per tick: the stand-in runs about twice as fast as a robot
FOLLOW = 0.2  # the share of the way to its target the TCP moves each tick
STATE_EVERY = 10  # ticks between finger states


class _StandInArm:
    def __init__(self, config, pose: Pose):
        self.config = config
        self.pose = pose
        self.target = pose
        self.width_m = 0.04


class LoopbackRosbridge:
    """`start()` serves on 127.0.0.1:`port` (free when 0); `drop()` cuts every link and stops publishing."""

    def __init__(
        self,
        config: Ros2Config,
        start_poses: dict[str, Pose],
        surface_z_m: float = 0.0,
        stiffness_n_m: float = 2000.0,
        object_width_m: float | None = None,
        torsion_nm_rad: float = 0.0,
    ):
        self.arms = {arm.name: _StandInArm(arm, start_poses[arm.name]) for arm in config.arms}
        self.surface_z_m = surface_z_m
        self.stiffness_n_m = stiffness_n_m
        self.object_width_m = object_width_m
        self.torsion_nm_rad = torsion_nm_rad
        self._start_rotations = {name: _rotation(pose) for name, pose in start_poses.items()}
        self.t_s = 0.0
        self.goals: list[tuple[str, dict]] = []  # (action name, goal args) as received
        self.answer_goals = True  # False: goals are taken and never answered (fingers that never stop)
        self._subscribers: dict[str, set] = {}
        self._lock = threading.Lock()
        self._send_locks: dict = {}
        self._running = threading.Event()
        self._server = serve(self._handle, "127.0.0.1", 0)
        self.port = self._server.socket.getsockname()[1]

    def start(self) -> LoopbackRosbridge:
        self._running.set()
        self._threads = [
            threading.Thread(target=self._server.serve_forever, daemon=True),
            threading.Thread(target=self._tick_forever, daemon=True),
        ]
        for thread in self._threads:
            thread.start()
        return self

    def drop(self) -> None:
        """The link drops: the server goes, every connection is cut, nothing more is published."""
        self._running.clear()
        self._server.shutdown()
        with self._lock:
            connections = {ws for subscribers in self._subscribers.values() for ws in subscribers}
            self._subscribers.clear()
        for ws in connections:
            ws.close()
        for thread in self._threads:
            thread.join(timeout=5)

    close = drop

    # --- the kinematic stand-in ---

    def wrench(self, arm: _StandInArm) -> tuple[np.ndarray, np.ndarray]:
        """(force, torque) the environment applies to the hand."""
        pressed_m = max(0.0, self.surface_z_m - float(arm.pose.position_m[2]))
        turned = (_rotation(arm.pose) * self._start_rotations[arm.config.name].inv()).as_rotvec()
        return np.array([0.0, 0.0, self.stiffness_n_m * pressed_m]), -self.torsion_nm_rad * turned

    def _tick_forever(self) -> None:
        tick = 0
        while self._running.is_set():
            with self._lock:
                self.t_s += STEP_S
                for arm in self.arms.values():
                    position = arm.pose.position_m + FOLLOW * (arm.target.position_m - arm.pose.position_m)
                    arm.pose = Pose(position, arm.target.quat_wxyz)
                    header = self._header()
                    self._publish(arm.config.pose_topic, {"header": header, "pose": _pose_msg(arm.pose)})
                    force, torque = self.wrench(arm)
                    if arm.config.wrench_in == "tcp":  # as the configuration says the robot publishes it
                        force, torque = _rotation(arm.pose).inv().apply([force, torque])
                    self._publish(
                        arm.config.wrench_topic,
                        {"header": header, "wrench": {"force": _xyz(force), "torque": _xyz(torque)}},
                    )
                    if tick % STATE_EVERY == 0:
                        self._publish_fingers(arm)
            tick += 1
            time.sleep(TICK_WALL_S)

    def _header(self) -> dict:
        sec = int(self.t_s)
        return {"stamp": {"sec": sec, "nanosec": int(round((self.t_s - sec) * 1e9))}, "frame_id": "table"}

    def _publish_fingers(self, arm: _StandInArm) -> None:
        half = arm.width_m / 2
        self._publish(
            arm.config.gripper.state_topic,
            {"header": self._header(), "name": ["finger_joint1", "finger_joint2"], "position": [half, half]},
        )

    def _publish(self, topic: str, msg: dict) -> None:
        for ws in list(self._subscribers.get(topic, ())):
            self._send(ws, {"op": "publish", "topic": topic, "msg": msg})

    def _send(self, ws, message: dict) -> None:
        try:
            with self._send_locks.setdefault(ws, threading.Lock()):
                ws.send(json.dumps(message))
        except ConnectionClosed:
            for subscribers in self._subscribers.values():
                subscribers.discard(ws)

    # --- the rosbridge protocol ---

    def _handle(self, ws) -> None:
        try:
            for raw in ws:
                message = json.loads(raw)
                op = message.get("op")
                if op == "subscribe":
                    with self._lock:
                        self._subscribers.setdefault(message["topic"], set()).add(ws)
                elif op == "unsubscribe":
                    with self._lock:
                        self._subscribers.get(message["topic"], set()).discard(ws)
                elif op == "publish":
                    self._on_target(message["topic"], message["msg"])
                elif op == "send_action_goal":
                    self._on_goal(ws, message)
        except ConnectionClosed:
            pass

    def _on_target(self, topic: str, msg: dict) -> None:
        p, q = msg["pose"]["position"], msg["pose"]["orientation"]
        with self._lock:
            for arm in self.arms.values():
                if arm.config.target_pose_topic == topic:
                    arm.target = Pose(np.array([p["x"], p["y"], p["z"]]), np.array([q["w"], q["x"], q["y"], q["z"]]))

    def _on_goal(self, ws, message: dict) -> None:
        name, args = message["action"], message["args"]
        with self._lock:
            self.goals.append((name, args))
            if not self.answer_goals:
                return
            for arm in self.arms.values():
                gripper = arm.config.gripper
                if isinstance(gripper, FrankaGripper) and name == gripper.move_action:
                    arm.width_m, values = float(args["width"]), {"success": True, "error": ""}
                elif isinstance(gripper, FrankaGripper) and name == gripper.grasp_action:
                    arm.width_m = self.object_width_m or 0.0
                    epsilon = args["epsilon"]
                    within = -epsilon["inner"] <= arm.width_m - args["width"] <= epsilon["outer"]
                    values = {"success": within, "error": "" if within else "grasp failed: width out of epsilon"}
                elif not isinstance(gripper, FrankaGripper) and name == gripper.command_action:
                    asked = float(args["command"]["position"])
                    stalled = self.object_width_m is not None and asked < self.object_width_m
                    arm.width_m = self.object_width_m if stalled else asked
                    values = {"position": arm.width_m, "effort": 0.0, "stalled": stalled, "reached_goal": not stalled}
                else:
                    continue
                self._publish_fingers(arm)
                break
            else:
                values = None
        if values is None:
            self._send(
                ws,
                {
                    "op": "action_result",
                    "id": message["id"],
                    "action": name,
                    "values": {},
                    "status": 6,
                    "result": False,
                },
            )
        else:
            self._send(
                ws,
                {
                    "op": "action_result",
                    "id": message["id"],
                    "action": name,
                    "values": values,
                    "status": 4,
                    "result": True,
                },
            )


def _xyz(v: np.ndarray) -> dict:
    return {"x": float(v[0]), "y": float(v[1]), "z": float(v[2])}


def _pose_msg(pose: Pose) -> dict:
    w, x, y, z = pose.quat_wxyz.tolist()
    return {"position": _xyz(pose.position_m), "orientation": {"w": w, "x": x, "y": y, "z": z}}


def _rotation(pose: Pose) -> Rotation:
    w, x, y, z = pose.quat_wxyz
    return Rotation.from_quat([x, y, z, w])
