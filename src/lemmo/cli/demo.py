"""`lemmo demo`: the whole method end to end in the simulator, into runs/<UTC time>/ with a report.html.

Stages (each a library call): record the default demonstration (`lemmo.sim`), segment its tactile streams
(`lemmo.tactile`), analyze it into a demonstration task plan (`lemmo.reasoning`), plan a new randomised scene
(`lemmo.planning`: cable, `--clips` clips; cap, an inner and an outer cap), execute the plan in the simulator with
the planner monitoring (a cap's tighten stroke that ends before the cap seats is retried), and write the report
(`lemmo.report`). Every number printed is one computed in this run.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable
from pathlib import Path

import typer
from rich.console import Console
from rich.table import Table

from lemmo.errors import LemmoError
from lemmo.scene.workspace import MAX_RANDOM_CLIPS

KEY_FRAMES_MAX = 8
_GOALS = {"cable": "clips", "cap": "caps"}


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


def register(app: typer.Typer) -> None:
    @app.command("demo")
    def demo(
        task: str = typer.Option("cable", "--task", help="cable or cap."),
        reasoner: str = typer.Option("symbolic", "--reasoner", help="'symbolic' (default, no network) or 'llm:MODEL'."),
        seed: int = typer.Option(0, "--seed", help="Seed of the new scene and of the simulated noise."),
        clips: int = typer.Option(4, "--clips", min=1, max=MAX_RANDOM_CLIPS, help="Clips in the new cable scene (U and C mixed)."),
        runs: Path = typer.Option(Path("runs"), "--runs", help="Folder the run folder is created in."),
        video: bool = typer.Option(True, "--video/--no-video", help="Record the execution camera video."),
        stateful: bool = typer.Option(
            True, "--stateful/--plain",
            help="Symbolic: 'force below' conditions (insert) as peak-then-drop (default; a plain threshold stops at the engage force).",
        ),
    ) -> None:
        """Record, segment, analyze, plan a new scene, execute it and write runs/<time>/report.html."""
        if task not in ("cable", "cap"):
            raise LemmoError(f"--task {task!r}: expected cable or cap")
        os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: recording and video render offscreen
        from lemmo.cli.execute import VIDEO_RATE_HZ, VIDEO_SPEEDUP, SimExecution, print_record
        from lemmo.demonstration import load
        from lemmo.planning import execute as run_plan
        from lemmo.planning import make_planner
        from lemmo.reasoning.analyzer import analyze
        from lemmo.reasoning.frames import key_frames
        from lemmo.reasoning.reasoner import make_reasoner
        from lemmo.report import plots
        from lemmo.report.html import ReportInputs, render_report
        from lemmo.report.run import create_run
        from lemmo.scene import default_scene_path, load_scene, random_cable_scene, random_cap_scene, scene_to_yaml
        from lemmo.sim.cap_demonstrator import record_cap
        from lemmo.sim.demonstrator import record_cable
        from lemmo.skills.loading import load_library
        from lemmo.tactile.pipeline import segment_file

        console = Console()
        run = create_run(runs)
        console.print(f"run folder: {run.path}", highlight=False)
        stages = _Stages(console)
        demo_scene = load_scene(default_scene_path(task))
        demo_file = run.file("demonstration.h5")
        recorded = stages.run("record", f"the {task} demonstration ({', '.join(demo_scene.goal_order)})",
                              lambda: (record_cable if task == "cable" else record_cap)(demo_scene, demo_file, seed=seed))
        segmentation = stages.run("segment", "tactile patterns -> object status events",
                                  lambda: segment_file(demo_file))
        run.write_model("segmentation.json", segmentation)
        demo_plan = stages.run("analyze", f"demonstration -> task plan ({reasoner} reasoner)",
                               lambda: analyze(demo_file, task, make_reasoner(reasoner, stateful=stateful), segmentation=segmentation))
        run.write_model("demo_plan.json", demo_plan)

        scene = random_cable_scene(seed, clips) if task == "cable" else random_cap_scene(seed)
        goals = " ".join(scene.object(g).kind if task == "cable" else g for g in scene.goal_order)
        run.write_text("scene.yaml", scene_to_yaml(scene))
        sim = SimExecution(scene, seed=seed, video=video)
        try:
            image = sim.image()
            run.write_bytes("scene.png", plots.png(image))
            planner = make_planner(reasoner, demo_plan)
            plan = stages.run("plan", f"new scene: {len(scene.goal_order)} {_GOALS[task]} ({goals})",
                              lambda: planner.plan(scene, image=image))
            run.write_model("plan.json", plan)
            console.print(f"plan: {len(plan.steps)} steps, {plan.provenance.rounds} round(s)", highlight=False)
            log = stages.run("execute", "the plan in the simulator, the planner monitoring each return",
                             lambda: run_plan(plan, sim.robot, scene, planner,
                                              progress=lambda r: print_record(console, r)))
            outcome = sim.outcome()
            frames, fps = sim.frames, sim.fps
        finally:
            sim.close()
        run.write_model("execution_log.json", log)

        def report() -> Path:
            skill_plots = {}
            for record in log.skills:
                figure = plots.skill_forces_png(record)
                if figure is not None:
                    name = f"plots/skill_{record.index + 1:03d}.png"
                    run.write_bytes(name, figure)
                    skill_plots[record.index] = name
            run.write_bytes("plots/segmentation.png", plots.segmentation_png(segmentation))
            times = segmentation.key_timestamps_s[:KEY_FRAMES_MAX]
            frames_out = []
            with load(demo_file) as d:
                for i, kf in enumerate(key_frames(d, times, [None] * len(times))):
                    run.write_bytes(f"frames/key_{i + 1:02d}.png", plots.png(kf.image))
                    frames_out.append((f"frames/key_{i + 1:02d}.png", f"t = {kf.t_s:.2f} s"))
            video_name = None
            if frames:
                plots.write_video(frames, fps, run.file("execution.mp4"))
                video_name = "execution.mp4"
            return run.write_text("report.html", render_report(ReportInputs(
                title=f"lemmo demo: {task}, {len(scene.goal_order)} {_GOALS[task]}, {reasoner} reasoner",
                scene_description=scene.description, demo_plan=demo_plan, plan=plan, log=log,
                outcome=outcome.to_dict(), demonstration_file="demonstration.h5", key_frames=frames_out,
                timeline_png="plots/segmentation.png", skill_plots=skill_plots, video=video_name,
                video_note=f"{VIDEO_RATE_HZ:g} frames per simulated second, played {VIDEO_SPEEDUP:g}x faster",
                scene_image="scene.png", stage_seconds=dict(stages.seconds))))

        page = stages.run("report", "plots, key frames, video, report.html", report)
        run.write_text("run.json", json.dumps({
            "task": task, "reasoner": reasoner, "stateful": stateful, "seed": seed, "clips": clips if task == "cable" else None,
            "stage_wall_s": {k: round(v, 2) for k, v in stages.seconds.items()},
            "demonstration": {"simulated_s": round(recorded.duration_s, 2), "seated": recorded.seated},
            "execution": {"status": log.status, "skills": len(log.skills), "skill_errors": sum(not s.ok for s in log.skills),
                          "simulated_s": round(log.duration_s, 2)},
            "outcome": outcome.to_dict()}, indent=1) + "\n")
        _summary(console, scene, load_library(task).goal_atoms(scene), log, outcome, recorded, stages.seconds)
        console.print(f"report: {page}", highlight=False)


def _summary(console: Console, scene, goal_atoms: tuple[str, ...], log, outcome, recorded,
             seconds: dict[str, float]) -> None:
    cable = scene.task == "cable"
    skill = "insert" if cable else "tighten"
    per_goal = Table(title=f"new scene: per {_GOALS[scene.task][:-1]}")
    for column in (_GOALS[scene.task][:-1], "kind" if cable else "final torque (N*m)", f"{skill} returns",
                   "executor believes", "simulator says"):
        per_goal.add_column(column)
    believed = set(log.goals_believed_reached)
    for goal, atom in zip(scene.goal_order, goal_atoms):
        returns = [s.outcome for s in log.skills if s.skill == skill and goal in (s.target, s.context)]
        per_goal.add_row(goal, scene.object(goal).kind if cable else f"{outcome.final_torque_nm[goal]:.3f}",
                         ", ".join(returns) or "not run",
                         ("mounted" if cable else "tightened") if atom in believed else "-",
                         "[green]seated[/green]" if outcome.done[goal] else "[red]not seated[/red]")
    console.print(per_goal)
    stages = Table(title="stages")
    stages.add_column("stage")
    stages.add_column("wall (s)", justify="right")
    for name, value in seconds.items():
        stages.add_row(name, f"{value:.1f}")
    stages.add_row("total", f"{sum(seconds.values()):.1f}")
    console.print(stages)
    errors = sum(1 for s in log.skills if not s.ok)
    console.print(f"demonstration: {recorded.duration_s:.1f} s simulated, {_GOALS[scene.task]} seated "
                  f"{sum(recorded.seated.values())}/{len(recorded.seated)}; execution {log.status}, "
                  f"{len(log.skills)} skills, {errors} skill error(s); task "
                  f"{'succeeded' if outcome.success else 'failed'} per the simulator", highlight=False)
