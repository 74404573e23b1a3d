"""Evaluation output: the results JSON, Markdown tables laid out like the paper's Tables I and II, bar charts with
95 % intervals, report.html, and the README's results section (ours beside the paper's)."""

from __future__ import annotations

import io
import json
import re
from collections import Counter
from pathlib import Path
from typing import Any

from lemmo.eval import paper
from lemmo.eval.metrics import METRICS, GroupTrial, rate, summarize
from lemmo.eval.runner import EvalResult
from lemmo.eval.table1 import VERSIONS, condition_rows
from lemmo.reasoning.registry import ConditionStyle
from lemmo.report.html import template

GROUP_NAMES = {
    "ours": "Ours (stateful)",
    "ours_plain": "Ours (paper: plain thresholds)",
    "A": "Group A",
    "B": "Group B",
    "C": "Group C",
    "D": "Group D",
}
PAPER_ROW = {"ours_plain": "ours", "A": "A", "B": "B", "C": "C", "D": "D"}
"""Our group -> the paper's Table II row it reproduces: the paper's method is the plain threshold (ours_plain);
ours (the stateful indicator) is lemmo's extension and has no row in the paper."""
PAPER_VERSION = {"before": "before", "after_plain": "after"}
"""Our Table I version -> the paper's: its "after" is the plain threshold; our stateful "after" has none."""
VERSION_NAMES = {"before": "Before", "after": "After (ours: stateful)", "after_plain": "After (paper: plain)"}
PREDATES = "predates the frozen protocol (no fingerprint)"


def results_json(result: EvalResult) -> dict[str, Any]:
    """The results object: the required keys, plus intervals of every rate, failure reasons and stage times.

    The condition style is written as `"stateful": true | false`, the field every results file has carried."""
    config = result.config
    groups = {g: _group_entry(g, [t.groups for t in result.trials]) for g in config.groups}
    conditions: dict[str, Any] = {}
    for row, texts in result.condition_texts.items():
        entry: dict[str, Any] = {}
        for version in VERSIONS:
            runs = [c for c in result.condition_trials if c.row == row and c.version == version]
            same = result.condition_same.get(row, {}).get(version)
            if same in entry:  # the same conditions as an earlier version: run once (table1.specs)
                entry[version] = {**entry[same], "same_trials_as": same}
                continue
            if version not in texts or not runs:
                continue
            r = rate(sum(c.success for c in runs), len(runs))
            entry[version] = {
                "condition": texts[version],
                "success": round(r.rate, 4),
                "n": r.n,
                "ci95": [round(x, 4) for x in r.ci95],
                "returns": dict(
                    Counter(
                        ", ".join(c.returns) + ("" if c.seated else " (not seated)") if c.error is None else c.error
                        for c in runs
                    ).most_common(3)
                ),
            }
        entry["n"] = max((v["n"] for v in entry.values()), default=0)
        conditions[row] = entry
    stage_s: Counter = Counter({"condition_trials": sum(c.wall_s for c in result.condition_trials)})
    stage_cpu_s: Counter = Counter()
    for t in result.trials:
        stage_s.update(t.stage_s)
        stage_cpu_s.update(t.stage_cpu_s)
        for g in t.groups.values():
            stage_s.update({f"{k}/{g.group}": v for k, v in g.stage_s.items()})
            stage_cpu_s.update({f"{k}/{g.group}": v for k, v in g.stage_cpu_s.items()})
    per_trial = [
        {
            "index": t.index,
            "seeds": t.seeds,
            "objects": [f"{o['name']}:{o.get('kind') or o.get('role') or o['type']}" for o in t.scene["objects"]],
            "error": t.error,
            "shared_executions": shared_executions(t.groups),
            "groups": {g: gt.model_dump(mode="json", exclude={"stage_s", "stage_cpu_s"}) for g, gt in t.groups.items()},
        }
        for t in result.trials
    ]
    return {
        "task": config.task,
        "reasoner": config.reasoner,
        "stateful": config.conditions is ConditionStyle.STATEFUL,
        "seed": config.seed,
        "trials": config.trials,
        "commit": result.commit,
        "fingerprint": result.fingerprint,
        "environment": result.environment,
        "groups": groups,
        "conditions": conditions,
        "condition_note": result.condition_note,
        "seat_rates": seat_rates(per_trial, "ours") if "ours" in config.groups else {},
        "seat_rates_by_group": {g: seat_rates(per_trial, g) for g in config.groups},
        "wall_s": round(result.wall_s, 1),
        "stage_s_total": {k: round(v, 1) for k, v in sorted(stage_s.items())},
        "stage_cpu_s_total": {k: round(v, 1) for k, v in sorted(stage_cpu_s.items())},
        "goals": None if config.goals is None else list(config.goals),
        "workers": config.workers,
        "ray": config.ray_address,
        "per_trial": per_trial,
    }


