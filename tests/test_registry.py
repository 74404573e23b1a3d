"""The task registry: tasks are found by name through entry points, and a broken registration is named at once."""

from __future__ import annotations

import os
import subprocess
import sys
from importlib.metadata import EntryPoint
from typing import Literal

import pytest

import lemmo.registry as registry
from lemmo.errors import SceneError
from lemmo.registry import TaskError, get_task, task_names
from lemmo.scene import scene_from_dict
from lemmo.scene.model import PlacedObject
from lemmo.scene.physics import Range
from lemmo.skills import ObjectSkillLibrary
from lemmo.task import Task


class Widget(PlacedObject):
    type: Literal["widget"]


class Gadget(PlacedObject):
    type: Literal["gadget"]


def _spec(name: str = "widgets", **changes) -> Task:
    fields = dict(
        name=name,
        description="put widgets down",
        library=ObjectSkillLibrary,
        object_types=(Widget,),
        goal_type="widget",
        random_scene=lambda seed, goals=None: None,
    )
    return Task(**{**fields, **changes})


GOOD = _spec()
NO_SUCH_GOAL = _spec(goal_type="gadget")
NOT_A_LIBRARY = _spec(library=dict)
MISNAMED = _spec(name="gadgets")
NOT_A_SPEC = object()
BAD_RANGES = _spec(physics_ranges={"spring_n_per_m": (1.0, 2.0)})
DEFAULT_WIDGETS = _spec(default=True)
DEFAULT_GADGETS = _spec(name="gadgets", default=True)
GADGETS = _spec(object_types=(Gadget,), goal_type="gadget", physics_ranges={"spring_n_per_m": Range(1, 2, "N/m", "")})


@pytest.fixture
def registered(monkeypatch):
    """Register entry points {name: [value, ...]} (this module's attributes) instead of the installed ones."""

    def register(points: dict[str, list[str]]) -> None:
        found = [
            EntryPoint(name, value, registry.ENTRY_POINT_GROUP) for name, values in points.items() for value in values
        ]
        monkeypatch.setattr(registry, "entry_points", lambda group: [p for p in found if p.group == group])
        registry.refresh()

    yield register
    monkeypatch.undo()
    registry.refresh()


def test_the_shipped_tasks_are_found_by_name_through_their_entry_points():
    assert {"cable", "cap"} <= set(task_names())
    cable = get_task("cable")
    assert cable.name == "cable" and cable.goal_type == "clip" and cable.has_simulator
    assert get_task("cap").library.NAME != cable.library.NAME


def test_the_default_task_is_the_one_that_declares_itself_so():
    assert registry.default_task() == next(name for name in task_names() if get_task(name).default)


def test_without_a_declared_default_the_only_task_is_the_default(registered):
    registered({"widgets": [f"{__name__}:GOOD"]})
    assert registry.default_task() == "widgets"


def test_no_default_among_several_or_two_declared_defaults_is_an_error_naming_the_tasks(registered):
    registered({"widgets": [f"{__name__}:GOOD"], "gadgets": [f"{__name__}:MISNAMED"]})
    with pytest.raises(TaskError, match="none is the default.*gadgets, widgets.*--task"):
        registry.default_task()
    registered({"widgets": [f"{__name__}:DEFAULT_WIDGETS"], "gadgets": [f"{__name__}:DEFAULT_GADGETS"]})
    with pytest.raises(TaskError, match="gadgets, widgets each declare themselves the default"):
        registry.default_task()


def test_a_users_task_registers_like_the_shipped_ones(registered):
    registered({"widgets": [f"{__name__}:GOOD"]})
    assert task_names() == ["widgets"] and get_task("widgets") is GOOD


def test_an_unknown_task_names_the_registered_ones(registered):
    registered({"widgets": [f"{__name__}:GOOD"]})
    with pytest.raises(TaskError, match="task 'knot' is not registered; registered tasks: widgets"):
        get_task("knot")


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("NO_SUCH_GOAL", r"goal_type: 'gadget' is not one of the task's object types \['widget'\]"),
        ("NOT_A_LIBRARY", "library: .* is not a SkillLibrary subclass"),
        ("MISNAMED", "holds the task 'gadgets'"),
        ("NOT_A_SPEC", "is a object, expected a Task"),
        ("BAD_RANGES", "physics_ranges: 'spring_n_per_m' is a tuple, expected a lemmo.scene.physics.Range"),
        ("NO_SUCH_ATTRIBUTE", "loading its entry point .* failed: AttributeError"),
    ],
)
def test_a_broken_registration_is_named_when_the_task_is_loaded(registered, value, message):
    registered({"widgets": [f"{__name__}:{value}"]})
    with pytest.raises(TaskError, match=message):
        get_task("widgets")


