"""What a robot may be commanded: the limits it declares (`RobotLimits`) and the one check of every command's numbers
against them, which every robot implementation runs before it acts (the simulator, `lemmo robot serve` through
the robot it serves, the ROS 2 arm).

A command with a number that is not finite, not positive where it must be, or over the robot's declared limit
(speed, force limit, torque limit, grasp force, width, timeout), a direction or axis that is zero or of the wrong
shape, or a quaternion that is not of unit length is refused with `CommandRefused`, naming the command, the field,
the value and the limit; the robot does not move. A target a move or a push would take the hand to outside the
robot's reach box is the action's `UNREACHABLE` result (the check returns its message). A pose a robot reports
that is not finite or not of unit length is `RobotFault` where it is read: never an action's success.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from lemmo.errors import LemmoError
from lemmo.scene.workspace import Box

if TYPE_CHECKING:
    from lemmo.geometry import Pose
    from lemmo.skills.motion import MotionSpec

QUAT_TOLERANCE = 1e-6
"""A quaternion is of unit length when its norm is within this of 1 (a pose normalised once, sent as JSON, is within
1e-15)."""


class CommandRefused(LemmoError, ValueError):
    """A command's number is not finite, out of its range or over the robot's declared limit: the robot did not act."""


class RobotFault(LemmoError):
    """The robot reported a pose that is not one (not finite, or its quaternion zero)."""


@dataclass(frozen=True)
class RobotLimits:
    """What one robot (one arm) declares it may be commanded. Every command's numbers are checked against these
    before the robot acts; a shipped task's plans command well inside them.

    Attributes:
        reach: what the TCP reaches, table frame (metres): a move or push that would end outside is UNREACHABLE.
        max_speed_m_s: fastest set-point speed of a move or push.
        max_turn_rad_s: fastest turn rate of a twist.
        max_force_n: highest force limit a push may be given.
        max_torque_nm: highest torque limit a twist may be given.
        max_grasp_force_n: highest grip force a grasp may ask for.
        max_width_m: widest opening a release may ask for.
        max_timeout_s: longest time budget of any action.
        press_margin_m: how far past `reach` a push's distance budget may end. A compliant hand pressed against a
            surface lags its set-point by force / stiffness, so a force-limited push onto a surface at the box's edge
            (the table) commands its set-point beyond it: at most `max_force_n` / the hand's stiffness.
    """

    reach: Box
    max_speed_m_s: float
    max_turn_rad_s: float
    max_force_n: float
    max_torque_nm: float
    max_grasp_force_n: float
    max_width_m: float
    max_timeout_s: float
    press_margin_m: float = 0.0

    def pressed_reach(self) -> Box:
        """`reach` widened by `press_margin_m` on every side: where a push's set-point may go."""
        m, box = self.press_margin_m, self.reach
        return Box((box.x_m[0] - m, box.x_m[1] + m), (box.y_m[0] - m, box.y_m[1] + m), (box.z_m[0] - m, box.z_m[1] + m))

    def check_move_to(self, robot: str, pose: Pose, speed_m_s: float, timeout_s: float) -> str | None:
        """Check a `move_to` before it runs.

        Args:
            robot: the acting robot.
            pose: the target (its position and quaternion as received: a served robot gets them off the wire).
            speed_m_s: the motion's speed.
            timeout_s: the time budget.

        Returns:
            The UNREACHABLE message when the target is outside `reach`, else None.

        Raises:
            CommandRefused: a number is not finite, the quaternion is not unit, or speed or timeout is out of range.
        """
        command = f"move_to {robot}"
        position = _vector(command, "position_m", pose.position_m, 3)
        quat = _vector(command, "quat_wxyz", pose.quat_wxyz, 4)
        with np.errstate(over="ignore"):  # a huge component's norm is inf: refused below
            norm = float(np.linalg.norm(quat))
        if abs(norm - 1.0) > QUAT_TOLERANCE:
            raise CommandRefused(
                f"{command}: quat_wxyz = {quat.tolist()} has norm {norm!r}, expected a unit quaternion "
                f"(within {QUAT_TOLERANCE})"
            )
        _positive(command, "speed_m_s", speed_m_s, self.max_speed_m_s)
        _positive(command, "timeout_s", timeout_s, self.max_timeout_s)
        if not self.reach.contains(position):
            return f"{robot}: {np.round(position, 3).tolist()} is outside {self.reach.describe()}"
        return None

    def check_grasp(self, robot: str, force_n: float, timeout_s: float) -> None:
        """Check a `grasp`: `force_n` in (0, max_grasp_force_n], `timeout_s` in (0, max_timeout_s].

        Raises:
            CommandRefused: naming the field, its value and the limit.
        """
        command = f"grasp {robot}"
        _positive(command, "force_n", force_n, self.max_grasp_force_n)
        _positive(command, "timeout_s", timeout_s, self.max_timeout_s)

    def check_release(self, robot: str, width_m: float, timeout_s: float) -> None:
        """Check a `release`: `width_m` in [0, max_width_m], `timeout_s` in (0, max_timeout_s].

        Raises:
            CommandRefused: naming the field, its value and the limit.
        """
        command = f"release {robot}"
        _within(command, "width_m", width_m, 0.0, self.max_width_m)
        _positive(command, "timeout_s", timeout_s, self.max_timeout_s)

    def check_numbers(self, spec: MotionSpec) -> None:
        """Check a guarded motion's limits against this robot's: speed, force (torque) limit, budget, timeout.

        Raises:
            CommandRefused: naming the motion, the field, its value and the limit.
        """
        command = f"{spec.kind} {', '.join(spec.robots)}"
        n = spec.limits
        if spec.twists:
            _within(command, "torque_limit_nm", n.torque_limit_nm, 0.0, self.max_torque_nm)
            _positive(command, "speed_rad_s", n.speed_rad_s, self.max_turn_rad_s)
            _within(command, "max_angle_rad", n.max_angle_rad, 0.0, math.inf)
        else:
            _within(command, "force_limit_n", n.force_limit_n, 0.0, self.max_force_n)
            _positive(command, "speed_m_s", n.speed_m_s, self.max_speed_m_s)
            _within(command, "max_distance_m", n.max_distance_m, 0.0, math.inf)
        _positive(command, "timeout_s", n.timeout_s, self.max_timeout_s)


