"""The ground-truth outcome of a task in a simulated world: which goal objects are done, read from the world.

Only `sim/` (and the CLI that drives the simulator) may call this: the pipeline never sees it. A cable goal clip
is done when the cable is seated in it (`CableWorld.seated`); a goal cap when it is turned down onto its seat
(`CapWorld.seated`), and the cap world also reports each cap's final torque (the torque to turn it on now).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from lemmo.errors import LemmoError
from lemmo.scene.model import Scene
from lemmo.sim.cable_world import CableWorld
from lemmo.sim.cap_world import CapWorld
from lemmo.sim.sim_robot import SimRobot


@dataclass(frozen=True)
class TaskOutcome:
    """Per goal object (in the scene's goal order) whether it is done, and whether all are; caps also carry the
    torque to turn each on now (N*m)."""

    task: str
    done: dict[str, bool]
    final_torque_nm: dict[str, float] = field(default_factory=dict)

    @property
    def success(self) -> bool:
        return all(self.done.values())

    def to_dict(self) -> dict:
        out = {"task": self.task, "success": self.success, "done": dict(self.done)}
        if self.final_torque_nm:
            out["final_torque_nm"] = dict(self.final_torque_nm)
        return out


def task_outcome(robot: SimRobot, scene: Scene) -> TaskOutcome:
    """What the simulated world says about `scene`'s goals now."""
    world = robot.world
    if isinstance(world, CableWorld):
        seated = world.seated()
        return TaskOutcome(scene.task, {clip: bool(seated[clip]) for clip in scene.goal_order})
    if isinstance(world, CapWorld):
        states = world.cap_states()
        return TaskOutcome(scene.task, {cap: bool(states[cap]["seated"]) for cap in scene.goal_order},
                           {cap: float(states[cap]["final_torque_nm"]) for cap in scene.goal_order})
    raise LemmoError(f"no ground-truth outcome for a {type(world).__name__}: expected a cable or a cap world")
