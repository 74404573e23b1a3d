"""The evaluator's view of a task: whether it has a simulator to evaluate in, and the new random scenes of its
trials (recording and executing go through `lemmo.pipeline`)."""

from __future__ import annotations

import numpy as np

from lemmo.errors import LemmoError
from lemmo.registry import TaskError, simulated_task
from lemmo.scene import Scene, random_scene


def check_task(task: str) -> None:
    """LemmoError unless `task` is registered and has a simulator."""
    try:
        simulated_task(task)
    except TaskError as err:
        raise LemmoError(f"--task {task!r}: {err}") from None


def new_scene(task: str, seed: int, goals: tuple[int, int] | None) -> Scene:
    """A new randomised scene: between goals[0] and goals[1] goal objects (cable: clips, U and C mixed), or the
    task's own draw where `goals` is None."""
    if goals is None:
        return random_scene(task, seed)
    n = int(np.random.default_rng([seed, 1]).integers(goals[0], goals[1] + 1))
    return random_scene(task, seed, n)
