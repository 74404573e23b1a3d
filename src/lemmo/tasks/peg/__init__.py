"""The peg task: one robot picks pegs from a tray and inserts each into its hole in a board (tight or loose, round
or square), searching for a tight hole before the push home."""

from __future__ import annotations

from pathlib import Path

from lemmo.tasks.peg.scene import (
    HOLE_COUNTS,
    HOLE_REGION,
    HOLE_SPACING_M,
    PEG_DESCRIPTION,
    PEG_LENGTH_M,
    PEG_WIDTH_M,
    TRAY_SPACING_M,
    TRAY_X_M,
    HoleObject,
    PegObject,
    check_peg_scene,
    random_peg_scene,
)
from lemmo.tasks.peg.skills import PegSkillLibrary
from lemmo.tasks.spec import ConditionRow, TaskSimulator, TaskSpec, lazy

TASK = TaskSpec(
    name="peg",
    description=PEG_DESCRIPTION,
    library=PegSkillLibrary,
    object_types=(HoleObject, PegObject),
    goal_type="hole",
    random_scene=random_peg_scene,
    goal_counts=HOLE_COUNTS,
    eval_goals=(2, 3),
    check_scene=check_peg_scene,
    scene_ranges={
        "holes": f"{HOLE_COUNTS[0]}-{HOLE_COUNTS[1]}, each tight or loose, round or square",
        "board": f"x {HOLE_REGION.x_m} m, holes in slots {HOLE_SPACING_M} m apart along y",
        "tray": f"x {TRAY_X_M} m, pegs in slots {TRAY_SPACING_M} m apart along y",
        "pegs": f"{PEG_WIDTH_M * 1000:g} mm across, {PEG_LENGTH_M} m long",
        "physics": "clearance, chamfer, friction, board compliance, peg offset in its pocket: lemmo.tasks.peg.world",
    },
    demo_scene=Path(__file__).parent / "demo_scene.yaml",
    simulator=TaskSimulator(
        world=lazy("lemmo.tasks.peg.world:build_world"),
        record=lazy("lemmo.tasks.peg.demonstrator:record_peg"),
        outcome=lazy("lemmo.tasks.peg.judge:outcome"),
        reference=lazy("lemmo.tasks.peg.judge:reference"),
        condition_rows={
            "insert_tight": ConditionRow(
                "Search + Insert tight",
                (("search", ""), ("insert", "tight")),
                lazy("lemmo.tasks.peg.table1:peg_trial"),
                seed_stream=0,
            ),
            "insert_loose": ConditionRow(
                "Insert loose", (("insert", "loose"),), lazy("lemmo.tasks.peg.table1:peg_trial"), seed_stream=1
            ),
        },
    ),
)
