"""The cap task: one robot tightens an inner cap onto a bottle, then an outer cap over it, stroke by stroke."""

from __future__ import annotations

from pathlib import Path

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
from lemmo.tasks.spec import ConditionRow, TaskSimulator, TaskSpec, lazy


def _random_scene(seed: int, goals: int | None = None):
    return random_cap_scene(seed) if goals is None else random_cap_scene(seed, roles=("inner", "outer")[:goals])


TASK = TaskSpec(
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
    simulator=TaskSimulator(
        world=lazy("lemmo.tasks.cap.world:build_world"),
        record=lazy("lemmo.tasks.cap.demonstrator:record_cap"),
        outcome=lazy("lemmo.tasks.cap.judge:outcome"),
        reference=lazy("lemmo.tasks.cap.judge:reference"),
        condition_rows={
            "tighten": ConditionRow(
                "Tighten",
                (("tighten", ""),),
                lazy("lemmo.tasks.cap.table1:cap_trial"),
                seed_stream=2,
                paper={"before": ("tau_r > 0.02 N*m", 0.00), "after": ("tau_r > 2 N*m", 1.00)},
            ),
        },
        expected_returns=frozenset({("tighten", "condition_never_met")}),
        paper_table_ii={
            "ours": {"reasonableness": 1.00, "executability": 1.00, "success": 1.00, "overall": 1.00},
            "A": {"reasonableness": 0.00, "executability": 0.00, "success": 0.00, "overall": 0.00},
            "B": {"reasonableness": 0.00, "executability": 0.00, "success": 0.00, "overall": 0.00},
            "C": {"reasonableness": 1.00, "executability": 1.00, "success": 0.00, "overall": 0.66},
            "D": {"reasonableness": 1.00, "executability": 1.00, "success": 0.00, "overall": 0.66},
        },
    ),
)
