"""The peg task: one robot picks pegs from a tray and inserts each into its hole in a board (tight or loose, round
or square), searching for a tight hole before the push home."""

from __future__ import annotations

from pathlib import Path

from lemmo.task import Task, TaskSimulator
from lemmo.tasks.peg.physics import PHYSICS_RANGES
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


def _simulator() -> TaskSimulator:
    """The peg simulator, imported when a stage first uses it (it imports MuJoCo)."""
    from lemmo.tasks.peg.simulator import PegSimulator

    return PegSimulator()


TASK = Task(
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
        "physics": "clearance, chamfer, friction, board compliance, peg offset in its pocket: lemmo scene ranges",
    },
    demo_scene=Path(__file__).parent / "demo_scene.yaml",
    physics_ranges=PHYSICS_RANGES,
    load_simulator=_simulator,
)
