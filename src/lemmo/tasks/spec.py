"""What a task is, for lemmo: a `TaskSpec` holds everything task-specific, so that the stages name no task.

A task brings its skill library, the scene object types its scene files may hold, a random-scene generator, and,
where it has a simulator, the pieces the simulated rig and the evaluation need (`TaskSimulator`). A task without a
simulator (a user's real rig) still registers: its recordings can be analyzed and its scenes planned.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:
    from lemmo.scene.model import Scene, SceneObject
    from lemmo.skills.library import SkillLibrary


def lazy(target: str) -> Callable[..., Any]:
    """`module:function`, imported on its first call: a task's simulator pieces import MuJoCo, which neither
    registering a task nor reading its scenes should."""

    def call(*args: Any, **kwargs: Any) -> Any:
        module, _, name = target.partition(":")
        return getattr(importlib.import_module(module), name)(*args, **kwargs)

    call.__qualname__ = call.__name__ = target
    return call


@dataclass(frozen=True)
class TaskOutcome:
    """Per goal object (in the scene's goal order) whether it is done, and whether all are; a task may add
    per-goal measures (name with its unit -> goal -> value: the cap task's `final_torque_nm`, the torque to turn
    each cap on now)."""

    task: str
    done: dict[str, bool]
    measures: dict[str, dict[str, float]] = field(default_factory=dict)

    @property
    def success(self) -> bool:
        return all(self.done.values())

    def to_dict(self) -> dict:
        out = {"task": self.task, "success": self.success, "done": dict(self.done)}
        out.update({name: dict(values) for name, values in self.measures.items()})
        return out

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> TaskOutcome:
        """The outcome `to_dict` wrote (every key but task, success and done is a measure)."""
        measures = {k: dict(v) for k, v in data.items() if k not in ("task", "success", "done")}
        return cls(str(data["task"]), {k: bool(v) for k, v in data["done"].items()}, measures)


class RandomScene(Protocol):
    """A new scene drawn from `seed`; `goals` goal objects where the task takes a number, else the task's own."""

    def __call__(self, seed: int, goals: int | None = None) -> Scene: ...


@dataclass(frozen=True)
class ConditionRow:
    """A row of the paper's Table I: the skills (and variants) judged together, and the trial that judges them
    (simulator truth; `run(spec)` takes and returns `lemmo.eval.table1` records)."""

    title: str
    skills: tuple[tuple[str, str], ...]
    run: Callable[[Any, ConditionRow], Any]
    seed_stream: int
    """Which stream of trial seeds the row draws from (unique across rows, so no two rows share positions)."""
    paper: Mapping[str, tuple[str, float]] = field(default_factory=dict)
    """The paper's Table I for the row, where it reports one: version -> (condition as printed, success)."""


@dataclass(frozen=True)
class TaskSimulator:
    """A task's simulated rig, and what only the evaluation may read of it (ground truth).

    `world(scene, seed)` builds the MuJoCo world a plan runs in (a `lemmo.sim.world.SimWorld`); `record(scene, out,
    seed, preview_dir, images, camera)` runs the scripted demonstrator and writes a demonstration file (`camera`
    False: without the camera stream, for stages that read no image); `outcome(world, scene)`
    says which goals are done (a `TaskOutcome`); `reference(scene, steps)` judges a planned
    sequence as reasonable or not (`lemmo.eval.reference`); `condition_rows` are its Table I rows.
    """

    world: Callable[[Scene, int], Any]
    record: Callable[..., Any]
    outcome: Callable[[Any, Scene], Any]
    reference: Callable[[Scene, Sequence[Any]], None] | None = None
    condition_rows: Mapping[str, ConditionRow] = field(default_factory=dict)
    expected_returns: frozenset[tuple[str, str]] = frozenset()
    """(skill, outcome) returns the plan expects while it runs, so they count as no skill error (a cap stroke that
    ends before the cap seats, after which release, grasp and another stroke follow)."""
    paper_table_ii: Mapping[str, Mapping[str, float]] = field(default_factory=dict)
    """The paper's Table II for the task, where it reports one: group -> metric -> value."""


@dataclass(frozen=True)
class TaskSpec:
    """One task: its name, skill library, scene object types and scene rules, random scenes and simulator."""

    name: str
    description: str
    library: type[SkillLibrary]
    object_types: tuple[type[SceneObject], ...]
    goal_type: str
    """Objects of this type are the task's goals, in file order unless the scene gives `goal`."""
    random_scene: RandomScene
    goal_counts: tuple[int, int] | None = None
    """Goal objects a random scene may have (lowest, highest), where the task takes a number (`--goals`)."""
    eval_goals: tuple[int, int] | None = None
    """Goal objects of the evaluation's random scenes (lowest, highest); None: the task's own draw."""
    check_scene: Callable[[Scene], None] | None = None
    """Rules of the task's scenes beyond the object types (ValueError saying which)."""
    scene_ranges: Mapping[str, str] = field(default_factory=dict)
    """What random scenes draw from, in words: name -> range with its unit."""
    demo_scene: Path | None = None
    """The shipped scene the task's demonstration is recorded in."""
    simulator: TaskSimulator | None = None

    def problem(self) -> str:
        """What is wrong with this spec ('' when nothing): checked when the task is loaded, so that its author hears
        of a mistake at once and not in a later stage."""
        from lemmo.scene.model import PlacedObject, SceneObject, object_type_name
        from lemmo.skills.library import SkillLibrary

        if not isinstance(self.library, type) or not issubclass(self.library, SkillLibrary):
            return f"library: {self.library!r} is not a SkillLibrary subclass"
        if not self.object_types:
            return "object_types: the task declares no scene object type"
        for t in self.object_types:
            if not isinstance(t, type) or not issubclass(t, SceneObject) or t in (SceneObject, PlacedObject):
                return f"object_types: {t!r} is not a subclass of lemmo.scene.SceneObject with its own type"
        try:
            names = [object_type_name(t) for t in self.object_types]
        except (AttributeError, IndexError, KeyError):
            return "object_types: each type sets `type: Literal['its name']`"
        if len(set(names)) != len(names):
            return f"object_types: a type name appears twice: {names}"
        if self.goal_type not in names:
            return f"goal_type: '{self.goal_type}' is not one of the task's object types {names}"
        if self.goal_counts is not None and not 1 <= self.goal_counts[0] <= self.goal_counts[1]:
            return f"goal_counts: {self.goal_counts}; expected (lowest, highest) with 1 <= lowest <= highest"
        return ""

    @property
    def goals_label(self) -> str:
        """What the goals are called in a sentence: the goal type's plural ('clips')."""
        return f"{self.goal_type}s"
