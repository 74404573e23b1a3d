"""Simulation speed: physics with every sensor but the camera (real-time factor), and recording the default demo.

Run: .venv/bin/python bench/bench_sim.py [--skip-record]. Prints a table and writes bench/results/bench_sim.json.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from pathlib import Path

from lemmo.scene import default_scene_path, load_scene
from lemmo.sim.sim_robot import SimRobot
from lemmo.tasks.cable.demonstrator import record_cable
from lemmo.tasks.cable.world import CableWorld, world_spec
from lemmo.tasks.cap import world as cap_world
from lemmo.tasks.cap.demonstrator import record_cap

SIM_S = 5.0


def physics_realtime_factor(scene) -> float:
    """Simulated seconds per wall second, hands holding, F/T + state + pad loads (no images) published."""
    world = CableWorld(world_spec(scene)) if scene.task == "cable" else cap_world.CapWorld(cap_world.world_spec(scene))
    SimRobot(world)
    world.tactile_enabled = True  # pad loads computed at 25 Hz; image synthesis is the recorder's cost
    start = time.perf_counter()
    world.run(SIM_S)
    return SIM_S / (time.perf_counter() - start)


def main() -> None:
    scene = load_scene(default_scene_path("cable"))
    cap_scene = load_scene(default_scene_path("cap"))
    load_start = os.getloadavg()
    rows = {
        "physics_realtime_factor": physics_realtime_factor(scene),
        "cap_physics_realtime_factor": physics_realtime_factor(cap_scene),
    }
    if "--skip-record" not in sys.argv:
        with tempfile.TemporaryDirectory() as tmp:
            report = record_cable(scene, Path(tmp) / "demo.h5", seed=3)
            rows["record_wall_s"] = report.wall_s
            rows["record_simulated_s"] = report.duration_s
            report = record_cap(cap_scene, Path(tmp) / "cap.h5", seed=3)
            rows["cap_record_wall_s"] = report.wall_s
            rows["cap_record_simulated_s"] = report.duration_s
    print(f"{'measure':28s} value")
    for key, value in rows.items():
        print(f"{key:28s} {value:8.2f}")
    out = Path(__file__).parent / "results" / "bench_sim.json"
    out.parent.mkdir(exist_ok=True)
    machine = {"cpus": os.cpu_count(), "load_avg_start": load_start, "load_avg_end": os.getloadavg()}
    out.write_text(json.dumps({"machine": machine, **rows}, indent=2))


if __name__ == "__main__":
    main()
