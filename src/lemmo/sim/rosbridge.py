"""The simulator as the robot behind a rosbridge: a scene's task world plays the robot side of a ros2 configuration
(`lemmo robot serve-rosbridge-sim`), so that `--robot ros2:CONFIG.yaml` can be tried, plan and all, with no robot
and no ROS install.

The world is the one `lemmo execute --robot sim` builds (`SimSession`). Each arm of the configuration is one of
its hands. A PoseStamped on an arm's `target_pose_topic` becomes its hand's impedance target (the control loop on
the robot's side, as on an FR3: a pose target, no velocity feed-forward). The physics steps in real time, or
`real_time_factor` times it (never faster: a step late is not made up in a burst), and on each wrist F/T sample
(500 Hz of simulated time) it publishes the arm's TCP pose (PoseStamped, `frame_id`) and the simulated sensor's
reading, noise and bias included, as WrenchStamped: the wrench the environment applies to the hand, in `frame_id`
(`wrench_in: pose_frame`) or the TCP's axes (`tcp`); pressing down on the table reads +z in the table frame. The
fingers' JointState follows at the state rate (100 Hz). Gripper goals move the simulated fingers and are answered
once the fingers have stopped: franka_msgs Move (position control to `width`), Grasp (squeeze with `force`; a
success when the width ends within `epsilon` of `width`), control_msgs GripperCommand (a `position` narrower than
the fingers with `max_effort` > 0 squeezes with it, anything else is position control).

The simulator checks what it is sent, as a robot's side would: a target that is not a pose (a field missing, a
number not finite, a quaternion not of unit length) or lies outside its arm's `reach` widened by `press_margin_m`,
and a gripper goal whose width, force or epsilon is missing, not finite or out of the configuration's `limits`, is
refused with a rosbridge `status` message to the client that sent it; nothing moves, and the simulation goes on.
"""

from __future__ import annotations

import math
import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from lemmo.geometry import Pose
from lemmo.robots.limits import QUAT_TOLERANCE, RobotLimits
from lemmo.robots.ros2.bridge_server import (
    GOAL_ABORTED,
    GOAL_CANCELED,
    ActionGoal,
    RosbridgeServer,
    header,
    joint_state,
    pose_msg,
    wrench_stamped,
)
from lemmo.robots.ros2.config import Arm, FrankaGripper, Ros2Config
from lemmo.scene.model import Scene
from lemmo.sim.robot import ImpedanceHand, quat_to_mat
from lemmo.sim.sim_robot import GRASP_SETTLE_M, GRASP_SETTLE_S, WIDTH_TOLERANCE_M
from lemmo.sim.world import Sample

MAX_LAG_S = 0.05  # the physics this far behind the wall clock gives up catching up (no burst of steps)
FINGER_JOINTS = ("finger_joint1", "finger_joint2")


@dataclass(frozen=True)
class _GripperGoal:
    """A gripper goal as received, its numbers checked: which arm, what kind, the width it goes to, the force it
    squeezes with (None: position control; a GripperCommand decides when it starts) and a grasp's epsilon."""

    goal: ActionGoal
    arm: str | None  # None: no gripper of the configuration has this action
    kind: str = ""  # "move", "grasp", "command"
    target_m: float = 0.0
    force_n: float | None = None
    epsilon_m: tuple[float, float] = (0.005, 0.005)


@dataclass
class _FingerGoal:
    """A gripper goal the fingers are carrying out."""

    goal: ActionGoal
    kind: str  # "move", "grasp", "command"
    target_width_m: float
    epsilon_m: tuple[float, float]
    widths_m: deque = field(default_factory=deque)


@dataclass
class _SimArm:
    config: Arm
    hand: ImpedanceHand
    limits: RobotLimits
    finger_goal: _FingerGoal | None = None


def match_arms(config: Ros2Config, hands: tuple[str, ...]) -> dict[str, str]:
    """Arm name -> the world's hand it is: by name when every arm is named as a hand, else in order when there are
    as many arms as hands."""
    names = [arm.name for arm in config.arms]
    if all(name in hands for name in names):
        return {name: name for name in names}
    if len(names) == len(hands) and not any(name in hands for name in names):
        return dict(zip(names, hands))
    from lemmo.robots import RobotError

    raise RobotError(
        f"the configuration's arms {names} do not match the simulated world's hands {list(hands)}: expected the "
        "arms named as the hands, or as many arms as hands (taken in order)"
    )


