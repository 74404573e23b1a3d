"""The cable task: two robots mount a cable onto snap-fit clips (U and C) in order, the paper's first task."""

from __future__ import annotations

from pathlib import Path

from lemmo.task import Task, TaskSimulator
from lemmo.tasks.cable.physics import PHYSICS_RANGES
from lemmo.tasks.cable.scene import (
    CABLE_CLIP_REGION,
    CLIP_MIN_SPACING_M,
    CLIP_YAW_DEG,
    MAX_RANDOM_CLIPS,
    CableObject,
    ClipObject,
    check_cable_scene,
    random_cable_scene,
)
from lemmo.tasks.cable.skills import CableSkillLibrary


def _random_scene(seed: int, goals: int | None = None):
    return random_cable_scene(seed, 4 if goals is None else goals)


def _simulator() -> TaskSimulator:
    """The cable simulator, imported when a stage first uses it (it imports MuJoCo)."""
    from lemmo.tasks.cable.simulator import CableSimulator

    return CableSimulator()


TASK = Task(
    name="cable",
    description="Two robots mount a cable onto clips in order: the leader holds the cable, the follower joins at each clip.",
    library=CableSkillLibrary,
    object_types=(CableObject, ClipObject),
    goal_type="clip",
    random_scene=_random_scene,
    goal_counts=(1, MAX_RANDOM_CLIPS),
    eval_goals=(2, 4),
    check_scene=check_cable_scene,
    scene_ranges={
        "clip region": f"x {CABLE_CLIP_REGION.x_m} m, y {CABLE_CLIP_REGION.y_m} m",
        "clip yaw": f"{CLIP_YAW_DEG} deg",
        "clip spacing": f">= {CLIP_MIN_SPACING_M} m",
        "clips": f"1-{MAX_RANDOM_CLIPS}, U and C mixed",
    },
    demo_scene=Path(__file__).parent / "demo_scene.yaml",
    physics_ranges=PHYSICS_RANGES,
    load_simulator=_simulator,
    done_word="seated",  # a clip with the cable in it
    default=True,  # the paper's first task: what `lemmo demo` runs when no task is named
)
