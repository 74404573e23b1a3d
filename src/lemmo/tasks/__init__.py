"""lemmo's shipped task packages (`cable`, `cap`, `peg`), each registered like a user's task, through its entry point.

The registry and the task API live in the core: `lemmo.registry` (get_task, task_names, ...) and `lemmo.task`
(Task, TaskSimulator). The names this package exported before (`lemmo.tasks.get_task`, `lemmo.tasks.TaskSpec`, ...)
keep working for one release, each with a DeprecationWarning naming its new spelling.
"""

from __future__ import annotations

import warnings
from typing import Any

from lemmo import registry
from lemmo.tasks import spec

_REGISTRY_NAMES = (
    "ENTRY_POINT_GROUP",
    "TaskError",
    "get_task",
    "refresh",
    "simulated_task",
    "simulated_task_names",
    "task_names",
)
_SPEC_NAMES = ("ConditionRow", "RandomScene", "TaskSimulator", "TaskSpec")


def __getattr__(name: str) -> Any:
    if name == "DEFAULT_TASK":
        warnings.warn(
            "lemmo.tasks.DEFAULT_TASK is deprecated: use lemmo.registry.default_task()",
            DeprecationWarning,
            stacklevel=2,
        )
        return registry.default_task()
    if name in _REGISTRY_NAMES:
        warnings.warn(f"lemmo.tasks.{name} is deprecated: use lemmo.registry.{name}", DeprecationWarning, stacklevel=2)
        return getattr(registry, name)
    if name in _SPEC_NAMES:
        value, new = spec.DEPRECATED[name]
        warnings.warn(f"lemmo.tasks.{name} is deprecated: use {new}", DeprecationWarning, stacklevel=2)
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
