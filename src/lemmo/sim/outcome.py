"""The ground-truth outcome of a task in a simulated world: which goal objects are done, read from the world.

Only `sim/` and the evaluation may call this: the pipeline never sees it. Each task's simulator judges its own
world (`TaskSimulator.outcome`); a task may add a per-goal number (the cap task's final torque).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from lemmo.registry import simulated_task
from lemmo.scene.model import Scene
from lemmo.task import TaskOutcome

if TYPE_CHECKING:
    from lemmo.sim.sim_robot import SimRobot


def task_outcome(robot: SimRobot, scene: Scene) -> TaskOutcome:
    """What the simulated world says about `scene`'s goals now (the task's own judge reads the world)."""
    return simulated_task(scene.task).simulator.outcome(robot.world, scene)
