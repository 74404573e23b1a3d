"""`lemmo demo`: the whole method end to end in the simulator, into runs/<UTC time>/ with a report.html.

The stages are `lemmo.pipeline.run_pipeline` (record the task's demonstration, segment, analyze, plan a new random
scene, execute it with the planner monitoring); this command shows each with a spinner and writes the report
(`lemmo.report.demo`). Every number printed is one computed in this run.
"""

from __future__ import annotations

import itertools
import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import typer
from rich.console import Console

from lemmo.cli.condition_options import conditions_option, deprecated_stateful_option, resolve_conditions
from lemmo.cli.llm_options import apply_llm_timeout, llm_timeout_option
from lemmo.reasoning.registry import ConditionStyle
from lemmo.robots import DEFAULT_ROBOT

if TYPE_CHECKING:
    from lemmo.pipeline import PipelineResult
    from lemmo.report.run import RunFolder


class _Stages:
    """Runs the stages with a spinner each and keeps their wall times."""

    def __init__(self, console: Console):
        self.console = console
        self.seconds: dict[str, float] = {}

    def run(self, name: str, what: str, call: Callable):
        started = time.perf_counter()
        with self.console.status(f"[bold]{name}[/bold]: {what}"):
            result = call()
        self.seconds[name] = time.perf_counter() - started
        self.console.print(f"[green]done[/green] {name} ({self.seconds[name]:.1f} s): {what}", highlight=False)
        return result


def demo(
    task: str | None = typer.Option(
        None, "--task", help="A task with a simulator (lemmo task list) (default: the registered default task)."
    ),
    reasoner: str = typer.Option(
        "symbolic", "--reasoner", help="'symbolic' (default, no network), 'llm:MODEL', or another registered one."
    ),
    llm_timeout: float | None = llm_timeout_option(),
    seed: int = typer.Option(0, "--seed", help="Seed of the new scene and of the simulated noise."),
    goals: int | None = typer.Option(
        None,
        "--goals",
        "--clips",
        min=1,
        help="Goal objects in the new scene (a cable scene's clips, U and C mixed; default: the task's).",
    ),
    runs: Path = typer.Option(Path("runs"), "--runs", help="Folder the run folder is created in."),
    video: bool = typer.Option(True, "--video/--no-video", help="Record the execution camera video."),
    robot: str = typer.Option(
        DEFAULT_ROBOT,
        "--robot",
        help="NAME[:OPTIONS] of the robot the new scene runs on (lemmo robot list): sim, remote:HOST:PORT.",
    ),
    conditions: ConditionStyle | None = conditions_option(
        "Symbolic: 'force below' conditions (insert) as peak-then-drop (stateful), or the paper's plain threshold "
        "(plain: it stops at the engage force)."
    ),
    stateful: bool | None = deprecated_stateful_option(),
) -> None:
    """Record, segment, analyze, plan a new scene, execute it and write runs/<time>/report.html."""
    apply_llm_timeout(llm_timeout)
    style = resolve_conditions(conditions, stateful)
    from lemmo.cli.execute import print_record
    from lemmo.pipeline import PipelineConfig, run_pipeline
    from lemmo.registry import default_task, simulated_task
    from lemmo.report.run import create_run
    from lemmo.scene import random_scene

    task = task if task is not None else default_task()
    spec = simulated_task(task)
    random_scene(task, seed, goals)  # a bad --goals is refused before anything is recorded
    console = Console()
    run = create_run(runs)
    console.print(f"run folder: {run.path}", highlight=False)
    stages = _Stages(console)
    config = PipelineConfig(
        task=task, reasoner=reasoner, conditions=style, seed=seed, goals=goals, video=video, robot=robot
    )
    result = run_pipeline(config, run, stages.run, progress=lambda r: print_record(console, r))
    console.print(f"plan: {len(result.plan.steps)} steps, {result.plan.provenance.rounds} round(s)", highlight=False)
    scene, log, outcome = result.scene, result.execution.log, result.execution.outcome
    title = f"lemmo demo: {task}, {len(scene.goal_order)} {spec.goals_label}, {reasoner} reasoner"
    page = stages.run(
        "report", "plots, key frames, video, report.html", lambda: _write_report(run, result, title, stages.seconds)
    )
    run.write_text("run.json", json.dumps(result.summary(stages.seconds), indent=1) + "\n")
    _summary(console, spec, log, outcome, result.recorded, stages.seconds, scene)
    console.print(f"report: {page}", highlight=False)


