"""docs/formats.md states the physics ranges the simulator draws from (every registered task's); the table must
match the code."""

from __future__ import annotations

import re
from pathlib import Path

from lemmo.registry import get_task, task_names

DOC = Path(__file__).parents[2] / "docs" / "formats.md"


def test_physics_table_matches_the_code():
    text = DOC.read_text()
    table = text[text.index("<!-- physics-ranges:start -->") : text.index("<!-- physics-ranges:end -->")]
    rows = {
        m[0]: (float(m[1]), float(m[2]), m[3].strip())
        for m in re.findall(r"^\| `(\w+)` \| ([-\d.e]+) \| ([-\d.e]+) \| ([^|]+) \|", table, flags=re.M)
    }
    ranges = {name: r for task in task_names() for name, r in get_task(task).physics_ranges.items()}
    expected = {name: (r.low, r.high, r.unit) for name, r in ranges.items()}
    assert rows == expected, "regenerate the table with `lemmo scene ranges --markdown`"
