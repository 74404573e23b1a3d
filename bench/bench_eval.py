"""Where the time of `lemmo eval` goes, per trial and per stage: record and segment (shared by a trial's groups),
and per group analyze, plan and execute (an execution shared with an identical plan costs nothing). Either runs a
small evaluation in this process twice, before and after on one host in one run (default: 1 trial, every group,
1 condition trial per Table I row and version; before: every demonstration recorded and segmented; after: the same
seeds again, each demonstration taken from the content cache `--cache` keeps), with wall and CPU seconds per stage,
or, with `--before REV`, the same small evaluation by the code of git revision REV (in a subprocess, from
`git archive`) and by the working tree's, every demonstration recorded in both, or reads a finished run's results
file (`--from runs/eval/cable.json`, the 20-trial run itself). Prints a table,
the 20-trial figure (measured, or extrapolated from the mean trial: sequential, and with 2 workers assuming the
trials parallelise perfectly) against the 30 min target, and writes bench/results/eval.json. Wall time on a shared
host includes other processes' load (the load average is printed); CPU time is this process's own.

    python bench/bench_eval.py [--trials 1] [--goals 2-4] [--condition-trials 1]
    python bench/bench_eval.py --before 1aefbde --goals 3   # that commit's code against the working tree's
    python bench/bench_eval.py --profile --goals 2          # where the CPU goes inside the stages (cProfile)
    python bench/bench_eval.py --from runs/eval/cable.json
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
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


def _per_stage(result, key: str) -> dict[str, float]:
    """Mean seconds per trial of each stage (wall: 'stage_s', CPU: 'stage_cpu_s')."""
    n = len(result.trials)
    out: dict[str, float] = defaultdict(float)
    for t in result.trials:
        for stage, s in getattr(t, key).items():
            out[stage] += s / n
        for g in t.groups.values():
            for stage, s in getattr(g, key).items():
                out[f"{stage}/{g.group}"] += s / n
    return dict(out)


def _evaluate(config) -> dict:
    from lemmo.eval.runner import evaluate

    wall, cpu = time.perf_counter(), time.process_time()
    result = evaluate(config)
    per_trial = _per_stage(result, "stage_s")
    return {
        "wall_s": time.perf_counter() - wall,
        "cpu_s": time.process_time() - cpu,
        "per_trial_s": per_trial,
        "per_trial_cpu_s": _per_stage(result, "stage_cpu_s"),
        "trial_s": sum(per_trial.values()),
        "condition_trials_s": sum(c.wall_s for c in result.condition_trials),
        "condition_trials": len(result.condition_trials),
        "cached": [t.demonstration.get("cached", False) for t in result.trials],
        "groups": list(result.config.groups),
    }


def profile(trials: int, goals: str, groups: tuple[str, ...]) -> None:
    """Where the CPU goes inside the stages: a cProfile of one small evaluation, the functions by their own time."""
    import cProfile
    import pstats

    from lemmo.eval.runner import EvalConfig, evaluate

    lo, _, hi = goals.partition("-")
    config = EvalConfig(task="cable", trials=trials, goals=(int(lo), int(hi or lo)), condition_trials=0, groups=groups)
    profiler = cProfile.Profile()
    profiler.runcall(evaluate, config)
    stats = pstats.Stats(profiler)
    total = stats.total_tt
    print(f"profiled: {total:.0f} s (cProfile adds overhead to every Python call)")
    print(f"{'function':<64}{'own s':>8}{'share':>8}{'with callees s':>16}")
    rows = sorted(stats.stats.items(), key=lambda kv: -kv[1][2])[:15]
    for (file, line, name), (_, _, own, cum, _) in rows:
        where = f"{Path(file).name}:{line}({name})" if line else name
        print(f"{where[:63]:<64}{own:>8.1f}{own / total:>8.1%}{cum:>16.1f}")


def _run_here(trials: int, goals: str, condition_trials: int) -> dict:
    """The same small evaluation twice in this process: before (every demonstration recorded, as without a cache)
    and after (the same seeds again: each demonstration and segmentation taken from the content cache)."""
    with tempfile.TemporaryDirectory(prefix="bench-eval-cache-") as cache:
        config = _config(trials, goals, condition_trials, cache)
        before = _evaluate(config)
        after = _evaluate(config)
    return _compared("this process", before, after, before, trials)


def _compared(source: str, before: dict, after: dict, summarised: dict, trials: int) -> dict:
    """A before/after pair of small evaluations, with the run figures of `summarised` (one of the two)."""
    return {
        "source": source,
        "task": "cable",
        "trials": trials,
        "groups": summarised["groups"],
        "workers": 1,
        "before": before,
        "after": after,
        "wall_s": summarised["wall_s"],
        "per_trial_s": summarised["per_trial_s"],
        "trial_s": summarised["trial_s"],
        "table2_estimated_wall_s": summarised["trial_s"] * trials,
        "table1_estimated_wall_s": summarised["wall_s"] - summarised["trial_s"] * trials,
        "condition_trials_s": summarised["condition_trials_s"],
        "condition_trials": summarised["condition_trials"],
    }


def _config(trials: int, goals: str, condition_trials: int, cache: str | None = None):
    from lemmo.eval.runner import EvalConfig

    lo, _, hi = goals.partition("-")
    return EvalConfig(
        task="cable", trials=trials, goals=(int(lo), int(hi or lo)), condition_trials=condition_trials, cache_dir=cache
    )


def _run_revisions(revision: str, trials: int, goals: str, condition_trials: int) -> dict:
    """The same small evaluation by the code of `revision` (a subprocess importing its `git archive`d src) and by
    the working tree's (this process), one after the other on this host."""
    root = Path(__file__).resolve().parents[1]
    with tempfile.TemporaryDirectory(prefix="bench-eval-rev-") as tmp:
        archive = subprocess.run(["git", "archive", revision, "src"], cwd=root, capture_output=True, check=True)
        subprocess.run(["tar", "-x", "-C", tmp], input=archive.stdout, check=True)
        measured = Path(tmp) / "before.json"
        command = [sys.executable, __file__, "--measure", str(measured), "--trials", str(trials), "--goals", goals]
        command += ["--condition-trials", str(condition_trials)]
        env = {**os.environ, "PYTHONPATH": str(Path(tmp) / "src"), "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
        subprocess.run(command, env=env, check=True)
        before = json.loads(measured.read_text())
    after = _evaluate(_config(trials, goals, condition_trials))
    source = f"this process (after: the working tree) and a subprocess (before: {revision})"
    return {**_compared(source, before, after, after, trials), "before_revision": revision}


def _rounded(value):
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    return round(value, 2) if isinstance(value, float) else value


def _before_after(before: dict, after: dict) -> None:
    """The per-stage table: mean seconds per trial, wall and CPU, before and after."""
    stages = sorted(
        set(before["per_trial_s"]) | set(after["per_trial_s"]), key=lambda k: -before["per_trial_s"].get(k, 0)
    )
    print(f"{'stage (mean per trial)':<24}{'before wall':>12}{'cpu':>8}{'after wall':>12}{'cpu':>8}")
    for k in stages:
        cells = [d[key].get(k) for d in (before, after) for key in ("per_trial_s", "per_trial_cpu_s")]
        print(f"{k:<24}" + "".join(f"{'-' if c is None else f'{c:.1f}':>{w}}" for c, w in zip(cells, (12, 8, 12, 8))))
    for name, d in (("before", before), ("after", after)):
        print(
            f"{name}: {d['wall_s']:.0f} s wall, {d['cpu_s']:.0f} s CPU for the run; demonstrations cached: {d['cached']}"
        )


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--from", dest="source", type=Path, help="a finished `lemmo eval --json` results file")
    parser.add_argument("--trials", type=int, default=1)
    parser.add_argument("--goals", "--clips", default="2-4")
    parser.add_argument("--condition-trials", type=int, default=1)
    parser.add_argument(
        "--profile", action="store_true", help="profile one evaluation (groups ours and A) instead; writes nothing"
    )
    parser.add_argument("--before", metavar="REV", help="compare the code of git revision REV with the working tree")
    parser.add_argument("--measure", type=Path, help=argparse.SUPPRESS)  # --before's subprocess: write and stop
    args = parser.parse_args()
    if args.profile:
        profile(args.trials, args.goals, ("ours", "A"))
        return
    if args.measure:
        measured = _evaluate(_config(args.trials, args.goals, args.condition_trials))
        args.measure.write_text(json.dumps(measured))
        return
    if args.source:
        out = _from_run(args.source)
    elif args.before:
        out = _run_revisions(args.before, args.trials, args.goals, args.condition_trials)
    else:
        out = _run_here(args.trials, args.goals, args.condition_trials)
    twenty = 20 * out["trial_s"]
    out.update(
        {
            "machine": f"{platform.node()} ({os.cpu_count()} cores), load average {os.getloadavg()[0]:.1f} at the end",
            "extrapolated_20_trials_s": {"sequential": round(twenty), "workers_2": round(twenty / 2)},
            "target_s": TARGET_S,
            "per_condition_trial_s": None
            if out["condition_trials_s"] is None
            else round(out["condition_trials_s"] / max(out["condition_trials"], 1), 1),
        }
    )
    out = _rounded(out)
    RESULTS.parent.mkdir(exist_ok=True)
    RESULTS.write_text(json.dumps(out, indent=1) + "\n")
    if "before" in out:
        _before_after(out["before"], out["after"])
    else:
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
        f"20 trials: {twenty / 60:.1f} min sequential, {twenty / 120:.1f} min with 2 workers (target {TARGET_S / 60:.0f} min)"
    )
    print(f"written: {RESULTS}")


if __name__ == "__main__":
    main()
