"""The old task API, for one release: a package written against `lemmo.tasks.spec` (TaskSpec, TaskSimulator, lazy),
`lemmo.tasks.get_task` and the recorder's old path still works, each name warning with its new spelling."""

from __future__ import annotations

import warnings
from importlib.metadata import EntryPoint
from typing import Literal

import pytest

import lemmo.registry as registry
from lemmo.scene.model import PlacedObject
from lemmo.skills import ObjectSkillLibrary
from lemmo.task import Task

CALLS: list[tuple] = []


class Widget(PlacedObject):
    type: Literal["widget"]


def build_world(scene, seed):
    CALLS.append(("world", scene, seed))
    return "a widget world"


def record_widgets(scene, out, seed=0, preview_dir=None, images="video", camera=True):
    CALLS.append(("record", scene, out, seed, images, camera))
    return "recorded"


def outcome(world, scene):
    return {"world": world}


def _old_style_task():
    """A task package's TASK as the old API wrote it."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        from lemmo.tasks.spec import TaskSimulator, TaskSpec, lazy

    return TaskSpec(
        name="widgets",
        description="put widgets down",
        library=ObjectSkillLibrary,
        object_types=(Widget,),
        goal_type="widget",
        random_scene=lambda seed, goals=None: None,
        simulator=TaskSimulator(
            world=lazy(f"{__name__}:build_world"),
            record=lazy(f"{__name__}:record_widgets"),
            outcome=lazy(f"{__name__}:outcome"),
        ),
    )


OLD_STYLE = _old_style_task()


@pytest.fixture
def registered(monkeypatch):
    point = EntryPoint("widgets", f"{__name__}:OLD_STYLE", registry.ENTRY_POINT_GROUP)
    monkeypatch.setattr(registry, "entry_points", lambda group: [point] if group == point.group else [])
    registry.refresh()
    yield
    monkeypatch.undo()
    registry.refresh()


@pytest.mark.parametrize(
    ("name", "new"),
    [
        ("TaskSpec", "lemmo.task.Task"),
        ("TaskSimulator", "lemmo.task.TaskSimulator"),
        ("lazy", "TaskSimulator subclass"),
        ("ConditionRow", "lemmo.eval.benchmark.ConditionRow"),
        ("TaskOutcome", "lemmo.task.TaskOutcome"),
    ],
)
def test_each_old_name_warns_with_its_new_spelling(name, new):
    import lemmo.tasks.spec as spec

    with pytest.warns(DeprecationWarning, match=f"lemmo.tasks.spec.{name} is deprecated: use .*{new}"):
        getattr(spec, name)


@pytest.mark.parametrize("name", ["get_task", "task_names", "simulated_task", "TaskError", "refresh"])
def test_the_old_registry_names_warn_and_are_the_core_ones(name):
    import lemmo.tasks

    with pytest.warns(DeprecationWarning, match=f"lemmo.tasks.{name} is deprecated: use lemmo.registry.{name}"):
        assert getattr(lemmo.tasks, name) is getattr(registry, name)


def test_the_old_default_task_warns_and_is_the_declared_default():
    import lemmo.tasks

    with pytest.warns(
        DeprecationWarning, match=r"lemmo.tasks.DEFAULT_TASK is deprecated: use lemmo.registry.default_task\(\)"
    ):
        assert lemmo.tasks.DEFAULT_TASK == registry.default_task()


def test_the_recorders_old_path_warns_and_is_the_generic_recorder():
    from lemmo.sim.demonstrator import record_demonstration
    from lemmo.tasks.cable import demonstrator

    with pytest.warns(DeprecationWarning, match="use lemmo.sim.demonstrator.record_demonstration"):
        assert demonstrator.record_demonstration is record_demonstration


def test_an_old_style_task_registers_and_runs_its_simulator_through_the_adapter(registered):
    CALLS.clear()
    with pytest.warns(DeprecationWarning, match="lemmo.tasks.get_task is deprecated"):
        from lemmo.tasks import get_task
    task = get_task("widgets")
    assert isinstance(task, Task) and task.has_simulator and registry.simulated_task_names() == ["widgets"]
    simulator = registry.simulated_task("widgets").simulator
    assert simulator.world("scene", 3) == "a widget world"
    assert simulator.record("scene", "out.h5", seed=2, camera=False) == "recorded"
    assert simulator.outcome("a widget world", "scene") == {"world": "a widget world"}
    assert CALLS == [("world", "scene", 3), ("record", "scene", "out.h5", 2, "video", False)]
    assert not simulator.judges_plans  # the old spec gave no reference model
