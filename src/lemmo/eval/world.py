"""The simulated world per task, as the evaluator uses it: record a demonstration, draw a new scene, build the
world a plan runs in, read its ground truth. Evaluation may use `lemmo.sim`; the pipeline never does."""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import numpy as np

from lemmo.errors import LemmoError
from lemmo.scene import Scene, random_cable_scene, random_cap_scene

TASKS = ("cable", "cap")


def check_task(task: str) -> None:
    """LemmoError unless `task` is known and the simulator has a world for it."""
    if task not in TASKS:
        raise LemmoError(f"--task {task!r}: expected one of {', '.join(TASKS)}")
    if task == "cap" and importlib.util.find_spec("lemmo.sim.cap_demonstrator") is None:
        raise LemmoError("--task cap: the simulator has no cap world yet, so there is no cap demonstration to record "
                         "nor a cap scene to execute")


def record(task: str, scene: Scene, out: Path, seed: int):
    """Record the scripted demonstration of `task` in `scene` into `out`; the recorder's report."""
    check_task(task)
    if task == "cap":
        from lemmo.sim.cap_demonstrator import record_cap

        return record_cap(scene, out, seed=seed)
    from lemmo.sim.demonstrator import record_cable

    return record_cable(scene, out, seed=seed)


def sim_world(scene: Scene, seed: int):
    """The task's simulated world for `scene` (CableWorld or CapWorld)."""
    check_task(scene.task)
    if scene.task == "cap":
        from lemmo.sim import cap_world

        return cap_world.CapWorld(cap_world.world_spec(scene), seed=seed)
    from lemmo.sim import cable_world

    return cable_world.CableWorld(cable_world.world_spec(scene), seed=seed)


def new_scene(task: str, seed: int, clips: tuple[int, int]) -> Scene:
    """A new randomised scene: cable with between clips[0] and clips[1] clips (U and C mixed), or the two caps."""
    if task == "cap":
        return random_cap_scene(seed)
    n = int(np.random.default_rng([seed, 1]).integers(clips[0], clips[1] + 1))
    return random_cable_scene(seed, n)


class World:
    """A simulated world for a scene: `robot` is the controller the executor drives."""

    def __init__(self, scene: Scene, seed: int):
        from lemmo.sim.sim_robot import SimRobot

        self.scene = scene
        self.robot = SimRobot(sim_world(scene, seed))

    def image(self) -> np.ndarray:
        """The scene camera's view now (for an LLM planner)."""
        os.environ.setdefault("MUJOCO_GL", "egl")
        import mujoco

        from lemmo.sim.recorder import CAMERA_NAME

        world = self.robot.world
        renderer = mujoco.Renderer(world.model, height=240, width=320)
        try:
            renderer.update_scene(world.data, camera=CAMERA_NAME)
            return renderer.render().copy()
        finally:
            renderer.close()

    def done(self) -> dict[str, bool]:
        """Per goal object, whether the world says it is done (ground truth)."""
        from lemmo.sim.outcome import task_outcome

        return dict(task_outcome(self.robot, self.scene).done)