def test_two_packages_registering_one_name_are_refused(registered):
    registered({"widgets": [f"{__name__}:GOOD", "someone_else.tasks:TASK"]})
    with pytest.raises(TaskError, match="task 'widgets' is registered twice, by .*GOOD' and 'someone_else.tasks:TASK'"):
        get_task("widgets")


def _widget_scene(kind: str, **physics) -> dict:
    return {
        "task": "widgets",
        "objects": [{"name": "w1", "type": kind, "position": [0.5, 0.0, 0.0]}],
        "physics": {"seed": 0, **physics},
    }


def test_refresh_leaves_no_stale_scene_model(registered):
    """A task registered anew under the same name brings its own object types and physics: scenes validate against
    those, not the ones the first registration had."""
    registered({"widgets": [f"{__name__}:GOOD"]})
    assert scene_from_dict(_widget_scene("widget")).objects[0].type == "widget"
    with pytest.raises(SceneError, match="unknown physics parameter 'spring_n_per_m' for a widgets scene"):
        scene_from_dict(_widget_scene("widget", spring_n_per_m=1.5))
    registered({"widgets": [f"{__name__}:GADGETS"]})
    assert isinstance(scene_from_dict(_widget_scene("gadget", spring_n_per_m=1.5)).objects[0], Gadget)
    with pytest.raises(SceneError, match="has type 'widget', a widgets scene takes \\['gadget'\\]"):
        scene_from_dict(_widget_scene("widget"))


def test_finding_a_task_and_reading_its_scenes_imports_no_simulator():
    """A task's simulator (MuJoCo) is imported when a stage first uses it, not when the task is found."""
    code = (
        "import sys\n"
        "from lemmo.registry import get_task, simulated_task_names\n"
        "from lemmo.scene import default_scene_path, load_scene\n"
        "for name in simulated_task_names():\n"
        "    load_scene(default_scene_path(name)); get_task(name).physics_ranges\n"
        "print(sorted(m for m in sys.modules if m == 'mujoco' or m.endswith('.simulator')))\n"
    )
    ran = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert ran.returncode == 0, ran.stderr
    assert ran.stdout.strip() == "[]"


def test_a_task_that_does_not_load_is_skipped_with_a_warning_naming_it_by_what_goes_through_every_task(registered):
    registered({"widgets": [f"{__name__}:DEFAULT_WIDGETS"], "broken": ["lemmo_no_such_module:TASK"]})
    with pytest.warns(
        registry.PluginWarning, match=r"task 'broken': loading .* No module named 'lemmo_no_such_module'"
    ):
        assert registry.default_task() == "widgets"
    assert registry.simulated_task_names() == []  # warned once only: pytest's filter turns a second one into an error
    with pytest.raises(TaskError, match=r"task 'broken': loading its entry point .* No module named"):
        get_task("broken")  # a command that names it gets the error


def test_a_skipped_plugin_is_one_line_on_the_command_line(tmp_path):
    from support.distribution import install_distribution

    install_distribution(
        tmp_path, "lemmo_broken", "import lemmo_no_such_module\n", {"lemmo.tasks": {"x": "lemmo_broken:T"}}
    )
    done = subprocess.run(
        [
            sys.executable,
            "-c",
            "from lemmo.cli.main import run; run()",
            "scene",
            "random",
            "--out",
            str(tmp_path / "s.yaml"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
        env={
            "PATH": "/usr/bin",
            "PYTHONPATH": os.pathsep.join(filter(None, [os.environ.get("PYTHONPATH"), str(tmp_path)])),
            "MUJOCO_GL": "egl",
        },
    )
    assert done.returncode == 0, done.stderr
    assert done.stderr == (
        "warning: task 'x': loading its entry point 'lemmo_broken:T' failed: ModuleNotFoundError: "
        "No module named 'lemmo_no_such_module'; skipped\n"
    )
