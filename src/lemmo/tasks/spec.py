"""Deprecated for one release: the task API this module held lives in the core now.

`TaskSpec` is `lemmo.task.Task`, a simulator is a `lemmo.task.TaskSimulator` subclass with methods (no `lazy()`
strings), `TaskOutcome` is `lemmo.task.TaskOutcome` and a Table I row is `lemmo.eval.benchmark.ConditionRow`. A
package written against the old names keeps working: each name warns (DeprecationWarning) with its new spelling,
and an old-style `TaskSimulator(world=lazy(...), ...)` runs through an adapter. docs/tasks.md has the migration.
"""

from __future__ import annotations

import importlib
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from lemmo import task as _task


def _lazy(target: str) -> Callable[..., Any]:
    """`module:function`, imported on its first call."""

    def call(*args: Any, **kwargs: Any) -> Any:
        module, _, name = target.partition(":")
        return getattr(importlib.import_module(module), name)(*args, **kwargs)

    call.__qualname__ = call.__name__ = target
    return call


@dataclass(frozen=True)
class _ConditionRow:
    """A Table I row as the old API declared it, with the trial that judges it (`run(spec, row)`)."""

    title: str
    skills: tuple[tuple[str, str], ...]
    run: Callable[[Any, Any], Any]
    seed_stream: int
    paper: Mapping[str, tuple[str, float]] = field(default_factory=dict)


@dataclass(frozen=True)
class _LegacySimulator:
    """A simulator as the old API declared it: its pieces as callables (often `lazy()` strings)."""

    world: Callable[..., Any]
    record: Callable[..., Any]
    outcome: Callable[..., Any]
    reference: Callable[..., None] | None = None
    condition_rows: Mapping[str, _ConditionRow] = field(default_factory=dict)
    expected_returns: frozenset[tuple[str, str]] = frozenset()
    paper_table_ii: Mapping[str, Mapping[str, float]] = field(default_factory=dict)


class _Adapter(_task.TaskSimulator):
    """A `lemmo.task.TaskSimulator` that calls an old-style simulator's pieces."""

    def __init__(self, legacy: _LegacySimulator):
        self.legacy = legacy
        self.expected_returns = legacy.expected_returns

    def world(self, scene, seed):
        return self.legacy.world(scene, seed)

    def record(self, scene, out, seed=0, preview_dir=None, images="video", camera=True):
        return self.legacy.record(scene, out, seed=seed, preview_dir=preview_dir, images=images, camera=camera)

    def outcome(self, world, scene):
        return self.legacy.outcome(world, scene)

    def reference(self, scene, steps: Sequence[Any]) -> None:
        if self.legacy.reference is None:
            super().reference(scene, steps)
        self.legacy.reference(scene, steps)

    @property
    def judges_plans(self) -> bool:
        return self.legacy.reference is not None

    def condition_trial(self, spec, row):
        return self.legacy.condition_rows[spec.row].run(spec, row)


def _task_spec(
    name: str,
    description: str,
    library: type,
    object_types: tuple[type, ...],
    goal_type: str,
    random_scene: _task.RandomScene,
    goal_counts: tuple[int, int] | None = None,
    eval_goals: tuple[int, int] | None = None,
    check_scene: Callable[[Any], None] | None = None,
    scene_ranges: Mapping[str, str] | None = None,
    demo_scene: Path | None = None,
    simulator: _LegacySimulator | None = None,
) -> _task.Task:
    """The `lemmo.task.Task` an old-style `TaskSpec(...)` declares (its simulator behind the adapter)."""
    return _task.Task(
        name=name,
        description=description,
        library=library,
        object_types=object_types,
        goal_type=goal_type,
        random_scene=random_scene,
        goal_counts=goal_counts,
        eval_goals=eval_goals,
        check_scene=check_scene,
        scene_ranges=dict(scene_ranges or {}),
        demo_scene=demo_scene,
        load_simulator=(lambda: _Adapter(simulator)) if simulator is not None else None,
    )


DEPRECATED: dict[str, tuple[Any, str]] = {  # old name -> (what it is now, its new spelling)
    "TaskSpec": (_task_spec, "lemmo.task.Task"),
    "TaskSimulator": (_LegacySimulator, "a subclass of lemmo.task.TaskSimulator with methods"),
    "lazy": (_lazy, "a TaskSimulator subclass imported in the task's load_simulator"),
    "ConditionRow": (_ConditionRow, "lemmo.eval.benchmark.ConditionRow, in the task's benchmark"),
    "TaskOutcome": (_task.TaskOutcome, "lemmo.task.TaskOutcome"),
    "RandomScene": (_task.RandomScene, "lemmo.task.RandomScene"),
}


def __getattr__(name: str) -> Any:
    if name in DEPRECATED:
        value, new = DEPRECATED[name]
        warnings.warn(f"lemmo.tasks.spec.{name} is deprecated: use {new}", DeprecationWarning, stacklevel=2)
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
