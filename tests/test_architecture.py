"""The pipeline sees only what real sensors give: nothing outside sim/ and eval/ reaches the simulator or its truth."""

from __future__ import annotations

import ast
from pathlib import Path

import lemmo

PACKAGE = Path(lemmo.__file__).parent
WORLD_SIDE = ("sim", "eval")  # may read simulator internals and ground truth
FORBIDDEN = {
    "lemmo.sim": "simulator internals",
    "lemmo.demonstration.ground_truth.read_ground_truth": "simulator ground truth",
    "lemmo.scene.physics.draw_physics": "the simulated world's physical parameters",
}
# Formats and the CLI may name these (the CLI's `record` command drives the simulator, as a user would).
ALLOWED_ELSEWHERE = {"cli"}


def _imports(path: Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
            names.update(f"{node.module}.{a.name}" for a in node.names)
    return names


def test_no_pipeline_module_reads_the_simulated_world():
    offenders = []
    for path in PACKAGE.rglob("*.py"):
        top = path.relative_to(PACKAGE).parts[0]
        if top in WORLD_SIDE or top in ALLOWED_ELSEWHERE:
            continue
        if path.name == "ground_truth.py" and top == "demonstration":
            continue  # the format module that defines the record
        for name in _imports(path):
            for forbidden, what in FORBIDDEN.items():
                if name == forbidden or name.startswith(forbidden + "."):
                    offenders.append(f"{path.relative_to(PACKAGE)} imports {name} ({what})")
    assert not offenders, "\n".join(offenders)
