"""One guarded-motion engine: a `MotionSpec` says what to do, `run_motion` does it on any robot's `MotionDriver`.

A guarded motion (push, push together, twist) advances a set-point every control step and, on every wrist F/T
sample, checks in this order: a grasp lost, the success condition, the force (torque) limit, the distance (angle)
budget and the time budget; the first that holds ends it. A robot supplies only what differs between robots
(`MotionDriver`: its clock, advancing its set-point, its next sample, holding still); `GuardedMotions` turns the
`RobotController` calls into specs, so a robot writes none of the signatures again.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np

from lemmo.skills.controller import ActionResult, Condition, Outcome, Perception, RobotController

MotionKind = Literal["push", "push_together", "twist"]


@dataclass(frozen=True)
class MotionLimits:
    """How fast, how far, how hard and how long a guarded motion may go: a push's fields or a twist's.

    Attributes:
        timeout_s: the time budget on the robot's clock.
        force_limit_n: a push's limit on each robot's resistance force.
        speed_m_s: a push's set-point speed.
        max_distance_m: a push's distance budget.
        torque_limit_nm: a twist's limit on the resistance torque.
        speed_rad_s: a twist's set-point turn rate.
        max_angle_rad: a twist's angle budget.
    """

    timeout_s: float
    force_limit_n: float | None = None
    speed_m_s: float | None = None
    max_distance_m: float | None = None
    torque_limit_nm: float | None = None
    speed_rad_s: float | None = None
    max_angle_rad: float | None = None


@dataclass(frozen=True)
class MotionSpec:
    """A guarded motion, as the `RobotController` call that asked for it.

    A push moves each robot's set-point along `direction` (table frame; one vector for all robots, or one row per
    robot) at `limits.speed_m_s` for at most `limits.max_distance_m`, stopping when a robot's resistance reaches
    `limits.force_limit_n`. A twist turns the one robot's set-point about `direction` (the axis, table frame, right
    hand, through the TCP) at `limits.speed_rad_s` for at most `limits.max_angle_rad`, stopping at
    `limits.torque_limit_nm`. Either stops on the first F/T sample where `until` holds, and after
    `limits.timeout_s`. `direction` is kept as given (not normalised): the robot normalises it once, as its motion
    starts. Every number is kept as given too (the messages write them so).

    Attributes:
        kind: "push" (one robot), "push_together" (several, moving alike) or "twist".
        robots: the acting robots; the first is the condition's current robot.
        direction: push direction(s) or twist axis, table frame, any non-zero length.
        until: the success condition, evaluated on every F/T sample.
        limits: speed, budgets and limits.
    """

    kind: MotionKind
    robots: tuple[str, ...]
    direction: np.ndarray
    until: Condition
    limits: MotionLimits

    @property
    def twists(self) -> bool:
        """Whether the motion is a twist (else a push)."""
        return self.kind == "twist"

    def unit_directions(self) -> np.ndarray:
        """One unit vector per robot, (len(robots), 3); ValueError for a zero direction or axis."""
        if self.twists:
            axis = np.asarray(self.direction, dtype=float)
            if np.linalg.norm(axis) < 1e-9:
                raise ValueError(f"axis must be non-zero, got {self.direction}")
            return (axis / np.linalg.norm(axis))[None, :]
        dirs = np.broadcast_to(np.asarray(self.direction, dtype=float), (len(self.robots), 3)).copy()
        norms = np.linalg.norm(dirs, axis=1)
        if (norms < 1e-9).any():
            raise ValueError(f"direction must be non-zero, got {self.direction}")
        dirs /= norms[:, None]
        return dirs

    def perform(self, controller: RobotController) -> ActionResult:
        """This motion as the `controller`'s own push, push_together or twist call (for a controller that is not
        a `GuardedMotions`, e.g. one a server wraps).

        Args:
            controller: the controller that runs the call.

        Returns:
            The call's result.
        """
        n = self.limits
        if self.kind == "twist":
            return controller.twist(
                self.robots[0],
                self.direction,
                self.until,
                n.torque_limit_nm,
                n.speed_rad_s,
                n.max_angle_rad,
                n.timeout_s,
            )
        limits = (n.force_limit_n, n.speed_m_s, n.max_distance_m, n.timeout_s)
        if self.kind == "push":
            return controller.push(self.robots[0], self.direction, self.until, *limits)
        return controller.push_together(self.robots, self.direction, self.until, *limits)


class MotionDriver(Protocol):
    """What a robot supplies for `run_motion`: its clock, its set-point, its samples. Every method is called from
    the thread running the motion.

    Attributes:
        perception: what the condition is evaluated on and the result's resistance is read from.
        timeout_margin_s: added to the elapsed time (read before the control step) when it is compared with
            `timeout_s`: a simulator's physics step, so that the step just taken counts; 0 for a robot whose
            clock is its samples' stamps.
    """

    perception: Perception
    timeout_margin_s: float

    def begin(self, spec: MotionSpec, directions: np.ndarray) -> float:
        """Start the motion: tare the wrench against `directions` and remember where each set-point starts.

        Args:
            spec: the motion.
            directions: one unit vector per robot of `spec.robots` (the axis, for a twist).

        Returns:
            The robot's clock at the start (s), which durations and elapsed times are measured from.
        """
        ...

    def clock_s(self) -> float:
        """The robot's clock for the next set-point (s): now, or, for a robot clocked by its F/T, the stamp of
        the next sample once it has come.

        Raises:
            MotionStopped: `stop()` was asked for (the hands hold where they are).
        """
        ...

    def advance(self, progress: float) -> None:
        """Command the set-point `progress` along the motion, from where it started.

        Args:
            progress: metres along each robot's direction (a push) or radians about the axis (a twist).
        """
        ...

    def next_sample(self) -> bool:
        """Run the robot to its next control step; True when it brought a new F/T sample (the guards are checked
        on it), False when the loop goes on to the next set-point without a check.

        Raises:
            MotionStopped: `stop()` was asked for (the hands hold where they are).
        """
        ...

    def grasp_lost(self) -> str | None:
        """The first acting robot whose grasped object slipped out of its fingers, or None."""
        ...

    def end(self, outcome: Outcome) -> None:
        """The motion ended with `outcome` (its result already read): stop commanding motion, and after a force or
        torque limit hold each hand where it is.

        Args:
            outcome: how the motion ended.
        """
        ...


def run_motion(spec: MotionSpec, driver: MotionDriver) -> ActionResult:
    """Run `spec` on `driver`: advance, sample, check the guards on each sample, end.

    Args:
        spec: the motion.
        driver: the robot's part.

    Returns:
        The ActionResult of the first guard that held (its duration and resistance read when it held; `extra`
        the distance travelled, `distance_m`, or the angle turned, `angle_rad`).

    Raises:
        ValueError: a zero direction or axis.
        MotionStopped: the driver was stopped from outside.
    """
    directions = spec.unit_directions()
    t0 = driver.begin(spec, directions)
    perception = driver.perception
    limits = spec.limits
    speed, budget = (
        (limits.speed_rad_s, limits.max_angle_rad) if spec.twists else (limits.speed_m_s, limits.max_distance_m)
    )
    key = "angle_rad" if spec.twists else "distance_m"
    while True:
        elapsed = driver.clock_s() - t0
        progress = min(elapsed * speed, budget)
        driver.advance(progress)
        if not driver.next_sample():
            continue
        if (lost := driver.grasp_lost()) is not None:
            return _end(driver, spec, t0, Outcome.GRASP_LOST, f"{lost}: the object slipped out of the hand")
        if spec.until(perception):
            return _end(driver, spec, t0, Outcome.SUCCESS, "", **{key: progress})
        if (limited := _limit_reached(spec, perception)) is not None:
            outcome, message = limited
            return _end(driver, spec, t0, outcome, message, **{key: progress})
        if progress >= budget:
            return _end(driver, spec, t0, Outcome.CONDITION_NEVER_MET, _budget_spent(spec), **{key: progress})
        if elapsed + driver.timeout_margin_s > limits.timeout_s:
            message = f"condition not met in {limits.timeout_s} s"
            return _end(driver, spec, t0, Outcome.TIMEOUT, message, **{key: progress})


def _limit_reached(spec: MotionSpec, perception: Perception) -> tuple[Outcome, str] | None:
    """The torque limit of a twist, or the first robot of a push whose resistance reached the force limit."""
    if spec.twists:
        robot, limit = spec.robots[0], spec.limits.torque_limit_nm
        tau = perception.resistance_torque_nm(robot)
        if tau >= limit:
            return Outcome.TORQUE_LIMIT, f"{robot}: resistance torque {tau:.2f} N*m reached the limit {limit} N*m"
        return None
    limit = spec.limits.force_limit_n
    for name in spec.robots:
        f_r = perception.resistance_force_n(name)
        if f_r >= limit:
            return Outcome.FORCE_LIMIT, f"{name}: resistance {f_r:.1f} N reached the limit {limit} N"
    return None


def _budget_spent(spec: MotionSpec) -> str:
    if spec.twists:
        return f"turned {spec.limits.max_angle_rad:.2f} rad without the condition"
    return f"moved {spec.limits.max_distance_m * 1000:.0f} mm without the condition"


def _end(driver: MotionDriver, spec: MotionSpec, t0: float, outcome: Outcome, message: str, **extra) -> ActionResult:
    """The result, read on the sample that ended the motion, then the driver told to end it."""
    perception, robot = driver.perception, spec.robots[0]
    result = ActionResult(
        outcome=outcome,
        message=message,
        duration_s=perception.time_s() - t0,
        resistance_force_n=perception.resistance_force_n(robot),
        resistance_torque_nm=perception.resistance_torque_nm(robot),
        extra=extra,
    )
    driver.end(outcome)
    return result


class GuardedMotions:
    """The guarded actions of `RobotController` (push, twist) as `MotionSpec`s handed to `guarded`: a robot that
    derives from it implements `guarded` (usually `run_motion` on its driver) and writes no signature again."""

    def guarded(self, spec: MotionSpec) -> ActionResult:
        """Run one guarded motion.

        Args:
            spec: the motion.

        Returns:
            How it ended.
        """
        raise NotImplementedError(f"{type(self).__name__} runs no guarded motion")

    def push(
        self,
        robot: str,
        direction: np.ndarray,
        until: Condition,
        force_limit_n: float,
        speed_m_s: float = 0.01,
        max_distance_m: float = 0.05,
        timeout_s: float = 10.0,
    ) -> ActionResult:
        """Move along `direction` until `until` holds (checked at every F/T sample), stopping at `force_limit_n`.

        `lemmo.skills.controller.RobotController.push` as a `MotionSpec` run by `guarded`: the arguments and the
        result are as there.

        Raises:
            ValueError: a zero direction.
        """
        return self.guarded(
            _push_spec("push", (robot,), direction, until, force_limit_n, speed_m_s, max_distance_m, timeout_s)
        )

    def twist(
        self,
        robot: str,
        axis: np.ndarray,
        until: Condition,
        torque_limit_nm: float,
        speed_rad_s: float = 0.5,
        max_angle_rad: float = 1.5,
        timeout_s: float = 10.0,
    ) -> ActionResult:
        """Rotate the TCP about `axis` (table frame, through the TCP) until `until` holds, stopping at the limit.

        `lemmo.skills.controller.RobotController.twist` as a `MotionSpec` run by `guarded`: the arguments and the
        result are as there.

        Raises:
            ValueError: a zero axis.
        """
        return self.guarded(
            MotionSpec(
                "twist",
                (robot,),
                np.asarray(axis, dtype=float),
                until,
                MotionLimits(
                    timeout_s, torque_limit_nm=torque_limit_nm, speed_rad_s=speed_rad_s, max_angle_rad=max_angle_rad
                ),
            )
        )


class GuardedMotionsTogether(GuardedMotions):
    """`GuardedMotions` and `push_together` (the `PushesTogether` protocol)."""

    def push_together(
        self,
        robots: tuple[str, ...],
        direction: np.ndarray,
        until: Condition,
        force_limit_n: float,
        speed_m_s: float = 0.01,
        max_distance_m: float = 0.05,
        timeout_s: float = 10.0,
    ) -> ActionResult:
        """`push` with several robots moving together (e.g. both hands inserting a stretched cable).

        `lemmo.skills.controller.PushesTogether.push_together` as a `MotionSpec` run by `guarded`: the arguments
        and the result are as there.

        Raises:
            ValueError: a zero direction.
        """
        return self.guarded(
            _push_spec(
                "push_together", tuple(robots), direction, until, force_limit_n, speed_m_s, max_distance_m, timeout_s
            )
        )


def _push_spec(kind: MotionKind, robots, direction, until, force_limit_n, speed_m_s, max_distance_m, timeout_s):
    """The MotionSpec of a push or push_together call."""
    return MotionSpec(
        kind,
        robots,
        np.asarray(direction, dtype=float),
        until,
        MotionLimits(timeout_s, force_limit_n=force_limit_n, speed_m_s=speed_m_s, max_distance_m=max_distance_m),
    )
