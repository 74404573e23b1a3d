"""The cap task: one robot tightens an inner cap onto a bottle, then an outer cap over it, stroke by stroke."""

from __future__ import annotations

from pathlib import Path

from lemmo.task import Task, TaskSimulator
from lemmo.tasks.cap.physics import PHYSICS_RANGES
from lemmo.tasks.cap.scene import (
    CAP_MIN_SPACING_M,
    CAP_REGION,
    CAP_YAW_DEG,
    BottleObject,
    CapObject,
    check_cap_scene,
    random_cap_scene,
)
from lemmo.tasks.cap.skills import CapSkillLibrary


def _random_scene(seed: int, goals: int | None = None):
    return random_cap_scene(seed) if goals is None else random_cap_scene(seed, roles=("inner", "outer")[:goals])


def _simulator() -> TaskSimulator:
    """The cap simulator, imported when a stage first uses it (it imports MuJoCo)."""
    from lemmo.tasks.cap.simulator import CapSimulator

    return CapSimulator()


TASK = Task(
    name="cap",
    description="One robot tightens the inner cap onto the bottle, then the outer cap over it.",
    library=CapSkillLibrary,
    object_types=(BottleObject, CapObject),
    goal_type="cap",
    random_scene=_random_scene,
    goal_counts=(1, 2),
    check_scene=check_cap_scene,
    scene_ranges={
        "region": f"x {CAP_REGION.x_m} m, y {CAP_REGION.y_m} m",
        "cap angle from its thread start": f"{CAP_YAW_DEG} deg",
        "spacing": f">= {CAP_MIN_SPACING_M} m between bottle and caps",
        "caps": "inner, then outer",
    },
    demo_scene=Path(__file__).parent / "demo_scene.yaml",
    physics_ranges=PHYSICS_RANGES,
    load_simulator=_simulator,
)
