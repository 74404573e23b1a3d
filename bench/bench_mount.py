"""How many clips the cable skills mount on random scenes, planned from one recorded demonstration (`lemmo demo`'s).

1. Record the default cable demonstration (`--demo-seed`), segment it and analyze it with the symbolic reasoner
   (or load `--demo-plan`), as `lemmo demo` does.
2. Plan and execute each of `--scenes` random scenes (`random_cable_scene(seed, 3 + seed % 4)`: 3-6 clips, U and C
   mixed; the same scenes as the slow sweep in tests/planning/test_sim_execution.py) in `--workers` processes.
3. Judge each by the simulator's ground truth: clips seated at the end, whether the executor completed, and the
   skills that failed.

Prints a table and writes bench/results/mount.json.

    python bench/bench_mount.py [--scenes 10] [--workers 2] [--demo-plan runs/<time>/demo_plan.json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

RESULTS = Path(__file__).parent / "results" / "mount.json"


def learn(demo_seed: int):
    """The demonstration task plan of the default cable demonstration recorded with `demo_seed`."""
    from lemmo.reasoning.analyzer import analyze
    from lemmo.reasoning.symbolic import SymbolicReasoner
    from lemmo.scene import default_scene_path, load_scene
    from lemmo.tactile.pipeline import segment_file
    from lemmo.tasks.cable.demonstrator import record_cable
    from lemmo.tasks.cable.skills import CableSkillLibrary

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "cable.h5"
        record_cable(load_scene(default_scene_path("cable")), path, seed=demo_seed)
        return analyze(path, CableSkillLibrary, SymbolicReasoner(), "none", segmentation=segment_file(path))


def mount(seed: int, demo_plan_json: str) -> dict:
    """Plan and execute scene `seed`; what the ground truth says about it."""
    from lemmo.planning import SymbolicPlanner, execute
    from lemmo.reasoning.demo_plan import DemoTaskPlan
    from lemmo.sim.outcome import task_outcome
    from lemmo.sim.sim_robot import SimRobot
    from lemmo.tasks.cable.scene import random_cable_scene
    from lemmo.tasks.cable.world import CableWorld, world_spec

    started = time.perf_counter()
    scene = random_cable_scene(seed, 3 + seed % 4)
    planner = SymbolicPlanner(DemoTaskPlan.model_validate_json(demo_plan_json))
    robot = SimRobot(CableWorld(world_spec(scene), seed=seed))
    log = execute(planner.plan(scene), robot, scene, planner)
    done = dict(task_outcome(robot, scene).done)
    inserted = {s.context for s in log.skills if s.skill == "insert" and s.ok}
    return {
        "seed": seed,
        "kinds": "".join(scene.object(c).kind for c in scene.goal_order),
        "done": done,
        "seated": sum(done.values()),
        "clips": len(done),
        "status": log.status,
        "inserted_not_seated": sorted(c for c in inserted if not done.get(c, False)),
        "failed_skills": [f"{s.step}: {s.outcome} ({s.diagnosis or s.message})" for s in log.skills if not s.ok],
        "simulated_s": round(robot.world.t_s, 1),
        "wall_s": round(time.perf_counter() - started, 1),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--demo-seed", type=int, default=0)
    parser.add_argument("--demo-plan", type=Path, default=None, help="a demo_plan.json instead of recording one")
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args()
    from lemmo.utils.atomic import write_text_atomic

    started = time.perf_counter()
    if args.demo_plan is not None:
        demo_plan_json, source = args.demo_plan.read_text(), str(args.demo_plan)
    else:
        demo_plan_json, source = (
            learn(args.demo_seed).model_dump_json(),
            f"default cable demonstration, seed {args.demo_seed}",
        )
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        futures = [pool.submit(mount, seed, demo_plan_json) for seed in range(args.scenes)]
        for done in as_completed(futures):  # each scene as it finishes: a long run shows where it is
            r = done.result()
            print(
                f"scene {r['seed']} ({r['kinds']}): {r['seated']}/{r['clips']} seated, {r['status']}, "
                f"{r['wall_s']:.0f} s",
                flush=True,
            )
        rows = [f.result() for f in futures]
    print(f"{'seed':>4}  {'kinds':6}  seated  {'status':9}  inserted, not seated  failed skills")
    for r in rows:
        failed = "; ".join(r["failed_skills"][:2])
        print(
            f"{r['seed']:>4}  {r['kinds']:6}  {r['seated']}/{r['clips']}     {r['status']:9}  "
            f"{','.join(r['inserted_not_seated']) or '-':20}  {failed[:90]}"
        )
    seated, clips = sum(r["seated"] for r in rows), sum(r["clips"] for r in rows)
    complete = sum(r["seated"] == r["clips"] for r in rows)
    wall = time.perf_counter() - started
    print(f"clips seated {seated}/{clips}, scenes complete {complete}/{len(rows)}, {wall:.0f} s")
    results = {
        "demo_plan": source,
        "scenes": rows,
        "clips_seated": seated,
        "clips": clips,
        "scenes_complete": complete,
        "wall_s": round(wall, 1),
        "workers": args.workers,
        "machine": {"cpus": os.cpu_count(), "python": platform.python_version(), "load_avg_end": list(os.getloadavg())},
    }
    write_text_atomic(args.out, json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()
