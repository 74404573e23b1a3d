"""Simulation speed: physics with every sensor but the camera (real-time factor), and recording the default demo.

Per task: the world idle with the hands holding; for the peg task also the physics while the peg library grasps a
peg, carries it, searches the tight hole and pushes it home (contacts in the hole, SimRobot's control loop).

Run: .venv/bin/python bench/bench_sim.py [--skip-record]. Prints a table and writes bench/results/bench_sim.json.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from pathlib import Path

from lemmo.registry import get_task
from lemmo.scene import default_scene_path, load_scene
from lemmo.sim.sim_robot import SimRobot
from lemmo.tasks.peg.skills import PegSkillLibrary

SIM_S = 5.0


def physics_realtime_factor(scene) -> float:
    """Simulated seconds per wall second, hands holding, F/T + state + pad loads (no images) published."""
    world = get_task(scene.task).simulator.world(scene, 0)
    SimRobot(world)
    world.tactile_enabled = True  # pad loads computed at 25 Hz; image synthesis is the recorder's cost
    start = time.perf_counter()
    world.run(SIM_S)
    return SIM_S / (time.perf_counter() - start)


def peg_insert_realtime_factor(scene) -> float:
    """Simulated seconds per wall second while the peg library puts the demo scene's first peg into its (tight) hole:
    grasp, carry, search, insert, with F/T, state and pad loads published (no images)."""
    world = get_task("peg").simulator.world(scene, 0)
    library = PegSkillLibrary(SimRobot(world), scene)
    world.tactile_enabled = True
    hole = scene.goal_order[0]
    peg = scene.object(hole).peg
    t0, start = world.t_s, time.perf_counter()
    for step in (("grasp", peg), ("move_object", peg, hole), ("search", peg), ("insert", peg, hole)):
        library.run(*step)
    return (world.t_s - t0) / (time.perf_counter() - start)


def main() -> None:
    scenes = {task: load_scene(default_scene_path(task)) for task in ("cable", "cap", "peg")}
    load_start = os.getloadavg()
    rows = {
        "physics_realtime_factor": physics_realtime_factor(scenes["cable"]),
        "cap_physics_realtime_factor": physics_realtime_factor(scenes["cap"]),
        "peg_physics_realtime_factor": physics_realtime_factor(scenes["peg"]),
        "peg_insert_realtime_factor": peg_insert_realtime_factor(scenes["peg"]),
    }
    if "--skip-record" not in sys.argv:
        with tempfile.TemporaryDirectory() as tmp:
            for task, prefix in (("cable", ""), ("cap", "cap_"), ("peg", "peg_")):
                report = get_task(task).simulator.record(scenes[task], Path(tmp) / f"{task}.h5", seed=3)
                rows[f"{prefix}record_wall_s"] = report.wall_s
                rows[f"{prefix}record_simulated_s"] = report.duration_s
    print(f"{'measure':28s} value")
    for key, value in rows.items():
        print(f"{key:28s} {value:8.2f}")
    out = Path(__file__).parent / "results" / "bench_sim.json"
    out.parent.mkdir(exist_ok=True)
    machine = {"cpus": os.cpu_count(), "load_avg_start": load_start, "load_avg_end": os.getloadavg()}
    out.write_text(json.dumps({"machine": machine, **rows}, indent=2))


if __name__ == "__main__":
    main()
