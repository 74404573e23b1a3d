"""Where the time of `lemmo eval` goes, per trial and per stage: record and segment (shared by a trial's groups),
and per group analyze, plan and execute (an execution shared with an identical plan costs nothing). Either runs a
small evaluation in this process (default: 1 trial, all five groups, 1 condition trial per Table I row and
version) or reads a finished run's results file (`--from runs/eval/cable.json`, the 20 x 5 run itself). Prints a
table, the 20 trials x 5 groups figure (measured, or extrapolated from the mean trial: sequential, and with 2
workers assuming the trials parallelise perfectly) against the 30 min target, and writes bench/results/eval.json.

    python bench/bench_eval.py [--trials 1] [--goals 2-4] [--condition-trials 1]
    python bench/bench_eval.py --from runs/eval/cable.json
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from collections import defaultdict
from pathlib import Path

TARGET_S = 30 * 60.0
RESULTS = Path(__file__).parent / "results" / "eval.json"


def _from_run(path: Path) -> dict:
    """Per-stage means from a results file's per-stage totals; the run's wall time as measured."""
    run = json.loads(path.read_text())
    totals, n = dict(run["stage_s_total"]), run["trials"]
    condition_s = totals.pop("condition_trials", None)  # absent from files written before it was recorded
    per_trial = {k: v / n for k, v in totals.items()}
    trial_s = sum(per_trial.values())
    workers = run["workers"]
    return {
        "source": str(path),
        "task": run["task"],
        "trials": n,
        "groups": list(run["groups"]),
        "workers": workers,
        "wall_s": run["wall_s"],
        "per_trial_s": per_trial,
        "trial_s": trial_s,
        "table2_estimated_wall_s": trial_s * n / workers,
        "table1_estimated_wall_s": run["wall_s"] - trial_s * n / workers,
        "condition_trials_s": condition_s,
        "condition_trials": sum(
            e.get(v, {}).get("n", 0) for e in run["conditions"].values() for v in ("before", "after")
        ),
    }


def _run_here(trials: int, goals: str, condition_trials: int) -> dict:
    from lemmo.eval.runner import EvalConfig, evaluate

    os.environ.setdefault("MUJOCO_GL", "egl")
    lo, _, hi = goals.partition("-")
    started = time.perf_counter()
    result = evaluate(
        EvalConfig(task="cable", trials=trials, goals=(int(lo), int(hi or lo)), condition_trials=condition_trials)
    )
    wall = time.perf_counter() - started
    per_trial: dict[str, float] = defaultdict(float)
    condition_s = sum(c.wall_s for c in result.condition_trials)
    for t in result.trials:
        for stage, s in t.stage_s.items():
            per_trial[stage] += s / trials
        for g in t.groups.values():
            for stage, s in g.stage_s.items():
                per_trial[f"{stage}/{g.group}"] += s / trials
    trial_s = sum(per_trial.values())
    return {
        "source": "this process",
        "task": "cable",
        "trials": trials,
        "groups": list(result.config.groups),
        "workers": 1,
        "wall_s": wall,
        "per_trial_s": dict(per_trial),
        "trial_s": trial_s,
        "table2_estimated_wall_s": trial_s * trials,
        "table1_estimated_wall_s": wall - trial_s * trials,
        "condition_trials_s": condition_s,
        "condition_trials": len(result.condition_trials),
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--from", dest="source", type=Path, help="a finished `lemmo eval --json` results file")
    parser.add_argument("--trials", type=int, default=1)
    parser.add_argument("--goals", "--clips", default="2-4")
    parser.add_argument("--condition-trials", type=int, default=1)
    args = parser.parse_args()
    out = _from_run(args.source) if args.source else _run_here(args.trials, args.goals, args.condition_trials)
    twenty = 20 * out["trial_s"]
    out.update({
        "machine": f"{platform.node()} ({os.cpu_count()} cores), load average {os.getloadavg()[0]:.1f} at the end",
        "extrapolated_20x5_s": {"sequential": round(twenty), "workers_2": round(twenty / 2)}, "target_s": TARGET_S,
        "per_condition_trial_s": None if out["condition_trials_s"] is None else round(out["condition_trials_s"] / max(out["condition_trials"], 1), 1),
    })  # fmt: skip
    out = {
        k: (
            {s: round(x, 2) for s, x in v.items()} if k == "per_trial_s" else round(v, 1) if isinstance(v, float) else v
        )
        for k, v in out.items()
    }
    RESULTS.parent.mkdir(exist_ok=True)
    RESULTS.write_text(json.dumps(out, indent=1) + "\n")
    print(f"{'stage (mean per trial)':<28}{'wall s':>10}   share")
    for k, v in sorted(out["per_trial_s"].items(), key=lambda kv: -kv[1]):
        print(f"{k:<28}{v:>10.1f}   {v / out['trial_s']:6.1%}")
    print(f"{'one trial, all groups':<28}{out['trial_s']:>10.1f}")
    print(
        f"run: {out['wall_s']:.0f} s wall for {out['trials']} trials with {out['workers']} worker(s); Table II part "
        f"~{out['table2_estimated_wall_s']:.0f} s, Table I part ~{out['table1_estimated_wall_s']:.0f} s "
        f"({out['condition_trials']} condition trials, {out['per_condition_trial_s'] or 'unrecorded'} s each)"
    )
    print(
        f"20 x 5: {twenty / 60:.1f} min sequential, {twenty / 120:.1f} min with 2 workers (target {TARGET_S / 60:.0f} min)"
    )
    print(f"written: {RESULTS}")


if __name__ == "__main__":
    main()
