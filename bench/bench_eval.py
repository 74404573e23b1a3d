"""Where the time of `lemmo eval` goes: runs a small evaluation in this process (default: 1 trial, all five
groups, 1 condition trial per Table I row and version) and reads each stage's wall time from the results: per
trial record and segment (shared by the groups), per group analyze, plan and execute (an execution shared with an
identical plan costs nothing), per condition trial. Extrapolates the 20 trials x 5 groups figure (sequential, and
with --workers 2 on 2 cores assuming the trials parallelise perfectly) against the 30 min target, and Table I's
20 trials per row and version on top. Writes bench/results/eval.json.

    python bench/bench_eval.py [--trials 1] [--clips 2-4] [--condition-trials 1]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from collections import defaultdict
from pathlib import Path

from lemmo.eval.runner import EvalConfig, evaluate

TARGET_S = 30 * 60.0
RESULTS = Path(__file__).parent / "results" / "eval.json"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--trials", type=int, default=1)
    parser.add_argument("--clips", default="2-4")
    parser.add_argument("--condition-trials", type=int, default=1)
    args = parser.parse_args()
    os.environ.setdefault("MUJOCO_GL", "egl")
    lo, _, hi = args.clips.partition("-")
    started = time.perf_counter()
    result = evaluate(EvalConfig(task="cable", trials=args.trials, clips=(int(lo), int(hi or lo)), condition_trials=args.condition_trials))
    wall = time.perf_counter() - started
    per_trial: dict[str, float] = defaultdict(float)
    for t in result.trials:
        for stage, s in t.stage_s.items():
            per_trial[stage] += s / len(result.trials)
        for g in t.groups.values():
            for stage, s in g.stage_s.items():
                per_trial[f"{stage} ({g.group})"] += s / len(result.trials)
    trial_s = sum(per_trial.values())
    conditions = len(result.condition_trials)
    per_condition = (wall - sum(sum(t.stage_s.values()) + sum(sum(g.stage_s.values()) for g in t.groups.values())
                                for t in result.trials)) / max(conditions, 1)
    table2_s = 20 * trial_s
    table1_s = 20 * 2 * 2 * per_condition
    out = {
        "machine": f"{platform.node()} ({os.cpu_count()} cores), load average {os.getloadavg()[0]:.1f} at the end",
        "trials": args.trials, "clips": args.clips, "condition_trials": conditions,
        "wall_s": round(wall, 1), "per_trial_s": {k: round(v, 2) for k, v in per_trial.items()}, "trial_s": round(trial_s, 1),
        "per_condition_trial_s": round(per_condition, 1),
        "extrapolated_20x5_s": {"sequential": round(table2_s), "workers_2": round(table2_s / 2)},
        "extrapolated_table1_s": {"sequential": round(table1_s), "workers_2": round(table1_s / 2)},
        "target_s": TARGET_S, "meets_target_with_2_workers": table2_s / 2 <= TARGET_S,
        "outcome": {g: [t.groups[g].success for t in result.trials] for g in result.config.groups},
    }  # fmt: skip
    RESULTS.parent.mkdir(exist_ok=True)
    RESULTS.write_text(json.dumps(out, indent=1) + "\n")
    print(f"{'stage (mean per trial)':<28}{'wall s':>10}")
    for k, v in per_trial.items():
        print(f"{k:<28}{v:>10.2f}")
    print(f"{'one trial, 5 groups':<28}{trial_s:>10.1f}")
    print(f"{'one condition trial':<28}{per_condition:>10.1f}")
    print(f"20 x 5 extrapolated: {table2_s / 60:.1f} min sequential, {table2_s / 120:.1f} min with 2 workers "
          f"(target {TARGET_S / 60:.0f} min); Table I (20 per row and version) {table1_s / 60:.1f} min sequential")
    print(f"written: {RESULTS}")


if __name__ == "__main__":
    main()
