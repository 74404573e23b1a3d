"""`lemmo execute`: run a plan in the simulated world, skill by skill, with the planner monitoring each return.

This module is also where the CLI meets the simulator (`SimExecution`): the world built from the scene, its
robot, the camera frames for the video, and the ground-truth outcome — none of which the pipeline sees.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import typer
from rich.console import Console

from lemmo.errors import LemmoError
from lemmo.scene.model import Scene

VIDEO_SIZE_PX = (320, 240)
VIDEO_RATE_HZ = 2.0  # frames per simulated second: offscreen rendering costs ~0.14 s a frame on a 2-core machine
VIDEO_SPEEDUP = 5.0  # the video plays this much faster than the execution
class SimExecution:
    """A simulated world for a scene: `robot` is the RobotController the executor drives."""

    def __init__(self, scene: Scene, seed: int = 0, video: bool = False):
        os.environ.setdefault("MUJOCO_GL", "egl")
        if scene.task not in ("cable", "cap"):
            raise LemmoError(f"the simulator has no {scene.task} world: only cable and cap scenes can be executed")
        import mujoco

        from lemmo.sim import cable_world, cap_world
        from lemmo.sim.recorder import CAMERA_NAME
        from lemmo.sim.sim_robot import SimRobot

        self.scene = scene
        if scene.task == "cable":
            self.world = cable_world.CableWorld(cable_world.world_spec(scene), seed=seed)
        else:
            self.world = cap_world.CapWorld(cap_world.world_spec(scene), seed=seed)
        self.robot = SimRobot(self.world)
        self.fps = VIDEO_RATE_HZ * VIDEO_SPEEDUP
        self.frames: list[np.ndarray] = []
        self._next_frame_s = 0.0
        width, height = VIDEO_SIZE_PX
        self._renderer = mujoco.Renderer(self.world.model, height=height, width=width)
        self._camera = CAMERA_NAME
        if video:
            self.world.camera_listeners.append(self._on_camera)

    def _on_camera(self, sample) -> None:
        if sample.t_s >= self._next_frame_s:
            self.frames.append(self.image())
            self._next_frame_s = sample.t_s + 1.0 / VIDEO_RATE_HZ

    def image(self) -> np.ndarray:
        """The third-person camera's view now (RGB)."""
        self._renderer.update_scene(self.world.data, camera=self._camera)
        return self._renderer.render().copy()

    def outcome(self):
        from lemmo.sim.outcome import task_outcome

        return task_outcome(self.robot, self.scene)

    def close(self) -> None:
        self._renderer.close()


def scene_image(scene: Scene) -> np.ndarray | None:
    """The camera image of a new scene for the LLM planner (None where the simulator has no world for it)."""
    if scene.task not in ("cable", "cap"):
        return None
    sim = SimExecution(scene)
    try:
        return sim.image()
    finally:
        sim.close()


def print_record(console: Console, record) -> None:
    """One line per executed skill."""
    colour = "green" if record.ok else "red"
    line = (f"{record.index + 1:3d} {record.step:<28} [{colour}]{record.outcome}[/{colour}] "
            f"{record.end_s - record.start_s:6.2f} s  -> {record.decision}")
    console.print(line, highlight=False)
    early = (record.diagnosis or "").startswith("condition met too early")
    if record.diagnosis and (early or not record.ok):
        console.print(f"      {record.diagnosis}", style="yellow", highlight=False)


def summary_json(log, outcome) -> dict:
    """The object `--json` prints: per-skill returns, how the execution ended, the world's ground truth."""
    return {
        "status": log.status, "reason": log.reason, "planner": log.planner, "retries": log.retries,
        "replans": log.replans, "duration_s": round(log.duration_s, 3), "wall_s": round(log.wall_s, 3),
        "skills": [{"step": s.step, "attempt": s.attempt, "outcome": s.outcome, "message": s.message,
                    "diagnosis": s.diagnosis, "decision": s.decision} for s in log.skills],
        "goals_believed_reached": log.goals_believed_reached,
        "outcome": None if outcome is None else outcome.to_dict(),
    }


def register(app: typer.Typer) -> None:
    @app.command("execute")
    def execute(
        plan: Path = typer.Argument(..., help="Plan file (JSON, from `lemmo plan`)."),
        scene: Path = typer.Option(..., "--scene", help="The scene the plan was made for (YAML)."),
        seed: int = typer.Option(0, "--seed", help="Seed of the simulated sensors' noise."),
        as_json: bool = typer.Option(False, "--json", help="Print one JSON object instead of progress lines."),
        reasoner: str | None = typer.Option(None, "--reasoner", help="Planner monitoring the returns (default: the plan's)."),
        log_out: Path | None = typer.Option(None, "--log", help="Also write the execution log (JSON)."),
    ) -> None:
        """Execute a plan in the simulator; each skill's return goes to the planner (continue/retry/re-plan)."""
        from lemmo.planning import execute as run_plan
        from lemmo.planning import load_plan, planner_for
        from lemmo.scene import load_scene

        loaded_plan = load_plan(plan)
        loaded = load_scene(scene)
        loaded_plan.check_scene(loaded, plan)
        planner = planner_for(loaded_plan, reasoner)
        console = Console()
        sim = SimExecution(loaded, seed=seed)
        try:
            log = run_plan(loaded_plan, sim.robot, loaded, planner,
                           progress=None if as_json else (lambda r: print_record(console, r)))
            outcome = sim.outcome()
        finally:
            sim.close()
        if log_out is not None:
            log.save(log_out)
        if as_json:
            typer.echo(json.dumps(summary_json(log, outcome), indent=1))
            return
        done = ", ".join(f"{k}: {'done' if v else 'not done'}" for k, v in outcome.done.items())
        console.print(f"execution {log.status}{': ' + log.reason if log.reason else ''}; "
                      f"simulator ground truth: {'success' if outcome.success else 'failure'} ({done})", highlight=False)
        if not outcome.success:
            raise typer.Exit(1)
