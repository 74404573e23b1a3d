"""Planning time per scene size and engine: cable scenes of 1-8 clips (U/C mixed) and the two-cap scene.

Each case is planned `--repeats` times from the PDDL model (text written, parsed by unified-planning, solved,
mapped back, validated); the table shows the median and the worst wall time. Results go to
bench/results/pddl.json. The target: an 8-clip cable scene plans in at most 1 s.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from machine import write_results

from lemmo.pddl.planner import available_engines, solve
from lemmo.pddl.problem import problem_from_scene
from lemmo.pddl.skill_domain import domain_from_library
from lemmo.pddl.validate import validate_plan
from lemmo.tasks.cable.scene import random_cable_scene
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.scene import random_cap_scene
from lemmo.tasks.cap.skills import CapSkillLibrary

RESULTS = Path(__file__).parent / "results" / "pddl.json"
TARGET_8_CLIPS_S = 1.0


def _cases():
    cable = domain_from_library(CableSkillLibrary).with_precondition("insert", "(stretched ?target)")
    for n in range(1, 9):
        scene = random_cable_scene(100 + n, n_clips=n)
        yield f"cable, {n} clip{'s' if n > 1 else ''}", cable, problem_from_scene(scene, cable)
    cap = domain_from_library(CapSkillLibrary)
    yield "cap, inner + outer", cap, problem_from_scene(random_cap_scene(0), cap)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    rows = []
    for engine in available_engines():
        for name, domain, problem in _cases():
            times = []
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                plan = solve(domain, problem, engine)
                times.append(time.perf_counter() - t0)
            assert validate_plan(domain, problem, plan).ok
            rows.append(
                {
                    "engine": engine,
                    "case": name,
                    "steps": len(plan),
                    "median_s": statistics.median(times),
                    "max_s": max(times),
                }
            )
    print(f"{'engine':<14} {'case':<20} {'steps':>5} {'median s':>9} {'max s':>7}")
    for r in rows:
        print(f"{r['engine']:<14} {r['case']:<20} {r['steps']:>5} {r['median_s']:>9.3f} {r['max_s']:>7.3f}")
    eight = [r for r in rows if r["case"] == "cable, 8 clips"]
    for r in eight:
        verdict = "meets" if r["max_s"] <= TARGET_8_CLIPS_S else "MISSES"
        print(f"{r['engine']}: 8 clips worst {r['max_s']:.3f} s, {verdict} the {TARGET_8_CLIPS_S:g} s target")
    write_results(RESULTS, repeats=args.repeats, rows=rows)


if __name__ == "__main__":
    main()
