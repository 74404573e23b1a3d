"""`lemmo eval`: the paper's evaluation (Tables I and II) in the simulator; the work is `lemmo.eval`."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import typer
from rich.console import Console

from lemmo.cli.condition_options import conditions_option, deprecated_stateful_option, resolve_conditions
from lemmo.cli.llm_options import apply_llm_timeout, llm_timeout_option
from lemmo.errors import LemmoError
from lemmo.reasoning.registry import ConditionStyle

if TYPE_CHECKING:
    from lemmo.eval.runner import EvalConfig, EvalResult


def _goals(text: str | None) -> tuple[int, int] | None:
    if text is None:
        return None
    try:
        lo, _, hi = text.partition("-")
        bounds = int(lo), int(hi or lo)
    except ValueError:
        raise LemmoError(f"--goals {text!r}: expected N or MIN-MAX, e.g. 2-4") from None
    return bounds


def eval_(
    task: str = typer.Option(..., "--task", help="A task with a simulator (lemmo task list)."),
    json_out: Path | None = typer.Option(
        None, "--json", help="Write the results (JSON) here (default: eval_TASK.json in the current folder)."
    ),
    trials: int | None = typer.Option(
        None, "--trials", help="Trials per group (default 20, or one per --scenes file)."
    ),
    groups: str = typer.Option(
        "ours,ours_plain,A,B,C,D",
        "--groups",
        help="Comma-separated: ours (stateful), ours_plain (the paper's plain thresholds), A, B, C, D.",
    ),
    reasoner: str = typer.Option(
        "symbolic", "--reasoner", help="'symbolic', 'llm:MODEL' or another registered one (analyzer and planner)."
    ),
    llm_timeout: float | None = llm_timeout_option(),
    conditions: ConditionStyle | None = conditions_option(
        "Symbolic: ours' and A-D's insert conditions as peak-then-drop (stateful) or the paper's plain "
        "threshold (plain; ours_plain has the plain one either way)."
    ),
    stateful: bool | None = deprecated_stateful_option(),
    seed: int = typer.Option(0, "--seed", min=0, help="Seed every trial's seeds are derived from."),
    scenes: Path | None = typer.Option(
        None, "--scenes", help="Folder of scene files (YAML) used instead of random scenes."
    ),
    goals: str | None = typer.Option(
        None,
        "--goals",
        "--clips",
        help="Goal objects per random scene (a cable scene's clips): N or MIN-MAX; default: the task's own.",
    ),
    condition_trials: int | None = typer.Option(
        None, "--condition-trials", help="Table I trials per row and version (default --trials; 0 skips)."
    ),
    workers: int = typer.Option(1, "--workers", min=1, help="Run trials in this many processes."),
    ray: bool = typer.Option(False, "--ray", help="Run trials as Ray tasks (a local cluster unless --ray-address)."),
    ray_address: str | None = typer.Option(None, "--ray-address", help="Address of a running Ray cluster."),
    report: Path | None = typer.Option(None, "--report", help="Folder for tables.md, bar charts and report.html."),
    cache: Path | None = typer.Option(
        None,
        "--cache",
        help="Keep each trial's demonstration and segmentation in this folder, keyed by content, and take them "
        "from it when recorded before (0.3-1 GB each).",
    ),
) -> None:
    """Evaluate groups ours, ours_plain and A-D on new scenes (Table II) and the learned conditions (Table I)."""
    apply_llm_timeout(llm_timeout)
    style = resolve_conditions(conditions, stateful)
    from lemmo.eval.report import results_json, write_report
    from lemmo.eval.runner import EvalConfig
    from lemmo.utils.atomic import write_text_atomic

    scene_dicts = _scene_dicts(scenes)
    n = trials if trials is not None else (len(scene_dicts) if scene_dicts else 20)
    config = EvalConfig(
        task=task,
        trials=n,
        groups=tuple(g.strip() for g in groups.split(",") if g.strip()),
        reasoner=reasoner,
        conditions=style,
        seed=seed,
        scenes=scene_dicts,
        goals=_goals(goals),
        condition_trials=n if condition_trials is None else condition_trials,
        workers=workers,
        ray_address=(ray_address or "local") if ray or ray_address else None,
        cache_dir=None if cache is None else str(cache.resolve()),
    )
    console = Console(stderr=True)
    result = _evaluate_with_progress(config, console)
    out = results_json(result)
    json_out = json_out if json_out is not None else Path(f"eval_{task}.json")
    write_text_atomic(json_out, json.dumps(out, indent=1) + "\n")
    console.print(f"results: {json_out} ({result.wall_s:.0f} s)", highlight=False)
    if report is not None:
        console.print(f"report: {write_report(out, report)}", highlight=False)


def _scene_dicts(scenes: Path | None) -> list[dict] | None:
    """The scenes of the `--scenes` folder (every *.yaml, *.yml in name order), None without the option."""
    if scenes is None:
        return None
    from lemmo.scene import load_scene

    files = sorted(p for p in scenes.glob("*.y*ml")) if scenes.is_dir() else []
    if not files:
        raise LemmoError(f"--scenes {scenes}: no scene files (*.yaml) there")
    return [load_scene(p).model_dump(mode="json") for p in files]


def _evaluate_with_progress(config: EvalConfig, console: Console) -> EvalResult:
    """`lemmo.eval.runner.evaluate` with a progress bar per phase and the groups' tally so far."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from lemmo.eval.runner import Tally, evaluate

    tally = Tally(config.groups)
    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TextColumn("{task.fields[tally]}"),
        console=console,
    ) as bar:
        current = {}

        def phase(name: str, total: int) -> None:
            current["id"] = bar.add_task(name, total=total, tally="")

        def done(result) -> None:
            tally.add(result)
            bar.update(current["id"], advance=1, tally=tally.line())

        return evaluate(config, on_result=done, on_phase=phase)


def register(app: typer.Typer) -> None:
    app.command("eval")(eval_)
