"""Tasks are plugins: each is a `TaskSpec` registered under the entry-point group `lemmo.tasks`, found by name.

lemmo's own tasks (`lemmo.tasks.cable`, `lemmo.tasks.cap`) register the same way a user's package does, in its
pyproject: `[project.entry-points."lemmo.tasks"] mytask = "mypkg.task:TASK"`. The stages import only this
registry, never a task's folder. docs/tasks.md says how to write one.
"""

from __future__ import annotations

from lemmo.errors import LemmoError
from lemmo.tasks.spec import ConditionRow, RandomScene, TaskSimulator, TaskSpec
from lemmo.utils.plugins import PluginRegistry

ENTRY_POINT_GROUP = "lemmo.tasks"
DEFAULT_TASK = (
    "cable"  # what `lemmo demo`, `lemmo record` and `lemmo scene random` run when no task is named: the paper's first
)


class TaskError(LemmoError):
    """A task is not registered, or its registration is broken."""


_REGISTRY = PluginRegistry(ENTRY_POINT_GROUP, "task", TaskSpec, TaskError, check=TaskSpec.problem)


def refresh() -> None:
    """Forget what was found, so that tasks installed since (`pip install -e`) are found."""
    _REGISTRY.refresh()


def get_task(name: str) -> TaskSpec:
    """The registered task called `name`; TaskError naming the registered ones otherwise."""
    return _REGISTRY.get(name)


def task_names() -> list[str]:
    """Every registered task's name, sorted."""
    return _REGISTRY.names()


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
