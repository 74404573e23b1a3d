"""The method's sensitivity to its one demonstration: per demonstration seed, the value each learned threshold takes
and the whole-task success with it.

For each of `--demos` demonstration seeds (`--demo-base`, `--demo-base` + 1, ...; reporting: 7100-7109), every
trial of one evaluation learns from that demonstration alone (`EvalConfig.demonstration_seed`); the trials' scenes
and execution seeds are the same for every demonstration (from `--seed`), so the rows differ only in what was
demonstrated. Groups: ours (stateful) and ours_plain (the paper's plain threshold). Prints one row per
demonstration (each learned threshold's value, each group's success) and the spread per threshold, and writes
the rows as JSON.

    python scripts/sensitivity.py --task cable --demos 10 --trials 10 --json runs/sensitivity/cable.json \
        --cache runs/cache
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from lemmo.eval import protocol
from lemmo.eval.cache import record_and_segment
from lemmo.eval.runner import EvalConfig, evaluate
from lemmo.reasoning.demo_plan import DemoTaskPlan
from lemmo.utils.atomic import write_text_atomic

GROUPS = ("ours", "ours_plain")


def learned_thresholds(plan: DemoTaskPlan) -> dict[str, float]:
    """Every threshold the F/T update placed, as 'skill[/variant].name' -> value."""
    out = {}
    for c in plan.conditions:
        if c.updated is not None:
            key = c.skill + (f"/{c.variant}" if c.variant else "")
            out.update({f"{key}.{name}": value for name, value in c.updated.thresholds.items()})
    return out


def one_demonstration(
    task: str, demo_seed: int, trials: int, seed: int, goals, cache: str | None, workers: int = 1
) -> dict:
    """Trials of ours and ours_plain that all learn from the demonstration with `demo_seed`."""
    if cache and workers > 1:  # recorded once before the trials, not by every worker at once
        record_and_segment(task, demo_seed, Path(cache))
    config = EvalConfig(
        task=task,
        trials=trials,
        groups=GROUPS,
        seed=seed,
        goals=goals,
        condition_trials=0,
        demonstration_seed=demo_seed,
        cache_dir=cache,
        workers=workers,
    )
    result = evaluate(config)
    plans = result.trials[0].demo_plans
    return {
        "demonstration_seed": demo_seed,
        "thresholds": {
            g: learned_thresholds(DemoTaskPlan.model_validate(plans[g])) if g in plans else {} for g in GROUPS
        },
        "success": {g: sum(t.groups[g].success for t in result.trials) for g in GROUPS},
        "trials": trials,
        "errors": {g: [t.groups[g].error for t in result.trials if t.groups[g].error] for g in GROUPS},
        "wall_s": round(result.wall_s, 1),
    }


def spread(rows: list[dict]) -> dict[str, dict[str, float]]:
    """Per group and threshold: lowest, highest and the number of distinct values over the demonstrations."""
    out: dict[str, dict[str, float]] = {}
    for g in GROUPS:
        names = sorted({k for r in rows for k in r["thresholds"][g]})
        for name in names:
            values = [r["thresholds"][g][name] for r in rows if name in r["thresholds"][g]]
            out[f"{g}: {name}"] = {"min": min(values), "max": max(values), "distinct": len(set(values))}
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="cable")
    parser.add_argument("--demos", type=int, default=10, help="demonstration seeds (default 10)")
    parser.add_argument("--demo-base", type=int, default=7100, help="the first demonstration seed (reporting: 7100)")
    parser.add_argument("--trials", type=int, default=10, help="whole-task trials per demonstration")
    parser.add_argument(
        "--seed", type=int, default=7001, help="seed of the trials' scenes and executions (reporting: 7001)"
    )
    parser.add_argument("--goals", help="goal objects per scene, N or MIN-MAX (default: the task's)")
    parser.add_argument("--cache", help="demonstration cache folder (kept; 0.3-1 GB per demonstration)")
    parser.add_argument("--workers", type=int, default=1, help="trials run at once (processes)")
    parser.add_argument("--json", type=Path, required=True, help="write the rows here")
    args = parser.parse_args()
    goals = None
    if args.goals:
        lo, _, hi = args.goals.partition("-")
        goals = (int(lo), int(hi or lo))
    started = time.perf_counter()
    code = protocol.provenance(args.task)  # as the run starts: the code may change while it runs
    rows = []
    for i in range(args.demos):
        rows.append(
            one_demonstration(args.task, args.demo_base + i, args.trials, args.seed, goals, args.cache, args.workers)
        )
        r = rows[-1]
        values = "; ".join(
            f"{g}: " + ", ".join(f"{k} = {v:.3g}" for k, v in r["thresholds"][g].items()) for g in GROUPS
        )
        success = ", ".join(f"{g} {r['success'][g]}/{r['trials']}" for g in GROUPS)
        print(f"demonstration seed {r['demonstration_seed']}: {values} | success {success}", flush=True)
    out = {
        "task": args.task,
        "demos": args.demos,
        "demo_base": args.demo_base,
        "trials": args.trials,
        "seed": args.seed,
        "goals": args.goals,
        **code,
        "rows": rows,
        "spread": spread(rows),
        "wall_s": round(time.perf_counter() - started, 1),
    }
    for name, s in out["spread"].items():
        print(f"{name}: {s['min']:.3g} .. {s['max']:.3g} ({s['distinct']} distinct of {len(rows)})")
    args.json.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(args.json, json.dumps(out, indent=1) + "\n")
    print(f"written: {args.json} ({out['wall_s']:.0f} s)")


if __name__ == "__main__":
    main()
