"""Import time of the `lemmo` command: `import lemmo.cli.main`, `lemmo --help` and `lemmo --version`.

Each case runs `--repeats` times in a fresh interpreter under `python -X importtime`; a run's import time is the sum
of the cumulative column over the top-level imports (the interpreter's own start-up modules included). The table
shows the median and the fastest run and the heaviest top-level imports of the median run. Results go to
bench/results/cli.json. The target: `lemmo --help` and `lemmo --version` import in at most 0.3 s.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
from pathlib import Path

from machine import write_results

RESULTS = Path(__file__).parent / "results" / "cli.json"
TARGET_S = 0.3
LEMMO = "import sys; sys.argv[0] = 'lemmo'; from lemmo.cli.main import run; run()"
CASES = {
    "import lemmo.cli.main": ["-c", "import lemmo.cli.main"],
    "lemmo --help": ["-c", LEMMO, "--help"],
    "lemmo --version": ["-c", LEMMO, "--version"],
}
TARGETED = ("lemmo --help", "lemmo --version")


def top_level_imports(importtime: str) -> dict[str, float]:
    """{module: cumulative seconds} of the top-level imports in `python -X importtime` output."""
    found = {}
    for line in importtime.splitlines():
        if not line.startswith("import time:") or "|" not in line:
            continue
        _, cumulative, name = line.split("|")
        if name.startswith(" ") and not name.startswith("  ") and cumulative.strip().isdigit():
            found[name.strip()] = int(cumulative) / 1e6
    return found


def measure(args: list[str]) -> dict[str, float]:
    """One run of `python -X importtime ARGS`: its top-level imports."""
    done = subprocess.run(
        [sys.executable, "-X", "importtime", *args],
        capture_output=True,
        text=True,
        env=os.environ | {"COLUMNS": "100"},
        check=True,
    )
    return top_level_imports(done.stderr)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    rows = []
    for case, argv in CASES.items():
        runs = sorted((measure(argv) for _ in range(args.repeats)), key=lambda r: sum(r.values()))
        median_run = runs[len(runs) // 2]
        heaviest = sorted(median_run.items(), key=lambda kv: -kv[1])[:3]
        rows.append(
            {
                "case": case,
                "median_s": statistics.median(sum(r.values()) for r in runs),
                "min_s": sum(runs[0].values()),
                "heaviest": {name: round(s, 4) for name, s in heaviest},
            }
        )
    print(f"{'case':<22} {'median s':>9} {'min s':>7}  heaviest top-level imports (median run)")
    for r in rows:
        heaviest = ", ".join(f"{name} {s:.3f}" for name, s in r["heaviest"].items())
        print(f"{r['case']:<22} {r['median_s']:>9.3f} {r['min_s']:>7.3f}  {heaviest}")
    for r in rows:
        if r["case"] in TARGETED:
            verdict = "meets" if r["median_s"] <= TARGET_S else "MISSES"
            print(f"{r['case']}: median {r['median_s']:.3f} s of imports, {verdict} the {TARGET_S:g} s target")
    write_results(RESULTS, repeats=args.repeats, rows=rows)


if __name__ == "__main__":
    main()
