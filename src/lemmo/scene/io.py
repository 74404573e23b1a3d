"""Reading and writing scene files (YAML)."""

from __future__ import annotations

from pathlib import Path

import yaml
from pydantic import ValidationError

from lemmo.errors import SceneError, field_part, join_problems
from lemmo.registry import TaskError, get_task, task_names
from lemmo.scene.model import Scene, object_type_name
from lemmo.utils.atomic import write_text_atomic
from lemmo.utils.yamlio import YamlProblem, load_yaml


def _field_path(loc: tuple) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif part in _object_type_names() or part == "function-after[_consistent(), Scene]":
            continue  # pydantic's union tag, not a field of the file
        else:
            out += f".{field_part(part)}" if out else field_part(part)
    return out or "(scene)"


def _object_type_names() -> set[str]:
    """Every registered task's object type names (a task whose registration is broken has none here)."""
    names = set()
    for task in task_names():
        try:
            names.update(object_type_name(t) for t in get_task(task).object_types)
        except TaskError:
            continue
    return names


def format_validation_error(err: ValidationError) -> str:
    """One entry per problem: the field path as written in the file, and what was expected; past `MAX_PROBLEMS` they
    are counted, not listed."""
    return join_problems(
        err.errors(), lambda e: f"{_field_path(tuple(e['loc']))}: {e['msg'].removeprefix('Value error, ')}"
    )


def scene_from_dict(data: object, source: str | Path | None = None) -> Scene:
    """Validate a parsed scene mapping.

    Args:
        data: the parsed mapping (e.g. a YAML file's top level).
        source: where it came from, named in errors (None: nowhere).

    Returns:
        The validated scene.

    Raises:
        SceneError: `data` is not a mapping, or a field is wrong (naming the field and what was expected).
    """
    if not isinstance(data, dict):
        raise SceneError(source, f"expected a mapping at the top level, got {type(data).__name__}")
    try:
        return Scene.model_validate(data)
    except ValidationError as err:
        raise SceneError(source, format_validation_error(err)) from None


def load_scene(path: str | Path) -> Scene:
    """Read and validate a scene YAML file.

    Args:
        path: the scene file.

    Returns:
        The validated scene.

    Raises:
        SceneError: no such file, a file that is no readable YAML, or a scene field that is wrong (naming the file,
            the field and what was expected).
    """
    path = Path(path)
    if not path.is_file():
        raise SceneError(path, "no such file")
    try:
        data = load_yaml(path)
    except (YamlProblem, OSError) as err:
        raise SceneError(path, str(err)) from None
    return scene_from_dict(data, path)


class _SceneDumper(yaml.SafeDumper):
    """Writes lists of numbers inline ([0.55, -0.2, 0.0]), as people write scene files."""


def _represent_list(dumper: yaml.SafeDumper, data: list):
    flow = all(isinstance(v, (int, float)) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_SceneDumper.add_representer(list, _represent_list)


def scene_to_yaml(scene: Scene) -> str:
    """The scene as YAML text, fields in schema order; unset optional fields left out.

    Args:
        scene: the scene written.

    Returns:
        The YAML text (numbers' lists inline).
    """
    return yaml.dump(scene.model_dump(mode="json", exclude_none=True), Dumper=_SceneDumper, sort_keys=False, width=120)


def save_scene(scene: Scene, path: str | Path) -> Path:
    """Write a scene YAML file atomically.

    Args:
        scene: the scene written.
        path: the file written (replaced if it exists).

    Returns:
        The path written.
    """
    return write_text_atomic(path, scene_to_yaml(scene))


def default_scene_path(task: str) -> Path:
    """The shipped scene file of `task`'s demonstration (its Task's `demo_scene`).

    Args:
        task: the registered task's name.

    Returns:
        The scene file's path.

    Raises:
        SceneError: the task is not registered, or ships no demonstration scene.
    """
    try:
        path = get_task(task).demo_scene
    except TaskError as err:
        raise SceneError(None, str(err)) from None
    if path is None or not Path(path).is_file():
        raise SceneError(None, f"task '{task}' ships no demonstration scene")
    return Path(path)


def random_scene(task: str, seed: int, goals: int | None = None) -> Scene:
    """A new random scene of `task` (its Task's generator).

    Args:
        task: the registered task's name.
        seed: the seed the scene is drawn from (the same seed gives the same scene).
        goals: the number of goal objects, where the task takes a number (None: the task's own draw).

    Returns:
        The drawn scene.

    Raises:
        SceneError: `goals` was given to a task that draws its own number, or is outside the task's range.
        TaskError: the task is not registered.
    """
    spec = get_task(task)
    if goals is not None:
        if spec.goal_counts is None:
            raise SceneError(None, f"task '{task}' draws its own number of {spec.goals_label}: give no count")
        lo, hi = spec.goal_counts
        if not lo <= goals <= hi:
            raise SceneError(None, f"{spec.goals_label}: {goals}; a random {task} scene has {lo} to {hi}")
    return spec.random_scene(seed, goals)
