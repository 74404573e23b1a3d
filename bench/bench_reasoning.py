"""Plain threshold vs stateful (peak-then-drop) insert conditions: where each one, learned by the symbolic reasoner
from one recorded demonstration, would stop the insert push on the clips of random scenes.

1. Record the default cable demonstration (`--demo-seed`), analyze it twice: plain thresholds (the paper's
   "f_r < th") and the stateful indicator (the default).
2. Mount every clip of `--scenes` random scenes (3-6 clips, U and C mixed) with the library's skills, stopping each
   insert push 0.5 s after the simulator reports the cable seated (a teleoperator's feel), and keep the follower's
   resistance and height over the push: the insert traces (cached in `--traces`, reused when the file exists).
3. Replay each learned condition through the insert skill's own gate (`Engaged`: consulted once the resistance passed
   the engage force) on every trace. A stop is **ok** when the hand stops at most `push_on_m` (the skill's push on
   after the condition) above where the cable seated, **early** when it stops higher (the push on cannot seat it),
   **missed** when the condition never held (the skill pushes on to its force limit).

Prints a table (per indicator and clip kind, with 95 % Wilson intervals) and writes bench/results/reasoning.json.

    python bench/bench_reasoning.py [--scenes 10] [--demo-seed 0] [--traces insert_traces.json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

RESULTS = Path(__file__).parent / "results" / "reasoning.json"
OVERPUSH_S = 0.5
SEQUENCE = ("move_object", "grasp", "stretch", "insert", "release")


def record_traces(seeds) -> list[dict]:
    """The insert traces of every clip mounted on the random scenes of `seeds` (a scene stops at its first failed
    skill), each from the push's start (no engage gate while recording: the replay applies it)."""
    from lemmo.sim.sim_robot import SimRobot
    from lemmo.tasks.cable.scene import random_cable_scene
    from lemmo.tasks.cable.skills import CableSkillLibrary
    from lemmo.tasks.cable.trials import FeelStop
    from lemmo.tasks.cable.world import CableWorld, world_spec

    traces = []
    for seed in seeds:
        scene = random_cable_scene(seed, n_clips=3 + seed % 4)
        world = CableWorld(world_spec(scene), seed=seed)
        lib = CableSkillLibrary(SimRobot(world), scene)
        lib.set_params("insert", push_on_m=0.0, engage_force_u_n=0.0, engage_force_c_n=0.0)
        started = time.perf_counter()
        for clip in scene.goal_order:
            feel = FeelStop(world, clip, OVERPUSH_S)
            lib.set_condition("insert", feel, variant=scene.object(clip).kind)
            returns = []
            for name in SEQUENCE:
                returns.append(lib.run(name, "cable", clip if name in ("move_object", "insert") else None))
                if not returns[-1].ok:
                    break
            if feel.seated_s is not None:
                traces.append(
                    {
                        "scene": seed,
                        "clip": clip,
                        "kind": scene.object(clip).kind,
                        "t_s": feel.t_s,
                        "f_n": feel.f_n,
                        "z_m": feel.z_m,
                        "seated_s": feel.seated_s,
                    }
                )
            if not returns[-1].ok:
                break
        print(
            f"scene {seed}: {sum(t['scene'] == seed for t in traces)} insert traces "
            f"({time.perf_counter() - started:.0f} s)",
            flush=True,
        )
    return traces


class _Replay:
    """One trace as the perception a condition reads, a sample at a time."""

    def __init__(self, trace: dict):
        self.trace, self.i = trace, 0

    def time_s(self) -> float:
        return self.trace["t_s"][self.i]

    def resistance_force_n(self, robot=None) -> float:
        return self.trace["f_n"][self.i]


