"""Tasks are plugins: each is a `TaskSpec` registered under the entry-point group `lemmo.tasks`, found by name.

lemmo's own tasks (`lemmo.tasks.cable`, `lemmo.tasks.cap`) register the same way a user's package does, in its
pyproject: `[project.entry-points."lemmo.tasks"] mytask = "mypkg.task:TASK"`. The stages import only this
registry, never a task's folder. docs/tasks.md says how to write one.
"""

from __future__ import annotations

from functools import cache
from importlib.metadata import entry_points

from lemmo.errors import LemmoError
from lemmo.tasks.spec import ConditionRow, RandomScene, TaskSimulator, TaskSpec

ENTRY_POINT_GROUP = "lemmo.tasks"
DEFAULT_TASK = (
    "cable"  # what `lemmo demo`, `lemmo record` and `lemmo scene random` run when no task is named: the paper's first
)


class TaskError(LemmoError):
    """A task is not registered, or its registration is broken."""


@cache
def _entry_points() -> dict[str, list]:
    found: dict[str, list] = {}
    for point in entry_points(group=ENTRY_POINT_GROUP):
        if point.value not in (p.value for p in found.get(point.name, [])):
            found.setdefault(point.name, []).append(point)
    return found


def refresh() -> None:
    """Forget what was found, so that tasks installed since (`pip install -e`) are found."""
    _entry_points.cache_clear()
    get_task.cache_clear()


@cache
def get_task(name: str) -> TaskSpec:
    """The registered task called `name`; TaskError naming the registered ones otherwise."""
    points = _entry_points().get(name)
    if not points:
        known = ", ".join(task_names()) or "none (is lemmo installed, e.g. `pip install -e .`?)"
        raise TaskError(f"task '{name}' is not registered; registered tasks: {known}")
    if len(points) > 1:
        raise TaskError(
            f"task '{name}' is registered twice, by {' and '.join(repr(p.value) for p in points)}: "
            f"uninstall one, or rename it"
        )
    point = points[0]
    try:
        spec = point.load()
    except Exception as err:
        raise TaskError(
            f"task '{name}': loading its entry point '{point.value}' failed: {type(err).__name__}: {err}"
        ) from None
    if not isinstance(spec, TaskSpec):
        raise TaskError(f"task '{name}': entry point '{point.value}' is a {type(spec).__name__}, expected a TaskSpec")
    if spec.name != name:
        raise TaskError(f"task '{name}': entry point '{point.value}' holds the task '{spec.name}'")
    problem = spec.problem()
    if problem:
        raise TaskError(f"task '{name}' ({point.value}): {problem}")
    return spec


def task_names() -> list[str]:
    """Every registered task's name, sorted."""
    return sorted(_entry_points())


def simulated_task_names() -> list[str]:
    """The registered tasks that have a simulator, sorted."""
    return [name for name in task_names() if get_task(name).simulator is not None]


def simulated_task(name: str) -> TaskSpec:
    """The registered task `name`, which must have a simulator; TaskError saying which tasks have one otherwise."""
    spec = get_task(name)
    if spec.simulator is None:
        raise TaskError(
            f"task '{name}' has no simulator: it can be analyzed and planned from a real recording, "
            f"not recorded or executed here; simulated tasks: {', '.join(simulated_task_names())}"
        )
    return spec


__all__ = [
    "DEFAULT_TASK",
    "ENTRY_POINT_GROUP",
    "ConditionRow",
    "RandomScene",
    "TaskError",
    "TaskSimulator",
    "TaskSpec",
    "get_task",
    "refresh",
    "simulated_task",
    "simulated_task_names",
    "task_names",
]
