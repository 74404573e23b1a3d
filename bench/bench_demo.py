"""Where the time of `lemmo demo` goes: runs the command as a user would (a fresh process, the default options)
and reads each stage's wall time from the run's run.json; also times the executor's own work per F/T sample
(monitor + sandboxed condition) against a plain condition on the same push. Target: the demo in at most 5 min.
Writes bench/results/demo.json.
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from lemmo.conditions.builtin import ForceAbove
from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.planning.monitor import monitored

TARGET_S = 300.0
RESULTS = Path(__file__).parent / "results" / "demo.json"
LEMMO = Path(sys.executable).with_name("lemmo")


class _Stream:
    """A controller stand-in that evaluates a push condition on `n` F/T samples (what a real push does)."""

    robots = ("robot",)

    def __init__(self, n: int):
        self.n, self.i = n, 0
        self.force = np.linspace(0.0, 20.0, n)

    @property
    def perception(self):
        return self

    def time_s(self):
        return self.i * 0.002

    def resistance_force_n(self, robot=None):
        return float(self.force[min(self.i, self.n - 1)])

    def resistance_torque_nm(self, robot=None):
        return 0.0

    def push(self, robot, direction, until, force_limit_n, speed_m_s=0.01, max_distance_m=0.05, timeout_s=10.0):
        for self.i in range(self.n):  # noqa: B020 - the stand-in perception reads sample i
            until(self)


def per_sample_us(condition, wrapped: bool, n: int = 20_000) -> float:
    stream = _Stream(n)
    controller = monitored(stream) if wrapped else stream
    started = time.perf_counter()
    controller.push("robot", np.zeros(3), condition, 1e9)
    return (time.perf_counter() - started) / n * 1e6


def main() -> None:
    stateful = compile_condition(
        "def c(p, s):\n    f = p.resistance_force_n()\n    return s.dropped_from_peak('f', f, 0.5) and f < -100.0\n"
    )
    overhead = {
        "plain_condition_us": per_sample_us(ForceAbove(1e9), False),
        "monitored_sandboxed_condition_us": per_sample_us(stateful, True),
    }
    with tempfile.TemporaryDirectory() as runs:
        env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
        started = time.perf_counter()
        done = subprocess.run([str(LEMMO), "demo", "--runs", runs], env=env, capture_output=True, text=True)
        total = time.perf_counter() - started
        if done.returncode != 0:
            sys.exit(f"lemmo demo failed ({done.returncode}):\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}")
        (run,) = list(Path(runs).iterdir())
        summary = json.loads((run / "run.json").read_text())
    results = {
        "machine": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
        "load_average_at_end": os.getloadavg()[0],
        "demo_wall_s": round(total, 1),
        "target_s": TARGET_S,
        "stage_wall_s": summary["stage_wall_s"],
        "execution": summary["execution"],
        "outcome": summary["outcome"],
        "executor_per_sample": {k: round(v, 2) for k, v in overhead.items()},
    }
    RESULTS.parent.mkdir(exist_ok=True)
    RESULTS.write_text(json.dumps(results, indent=1) + "\n")
    print(
        f"lemmo demo: {total:.1f} s (target {TARGET_S:.0f} s); process start, imports and set-up: "
        f"{total - sum(summary['stage_wall_s'].values()):.1f} s"
    )
    for stage, seconds in summary["stage_wall_s"].items():
        print(f"  {stage:<8} {seconds:7.1f} s")
    print(
        f"executor per F/T sample: plain condition {overhead['plain_condition_us']:.2f} us, monitored sandboxed "
        f"condition {overhead['monitored_sandboxed_condition_us']:.2f} us"
    )


if __name__ == "__main__":
    main()