def stop_outcome(condition, engage_n: float, trace: dict, push_on_m: float) -> tuple[str, float | None]:
    """'ok' / 'early' / 'missed' and how far above the seat the hand stopped (mm)."""
    from lemmo.tasks.cable.skills import Engaged

    gate = Engaged(condition, engage_n)
    gate.reset()
    replay = _Replay(trace)
    seat = int(np.searchsorted(trace["t_s"], trace["seated_s"]))
    z_seat = trace["z_m"][min(seat, len(trace["z_m"]) - 1)]
    for i in range(len(trace["t_s"])):
        replay.i = i
        if gate(replay):
            above_mm = (trace["z_m"][i] - z_seat) * 1000.0
            return ("early" if above_mm > push_on_m * 1000.0 else "ok"), round(above_mm, 2)
    return "missed", None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenes", type=int, default=10)
    parser.add_argument("--demo-seed", type=int, default=0)
    parser.add_argument("--traces", type=Path, default=None, help="cache of the insert traces (JSON)")
    args = parser.parse_args()

    from lemmo.conditions.sandbox.compiled import compile_condition
    from lemmo.eval.metrics import wilson
    from lemmo.reasoning.analyzer import analyze
    from lemmo.reasoning.registry import ConditionStyle
    from lemmo.reasoning.symbolic import SymbolicReasoner
    from lemmo.scene import default_scene_path, load_scene
    from lemmo.tactile.pipeline import segment_file
    from lemmo.tasks.cable.demonstrator import record_cable
    from lemmo.tasks.cable.skills import CableSkillLibrary, InsertParams
    from lemmo.utils.atomic import write_text_atomic

    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        demo = Path(tmp) / "cable.h5"
        record_cable(load_scene(default_scene_path("cable")), demo, seed=args.demo_seed)
        segmentation = segment_file(demo)
        plans = {
            name: analyze(demo, CableSkillLibrary, SymbolicReasoner(style), segmentation=segmentation)
            for name, style in (("plain", ConditionStyle.PLAIN), ("stateful", ConditionStyle.STATEFUL))
        }
    record_s = time.perf_counter() - started
    traces_from = "recorded in this run"
    if args.traces is not None and args.traces.exists():
        traces, traces_from = json.loads(args.traces.read_text()), f"read from {args.traces}"
    else:
        traces = record_traces(range(args.scenes))
        if args.traces is not None:
            write_text_atomic(args.traces, json.dumps(traces))
    params = InsertParams()
    engage = {"U": params.engage_force_u_n, "C": params.engage_force_c_n}
    rows, conditions = [], {}
    print(f"{'indicator':9s} {'kind':4s} {'n':>3s} {'ok':>3s} {'early':>5s} {'missed':>6s}  ok rate [95 % CI]")
    for name, plan in plans.items():
        for kind in ("U", "C"):
            learned = plan.condition("insert", kind).updated
            compiled = compile_condition(learned.source, f"insert_{kind}")
            conditions[f"{name}/{kind}"] = learned.thresholds
            outcomes = [stop_outcome(compiled, engage[kind], t, params.push_on_m) for t in traces if t["kind"] == kind]
            counts = {k: sum(o == k for o, _ in outcomes) for k in ("ok", "early", "missed")}
            n = len(outcomes)
            low, high = wilson(counts["ok"], n)
            rows.append(
                {
                    "indicator": name,
                    "kind": kind,
                    "n": n,
                    **counts,
                    "ok_rate": round(counts["ok"] / max(n, 1), 3),
                    "ci95": [round(low, 3), round(high, 3)],
                    "thresholds": learned.thresholds,
                    "stop_above_seat_mm": [mm for _, mm in outcomes],
                }
            )
            print(
                f"{name:9s} {kind:4s} {n:3d} {counts['ok']:3d} {counts['early']:5d} {counts['missed']:6d}  "
                f"{counts['ok'] / max(n, 1):.2f} [{low:.2f}, {high:.2f}]  {learned.thresholds}"
            )
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(
        json.dumps(
            {
                "benchmark": "reasoning: plain vs stateful insert conditions",
                "demo_seed": args.demo_seed,
                "scenes": args.scenes,
                "traces": len(traces),
                "traces_from": traces_from,
                "push_on_m": params.push_on_m,
                "engage_n": engage,
                "wall_s": round(time.perf_counter() - started, 1),
                "record_and_analyze_s": round(record_s, 1),
                "machine": f"{platform.machine()}, {os.cpu_count()} cores",
                "python": platform.python_version(),
                "results": rows,
            },
            indent=2,
        )
        + "\n"
    )
    print(f"wrote {RESULTS}")


if __name__ == "__main__":
    main()
