"""The conformance suite a robot implementation runs against itself (`lemmo robot check NAME`).

Each check drives the robot through the `RobotController` a plan uses, with small motions from where each hand is
(2 cm up and back, a 1 cm push up, a 0.2 rad turn about the vertical), and compares what perception reports with
what was commanded: names, clock, units, the TCP frame of `object_skills.top_down`, the rate and the stop of the
success condition, the returns of failed actions, and that commands over any robot's limits are refused before
the hand moves (`lemmo.robots.limits`). A hand that holds something keeps it: its gripper and its
free-space resistance are not checked. Conditions are the sandboxed or built-in kinds, so a remote robot is
checked the same way (they travel). docs/robots.md lists what each check asserts.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np

from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.errors import LemmoError
from lemmo.geometry import Pose
from lemmo.planning.monitor import ActionTrace, Probe
from lemmo.registry import get_task
from lemmo.scene.model import Scene
from lemmo.skills.controller import Outcome, PushesTogether, RobotController
from lemmo.skills.object_skills import top_down

STEP_M = 0.02  # each hand moves this far up and back
PUSH_M = 0.01  # ... pushes this far up
FAR_M = 10.0  # a push this far up leaves any arm's reach: refused before it starts
TURN_RAD = 0.2  # ... and turns this much about the vertical
POSITION_TOLERANCE_M = 0.003  # a move ends this close to its target
ANGLE_TOLERANCE_RAD = 0.05
# a condition is evaluated on every F/T sample: the simulator's 500 Hz, a robot's 0.5-1 kHz
MIN_CONDITION_RATE_HZ = 250.0
FREE_RESISTANCE_N = 2.0  # a push through free air meets less than this (the wrench is tared at the action's start)
MAX_GRIPPER_WIDTH_M = 0.2
OPEN_WIDTH_M = 0.06
WIDTH_TOLERANCE_M = 0.005
NEVER = "p.time_s() < 0.0"  # a condition that does not hold (time runs forward from 0)
HOLDS_AFTER_S = 0.1
HOLDS_LATER = f"s.held('t', True, {HOLDS_AFTER_S}, p.time_s())"  # holds once it has been consulted this long
BROKEN = "p.resistance_force_n() / 0.0 > 1.0"  # raises on its first sample


@dataclass(frozen=True)
class CheckResult:
    """One check: its name, whether it passed, and what was measured (or why it failed)."""

    name: str
    passed: bool
    detail: str


class _Failed(Exception):
    pass


def _expect(holds: bool, problem: str) -> None:
    if not holds:
        raise _Failed(problem)


def _probe(kind: str, robots: tuple[str, ...], source: str, perception) -> Probe:
    return Probe(compile_condition(source, "check"), ActionTrace(kind, robots, perception.time_s()))


def _z_axis(pose: Pose) -> np.ndarray:
    w, x, y, z = pose.quat_wxyz
    return np.array([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])


def _x_axis(pose: Pose) -> np.ndarray:
    w, x, y, z = pose.quat_wxyz
    return np.array([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)])


class _Suite:
    def __init__(self, controller: RobotController, scene: Scene):
        self.c = controller
        self.p = controller.perception
        self.scene = scene
        self.robots = tuple(controller.robots)
        self.start = {r: self.p.ee_pose(r) for r in self.robots}
        self.holding = {r: bool(self.p.is_grasped(r)) for r in self.robots}

    def checks(self) -> Iterator[tuple[str, Callable[[], str]]]:
        yield "names", self.names
        yield "perception", self.perception
        yield "clock", self.clock
        yield "move_to", self.move_to
        yield "tcp_frame", self.tcp_frame
        yield "unreachable", self.unreachable
        yield "push", self.push
        yield "condition_rate", self.condition_rate
        yield "condition_stops", self.condition_stops
        yield "condition_error", self.condition_error
        yield "twist", self.twist
        yield "limits", self.limits
        yield "gripper", self.gripper
        if isinstance(self.c, PushesTogether):
            yield "push_together", self.push_together

    def names(self) -> str:
        _expect(len(self.robots) > 0 and len(set(self.robots)) == len(self.robots), f"robots {self.robots}")
        library = get_task(self.scene.task).library
        try:
            library(self.c, self.scene)
        except LemmoError as err:
            raise _Failed(str(err)) from None
        return f"robots {', '.join(self.robots)}; the {self.scene.task} skill library accepts them"

    def perception(self) -> str:
        for r in self.robots:
            for name in ("resistance_force_n", "resistance_torque_nm", "gripper_width_m"):
                value = getattr(self.p, name)(r)
                _expect(isinstance(value, float) and np.isfinite(value), f"{r}: {name} gave {value!r}")
            width = self.p.gripper_width_m(r)
            _expect(0.0 <= width <= MAX_GRIPPER_WIDTH_M, f"{r}: gripper width {width} m is not in metres")
            _expect(isinstance(self.p.is_grasped(r), bool), f"{r}: is_grasped is not a bool")
            pose = self.p.ee_pose(r)
            _expect(isinstance(pose, Pose), f"{r}: ee_pose is a {type(pose).__name__}, expected a Pose")
            _expect(float(np.abs(pose.position_m).max()) < 3.0, f"{r}: ee_pose {pose.position_m} is not in metres")
        return "floats in N, N*m and m, bools, poses in metres for every robot"

    def clock(self) -> str:
        t0 = self.p.time_s()
        _expect(isinstance(t0, float), f"time_s gave {t0!r}")
        r = self.robots[0]
        self.c.move_to(r, self._shifted(r, STEP_M / 4))
        t1 = self.p.time_s()
        self.c.move_to(r, self.start[r])
        _expect(t1 > t0, f"time_s did not advance over a move ({t0} -> {t1})")
        return f"advanced {t1 - t0:.3f} s over a 5 mm move"

    def _shifted(self, r: str, dz_m: float) -> Pose:
        pose = self.start[r]
        return Pose(pose.position_m + np.array([0.0, 0.0, dz_m]), pose.quat_wxyz)

    def move_to(self) -> str:
        errors = []
        for r in self.robots:
            for target in (self._shifted(r, STEP_M), self.start[r]):
                result = self.c.move_to(r, target, speed_m_s=0.05)
                _expect(
                    result.outcome is Outcome.SUCCESS, f"{r}: move_to returned {result.outcome.value}: {result.message}"
                )
                error = float(np.linalg.norm(self.p.ee_pose(r).position_m - target.position_m))
                _expect(error < POSITION_TOLERANCE_M, f"{r}: ended {error * 1000:.1f} mm from the target")
                errors.append(error)
        return f"2 cm up and back, at most {max(errors) * 1000:.2f} mm from each target"

    def tcp_frame(self) -> str:
        for r in self.robots:
            pose = top_down(self.start[r].position_m, 0.0)
            result = self.c.move_to(r, pose, speed_m_s=0.05)
            _expect(result.ok, f"{r}: move_to top_down returned {result.outcome.value}: {result.message}")
            got = self.p.ee_pose(r)
            _expect(
                float(_z_axis(got) @ np.array([0.0, 0.0, -1.0])) > np.cos(ANGLE_TOLERANCE_RAD),
                f"{r}: TCP z is {np.round(_z_axis(got), 3)}, not down",
            )
            _expect(
                float(_x_axis(got) @ np.array([0.0, 1.0, 0.0])) > np.cos(ANGLE_TOLERANCE_RAD),
                f"{r}: TCP x is {np.round(_x_axis(got), 3)}, not along table y at yaw 0",
            )
            self.c.move_to(r, self.start[r], speed_m_s=0.05)
        return "top_down(yaw 0): TCP z down the table's -z, x along table y"

    def unreachable(self) -> str:
        r = self.robots[0]
        far = Pose(np.array([10.0, 0.0, 0.2]), self.start[r].quat_wxyz)
        result = self.c.move_to(r, far)
        _expect(result.outcome is Outcome.UNREACHABLE, f"move_to 10 m away returned {result.outcome.value}")
        moved = float(np.linalg.norm(self.p.ee_pose(r).position_m - self.start[r].position_m))
        _expect(moved < POSITION_TOLERANCE_M, f"the hand moved {moved * 1000:.1f} mm towards it")
        return f"UNREACHABLE ({result.message})"

    def push(self) -> str:
        for r in self.robots:
            probe = _probe("push", (r,), NEVER, self.p)
            result = self.c.push(r, np.array([0.0, 0.0, 1.0]), probe, 20.0, 0.02, PUSH_M, 5.0)
            _expect(
                result.outcome is Outcome.CONDITION_NEVER_MET,
                f"{r}: push returned {result.outcome.value}: {result.message}",
            )
            rise = float(self.p.ee_pose(r).position_m[2] - self.start[r].position_m[2])
            _expect(
                abs(rise - PUSH_M) < POSITION_TOLERANCE_M,
                f"{r}: pushed {PUSH_M * 1000:.0f} mm up, rose {rise * 1000:.1f} mm",
            )
            if not self.holding[r]:
                peak = max(abs(f) for f in probe.trace.force_n)
                _expect(
                    peak < FREE_RESISTANCE_N,
                    f"{r}: resistance {peak:.2f} N in free air (is the wrench tared at the start?)",
                )
            self.c.move_to(r, self.start[r], speed_m_s=0.05)
        return f"{PUSH_M * 1000:.0f} mm up: CONDITION_NEVER_MET at the distance, resistance under {FREE_RESISTANCE_N} N in free air"

    def condition_rate(self) -> str:
        r = self.robots[0]
        probe = _probe("push", (r,), NEVER, self.p)
        self.c.push(r, np.array([0.0, 0.0, 1.0]), probe, 20.0, 0.02, PUSH_M, 5.0)
        t = probe.trace.t_s
        self.c.move_to(r, self.start[r], speed_m_s=0.05)
        _expect(len(t) > 2, f"the condition was evaluated {len(t)} times in a {PUSH_M * 1000:.0f} mm push")
        _expect(all(b > a for a, b in zip(t, t[1:])), "the condition saw time stand still or run back between samples")
        rate = (len(t) - 1) / (t[-1] - t[0])
        _expect(rate >= MIN_CONDITION_RATE_HZ, f"evaluated at {rate:.0f} Hz, less than {MIN_CONDITION_RATE_HZ:.0f} Hz")
        return f"evaluated at {rate:.0f} Hz of robot time ({len(t)} samples)"

    def condition_stops(self) -> str:
        r = self.robots[0]
        probe = _probe("push", (r,), HOLDS_LATER, self.p)
        result = self.c.push(r, np.array([0.0, 0.0, 1.0]), probe, 20.0, 0.02, 0.05, 5.0)
        self.c.move_to(r, self.start[r], speed_m_s=0.05)
        values = probe.trace.value
        _expect(result.outcome is Outcome.SUCCESS, f"push returned {result.outcome.value}: {result.message}")
        _expect(values and values[-1] and not any(values[:-1]), "the motion went on after the condition held")
        held_s = probe.trace.t_s[-1] - probe.trace.t_s[0]
        _expect(
            abs(held_s - HOLDS_AFTER_S) < 0.02,
            f"a condition that holds after {HOLDS_AFTER_S} s stopped the push after {held_s:.3f} s",
        )
        return f"SUCCESS on the sample the condition held ({held_s:.3f} s in), none evaluated after it"

    def condition_error(self) -> str:
        r = self.robots[0]
        probe = _probe("push", (r,), BROKEN, self.p)
        self.c.push(r, np.array([0.0, 0.0, 1.0]), probe, 20.0, 0.02, PUSH_M, 5.0)
        self.c.move_to(r, self.start[r], speed_m_s=0.05)
        _expect(probe.trace.error is not None, "a condition that raises was not reported")
        _expect(
            len(probe.trace.t_s) == 1,
            f"the motion went on for {len(probe.trace.t_s)} samples after the condition failed",
        )
        return "a failing condition stopped the push on its first sample"

    def twist(self) -> str:
        for r in self.robots:
            probe = _probe("twist", (r,), NEVER, self.p)
            result = self.c.twist(r, np.array([0.0, 0.0, 1.0]), probe, 5.0, 0.5, TURN_RAD, 5.0)
            _expect(
                result.outcome is Outcome.CONDITION_NEVER_MET,
                f"{r}: twist returned {result.outcome.value}: {result.message}",
            )
            before, after = _x_axis(self.start[r]), _x_axis(self.p.ee_pose(r))
            turned = float(np.arctan2(np.cross(before, after)[2], before @ after))
            _expect(
                abs(turned - TURN_RAD) < ANGLE_TOLERANCE_RAD,
                f"{r}: twisted {TURN_RAD} rad about +z, turned {turned:.3f} rad",
            )
            self.c.move_to(r, self.start[r], speed_m_s=0.05)
        return f"{TURN_RAD} rad about table +z (right hand): CONDITION_NEVER_MET at the angle"

    def limits(self) -> str:
        r = self.robots[0]
        try:
            self.c.grasp(r, float("nan"))
        except (LemmoError, ValueError) as err:
            refused = str(err)
        else:
            raise _Failed("a grasp with force_n = NaN was not refused")
        _expect("force_n" in refused, f"the refusal of a NaN grasp force does not name force_n: {refused}")
        probe = _probe("push", (r,), NEVER, self.p)
        result = self.c.push(r, np.array([0.0, 0.0, 1.0]), probe, 20.0, 0.02, FAR_M, 5.0)
        _expect(result.outcome is Outcome.UNREACHABLE, f"a push {FAR_M:.0f} m up returned {result.outcome.value}")
        moved = float(np.linalg.norm(self.p.ee_pose(r).position_m - self.start[r].position_m))
        _expect(moved < POSITION_TOLERANCE_M, f"the hand moved {moved * 1000:.1f} mm on refused commands")
        return f"a NaN grasp force refused ({refused}); a push {FAR_M:.0f} m up UNREACHABLE; the hand unmoved"

    def gripper(self) -> str:
        free = [r for r in self.robots if not self.holding[r]]
        for r in free:
            result = self.c.release(r, OPEN_WIDTH_M)
            _expect(result.ok, f"{r}: release returned {result.outcome.value}: {result.message}")
            width = self.p.gripper_width_m(r)
            _expect(
                abs(width - OPEN_WIDTH_M) < WIDTH_TOLERANCE_M,
                f"{r}: opened to {OPEN_WIDTH_M} m, width reads {width:.4f} m",
            )
            _expect(not self.p.is_grasped(r), f"{r}: is_grasped after release")
            result = self.c.grasp(r, 20.0)
            _expect(result.outcome is Outcome.GRASP_LOST, f"{r}: a grasp on nothing returned {result.outcome.value}")
            self.c.release(r, OPEN_WIDTH_M)
        held = [r for r in self.robots if self.holding[r]]
        return f"checked {', '.join(free) or 'no robot'}" + (
            f"; {', '.join(held)} holds something: not checked" if held else ""
        )

    def push_together(self) -> str:
        probe = _probe("push_together", self.robots, NEVER, self.p)
        result = self.c.push_together(self.robots, np.array([0.0, 0.0, 1.0]), probe, 20.0, 0.02, PUSH_M, 5.0)
        _expect(result.outcome is Outcome.CONDITION_NEVER_MET, f"returned {result.outcome.value}: {result.message}")
        for r in self.robots:
            rise = float(self.p.ee_pose(r).position_m[2] - self.start[r].position_m[2])
            _expect(abs(rise - PUSH_M) < POSITION_TOLERANCE_M, f"{r}: rose {rise * 1000:.1f} mm of {PUSH_M * 1000:.0f}")
            self.c.move_to(r, self.start[r], speed_m_s=0.05)
        return f"{', '.join(self.robots)} {PUSH_M * 1000:.0f} mm up together"


def run_checks(controller: RobotController, scene: Scene) -> list[CheckResult]:
    """Every check on `controller` (a session's robot in `scene`), in order; a check that raises fails."""
    suite = _Suite(controller, scene)
    results = []
    for name, check in suite.checks():
        try:
            results.append(CheckResult(name, True, check()))
        except _Failed as failed:
            results.append(CheckResult(name, False, str(failed)))
        except (LemmoError, ValueError, KeyError) as err:
            results.append(CheckResult(name, False, f"{type(err).__name__}: {err}"))
    return results
