"""The cable task: two robots mount a cable onto snap-fit clips (U and C) in order, the paper's first task."""

from __future__ import annotations

from pathlib import Path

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
from lemmo.tasks.spec import ConditionRow, TaskSimulator, TaskSpec


def _random_scene(seed: int, goals: int | None = None):
    return random_cable_scene(seed, 4 if goals is None else goals)


def _world(scene, seed: int):
    from lemmo.tasks.cable.world import CableWorld, world_spec

    return CableWorld(world_spec(scene), seed=seed)


def _record(scene, out, seed: int = 0, preview_dir=None):
    from lemmo.tasks.cable.demonstrator import record_cable

    return record_cable(scene, out, seed=seed, preview_dir=preview_dir)


def _outcome(world, scene):
    from lemmo.tasks.cable.judge import outcome

    return outcome(world, scene)


def _reference(scene, steps) -> None:
    from lemmo.tasks.cable.judge import reference

    reference(scene, steps)


def _table1(spec, row):
    from lemmo.tasks.cable.table1 import cable_trial

    return cable_trial(spec, row)


TASK = TaskSpec(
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
    simulator=TaskSimulator(
        world=_world, record=_record, outcome=_outcome, reference=_reference,
        condition_rows={
            "insert_U": ConditionRow("Stretch + Insert U", (("stretch", ""), ("insert", "U")), _table1, seed_stream=0, paper={
                "before": ("stretch f_r > 10 N; insert U f_r < 5 N", 0.00),
                "after": ("stretch f_r > 9.5 N; insert U f_r < 2.5 N", 0.90)}),
            "insert_C": ConditionRow("Stretch + Insert C", (("stretch", ""), ("insert", "C")), _table1, seed_stream=1, paper={
                "before": ("stretch f_r > 10 N; insert C f_r < 10 N", 0.00),
                "after": ("stretch f_r > 9.5 N; insert C f_r < 4.5 N", 0.50)}),
        },
        paper_table_ii={
            "ours": {"reasonableness": 1.00, "executability": 0.91, "success": 0.91, "overall": 0.94},
            "A": {"reasonableness": 0.00, "executability": 0.95, "success": 0.15, "overall": 0.36},
            "B": {"reasonableness": 0.00, "executability": 0.95, "success": 0.15, "overall": 0.36},
            "C": {"reasonableness": 1.00, "executability": 1.00, "success": 0.00, "overall": 0.66},
            "D": {"reasonableness": 0.00, "executability": 0.90, "success": 0.00, "overall": 0.30},
        },
    ),
)
