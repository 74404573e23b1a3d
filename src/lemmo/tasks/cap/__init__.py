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
from lemmo.tasks.spec import ConditionRow, TaskSimulator, TaskSpec


def _random_scene(seed: int, goals: int | None = None):
    return random_cap_scene(seed) if goals is None else random_cap_scene(seed, roles=("inner", "outer")[:goals])


def _world(scene, seed: int):
    from lemmo.tasks.cap.world import CapWorld, world_spec

    return CapWorld(world_spec(scene), seed=seed)


def _record(scene, out, seed: int = 0, preview_dir=None):
    from lemmo.tasks.cap.demonstrator import record_cap

    return record_cap(scene, out, seed=seed, preview_dir=preview_dir)


def _outcome(world, scene):
    from lemmo.tasks.cap.judge import outcome

    return outcome(world, scene)


def _reference(scene, steps) -> None:
    from lemmo.tasks.cap.judge import reference

    reference(scene, steps)


def _table1(spec, row):
    from lemmo.tasks.cap.table1 import cap_trial

    return cap_trial(spec, row)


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
        world=_world, record=_record, outcome=_outcome, reference=_reference,
        condition_rows={
            "tighten": ConditionRow("Tighten", (("tighten", ""),), _table1, seed_stream=2, paper={
                "before": ("tau_r > 0.02 N*m", 0.00), "after": ("tau_r > 2 N*m", 1.00)}),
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
