"""The ground-truth outcome of a task in a simulated world: which goal objects are done, read from the world.

Only `sim/` (and the CLI that drives the simulator) may call this: the pipeline never sees it. A cable goal clip
is done when the cable is seated in it (`CableWorld.seated`). The cap world does not exist yet.
"""

from __future__ import annotations

from dataclasses import dataclass

from lemmo.errors import LemmoError
from lemmo.scene.model import Scene
from lemmo.sim.cable_world import CableWorld
from lemmo.sim.sim_robot import SimRobot


@dataclass(frozen=True)
class TaskOutcome:
    """Per goal object (in the scene's goal order) whether it is done, and whether all are."""

    task: str
    done: dict[str, bool]

    @property
    def success(self) -> bool:
        return all(self.done.values())

    def to_dict(self) -> dict:
        return {"task": self.task, "success": self.success, "done": dict(self.done)}


def task_outcome(robot: SimRobot, scene: Scene) -> TaskOutcome:
    """What the simulated world says about `scene`'s goals now."""
    world = robot.world
    if isinstance(world, CableWorld):
        seated = world.seated()
        return TaskOutcome(scene.task, {clip: bool(seated[clip]) for clip in scene.goal_order})
    raise LemmoError(f"no ground-truth outcome for a {type(world).__name__}: lemmo's simulator has a cable world only")