def _summary(console: Console, spec, log, outcome, recorded, seconds: dict[str, float], scene) -> None:
    from rich.table import Table

    goal = spec.goal_type
    measured = sorted(outcome.measures) if outcome is not None else []
    per_goal = Table(title=f"new scene: per {goal}")
    for column in (
        goal,
        "is",
        *measured,
        "returns of the skill that reaches it",
        "executor believes",
        "simulator says",
    ):
        per_goal.add_column(column)
    believed = set(log.goals_believed_reached)
    for name, atom in zip(scene.goal_order, spec.library.goal_atoms(scene)):
        reaching = _reaching(spec.library, atom)
        returns = [s.outcome for s in log.skills if s.skill in reaching and name in (s.target, s.context)]
        per_goal.add_row(
            name,
            scene.object(name).summary(),
            *(f"{outcome.measures[m][name]:.3f}" for m in measured),
            _runs(returns) or "not run",
            "done" if atom in believed else "-",
            "-" if outcome is None else "[green]done[/green]" if outcome.done[name] else "[red]not done[/red]",
        )
    console.print(per_goal)
    stages = Table(title="stages")
    stages.add_column("stage")
    stages.add_column("wall (s)", justify="right")
    for name, value in seconds.items():
        stages.add_row(name, f"{value:.1f}")
    stages.add_row("total", f"{sum(seconds.values()):.1f}")
    console.print(stages)
    console.print(
        f"demonstration: {recorded.duration_s:.1f} s simulated, {spec.goals_label} {spec.done_word} "
        f"{sum(recorded.seated.values())}/{len(recorded.seated)}; execution {log.status}, {log.summary()}; "
        + (
            "no ground truth from the robot"
            if outcome is None
            else f"task {'succeeded' if outcome.success else 'failed'} per the simulator"
        ),
        highlight=False,
    )


def _runs(returns: list[str]) -> str:
    """Returns in order, each run of the same one counted: '4x condition_never_met, success'."""
    runs = [(r, len(list(same))) for r, same in itertools.groupby(returns)]
    return ", ".join(f"{n}x {r}" if n > 1 else r for r, n in runs)


def _reaching(library, atom: str) -> set[str]:
    """The skills whose effects make a goal atom's predicate true (a cable's insert, a cap's tighten)."""
    from lemmo.pddl.domain import Atom, Literal

    predicate = Atom.parse(atom).predicate
    return {
        name
        for name, skill in library.skill_specs().items()
        if any(lit.positive and lit.atom.predicate == predicate for lit in map(Literal.parse, skill.effect))
    }


def _write_report(run: RunFolder, result: PipelineResult, title: str, stage_seconds: dict[str, float]) -> Path:
    """The run's report.html and its pictures (`lemmo.report.demo`), from what the pipeline produced."""
    from lemmo.report.demo import write_demo_report
    from lemmo.sim.session import VIDEO_RATE_HZ, VIDEO_SPEEDUP

    outcome = result.execution.outcome
    return write_demo_report(
        run,
        title=title,
        demonstration=result.demonstration,
        segmentation=result.segmentation,
        demo_plan=result.demo_plan,
        scene=result.scene,
        plan=result.plan,
        log=result.execution.log,
        outcome=None if outcome is None else outcome.to_dict(),
        video_frames=result.execution.frames,
        video_fps=result.execution.fps,
        video_note=f"{VIDEO_RATE_HZ:g} frames per simulated second, played {VIDEO_SPEEDUP:g}x faster",
        scene_image=None if result.scene_image is None else "scene.png",
        stage_seconds=stage_seconds,
    )


def register(app: typer.Typer) -> None:
    app.command("demo")(demo)
