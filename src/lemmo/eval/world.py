"""The evaluator's view of a task: whether it has everything an evaluation needs from it (checked before the first
trial), and the new random scenes of its trials (recording and executing go through `lemmo.pipeline`)."""

from __future__ import annotations

import numpy as np

from lemmo.errors import LemmoError
from lemmo.eval.benchmark import benchmark
from lemmo.registry import TaskError, simulated_task
from lemmo.scene import Scene, load_scene, random_scene
from lemmo.task import TaskSimulator

_SIMULATOR_NEEDS = (
    ("world", "a world (TaskSimulator.world)"),
    ("record", "a scripted demonstrator (TaskSimulator.record)"),
    ("outcome", "a judge of the outcome (TaskSimulator.outcome)"),
)
"""What every trial of an evaluation calls on the task's simulator, and how a missing one is named."""


def missing_for_eval(task: str, condition_trials: bool = True) -> list[str]:
    """What the evaluation needs from `task` and does not find, in words ([] when nothing is missing): the
    simulator's world, scripted demonstrator, judge of the outcome and reference model; a demonstration scene that
    loads; a valid benchmark definition (`lemmo.eval.benchmark`) and, where that has Table I rows and
    `condition_trials`, the simulator's condition trial.

    Args:
        task: the task's registered name.
        condition_trials: whether the run evaluates Table I's rows.

    Returns:
        One phrase per missing thing ('a reference model (...)').

    Raises:
        LemmoError: the task is not registered, has no simulator, or its simulator does not load.
    """
    try:
        spec = simulated_task(task)
        simulator = spec.simulator
    except TaskError as err:
        raise LemmoError(f"--task {task!r}: {err}") from None
    except Exception as err:  # noqa: BLE001 - a task's own code: whatever it raises is reported as the task's
        raise LemmoError(f"--task {task!r}: its simulator does not load: {type(err).__name__}: {err}") from None
    kind = type(simulator)
    missing = [what for name, what in _SIMULATOR_NEEDS if getattr(kind, name) is getattr(TaskSimulator, name)]
    if not simulator.judges_plans:
        missing.append("a reference model (TaskSimulator.reference, lemmo.eval.reference)")
    if spec.demo_scene is None:
        missing.append("a demonstration scene (Task.demo_scene)")
    else:
        try:
            load_scene(spec.demo_scene)
        except LemmoError as err:
            missing.append(f"a demonstration scene that loads ({err})")
    try:
        rows = benchmark(task).rows
    except LemmoError as err:
        missing.append(f"a valid benchmark definition ({err})")
        rows = {}
    if rows and condition_trials and kind.condition_trial is TaskSimulator.condition_trial:
        missing.append(
            "a Table I trial for its benchmark's rows (TaskSimulator.condition_trial; or --condition-trials 0)"
        )
    return missing


def check_task(task: str, condition_trials: bool = True) -> None:
    """Refuse, in one line, a task the evaluation cannot run to the end (`missing_for_eval`), before any trial.

    Args:
        task: the task's registered name.
        condition_trials: whether the run evaluates Table I's rows.

    Raises:
        LemmoError: naming everything missing.
    """
    missing = missing_for_eval(task, condition_trials)
    if missing:
        raise LemmoError(f"--task {task!r}: cannot be evaluated: it lacks {'; '.join(missing)}")


def new_scene(task: str, seed: int, goals: tuple[int, int] | None) -> Scene:
    """A new randomised scene: between goals[0] and goals[1] goal objects (cable: clips, U and C mixed), or the
    task's own draw where `goals` is None."""
    if goals is None:
        return random_scene(task, seed)
    n = int(np.random.default_rng([seed, 1]).integers(goals[0], goals[1] + 1))
    return random_scene(task, seed, n)