def shared_executions(groups: dict[str, GroupTrial]) -> list[list[str]]:
    """The groups of one trial that executed one plan together (an identical plan, executed once), each list
    starting with the group that ran it; groups that executed on their own are not listed."""
    together: dict[str, list[str]] = {}
    for g, trial in groups.items():
        if trial.shared_execution_with is not None:
            together.setdefault(trial.shared_execution_with, [trial.shared_execution_with]).append(g)
    return list(together.values())


def _shared_groups(groups: dict[str, GroupTrial]) -> set[str]:
    return {g for shared in shared_executions(groups) for g in shared}


_STEP_OBJECT = re.compile(r"\(\w+((?: [\w-]+)*)\)")


def seat_rates(per_trial: list[dict[str, Any]], group: str) -> dict[str, dict[str, Any]]:
    """Per goal-object kind (cable: U, C; cap: inner, outer), how often a goal that `group`'s execution worked on
    (a step named it) ended done (seated) per the simulator, over the whole-task trials of the results file's
    `per_trial` records; and the same by its position in the goal order ('by_position': '1', '2', ...: the order
    of `done`, the scene's goal order). A goal the execution never reached (it ended before any step named it) is
    not counted."""
    counts: dict[str, dict[str, list[int]]] = {}
    for t in per_trial:
        trial = t["groups"].get(group)
        if trial is None or not trial.get("done"):
            continue
        kinds = dict(o.split(":", 1) for o in t["objects"])
        named = {n for step in trial["executed"] if (m := _STEP_OBJECT.match(step)) for n in m.group(1).split()}
        for position, (goal, done) in enumerate(trial["done"].items(), start=1):
            if goal not in named:
                continue
            for key in ("all", str(position)):
                k = counts.setdefault(kinds.get(goal, "?"), {}).setdefault(key, [0, 0])
                k[0] += bool(done)
                k[1] += 1
    out = {}
    for kind, by in sorted(counts.items()):
        k, n = by.pop("all")
        r = rate(k, n)
        out[kind] = {
            "rate": round(r.rate, 4),
            "n": n,
            "ci95": [round(x, 4) for x in r.ci95],
            "by_position": {
                p: {"rate": round(v[0] / v[1], 4), "n": v[1]} for p, v in sorted(by.items(), key=lambda kv: int(kv[0]))
            },
        }
    return out


def _group_entry(group: str, per_trial: list[dict[str, GroupTrial]]) -> dict[str, Any]:
    """A group's summary over the trials' groups; `distinct_executions`: its trials whose execution (or failure
    before one) no other group shared."""
    trials = [t[group] for t in per_trial if group in t]
    s = summarize(group, trials)
    return {
        "distinct_executions": sum(group in t and group not in _shared_groups(t) for t in per_trial),
        "reasonableness": round(s.reasonableness.rate, 4),
        "executability": round(s.executability.rate, 4),
        "success": round(s.success.rate, 4),
        "overall": round(s.overall, 4),
        "n": s.n,
        "ci95": {m: [round(x, 4) for x in getattr(s, m).ci95] for m in METRICS},
        "errors": s.errors,
        "causes": _causes(trials),
    }


def regroup(data: dict[str, Any]) -> dict[str, Any]:
    """A results object with its group summaries and seat rates recomputed from its per-trial records (by this
    version's aggregation: rates, intervals, causes), e.g. for a file written before the summaries gained a field."""
    per_trial = [{g: GroupTrial.model_validate(r) for g, r in t["groups"].items()} for t in data["per_trial"]]
    names = dict.fromkeys(g for t in per_trial for g in t)
    rates = (
        {g: seat_rates(data["per_trial"], g) for g in names} if all("objects" in t for t in data["per_trial"]) else {}
    )
    return {
        **data,
        "groups": {g: _group_entry(g, per_trial) for g in names},
        "seat_rates_by_group": rates,
        "seat_rates": rates.get("ours", {}),
    }


