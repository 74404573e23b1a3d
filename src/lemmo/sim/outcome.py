"""The ground-truth outcome of a task in a simulated world: which goal objects are done, read from the world.

Only `sim/` and the evaluation may call this: the pipeline never sees it. Each task's simulator judges its own
world (`TaskSimulator.outcome`); a task may add a per-goal number (the cap task's final torque).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from lemmo.scene.model import Scene
from lemmo.tasks import simulated_task

if TYPE_CHECKING:
    from lemmo.sim.sim_robot import SimRobot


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


def task_outcome(robot: SimRobot, scene: Scene) -> TaskOutcome:
    """What the simulated world says about `scene`'s goals now (the task's own judge reads the world)."""
    return simulated_task(scene.task).simulator.outcome(robot.world, scene)
