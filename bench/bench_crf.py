"""Which H.264 quality keeps the tactile events: demonstrations recorded raw on tuning seeds, transcoded at several
x264 crf values, each scored by `lemmo tactile eval`'s measure (analytic classifier) beside the raw files.

This is how `X264_CRF` was chosen (docs/formats.md, "Why crf 18"): the smallest crf whose event F1 is the raw
recordings'. Only tuning seeds (11-13 by default) are used, never the held-out ones.

Usage: python bench/bench_crf.py [--tasks cap,cable] [--seeds 11,12,13] [--crfs 23,20,18,14] [--work DIR].
With --work, the recordings and transcoded files are kept there and reused. Prints a table and writes
bench/results/crf.json.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
from pathlib import Path

from bench_recording import transcode

import lemmo.demonstration.video as video
from lemmo.eval.tactile import evaluate_tactile

RESULTS = Path(__file__).parent / "results" / "crf.json"


def record_raw(task: str, seed: int, out: Path) -> None:
    os.environ.setdefault("MUJOCO_GL", "egl")
    from lemmo.registry import simulated_task
    from lemmo.scene import default_scene_path, load_scene

    simulated_task(task).simulator.record(load_scene(default_scene_path(task)), out, seed=seed, images="raw")


def score(task: str, seeds: list[int], folder: Path) -> dict:
    """Event F1 (analytic) of the files `<task>_seed<N>.h5` in `folder`, and their size."""
    report = evaluate_tactile([task], ["analytic"], seeds, folder)
    result = next(r for r in report.results if r.task == task)
    size = sum((folder / f"{task}_seed{s}.h5").stat().st_size for s in seeds)
    return {"f1": result.events.f1, "true_events": result.events.true_events, "mb": size / 1e6}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", default="cap,cable")
    parser.add_argument("--seeds", default="11,12,13", help="tuning seeds (never the held-out 201-203)")
    parser.add_argument("--crfs", default="23,20,18,14")
    parser.add_argument("--work", type=Path, help="keep the files here and reuse them (default: a temporary folder)")
    args = parser.parse_args()
    tasks, seeds = args.tasks.split(","), [int(s) for s in args.seeds.split(",")]
    crfs = [int(c) for c in args.crfs.split(",")]
    with tempfile.TemporaryDirectory(prefix="lemmo-bench-crf-") as scratch:
        work = args.work or Path(scratch)
        rows: dict[str, dict] = {}
        for task in tasks:
            raw = work / "raw"
            raw.mkdir(parents=True, exist_ok=True)
            for seed in seeds:
                if not (raw / f"{task}_seed{seed}.h5").exists():
                    record_raw(task, seed, raw / f"{task}_seed{seed}.h5")
            rows[task] = {"raw": score(task, seeds, raw)}
            for crf in crfs:
                folder = work / f"crf{crf}"
                folder.mkdir(exist_ok=True)
                video.X264_CRF = crf  # the quality under test, for the transcoding below
                for seed in seeds:
                    name = f"{task}_seed{seed}.h5"
                    if not (folder / name).exists():
                        transcode(raw / name, folder / name, "video")
                rows[task][f"crf {crf}"] = score(task, seeds, folder)
    print(f"{'task':<8}{'storage':<10}{'event F1':>10}{'MB':>10}")
    for task, by_storage in rows.items():
        for storage, row in by_storage.items():
            print(f"{task:<8}{storage:<10}{row['f1']:>10.3f}{row['mb']:>10.1f}")
    RESULTS.parent.mkdir(exist_ok=True)
    RESULTS.write_text(
        json.dumps({"seeds": seeds, "machine": platform.platform(), "cpus": os.cpu_count(), "results": rows}, indent=2)
        + "\n"
    )
    print(f"wrote {RESULTS}")


if __name__ == "__main__":
    main()
