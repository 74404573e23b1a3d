"""What a task is, for lemmo: a `Task` holds everything task-specific, so that the stages name no task.

A task brings its skill library, the scene object types its scene files may hold, the rules of its scenes beyond
those types, the physical parameters its world draws (with their documented ranges) and a random-scene generator.
Where it has a simulator, the task names how to load it: a `TaskSimulator` subclass in the task's package (the
world a plan runs in, the scripted demonstrator, the judge of the outcome and of a planned sequence), imported only
when a stage first uses it, as it imports MuJoCo. A task without a simulator (a user's real rig) still registers:
its recordings can be analyzed and its scenes planned. The evaluation's benchmark of a task (the paper's numbers,
Table I's rows) is no part of the task: `lemmo.eval.benchmark`.

This module imports no stage at module level: the registry (`lemmo.registry`) that the data model calls is built on
it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, Protocol

if TYPE_CHECKING:
    from lemmo.demonstration.video import ImageStorage
    from lemmo.scene.model import Scene, SceneObject
    from lemmo.scene.physics import Range
    from lemmo.skills.library import SkillLibrary


@dataclass(frozen=True)
class TaskOutcome:
    """Per goal object (in the scene's goal order) whether it is done, and whether all are; a task may add
    per-goal measures (name with its unit -> goal -> value: the cap task's `final_torque_nm`, the torque to turn
    each cap on now).

    Attributes:
        task: the task's name.
        done: goal object -> whether it is done, in the scene's goal order.
        measures: measure name (with its unit) -> goal object -> value.
    """

    task: str
    done: dict[str, bool]
    measures: dict[str, dict[str, float]] = field(default_factory=dict)

    @property
    def success(self) -> bool:
        """Whether every goal object is done."""
        return all(self.done.values())

    def to_dict(self) -> dict:
        """The outcome as a JSON-ready dictionary: task, success, done and each measure under its name."""
        out = {"task": self.task, "success": self.success, "done": dict(self.done)}
        out.update({name: dict(values) for name, values in self.measures.items()})
        return out

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> TaskOutcome:
        """The outcome `to_dict` wrote (every key but task, success and done is a measure).

        Args:
            data: the dictionary `to_dict` returned (e.g. read back from JSON).

        Returns:
            The outcome it describes.
        """
        measures = {k: dict(v) for k, v in data.items() if k not in ("task", "success", "done")}
        return cls(str(data["task"]), {k: bool(v) for k, v in data["done"].items()}, measures)


class RandomScene(Protocol):
    """A new scene drawn from `seed`; `goals` goal objects where the task takes a number, else the task's own."""

    def __call__(self, seed: int, goals: int | None = None) -> Scene:
        """Draw the scene.

        Args:
            seed: the seed the scene is drawn from (the same seed gives the same scene).
            goals: the number of goal objects (None: the task's own draw).

        Returns:
            The new scene.
        """
        ...


class TaskSimulator:
    """A task's simulated rig, and what only the evaluation may read of it (ground truth).

    A task's package subclasses it (`CableSimulator(TaskSimulator)`) and overrides the methods its evaluation uses;
    `world`, `record` and `outcome` every simulated task has.
    """

    expected_returns: ClassVar[frozenset[tuple[str, str]]] = frozenset()
    """(skill, outcome) returns the plan expects while it runs, so they count as no skill error (a cap stroke that
    ends before the cap seats, after which release, grasp and another stroke follow)."""

    def world(self, scene: Scene, seed: int) -> Any:
        """The MuJoCo world a plan of `scene` runs in, its noise seeded by `seed`.

        Args:
            scene: the scene the world is built from.
            seed: the seed of the world's sensor noise.

        Returns:
            The world (a `lemmo.sim.world.SimWorld`).

        Raises:
            NotImplementedError: the subclass builds no world.
        """
        raise NotImplementedError(f"{type(self).__name__} builds no world")

    def record(
        self,
        scene: Scene,
        out: str | Path,
        seed: int = 0,
        preview_dir: str | Path | None = None,
        images: ImageStorage = "video",
        camera: bool = True,
    ) -> Any:
        """Run the scripted demonstrator in `scene` and write a demonstration file.

        Args:
            scene: the scene demonstrated.
            out: the demonstration file written (HDF5).
            seed: the demonstrator's seed (its variation, the sensors' noise).
            preview_dir: where a contact sheet and a video are written too (None: none).
            images: how the file stores images (`lemmo.demonstration.video.ImageStorage`).
            camera: False: without the camera stream, for stages that read no image.

        Returns:
            The recorder's report (`lemmo.sim.demonstrator.RecordReport`).

        Raises:
            NotImplementedError: the subclass records no demonstration.
        """
        raise NotImplementedError(f"{type(self).__name__} records no demonstration")

    def outcome(self, world: Any, scene: Scene) -> TaskOutcome:
        """Which goals of `scene` the simulated `world` says are done.

        Args:
            world: the simulated world the plan ran in (what `world` built).
            scene: the scene the world was built from.

        Returns:
            Per goal object whether it is done.

        Raises:
            NotImplementedError: the subclass judges no outcome.
        """
        raise NotImplementedError(f"{type(self).__name__} judges no outcome")

    def reference(self, scene: Scene, steps: Sequence[Any]) -> None:
        """Judge a planned sequence of `scene` as reasonable (`lemmo.eval.reference`); a task that has no judge
        of its plans leaves this as it is.

        Args:
            scene: the scene the sequence was planned for.
            steps: the planned steps, in order.

        Raises:
            NotImplementedError: the subclass judges no planned sequence.
        """
        raise NotImplementedError(f"{type(self).__name__} judges no planned sequence")

    @property
    def judges_plans(self) -> bool:
        """Whether `reference` judges planned sequences (the subclass overrides it)."""
        return type(self).reference is not TaskSimulator.reference

    def condition_trial(self, spec: Any, row: Any) -> Any:
        """One trial of a Table I row under the conditions `spec` gives.

        Args:
            spec: the trial's conditions and seed (a `lemmo.eval.table1.ConditionSpec`).
            row: the Table I row (a `lemmo.eval.benchmark.ConditionRow`).

        Returns:
            The trial's result (a `lemmo.eval.table1.ConditionTrial`).

        Raises:
            NotImplementedError: the subclass runs no condition trial.
        """
        raise NotImplementedError(f"{type(self).__name__} runs no condition trial")


@dataclass(frozen=True)
class Task:
    """One task: its name, skill library, scene object types and scene rules, physics, random scenes and simulator.

    Attributes:
        physics_ranges: every physical parameter the task's world draws (name with its unit -> documented range,
            `lemmo.scene.physics.Range`): what its scenes' `physics:` block may fix.
        load_simulator: imports and builds the task's `TaskSimulator` (None: the task has none); called once,
            when a stage first reads `simulator`.
    """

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
    physics_ranges: Mapping[str, Range] = field(default_factory=dict)
    demo_scene: Path | None = None
    """The shipped scene the task's demonstration is recorded in."""
    load_simulator: Callable[[], TaskSimulator] | None = None
    done_word: str = "done"
    """What per-goal output calls a goal object that is done ('done'; the cable's clips: 'seated'), and, with 'not ',
    one that is not."""
    default: bool = False
    """The task a command runs when it names none (`lemmo demo`, `lemmo record`, `lemmo scene random`); at most one
    registered task declares it (`lemmo.registry.default_task`)."""

    @property
    def has_simulator(self) -> bool:
        """Whether the task has a simulator (`load_simulator` is set)."""
        return self.load_simulator is not None

    @cached_property
    def simulator(self) -> TaskSimulator | None:
        """The task's simulator, loaded on first use (None where the task has none)."""
        return self.load_simulator() if self.load_simulator is not None else None

    def problem(self) -> str:
        """What is wrong with this task ('' when nothing): checked when the task is loaded, so that its author hears
        of a mistake at once and not in a later stage."""
        from lemmo.scene.objects import PlacedObject, SceneObject, object_type_name
        from lemmo.scene.physics import Range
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
        if not self.done_word or not self.done_word.isprintable() or len(self.done_word) > 20:
            return f"done_word: {self.done_word!r}; expected a word of 1-20 printable characters, e.g. 'done'"
        for name, rng in self.physics_ranges.items():
            if not isinstance(rng, Range):
                return f"physics_ranges: '{name}' is a {type(rng).__name__}, expected a lemmo.scene.physics.Range"
        return ""

    @property
    def goals_label(self) -> str:
        """What the goals are called in a sentence: the goal type's plural ('clips')."""
        return f"{self.goal_type}s"
