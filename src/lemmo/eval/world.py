"""The simulated world per task, as the evaluator uses it: record a demonstration, draw a new scene, build the
world a plan runs in, read its ground truth. Evaluation may use `lemmo.sim`; the pipeline never does. Each piece
comes from the task's simulator (`lemmo.tasks`)."""

from __future__ import annotations

import numpy as np

from lemmo.errors import LemmoError
from lemmo.scene import Scene, random_scene
from lemmo.tasks import TaskError, simulated_task


def check_task(task: str) -> None:
    """LemmoError unless `task` is registered and has a simulator."""
    try:
        simulated_task(task)
    except TaskError as err:
        raise LemmoError(f"--task {task!r}: {err}") from None


def sim_world(scene: Scene, seed: int):
    """The task's simulated world for `scene`."""
    check_task(scene.task)
    return simulated_task(scene.task).simulator.world(scene, seed)


def new_scene(task: str, seed: int, goals: tuple[int, int] | None) -> Scene:
    """A new randomised scene: between goals[0] and goals[1] goal objects (cable: clips, U and C mixed), or the
    task's own draw where `goals` is None."""
    if goals is None:
        return random_scene(task, seed)
    n = int(np.random.default_rng([seed, 1]).integers(goals[0], goals[1] + 1))
    return random_scene(task, seed, n)
