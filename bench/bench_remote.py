"""What a remote robot costs: the latency `--robot remote:HOST:PORT` adds per action on loopback (target: at most
5 ms), and how fast the robot side evaluates a success condition (target: keeps up with a 1 kHz F/T stream).

1. An instant robot (actions return at once; a push evaluates its condition on a given number of 1 kHz samples)
   is served by `lemmo.robots.remote.server.RobotServer` on 127.0.0.1 in another process. Each action is timed called
   directly and through the remote client; the difference is the added latency (request, condition sent as data
   and compiled through the sandbox again, the reply with the condition's samples).
2. The robot side's condition loop: the learned peak-then-drop insert condition inside the insert's gate, rebuilt
   from its wire form and run in the server's probe, on a 10 s 1 kHz stream: samples evaluated per wall second.
Prints a table and writes bench/results/remote.json.
"""

from __future__ import annotations

import json
import os
import platform
import time
from pathlib import Path

import numpy as np

from lemmo.conditions.builtin import Engaged
from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.conditions.wire import from_wire, to_wire
from lemmo.geometry import Pose
from lemmo.planning.monitor import ActionTrace, Probe
from lemmo.robots.remote.client import RemoteSession
from lemmo.robots.remote.server import RobotServer
from lemmo.skills.controller import ActionResult, Outcome
from lemmo.tasks.cap.scene import random_cap_scene

REPEATS = 200
TARGET_ADDED_MS = 5.0
FT_RATE_HZ = 1000.0
STREAM_S = 10.0
RESULTS = Path(__file__).parent / "results" / "remote.json"
LEARNED = """def is_inserted(p, s):
    f = p.resistance_force_n()
    return s.dropped_from_peak("f", f, 0.5)
"""


class InstantRobot:
    """A controller whose actions take no time; a push evaluates `until` on `samples` samples of a 1 kHz stream
    (a rising then falling force) and keeps the wall time of that loop."""

    robots = ("leader", "follower")

    def __init__(self, samples: int):
        self.samples = samples
        self.t_s = 0.0
        self.force = 0.0
        self.loop_s = 0.0
        self.evaluated = 0
        self.pose = Pose(np.array([0.5, 0.0, 0.2]))

    @property
    def perception(self):
        return self

    def time_s(self):
        return self.t_s

    def resistance_force_n(self, robot=None):
        return self.force

    def resistance_torque_nm(self, robot=None):
        return 0.0

    def is_grasped(self, robot=None):
        return True

    def gripper_width_m(self, robot=None):
        return 0.01

    def ee_pose(self, robot=None):
        return self.pose

    def move_to(self, robot, pose, speed_m_s=0.1, timeout_s=10.0):
        return ActionResult(Outcome.SUCCESS)

    def grasp(self, robot, force_n=20.0, timeout_s=3.0):
        return ActionResult(Outcome.SUCCESS)

    def release(self, robot, width_m=0.04, timeout_s=3.0):
        return ActionResult(Outcome.SUCCESS)

    def push(self, robot, direction, until, force_limit_n, speed_m_s=0.01, max_distance_m=0.05, timeout_s=10.0):
        started = time.perf_counter()
        outcome = Outcome.CONDITION_NEVER_MET
        for i in range(self.samples):
            self.t_s += 1.0 / FT_RATE_HZ
            self.force = 5.0 * np.sin(np.pi * i / max(self.samples, 1)) + 1.0  # rises to 6 N, falls back to 1 N
            if until(self):
                outcome = Outcome.SUCCESS
                break
            self.evaluated = i + 1
        self.loop_s = time.perf_counter() - started
        return ActionResult(outcome)

    def twist(self, robot, axis, until, torque_limit_nm, speed_rad_s=0.5, max_angle_rad=1.5, timeout_s=10.0):
        return self.push(robot, axis, until, torque_limit_nm)


class InstantSession:
    def __init__(self, robot):
        self.robot = robot

    def image(self):
        return None

    def outcome(self):
        return None

    def close(self):
        pass


def _gated():
    return Engaged(compile_condition(LEARNED, "is_inserted"), engage_n=0.8, bump_m=0.0005)


def _watched() -> Probe:
    """The condition as the executor hands it to a controller: in its monitor's probe."""
    return Probe(_gated(), ActionTrace("push", ("leader",), 0.0))


def _timed(call) -> list[float]:
    times = []
    for _ in range(REPEATS):
        started = time.perf_counter()
        call()
        times.append((time.perf_counter() - started) * 1000.0)
    return times


