"""The results section of docs/results.md from `lemmo eval` results files: our Tables I and II beside the paper's, and where
they differ (the paper's value outside our 95 % interval) with the most common cause in our trials.

A results file measured with other tunable parameters than the code's (its `fingerprint` differs from
`lemmo.eval.protocol.fingerprint()`) is refused; one written before results files carried a fingerprint is rendered
with a visible "predates the frozen protocol" mark.

    python scripts/results_tables.py runs/eval/cable.json [runs/eval/cap.json] [--out results.md] [--charts DIR]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from lemmo.errors import LemmoError
from lemmo.eval.protocol import fingerprint
from lemmo.eval.report import bar_charts, readme_section, regroup


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", nargs="+", type=Path, help="results files of `lemmo eval --json` (one per task)")
    parser.add_argument("--out", type=Path, help="write the section here instead of printing it")
    parser.add_argument("--charts", type=Path, help="also write each task's bar charts (PNG) into this folder")
    args = parser.parse_args()
    results = {}
    for path in args.results:
        data = json.loads(path.read_text())
        code = fingerprint(data.get("task"))
        if data.get("fingerprint") and data["fingerprint"] != code:
            raise LemmoError(
                f"{path}: fingerprint {data['fingerprint']} (commit {data.get('commit', '?')}) differs from the code's "
                f"{code}: its tunable parameters are not the code's; re-run the evaluation (scripts/reported_run.sh)"
            )
        if data.get("task") in results:
            raise LemmoError(f"{path}: a second results file of task '{data['task']}'")
        results[data["task"]] = regroup(data)
    section = readme_section(results)
    if args.charts:
        args.charts.mkdir(parents=True, exist_ok=True)
        for result in results.values():
            bar_charts(result, args.charts)
    if args.out:
        args.out.write_text(section)
    else:
        print(section, end="")


if __name__ == "__main__":
    main()
