"""The evaluation checks everything it needs from a task before its first trial, and refuses in one line naming
what is missing."""

from __future__ import annotations

import dataclasses

import pytest

from lemmo.errors import LemmoError
from lemmo.eval import runner, world
from lemmo.eval.runner import EvalConfig, evaluate
from lemmo.registry import get_task, simulated_task
from lemmo.task import TaskSimulator


class _WithoutReference(TaskSimulator):
    """A simulator with a world, a demonstrator and a judge, but no reference model."""

    def world(self, scene, seed):
        raise AssertionError("no trial may run")

    record = outcome = world


def _drawer(**changes):
    """The peg task under another name, with the simulator and demonstration scene of `changes`."""
    return dataclasses.replace(get_task("peg"), name="drawer", **changes)


@pytest.fixture
def registered(monkeypatch):
    """Registers a task under the name 'drawer' for the evaluation's checks."""

    def register(task):
        found = lambda name: task if name == "drawer" else simulated_task(name)  # noqa: E731
        monkeypatch.setattr(world, "simulated_task", found)
        monkeypatch.setattr(runner, "simulated_task", found)

    return register


@pytest.mark.parametrize("task", ["cable", "cap", "peg"])
def test_the_shipped_tasks_lack_nothing(task):
    assert world.missing_for_eval(task) == []


def test_a_task_without_a_reference_model_or_demonstration_scene_is_refused_before_any_trial(registered, monkeypatch):
    registered(_drawer(load_simulator=_WithoutReference, demo_scene=None))
    trials = []
    monkeypatch.setattr(runner, "run_trial", trials.append)
    with pytest.raises(LemmoError) as refused:
        evaluate(EvalConfig(task="drawer", trials=2))
    said = str(refused.value)
    assert said == (
        "--task 'drawer': cannot be evaluated: it lacks a reference model (TaskSimulator.reference, "
        "lemmo.eval.reference); a demonstration scene (Task.demo_scene)"
    )
    assert "\n" not in said and trials == []


def test_a_simulator_that_does_not_load_is_named(registered):
    def broken():
        raise ModuleNotFoundError("No module named 'mujoco_drawer'")

    registered(_drawer(load_simulator=broken))
    with pytest.raises(LemmoError, match="--task 'drawer': its simulator does not load: ModuleNotFoundError: No mod"):
        world.check_task("drawer")