def _serve(port: int, ready) -> None:
    """The robot's computer: the instant robot served on loopback (its push's sample count set by `samples`)."""
    served = InstantRobot(samples=0)

    class Sized(InstantSession):
        def __init__(self, scene, seed):
            super().__init__(served)
            served.samples = seed  # the bench opens a session per sample count, the count as its seed

    server = RobotServer(Sized, "instant", port, "127.0.0.1", 1.0)
    ready.set()
    server.serve_forever()


def main() -> None:
    import multiprocessing
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    spawn = multiprocessing.get_context("spawn")
    ready = spawn.Event()
    server = spawn.Process(target=_serve, args=(port, ready), daemon=True)
    server.start()
    ready.wait(timeout=120)
    local = InstantRobot(samples=0)
    scene = random_cap_scene(3, roles=("inner",))
    up = np.array([0.0, 0.0, 1.0])
    pose = Pose(np.array([0.5, 0.0, 0.2]))
    rows = []
    for name, samples, act in [
        ("ee_pose (perception)", 0, lambda r: r.ee_pose("leader")),
        ("move_to", 0, lambda r: r.move_to("leader", pose)),
        ("grasp", 0, lambda r: r.grasp("leader")),
        ("push, gated learned condition, 1 sample", 1, lambda r: r.push("leader", up, _watched(), 30.0)),
        ("push, gated learned condition, 1000 samples", 1000, lambda r: r.push("leader", up, _watched(), 30.0)),
    ]:
        local.samples = samples
        session = RemoteSession("127.0.0.1", port, scene, seed=samples)
        direct = _timed(lambda: act(local))  # noqa: B023 - called within the iteration
        through = _timed(lambda: act(session.robot))  # noqa: B023
        session.close()
        added = np.median(through) - np.median(direct)
        rows.append(
            {
                "action": name,
                "local_median_ms": round(float(np.median(direct)), 3),
                "remote_median_ms": round(float(np.median(through)), 3),
                "remote_p95_ms": round(float(np.percentile(through, 95)), 3),
                "added_median_ms": round(float(added), 3),
                "added_min_ms": round(float(np.min(through) - np.min(direct)), 3),
            }
        )
    server.terminate()
    server.join(timeout=10)

    stream = InstantRobot(samples=int(STREAM_S * FT_RATE_HZ))
    never = Engaged(compile_condition("p.time_s() < 0.0", "never"), engage_n=0.8)  # evaluated on every sample
    rebuilt = from_wire(to_wire(never))
    probe = Probe(rebuilt, ActionTrace("push", ("leader",), 0.0))
    stream.push("leader", up, probe, 30.0)
    rate_hz = len(probe.trace.t_s) / stream.loop_s

    print("median wall ms per call (added: remote - local; min: the least of each, what the machine's load hides)")
    print(f"{'action':<46} {'local':>8} {'remote':>8} {'p95':>8} {'added':>8} {'added min':>10}")
    for r in rows:
        print(
            f"{r['action']:<46} {r['local_median_ms']:>8.3f} {r['remote_median_ms']:>8.3f} "
            f"{r['remote_p95_ms']:>8.3f} {r['added_median_ms']:>8.3f} {r['added_min_ms']:>10.3f}"
        )
    worst = max(r["added_median_ms"] for r in rows if r["action"] != "ee_pose (perception)")
    print(
        f"added latency per action: at most {worst:.2f} ms median (target <= {TARGET_ADDED_MS} ms); "
        f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs"
    )
    print(
        f"robot-side condition evaluation: {rate_hz:,.0f} samples per wall second "
        f"({rate_hz / FT_RATE_HZ:.0f}x a {FT_RATE_HZ:.0f} Hz F/T stream)"
    )
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(
        json.dumps(
            {
                "machine": platform.machine(),
                "python": platform.python_version(),
                "repeats": REPEATS,
                "load_average_1min": round(os.getloadavg()[0], 2),
                "cpus": os.cpu_count(),
                "actions": rows,
                "worst_added_median_ms": worst,
                "target_added_ms": TARGET_ADDED_MS,
                "robot_side_condition_rate_hz": round(rate_hz),
                "ft_rate_hz": FT_RATE_HZ,
            },
            indent=1,
        )
        + "\n"
    )
    print(f"wrote {RESULTS}")


if __name__ == "__main__":
    main()