def _causes(trials) -> dict[str, dict[str, int]]:
    """Per metric, the most common reasons a group's trials failed it (the first cause in each trial)."""
    found = {m: Counter() for m in METRICS}
    for t in trials:
        first_error = t.error or (t.skill_errors[0] if t.skill_errors else None)
        if not t.reasonable:
            found["reasonableness"][_generic(t.error or t.reason)] += 1
        if not t.executable:
            found["executability"][_generic(first_error or f"execution {t.execution_status}")] += 1
        if not t.success:
            found["success"][_generic(first_error or _not_done(t.done))] += 1
    return {m: dict(c.most_common(3)) for m, c in found.items()}


def _not_done(done: dict[str, bool]) -> str:
    """Why a completed execution failed per the simulator, without naming the parts (so equal causes count together)."""
    missing = sum(not ok for ok in done.values())
    return f"not done per the simulator: {missing} of {len(done)} goal parts not in place"


def _generic(reason: str) -> str:
    """A reason without the object names, so equal causes count together."""
    return re.sub(r"\b(clip|cap)\d+\b", r"\1N", reason)[:200]


def _f(x: float | None) -> str:
    return "-" if x is None else f"{x:.2f}"


def table_ii(results: dict[str, dict], with_paper: bool = True) -> str:
    """Markdown like the paper's Table II: per group, each metric for each task (ours, and the paper's beside)."""
    tasks = sorted(results)
    head = "| |" + "|".join(f" {m.capitalize()} {t.capitalize()} " for m in (*METRICS, "overall") for t in tasks) + "|"
    lines = [head, "|---|" + "---:|" * (4 * len(tasks))]
    groups = [g for g in GROUP_NAMES if any(g in results[t]["groups"] for t in tasks)]
    for g in groups:
        cells = []
        for m in (*METRICS, "overall"):
            for t in tasks:
                ours = results[t]["groups"].get(g, {}).get(m)
                cell = _f(ours)
                if with_paper:
                    cell += f" ({_f(_paper_ii(t, g, m))})"
                cells.append(cell)
        lines.append(f"| {GROUP_NAMES[g]} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _paper_ii(task: str, group: str, metric: str) -> float | None:
    """The paper's Table II value for our group (None for ours, the stateful extension the paper has no row of)."""
    row = PAPER_ROW.get(group)
    return paper.table_ii(task).get(row, {}).get(metric) if row else None


def _paper_i(task: str, row: str, version: str) -> tuple[str, float] | None:
    """The paper's Table I (condition, success) for our version (None for our stateful 'after')."""
    theirs = PAPER_VERSION.get(version)
    return paper.table_i(task, row).get(theirs) if theirs else None


def table_i(results: dict[str, dict], with_paper: bool = True) -> str:
    """Markdown like the paper's Table I: per row, the condition and its success before the update, after it
    (ours: the stateful indicator) and after it with the paper's plain threshold (ours_plain)."""
    head = "".join(f" {VERSION_NAMES[v]}: condition | Success |" for v in VERSIONS)
    lines = ["| |" + head, "|---|" + "---|---:|" * len(VERSIONS)]
    for task, row, title in _rows(results):
        entry = results[task].get("conditions", {}).get(row)
        cells = []
        for version in VERSIONS:
            ours = (entry or {}).get(version)
            text = ours["condition"] if ours else "not run"
            value = _f(ours["success"]) + f" (n = {ours['n']})" if ours else "-"
            theirs = _paper_i(task, row, version)
            if with_paper and theirs:
                text += f"<br>paper: {theirs[0]}"
                value += f" ({_f(theirs[1])})"
            cells += [text, value]
        lines.append(f"| {title} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def seat_table(results: dict[str, dict]) -> str:
    """Markdown: per task, group and goal-object kind, the whole-task seat rate (`seat_rates_by_group`) overall and
    by position in the goal order, to set beside Table I's single-clip trials."""
    lines = ["| task | group | kind | seated (n) | by position: seated (n) |", "|---|---|---|---:|---|"]
    for task in sorted(results):
        for g, kinds in results[task].get("seat_rates_by_group", {}).items():
            for kind, r in kinds.items():
                where = ", ".join(f"{p}: {v['rate']:.2f} ({v['n']})" for p, v in r["by_position"].items())
                lines.append(f"| {task} | {GROUP_NAMES[g]} | {kind} | {r['rate']:.2f} ({r['n']}) | {where} |")
    return "\n".join(lines)


def _rows(results: dict[str, dict]) -> list[tuple[str, str, str]]:
    """(task, row, title) of every Table I row of the tasks in `results`, task by task in name order."""
    return [(task, row, spec.title) for task in sorted(results) for row, spec in condition_rows(task).items()]


def _row_title(task: str, row: str) -> str:
    return condition_rows(task)[row].title


def intervals(result: dict) -> str:
    """Markdown: every rate of one task with its trial count and 95 % Wilson interval."""
    lines = ["| group | n | " + " | ".join(METRICS) + " |", "|---|---:|" + "---|" * len(METRICS)]
    for g, s in result["groups"].items():
        cells = [f"{s[m]:.2f} [{s['ci95'][m][0]:.2f}, {s['ci95'][m][1]:.2f}]" for m in METRICS]
        lines.append(f"| {GROUP_NAMES[g]} | {s['n']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def differences(results: dict[str, dict]) -> list[str]:
    """Where ours and the paper differ beyond our 95 % interval, with the most common cause from our trials."""
    out = []
    for task, r in results.items():
        for g, s in r["groups"].items():
            for m in METRICS:
                theirs = _paper_ii(task, g, m)
                lo, hi = s["ci95"][m]
                if theirs is not None and not lo <= theirs <= hi:
                    why = "; ".join(f"{k} ({n}x)" for k, n in s["causes"][m].items()) or "none failed"
                    out.append(
                        f"{task}, {GROUP_NAMES[g]}, {m}: ours {s[m]:.2f} [{lo:.2f}, {hi:.2f}] vs paper "
                        f"{theirs:.2f}; our failures: {why}"
                    )
        for row, entry in r.get("conditions", {}).items():
            for version in VERSIONS:
                found = _paper_i(task, row, version)
                if version in entry and found:
                    lo, hi = entry[version]["ci95"]
                    theirs = found[1]
                    if not lo <= theirs <= hi:
                        why = "; ".join(f"{k} ({n}x)" for k, n in entry[version]["returns"].items())
                        out.append(
                            f"Table I {_row_title(task, row)} {VERSION_NAMES[version]}: ours {entry[version]['success']:.2f} "
                            f"[{lo:.2f}, {hi:.2f}] vs paper {theirs:.2f}; our trials ended: {why}"
                        )
    return out


def bar_charts(result: dict, out: Path) -> list[Path]:
    """PNG bar charts: per group the three rates with their 95 % intervals; Table I before/after."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    written = []
    groups = list(result["groups"])
    fig, ax = plt.subplots(figsize=(7, 3.5))
    width = 0.8 / len(METRICS)
    for i, m in enumerate(METRICS):
        values = np.array([result["groups"][g][m] for g in groups])
        ci = np.array([result["groups"][g]["ci95"][m] for g in groups])
        x = np.arange(len(groups)) + (i - 1) * width
        ax.bar(x, values, width, label=m, yerr=[values - ci[:, 0], ci[:, 1] - values], capsize=3)
        _paper_marks(ax, x, [_paper_ii(result["task"], g, m) for g in groups], first=i == 0)
    ax.set_xticks(np.arange(len(groups)), [GROUP_NAMES[g] for g in groups])
    _rate_axis(ax, "rate (95 % Wilson interval)", len(METRICS) + 1)
    ax.set_title(f"{result['task']}: {result['trials']} trials, {result['reasoner']} reasoner")
    written.append(_save(fig, out / f"table2_{result['task']}.png"))
    rows = [r for r, e in result["conditions"].items() if any(v in e for v in VERSIONS)]
    if rows:
        fig, ax = plt.subplots(figsize=(6, 3.2))
        for i, version in enumerate(VERSIONS):
            values = np.array([result["conditions"][r].get(version, {}).get("success", 0.0) for r in rows])
            ci = np.array([result["conditions"][r].get(version, {}).get("ci95", [0.0, 0.0]) for r in rows])
            width = 0.8 / len(VERSIONS)
            x = np.arange(len(rows)) + (i - (len(VERSIONS) - 1) / 2) * width
            ax.bar(
                x, values, width, label=VERSION_NAMES[version], yerr=[values - ci[:, 0], ci[:, 1] - values], capsize=3
            )
            marks = [found[1] if (found := _paper_i(result["task"], r, version)) else None for r in rows]
            _paper_marks(ax, x, marks, first=i == 0)
        ax.set_xticks(np.arange(len(rows)), [_row_title(result["task"], r) for r in rows])
        _rate_axis(ax, "success (95 % Wilson interval)", 2)
        written.append(_save(fig, out / f"table1_{result['task']}.png"))
    return written


def _paper_marks(ax, x, values: list[float | None], first: bool) -> None:
    """The paper's value over each bar that has one (a black diamond; labelled once)."""
    shown = [(xi, v) for xi, v in zip(x, values) if v is not None]
    if shown:
        xs, vs = zip(*shown)
        ax.scatter(xs, vs, marker="D", s=18, color="black", zorder=3, label="paper" if first else None)


def _rate_axis(ax, label: str, legend_columns: int) -> None:
    """A 0-1 rate axis with the legend in a row above the bars, clear of the intervals."""
    ax.set_ylim(0, 1.22)
    ax.set_yticks([0.0, 0.2, 0.4, 0.6, 0.8, 1.0])
    ax.set_ylabel(label)
    ax.legend(fontsize=8, ncol=legend_columns, loc="upper center", frameon=False)


def _save(fig, path: Path) -> Path:
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buffer, format="png", dpi=110)
    plt.close(fig)
    path.write_bytes(buffer.getvalue())
    return path


def write_report(result: dict, out: Path) -> Path:
    """tables.md, the bar charts and report.html into `out`; the page's path."""
    out.mkdir(parents=True, exist_ok=True)
    sections = {
        "Table II: task planning (ours, paper in parentheses)": table_ii({result["task"]: result}),
        "Rates with 95 % Wilson intervals": intervals(result),
        "Table I: skill conditions (ours, paper in parentheses)": table_i({result["task"]: result}),
        "Seat rates in whole tasks, by goal-object kind and position": seat_table({result["task"]: result}),
    }
    markdown = "\n\n".join(f"### {title}\n\n{table}" for title, table in sections.items())
    diffs = differences({result["task"]: result})
    markdown += "\n\n### Where ours differs from the paper (beyond our 95 % interval)\n\n" + (
        "\n".join(f"- {d}" for d in diffs) or "nowhere"
    )
    (out / "tables.md").write_text(markdown + "\n")
    images = bar_charts(result, out)
    page = out / "report.html"
    page.write_text(
        template("eval_report.html.j2").render(
            result=result,
            tables={title: _table_cells(table) for title, table in sections.items()},
            differences=diffs,
            images=images,
            trials=json.dumps(result["per_trial"], indent=1)[:200_000],
        )
    )
    return page


def _table_cells(markdown: str) -> tuple[list[list[str]], list[list[list[str]]]]:
    """A Markdown table as (header, rows), each cell the lines of its text (a `<br>` in the Markdown breaks one)."""
    rows = [
        [c.strip().split("<br>") for c in line.strip("|").split("|")]
        for line in markdown.splitlines()
        if not line.startswith("|---")
    ]
    return rows[0], rows[1:]


def readme_section(results: dict[str, dict]) -> str:
    """The README's results section from the results files: tables beside the paper's and where they differ."""
    runs = ", ".join(
        f"{t}: {r['trials']} trials, {r['reasoner']} reasoner, seed {r['seed']}, "
        + (f"commit {r['commit'][:12]}, fingerprint {r['fingerprint']}" if r.get("fingerprint") else f"**{PREDATES}**")
        for t, r in results.items()
    )
    diffs = differences(results)
    return (
        "\n\n".join(
            [
                f"Ours ({runs}; simulator), the paper's in parentheses ({paper.SOURCE}; real robots, GPT-4o). "
                "The paper's method is the plain threshold (`Ours (paper: plain thresholds)`, Table I's `After (paper: "
                "plain)`); `Ours (stateful)` is lemmo's extension, which the paper has no number for.",
                "**Table II - task planning**\n\n" + table_ii(results),
                "**Table I - skill conditions**\n\n" + table_i(results),
                "**Seat rates in whole tasks** (a goal object the execution worked on, done at its end; Table I starts "
                "each trial from an idealised hold over a single clip)\n\n" + seat_table(results),
                "**Where we differ** (the paper's value outside our 95 % Wilson interval), with the most common cause in our "
                "trials:\n\n" + ("\n".join(f"- {d}" for d in diffs) or "- nowhere"),
            ]
        )
        + "\n"
    )
