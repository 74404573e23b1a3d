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
from lemmo.tasks.spec import ConditionRow, TaskSimulator, TaskSpec, lazy


def _random_scene(seed: int, goals: int | None = None):
    return random_cable_scene(seed, 4 if goals is None else goals)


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
        world=lazy("lemmo.tasks.cable.world:build_world"),
        record=lazy("lemmo.tasks.cable.demonstrator:record_cable"),
        outcome=lazy("lemmo.tasks.cable.judge:outcome"),
        reference=lazy("lemmo.tasks.cable.judge:reference"),
        condition_rows={
            "insert_U": ConditionRow(
                "Stretch + Insert U",
                (("stretch", ""), ("insert", "U")),
                lazy("lemmo.tasks.cable.table1:cable_trial"),
                seed_stream=0,
                paper={
                    "before": ("stretch f_r > 10 N; insert U f_r < 5 N", 0.00),
                    "after": ("stretch f_r > 9.5 N; insert U f_r < 2.5 N", 0.90),
                },
            ),
            "insert_C": ConditionRow(
                "Stretch + Insert C",
                (("stretch", ""), ("insert", "C")),
                lazy("lemmo.tasks.cable.table1:cable_trial"),
                seed_stream=1,
                paper={
                    "before": ("stretch f_r > 10 N; insert C f_r < 10 N", 0.00),
                    "after": ("stretch f_r > 9.5 N; insert C f_r < 4.5 N", 0.50),
                },
            ),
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
