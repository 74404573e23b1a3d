"""The core's registry: plugins found by name through an entry-point group, and the task registry built on it.

A `PluginRegistry` names its kind ("task", "robot") in every error, refuses a name two packages register, a load
that fails, an object of the wrong type and an entry point whose object carries another name. Tasks are plugins:
each is a `lemmo.task.Task` registered under the entry-point group `lemmo.tasks`; lemmo's own tasks register the
same way a user's package does, in its pyproject: `[project.entry-points."lemmo.tasks"] mytask = "mypkg.task:TASK"`.

This module is a leaf: it imports the plugin types (`lemmo.task`) and nothing of a stage, so that the data model
(`lemmo.scene`) may ask it for a task's scene model. docs/tasks.md says how to write a task.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Generic, TypeVar

from lemmo.errors import LemmoError
from lemmo.task import Task

if TYPE_CHECKING:
    from importlib.metadata import EntryPoint

Spec = TypeVar("Spec")


class PluginWarning(UserWarning):
    """A registered plugin that does not load, skipped by a command that does not need it (the message names it)."""


def entry_points(group: str) -> Iterable[EntryPoint]:
    """The installed entry points of `group`.

    importlib.metadata is imported here, when a plugin is first asked for: it takes about a tenth of a second, which
    `lemmo --help` does not wait for.

    Args:
        group: the entry-point group (`lemmo.tasks`, `lemmo.robots`, ...).

    Returns:
        The entry points installed packages declare in `group`.
    """
    from importlib import metadata

    return metadata.entry_points(group=group)


class PluginRegistry(Generic[Spec]):
    """The `spec_type` objects registered under the entry-point group `group`, found by name and kept once loaded.

    `check(spec)` returns what is wrong with a loaded spec ('' for nothing), raised as `error`.

    Args:
        group: the entry-point group the plugins are registered under.
        kind: what a plugin is called in messages ("task", "robot").
        spec_type: the type every loaded entry point must be an instance of.
        error: the error raised for a plugin that is not registered or is broken.
        check: what is wrong with a loaded spec ('' for nothing); None: no check beyond type and name.
    """

    def __init__(
        self,
        group: str,
        kind: str,
        spec_type: type[Spec],
        error: type[LemmoError],
        check: Callable[[Spec], str] | None = None,
    ):
        self.group, self.kind, self.spec_type, self.error, self.check = group, kind, spec_type, error, check
        self._points: dict[str, list[EntryPoint]] | None = None
        self._loaded: dict[str, Spec] = {}
        self._warned: set[str] = set()

    def refresh(self) -> None:
        """Forget what was found, so that plugins installed since (`pip install -e`) are found."""
        self._points = None
        self._loaded.clear()
        self._warned.clear()

    def names(self) -> list[str]:
        """Every registered name, sorted."""
        return sorted(self._entry_points())

    def loadable(self) -> list[str]:
        """Every registered name whose plugin loads, sorted: what a command that goes through all of them (the
        default task, every simulated task) uses. Each that does not load is skipped with a `PluginWarning` naming
        it and why, once; a command that names it still gets the error.

        Returns:
            The names `get` loads without an error.
        """
        found = []
        for name in self.names():
            try:
                self.usable(name)
            except self.error as err:
                if name not in self._warned:
                    self._warned.add(name)
                    warnings.warn(PluginWarning(f"{err}; skipped"), stacklevel=2)
                continue
            found.append(name)
        return found

    def usable(self, name: str) -> Spec:
        """The plugin `name`, loaded and ready to be used (here: `get`; a registry whose plugins load more when
        they are used checks that too).

        Raises:
            LemmoError: (the registry's `error` type) what `get` raises.
        """
        return self.get(name)

    def get(self, name: str) -> Spec:
        """The plugin registered as `name`, loaded on first use and kept.

        Args:
            name: the entry point's name.

        Returns:
            The loaded plugin.

        Raises:
            LemmoError: (the registry's `error` type) `name` is not registered (naming the registered ones), is
                registered twice, fails to load, is not a `spec_type`, carries another name or fails `check`.
        """
        if name not in self._loaded:
            self._loaded[name] = self._load(name)
        return self._loaded[name]

    def _entry_points(self) -> dict[str, list[EntryPoint]]:
        if self._points is None:
            found: dict[str, list[EntryPoint]] = {}
            for point in entry_points(group=self.group):
                if point.value not in (p.value for p in found.get(point.name, [])):
                    found.setdefault(point.name, []).append(point)
            self._points = found
        return self._points

    def _load(self, name: str) -> Spec:
        kind, points = self.kind, self._entry_points().get(name)
        if not points:
            known = ", ".join(self.names()) or "none (is lemmo installed, e.g. `pip install -e .`?)"
            raise self.error(f"{kind} '{name}' is not registered; registered {kind}s: {known}")
        if len(points) > 1:
            raise self.error(
                f"{kind} '{name}' is registered twice, by {' and '.join(repr(p.value) for p in points)}: "
                f"uninstall one, or rename it"
            )
        point = points[0]
        try:
            spec = point.load()
        except Exception as err:
            raise self.error(
                f"{kind} '{name}': loading its entry point '{point.value}' failed: {type(err).__name__}: {err}"
            ) from None
        expected = self.spec_type.__name__
        if not isinstance(spec, self.spec_type):
            raise self.error(
                f"{kind} '{name}': entry point '{point.value}' is a {type(spec).__name__}, expected a {expected}"
            )
        if spec.name != name:
            raise self.error(f"{kind} '{name}': entry point '{point.value}' holds the {kind} '{spec.name}'")
        problem = self.check(spec) if self.check else ""
        if problem:
            raise self.error(f"{kind} '{name}' ({point.value}): {problem}")
        return spec


ENTRY_POINT_GROUP = "lemmo.tasks"


class TaskError(LemmoError):
    """A task is not registered, or its registration is broken."""


_TASKS = PluginRegistry(ENTRY_POINT_GROUP, "task", Task, TaskError, check=Task.problem)


def refresh() -> None:
    """Forget what was found, so that tasks installed since (`pip install -e`) are found."""
    _TASKS.refresh()


def default_task() -> str:
    """The task a command runs when it names none: the registered task that declares itself the default
    (`Task.default`), or the only registered task.

    Returns:
        The task's registered name.

    Raises:
        TaskError: several tasks declare themselves the default, or none does and more than one is registered (a
            task that does not load is skipped, with a `PluginWarning`).
    """
    names = _TASKS.loadable()
    declared = [name for name in names if get_task(name).default]
    if len(declared) == 1:
        return declared[0]
    if not declared and len(names) == 1:
        return names[0]
    why = f"{', '.join(declared)} each declare themselves the default" if declared else "none is the default"
    raise TaskError(f"no default task ({why}); registered tasks: {', '.join(names) or 'none'}: name one with --task")


def get_task(name: str) -> Task:
    """The registered task called `name`.

    Args:
        name: the task's registered name (`cable`, `cap`, `peg`, a user's).

    Returns:
        The task, loaded on first use.

    Raises:
        TaskError: no task, or a broken one, is registered as `name` (the message names the registered ones).
    """
    return _TASKS.get(name)


def task_names() -> list[str]:
    """Every registered task's name, sorted."""
    return _TASKS.names()


def simulated_task_names() -> list[str]:
    """The registered tasks that have a simulator, sorted (a task that does not load is skipped, with a
    `PluginWarning` naming it)."""
    return [name for name in _TASKS.loadable() if get_task(name).has_simulator]


def simulated_task(name: str) -> Task:
    """The registered task `name`, which must have a simulator.

    Args:
        name: the task's registered name.

    Returns:
        The task (its `simulator` is not None).

    Raises:
        TaskError: `name` is not registered, or has no simulator (the message says which tasks have one).
    """
    task = get_task(name)
    if not task.has_simulator:
        raise TaskError(
            f"task '{name}' has no simulator: it can be analyzed and planned from a real recording, "
            f"not recorded or executed here; simulated tasks: {', '.join(simulated_task_names())}"
        )
    return task
