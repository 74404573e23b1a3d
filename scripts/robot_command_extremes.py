"""Run a lemmo command with every simulated robot command recorded against the robot's declared limits
(`lemmo.robots.limits`, `lemmo.sim.sim_robot.LIMITS`): the extremes of each command's numbers, each push's
distance-budget end, and every command the limits answered UNREACHABLE or refused.

    python scripts/robot_command_extremes.py OUT.json demo --task peg --no-video   # any lemmo command after OUT

Nothing is changed in what runs: the checks run as they always do, their inputs are only noted. A shipped task's
demonstration and execution are within the limits when OUT.json's `refused` and `unreachable` are empty.
"""

from __future__ import annotations

import atexit
import json
import sys

import numpy as np

import lemmo.robots.limits as limits
import lemmo.sim.sim_robot as sim_robot

EXTREMES: dict[str, list[float]] = {}
UNREACHABLE: list[str] = []
REFUSED: list[str] = []
MOTION_FIELDS = ("timeout_s", "force_limit_n", "speed_m_s", "max_distance_m", "torque_limit_nm", "speed_rad_s")


def _note(key: str, value: object) -> None:
    if isinstance(value, int | float) and not isinstance(value, bool):
        low, high = EXTREMES.get(key, [np.inf, -np.inf])
        EXTREMES[key] = [min(low, float(value)), max(high, float(value))]


def _recorded(check, name: str):
    def run(*args):
        try:
            answer = check(*args)
        except limits.CommandRefused as err:
            REFUSED.append(str(err))
            raise
        if answer is not None:
            UNREACHABLE.append(f"{name}: {answer}")
        return answer

    return run


def _move_to(self, robot, pose, speed_m_s, timeout_s):
    _note("move_to.speed_m_s", speed_m_s)
    _note("move_to.timeout_s", timeout_s)
    for axis, value in zip("xyz", pose.position_m):
        _note(f"move_to.{axis}_m", value)
    return _recorded(_CHECKS["move_to"], "move_to")(self, robot, pose, speed_m_s, timeout_s)


def _grasp(self, robot, force_n, timeout_s):
    _note("grasp.force_n", force_n)
    _note("grasp.timeout_s", timeout_s)
    return _recorded(_CHECKS["grasp"], "grasp")(self, robot, force_n, timeout_s)


def _release(self, robot, width_m, timeout_s):
    _note("release.width_m", width_m)
    _note("release.timeout_s", timeout_s)
    return _recorded(_CHECKS["release"], "release")(self, robot, width_m, timeout_s)


def _motion(spec, arms):
    for field in MOTION_FIELDS:
        _note(f"{spec.kind}.{field}", getattr(spec.limits, field))
    if not spec.twists:
        for robot, unit in zip(spec.robots, spec.unit_directions()):
            end = np.asarray(arms[robot][1]) + spec.limits.max_distance_m * unit
            for axis, value in zip("xyz", end):
                _note(f"{spec.kind}.end_{axis}_m", value)
    return _recorded(_CHECKS["motion"], spec.kind)(spec, arms)


_CHECKS = {
    "move_to": limits.RobotLimits.check_move_to,
    "grasp": limits.RobotLimits.check_grasp,
    "release": limits.RobotLimits.check_release,
    "motion": limits.check_motion,
}


def main() -> None:
    out = sys.argv.pop(1)
    limits.RobotLimits.check_move_to = _move_to
    limits.RobotLimits.check_grasp = _grasp
    limits.RobotLimits.check_release = _release
    sim_robot.check_motion = _motion

    @atexit.register
    def write() -> None:
        with open(out, "w") as file:
            json.dump({"extremes": EXTREMES, "unreachable": UNREACHABLE, "refused": REFUSED}, file, indent=1)

    sys.argv[0] = "lemmo"
    from lemmo.cli.main import run

    run()


if __name__ == "__main__":
    main()
