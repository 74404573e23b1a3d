"""Compare `lemmo eval --json` results files field by field, timings and provenance aside: does other code give the
same trials, plans, executions, outcomes and fingerprints?

    python scripts/compare_results.py BASE_DIR NEW_DIR [TASK ...]   # compares BASE_DIR/TASK.json with NEW_DIR/TASK.json

Each TASK (default: cable cap peg) prints how many fields were compared and every one that differs; the exit
status is 1 when any differs.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

IGNORED = re.compile(r"^(commit|environment|workers|ray|wall_s|stage_s_total|stage_cpu_s_total|.*_s|.*duration.*)$")
"""Provenance and timings: what a run of the same code on another machine or host load changes."""


def differences(base: object, new: object, path: str) -> list[str]:
    """Every field of `base` and `new` (nested dicts and lists) that differs, as 'path: base != new'."""
    if isinstance(base, dict) and isinstance(new, dict):
        out = []
        for key in sorted(set(base) | set(new)):
            if IGNORED.match(key):
                continue
            if key not in base or key not in new:
                out.append(f"{path}.{key}: only in {'the new file' if key in new else 'the base file'}")
            else:
                out += differences(base[key], new[key], f"{path}.{key}")
        return out
    if isinstance(base, list) and isinstance(new, list):
        out = [f"{path}: {len(base)} items != {len(new)}"] if len(base) != len(new) else []
        for i, (b, n) in enumerate(zip(base, new)):
            out += differences(b, n, f"{path}[{i}]")
        return out
    return [] if base == new else [f"{path}: {str(base)[:80]!r} != {str(new)[:80]!r}"]


def field_count(value: object) -> int:
    """The compared leaf fields of one results file."""
    if isinstance(value, dict):
        return sum(field_count(v) for k, v in value.items() if not IGNORED.match(k))
    if isinstance(value, list):
        return sum(field_count(v) for v in value)
    return 1


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("base", type=Path)
    parser.add_argument("new", type=Path)
    parser.add_argument("tasks", nargs="*", default=["cable", "cap", "peg"])
    args = parser.parse_args()
    differ = False
    for task in args.tasks:
        base = json.loads((args.base / f"{task}.json").read_text())
        found = differences(base, json.loads((args.new / f"{task}.json").read_text()), task)
        print(f"{task}: {field_count(base)} fields compared, {len(found)} differ")
        for line in found[:30]:
            print(f"    {line}")
        differ = differ or bool(found)
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
