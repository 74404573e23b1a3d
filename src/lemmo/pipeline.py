"""The method end to end as library calls: record -> segment -> analyze -> plan -> execute (the demonstration in
the simulator, the new scene on any registered robot, the simulator by default).

`run_pipeline(config, run)` is what `lemmo demo` does (the report is the CLI's last stage); the stage functions
(`record_demonstration`, `segment`, `learn`, `plan_scene`, `execute_in_sim`) are what the evaluation runs per trial
and group (`lemmo.eval.trial`). Each artifact of `run_pipeline` is written into the run folder as it is made.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from lemmo.planning import ExecutionLog, Plan, Planner, SkillMemory, execute, make_planner
from lemmo.reasoning.demo_plan import DemoTaskPlan
from lemmo.registry import simulated_task
from lemmo.report.run import RunFolder
from lemmo.robots import DEFAULT_ROBOT, open_robot
from lemmo.scene import Scene, default_scene_path, load_scene, random_scene, scene_to_yaml
from lemmo.tactile.segment import Segmentation

Stage = Callable[[str, str, Callable[[], Any]], Any]
"""Runs one stage: (name, what it does, the call) -> the call's result (a progress display, a timer)."""


def _plain(name: str, what: str, call: Callable[[], Any]) -> Any:
    return call()


def record_demonstration(task: str, out: str | Path, seed: int = 0, camera: bool = True):
    """Record `task`'s scripted demonstration in its shipped scene into `out` (without the camera stream where
    `camera` is False); the recorder's report."""
    return simulated_task(task).simulator.record(load_scene(default_scene_path(task)), out, seed=seed, camera=camera)


def segment(demo_file: str | Path) -> Segmentation:
    """The tactile segmentation of a demonstration file (the analytic classifier)."""
    from lemmo.tactile.pipeline import segment_file

    return segment_file(demo_file)


def learn(
    demo_file: str | Path,
    task: str,
    reasoner: str = "symbolic",
    stateful: bool = True,
    ablation: str = "none",
    segmentation: Segmentation | None = None,
) -> DemoTaskPlan:
    """The demonstration task plan of `demo_file`, learned with the task's skill library."""
    from lemmo.reasoning.analyzer import analyze
    from lemmo.reasoning.reasoner import make_reasoner

    return analyze(
        demo_file, task, make_reasoner(reasoner, stateful=stateful), ablation=ablation, segmentation=segmentation
    )


def plan_scene(
    demo_plan: DemoTaskPlan, scene: Scene, reasoner: str = "symbolic", image: np.ndarray | None = None
) -> tuple[Plan, Planner]:
    """A validated plan for `scene` from the demonstration task plan, and the planner that monitors its execution."""
    planner = make_planner(reasoner, demo_plan)
    return planner.plan(scene, image=image), planner


@dataclass
class Execution:
    """A plan executed: the log, the world's truth where the robot knows it (the simulator), the camera frames
    (with `video`, where the robot keeps them)."""

    log: ExecutionLog
    outcome: Any
    frames: list[np.ndarray] = field(default_factory=list)
    fps: float = 0.0


def execute_in_sim(
    plan: Plan,
    scene: Scene,
    planner: Planner,
    seed: int = 0,
    video: bool = False,
    progress: Callable | None = None,
    memory: Callable[[Any], SkillMemory | None] | None = None,
) -> Execution:
    """Execute `plan` in a simulated session of `scene`, the planner monitoring each return; `memory`, given the
    session's robot, recalls skills executions before this one ran from the same start (`lemmo.eval.sharing`)."""
    from lemmo.sim.session import SimSession

    with SimSession(scene, seed=seed, video=video) as session:
        return _execute(plan, scene, planner, session, progress, memory(session.robot) if memory else None)


def _execute(
    plan: Plan, scene: Scene, planner: Planner, session, progress: Callable | None, memory: SkillMemory | None = None
) -> Execution:
    log = execute(plan, session.robot, scene, planner, progress=progress, memory=memory)
    frames = getattr(session, "frames", [])  # a simulated session's video; a robot's camera stays on its side
    return Execution(log, session.outcome(), frames, getattr(session, "fps", 0.0))


@dataclass(frozen=True)
class PipelineConfig:
    """One end-to-end run: the task, the reasoner, the seed of the demonstration, the new scene and the noise."""

    task: str
    reasoner: str = "symbolic"
    stateful: bool = True
    seed: int = 0
    goals: int | None = None
    video: bool = False
    robot: str = DEFAULT_ROBOT
    """NAME[:OPTIONS] of the registered robot the new scene is executed on (`lemmo.robots`)."""


@dataclass
class PipelineResult:
    """What each stage produced, and its wall time."""

    config: PipelineConfig
    demonstration: Path
    recorded: Any
    segmentation: Segmentation
    demo_plan: DemoTaskPlan
    scene: Scene
    scene_image: np.ndarray | None
    plan: Plan
    execution: Execution
    stage_seconds: dict[str, float] = field(default_factory=dict)


def run_pipeline(
    config: PipelineConfig, run: RunFolder, stage: Stage = _plain, progress: Callable | None = None
) -> PipelineResult:
    """Record the task's demonstration, segment and analyze it, draw a new scene, plan and execute it; every
    artifact goes into `run` (demonstration.h5, segmentation.json, demo_plan.json, scene.yaml, plan.json,
    execution_log.json). `stage` wraps each stage (a spinner); `progress` gets each executed skill's record."""
    from lemmo.report import plots

    spec = simulated_task(config.task)
    seconds: dict[str, float] = {}

    def timed(name: str, what: str, call: Callable[[], Any]) -> Any:
        started = time.perf_counter()
        result = stage(name, what, call)
        seconds[name] = time.perf_counter() - started
        return result

    demo_file = run.file("demonstration.h5")
    demo_scene = load_scene(default_scene_path(config.task))
    recorded = timed(
        "record",
        f"the {config.task} demonstration ({', '.join(demo_scene.goal_order)})",
        lambda: record_demonstration(config.task, demo_file, config.seed),
    )
    segmentation = timed("segment", "tactile patterns -> object status events", lambda: segment(demo_file))
    run.write_model("segmentation.json", segmentation)
    demo_plan = timed(
        "analyze",
        f"demonstration -> task plan ({config.reasoner} reasoner)",
        lambda: learn(demo_file, config.task, config.reasoner, config.stateful, segmentation=segmentation),
    )
    run.write_model("demo_plan.json", demo_plan)
    scene = random_scene(config.task, config.seed, config.goals)
    run.write_text("scene.yaml", scene_to_yaml(scene))
    goals = " ".join(scene.object(g).summary() for g in scene.goal_order)
    # one session: the scene's view from its camera, then the run
    with open_robot(config.robot, scene, seed=config.seed, video=config.video) as session:
        image = session.image()
        if image is not None:
            run.write_bytes("scene.png", plots.png(image))
        plan, planner = timed(
            "plan",
            f"new scene: {len(scene.goal_order)} {spec.goals_label} ({goals})",
            lambda: plan_scene(demo_plan, scene, config.reasoner, image),
        )
        run.write_model("plan.json", plan)
        execution = timed(
            "execute",
            f"the plan on robot '{config.robot}', the planner monitoring each return",
            lambda: _execute(plan, scene, planner, session, progress),
        )
    run.write_model("execution_log.json", execution.log)
    return PipelineResult(config, demo_file, recorded, segmentation, demo_plan, scene, image, plan, execution, seconds)