class SimRosbridge:
    """A rosbridge on `host`:`port` (0: a free port; `port` says which) in front of `scene`'s simulated world.

    `start()` begins the physics and the streams; `close()` stops both and cuts every link. `outcome()` is the
    world's truth about the scene's goals (the simulator's, never sent over the link).
    """

    def __init__(
        self,
        config: Ros2Config,
        scene: Scene,
        seed: int = 0,
        real_time_factor: float = 1.0,
        host: str = "127.0.0.1",
        port: int = 0,
        say: Callable[[str], None] | None = None,
    ):
        from lemmo.sim.session import SimSession

        try:
            import websockets  # noqa: F401
        except ImportError:
            from lemmo.robots import RobotError

            raise RobotError("a simulated rosbridge needs websockets: pip install 'lemmo[robot]'") from None
        if real_time_factor <= 0:
            raise ValueError(f"real_time_factor must be > 0, got {real_time_factor}")
        self.config = config
        self.real_time_factor = real_time_factor
        self.session = SimSession(scene, seed)
        self.world = self.session.world
        hands = match_arms(config, tuple(self.world.hands))
        self.arms = {
            arm.name: _SimArm(arm, self.world.hands[hands[arm.name]], config.limits.of(arm.reach))
            for arm in config.arms
        }
        self._by_hand = {hands[name]: arm for name, arm in self.arms.items()}
        self._by_target = {arm.config.target_pose_topic: arm for arm in self.arms.values()}
        self._say = say or (lambda message: None)
        self._targets: dict[str, tuple[np.ndarray, np.ndarray]] = {}  # arm -> (position, rotation) to apply
        self._goals: list[_GripperGoal] = []  # received, not yet started
        self._cancels: list[str] = []
        self._inbox = threading.Lock()  # targets, goals and cancels from the connection threads
        self._world_lock = threading.Lock()  # the physics thread steps under it; outcome() reads under it
        self._running = threading.Event()
        self._thread: threading.Thread | None = None
        self.error: BaseException | None = None  # what stopped the physics, if anything did
        self.targets_received = 0
        self.last_published: dict[str, dict] = {}  # topic -> its last message (for a test or a look)
        self._goal_window = max(1, int(round(GRASP_SETTLE_S / self.world.model.opt.timestep)))
        self.world.listeners.append(self._on_sample)
        try:
            self.server = RosbridgeServer(self, host, port)
        except OSError as err:
            from lemmo.robots import RobotError

            self.session.close()
            raise RobotError(f"a simulated rosbridge cannot listen on {host}:{port}: {err.strerror or err}") from None
        self.port = self.server.port

    # --- running ---

    def start(self) -> SimRosbridge:
        self._running.set()
        self.server.start()
        self._thread = threading.Thread(target=self._physics, daemon=True, name="sim-rosbridge physics")
        self._thread.start()
        return self

    def close(self) -> None:
        """Stop the physics and the streams, and cut every link."""
        self._running.clear()
        if self._thread is not None:
            self._thread.join(timeout=10)
        self.server.close()
        self.session.close()

    def __enter__(self) -> SimRosbridge:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()

    def wait(self, timeout_s: float) -> bool:
        """Wait up to `timeout_s` for the physics to stop (False while it runs)."""
        if self._thread is None:
            return True
        self._thread.join(timeout_s)
        return not self._thread.is_alive()

    @property
    def t_s(self) -> float:
        return self.world.t_s

    def outcome(self):
        """The simulated world's truth about the scene's goals now (`TaskOutcome`)."""
        with self._world_lock:
            return self.session.outcome()

    def _physics(self) -> None:
        wall0, sim0 = time.monotonic(), self.world.t_s
        try:
            while self._running.is_set():
                with self._world_lock:
                    self._take_inbox()
                    self.world.step()  # its samples are published by _on_sample
                    for arm in self.arms.values():
                        self._advance_fingers(arm)
                ahead_s = (self.world.t_s - sim0) / self.real_time_factor - (time.monotonic() - wall0)
                if ahead_s > 0.002:
                    time.sleep(ahead_s)
                elif ahead_s < -MAX_LAG_S:
                    wall0, sim0 = time.monotonic(), self.world.t_s
        except Exception as err:  # a diverged simulation: the streams stop, as a robot's would on a fault
            self.error = err
            self._say(f"the simulation stopped: {type(err).__name__}: {err}")
            self._running.clear()
            self.server.close()

    # --- the streams ---

    def _on_sample(self, sample: Sample) -> None:
        kind, _, hand = sample.stream.partition("/")
        arm = self._by_hand.get(hand)
        if arm is None:
            return
        if kind == "wrench":
            config, data = arm.config, self.world.data
            self._publish(
                config.pose_topic,
                {"header": header(sample.t_s, self.config.frame_id), "pose": pose_msg(arm.hand.pose(data))},
            )
            reading = np.asarray(sample.fields["wrench"])  # the load on the tool, in the sensor's (= the hand's) axes
            force_n, torque_nm = reading[:3], reading[3:]
            frame = f"{config.name}_tcp"
            if config.wrench_in == "pose_frame":
                rotation = arm.hand.tcp_rotation(data)
                force_n, torque_nm, frame = rotation @ force_n, rotation @ torque_nm, self.config.frame_id
            self._publish(config.wrench_topic, wrench_stamped(sample.t_s, frame, force_n, torque_nm))
        elif kind == "gripper":
            positions = self.world.data.qpos[arm.hand.ids.finger_qpos]
            names = [f"{arm.config.name}_{joint}" for joint in FINGER_JOINTS]
            self._publish(arm.config.gripper.state_topic, joint_state(sample.t_s, names, list(positions)))

    def _publish(self, topic: str, msg: dict) -> None:
        self.last_published[topic] = msg
        self.server.publish(topic, msg)

    # --- what the rosbridge server hands over (connection threads) ---

    def on_publish(self, topic: str, msg: dict) -> None:
        arm = self._by_target.get(topic)
        if arm is None:
            return
        frame_id = msg.get("header", {}).get("frame_id", "")
        if frame_id != self.config.frame_id:
            self._say(f"{topic}: a target in frame '{frame_id}' ignored (expected '{self.config.frame_id}')")
            return
        pose = self._target(topic, arm, msg)
        with self._inbox:
            self._targets[arm.config.name] = (
                pose.position_m,
                quat_to_mat(pose.quat_wxyz / np.linalg.norm(pose.quat_wxyz)),
            )
            self.targets_received += 1

    def _target(self, topic: str, arm: _SimArm, msg: dict):
        """The target pose of `msg`; ValueError when it is not a pose of finite numbers and a unit quaternion, or lies
        outside the arm's reach widened by its press margin (where the ros2 robot sends targets: its hand, a move's
        line, a push's set-point)."""
        orientation = msg["pose"]["orientation"]
        quat = np.array([_finite(orientation, k, topic) for k in "wxyz"])
        with np.errstate(over="ignore"):  # a huge component's norm is inf: refused below
            norm = float(np.linalg.norm(quat))
        if abs(norm - 1.0) > QUAT_TOLERANCE:
            raise ValueError(f"{topic}: orientation of norm {norm!r}, expected a unit quaternion")
        position = msg["pose"]["position"]
        pose = Pose(np.array([_finite(position, k, topic) for k in "xyz"]), quat)
        reach = arm.limits.pressed_reach()
        if not reach.contains(pose.position_m):
            raise ValueError(
                f"{topic}: position {np.round(pose.position_m, 3).tolist()} is outside {reach.describe()} "
                f"({arm.config.name}'s reach with its press margin)"
            )
        return pose

    def on_goal(self, goal: ActionGoal) -> None:
        parsed = self._gripper_goal(goal)
        with self._inbox:
            self._goals.append(parsed)

    def _gripper_goal(self, goal: ActionGoal) -> _GripperGoal:
        """`goal` with its numbers checked; ValueError naming the action, the field and what was expected."""
        args = goal.args
        for arm in self.arms.values():
            gripper, limits, name = arm.config.gripper, arm.limits, goal.action
            if isinstance(gripper, FrankaGripper) and name == gripper.move_action:
                return _GripperGoal(goal, arm.config.name, "move", _width(args, "width", name, limits))
            if isinstance(gripper, FrankaGripper) and name == gripper.grasp_action:
                epsilon = _field(args, "epsilon", name, dict) if "epsilon" in args else {"inner": 0.005, "outer": 0.005}
                inner, outer = (_finite(epsilon, k, f"{name} epsilon") for k in ("inner", "outer"))
                if min(inner, outer) < 0.0:
                    raise ValueError(f"{name}: epsilon = {epsilon}, expected inner and outer >= 0 m")
                force_n = _finite(args, "force", name)
                if not 0.0 < force_n <= limits.max_grasp_force_n:
                    raise ValueError(f"{name}: force = {force_n!r}, expected in (0, {limits.max_grasp_force_n}] N")
                target_m = _width(args, "width", name, limits)
                return _GripperGoal(goal, arm.config.name, "grasp", target_m, force_n, (inner, outer))
            if not isinstance(gripper, FrankaGripper) and name == gripper.command_action:
                command = _field(args, "command", name, dict)
                target_m = _width(command, "position", name, limits)
                effort_n = _finite(command, "max_effort", name) if "max_effort" in command else 0.0
                if not 0.0 <= effort_n <= limits.max_grasp_force_n:
                    raise ValueError(
                        f"{name}: max_effort = {effort_n!r}, expected in [0, {limits.max_grasp_force_n}] N"
                    )
                return _GripperGoal(goal, arm.config.name, "command", target_m, effort_n)
        return _GripperGoal(goal, None)

    def on_cancel(self, goal_id: str, action: str) -> None:
        with self._inbox:
            self._cancels.append(goal_id)

    # --- the physics thread's side ---

    def _take_inbox(self) -> None:
        with self._inbox:
            targets, self._targets = self._targets, {}
            goals, self._goals = self._goals, []
            cancels, self._cancels = self._cancels, []
        for name, (position_m, rotation) in targets.items():
            command = self.arms[name].hand.command
            command.position_m, command.rotation, command.velocity_m_s = position_m, rotation, np.zeros(3)
        for goal in goals:
            self._start_goal(goal)
        for goal_id in cancels:
            for arm in self.arms.values():
                if arm.finger_goal is not None and arm.finger_goal.goal.id == goal_id:
                    self.server.answer(arm.finger_goal.goal, {}, GOAL_CANCELED)
                    arm.finger_goal = None

    def _start_goal(self, parsed: _GripperGoal) -> None:
        goal = parsed.goal
        if parsed.arm is None:
            self._say(f"{goal.action}: no gripper of the configuration has this action: goal aborted")
            self.server.answer(goal, {}, GOAL_ABORTED)
            return
        arm = self.arms[parsed.arm]
        command, target_m = arm.hand.command, parsed.target_m
        width_m = arm.hand.width_m(self.world.data)
        if parsed.kind == "move":
            command.grasp_force_n, command.width_m = None, target_m
        elif parsed.kind == "grasp":
            command.grasp_force_n = parsed.force_n
        elif parsed.force_n > 0 and target_m < width_m:
            command.grasp_force_n = parsed.force_n
        else:
            command.grasp_force_n, command.width_m = None, target_m
        if arm.finger_goal is not None:  # a new goal preempts the running one
            self.server.answer(arm.finger_goal.goal, {}, GOAL_ABORTED)
        window = deque([width_m], maxlen=self._goal_window + 1)
        arm.finger_goal = _FingerGoal(goal, parsed.kind, target_m, parsed.epsilon_m, window)

    def _advance_fingers(self, arm: _SimArm) -> None:
        """End a gripper goal once its fingers have arrived (position control) or stopped."""
        running = arm.finger_goal
        if running is None:
            return
        hand = arm.hand
        width_m = hand.width_m(self.world.data)
        running.widths_m.append(width_m)
        still = len(running.widths_m) > self._goal_window and abs(width_m - running.widths_m[0]) < GRASP_SETTLE_M
        squeezing = hand.command.grasp_force_n is not None
        arrived = (
            not squeezing and abs(width_m - min(running.target_width_m, hand.spec.max_width_m)) < WIDTH_TOLERANCE_M
        )
        if not (arrived or still):
            return
        goal = running.goal
        if running.kind == "move":
            error = (
                ""
                if arrived
                else f"the fingers stopped at {width_m * 1000:.1f} mm, not {running.target_width_m * 1000:.1f} mm"
            )
            values = {"success": arrived, "error": error}
        elif running.kind == "grasp":
            inner_m, outer_m = running.epsilon_m
            within = -inner_m <= width_m - running.target_width_m <= outer_m
            error = (
                ""
                if within
                else f"grasp failed: the fingers stopped at {width_m * 1000:.1f} mm, outside width ± epsilon"
            )
            values = {"success": within, "error": error}
        else:
            reached = abs(width_m - running.target_width_m) < WIDTH_TOLERANCE_M
            effort_n = hand.command.grasp_force_n or 0.0
            values = {"position": width_m, "effort": effort_n, "stalled": not reached, "reached_goal": reached}
        arm.finger_goal = None
        self.server.answer(goal, values)


def _field(values: object, key: str, action: str, kind: type) -> object:
    if not isinstance(values, dict) or key not in values:
        raise ValueError(f"{action}: {key} is missing")
    value = values[key]
    if kind is float and (isinstance(value, bool) or not isinstance(value, int | float)):
        raise ValueError(f"{action}: {key} = {str(value)[:40]!r}, expected a number")
    if kind is dict and not isinstance(value, dict):
        raise ValueError(f"{action}: {key} = {str(value)[:40]!r}, expected an object")
    return value


def _finite(values: object, key: str, action: str) -> float:
    value = float(_field(values, key, action, float))
    if not math.isfinite(value):
        raise ValueError(f"{action}: {key} = {value!r}, expected a finite number")
    return value


def _width(values: object, key: str, action: str, limits: RobotLimits) -> float:
    value = _finite(values, key, action)
    if not 0.0 <= value <= limits.max_width_m:
        raise ValueError(f"{action}: {key} = {value!r}, expected in [0, {limits.max_width_m}] m")
    return value