def check_motion(spec: MotionSpec, arms: Mapping[str, tuple[RobotLimits, np.ndarray]]) -> str | None:
    """Check a guarded motion (push, push_together, twist) before it runs.

    Args:
        spec: the motion as asked for.
        arms: each acting robot's limits and where its set-point starts (table frame, metres).

    Returns:
        The UNREACHABLE message when a push's distance budget would end outside a hand's reach box (widened by its
        `press_margin_m`), else None.

    Raises:
        CommandRefused: a number is not finite or over a limit, a direction or axis is zero or of the wrong shape,
            or no robot or one robot twice is named.
    """
    command = f"{spec.kind} {', '.join(spec.robots)}"
    if not spec.robots or len(set(spec.robots)) != len(spec.robots):
        raise CommandRefused(f"{command}: robots = {list(spec.robots)}, expected one or more robots, none twice")
    for robot in spec.robots:
        arms[robot][0].check_numbers(spec)
    field = "axis" if spec.twists else "direction"
    direction = np.asarray(spec.direction, dtype=float) if _numeric(spec.direction) else None
    rows = 1 if spec.twists else len(spec.robots)
    if direction is None or direction.shape not in {(3,), (rows, 3)} or (spec.twists and direction.shape != (3,)):
        shape = "(3,)" if rows == 1 else f"(3,) or ({rows}, 3)"
        raise CommandRefused(f"{command}: {field} = {_shown(spec.direction)}, expected numbers of shape {shape}")
    with np.errstate(over="ignore"):  # a huge direction's norm is inf: it is finite, and normalised below
        norms = np.linalg.norm(direction.reshape(-1, 3), axis=1)
    if not np.isfinite(direction).all() or not np.isfinite(norms).all() or (norms < 1e-9).any():
        raise CommandRefused(f"{command}: {field} = {direction.tolist()}, expected a finite, non-zero vector")
    if spec.twists:
        return None
    units = spec.unit_directions()
    for robot, unit in zip(spec.robots, units, strict=True):
        limits, start = arms[robot]
        end = np.asarray(start, dtype=float) + spec.limits.max_distance_m * unit
        if not limits.pressed_reach().contains(end):
            return (
                f"{robot}: max_distance_m = {spec.limits.max_distance_m} along {np.round(unit, 3).tolist()} ends at "
                f"{np.round(end, 3).tolist()}, more than press_margin_m = {limits.press_margin_m} outside "
                f"{limits.reach.describe()}"
            )
    return None


def _numeric(value: object) -> bool:
    try:
        np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return False
    return True


def _shown(value: object) -> str:
    text = repr(value.tolist() if isinstance(value, np.ndarray) else value)
    return text if len(text) <= 80 else text[:77] + "..."


def _vector(command: str, field: str, value: object, size: int) -> np.ndarray:
    """`value` as `size` finite floats."""
    array = np.asarray(value, dtype=float) if _numeric(value) else None
    if array is None or array.shape != (size,) or not np.isfinite(array).all():
        raise CommandRefused(f"{command}: {field} = {_shown(value)}, expected {size} finite numbers")
    return array


def _number(command: str, field: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise CommandRefused(f"{command}: {field} = {_shown(value)}, expected a number")
    if not math.isfinite(value):
        raise CommandRefused(f"{command}: {field} = {value!r}, expected a finite number")
    return float(value)


def _positive(command: str, field: str, value: object, limit: float) -> None:
    """`value` in (0, limit]."""
    number = _number(command, field, value)
    if not 0.0 < number <= limit:
        raise CommandRefused(f"{command}: {field} = {number!r}, expected > 0 and at most the robot's limit {limit}")


def _within(command: str, field: str, value: object, low: float, high: float) -> None:
    """`value` in [low, high]."""
    number = _number(command, field, value)
    if not low <= number <= high:
        bound = f"at least {low}" if high == math.inf else f"in [{low}, {high}] (the robot's limit)"
        raise CommandRefused(f"{command}: {field} = {number!r}, expected {bound}")
