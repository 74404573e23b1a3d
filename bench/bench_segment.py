"""`lemmo segment` speed on a recorded demonstration: reading the HDF5 streams, the marker fields, the classifier and
the segmentation, against the recording's own duration (4 sensors at 25 fps on the simulator's cable recording).

Usage: python bench/bench_segment.py [--demo FILE.h5] [--classifiers analytic,timesformer] [--workers 2]. Without
--demo, records the cable demonstration (seed 0, about a minute) into a temporary folder first. Prints a table and
writes bench/results/segment.json.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time
from pathlib import Path

RESULTS = Path(__file__).parent / "results" / "segment.json"


def bench_segment(path: Path, classifier: str, workers: int) -> dict:
    """Wall time of `segment_file` and the recording's span (the longest tactile stream)."""
    from lemmo.demonstration import load
    from lemmo.tactile.pipeline import segment_file

    with load(path) as demo:
        streams = {name: (len(s), float(s.t_s[-1]) - float(s.t_s[0])) for name, s in demo.tactile.items()}
    frames = sum(n for n, _ in streams.values())
    span_s = max(span for _, span in streams.values())
    start = time.perf_counter()
    seg = segment_file(path, classifier=classifier, workers=workers)
    wall_s = time.perf_counter() - start
    return {
        "classifier": classifier,
        "workers": workers,
        "sensors": len(streams),
        "frames": frames,
        "fps": (frames / len(streams) - 1) / span_s,
        "recorded_s": span_s,
        "wall_s": wall_s,
        "ms_per_frame": wall_s / frames * 1e3,
        "realtime_factor": span_s / wall_s,
        "events": len(seg.events),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--demo", type=Path, default=None, help="a recorded demonstration (.h5)")
    parser.add_argument("--classifiers", default="analytic,timesformer", help="comma-separated")
    parser.add_argument("--workers", type=int, default=2, help="sensors analysed in parallel")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="lemmo-bench-segment-") as scratch:
        path = args.demo
        if path is None:
            os.environ.setdefault("MUJOCO_GL", "egl")
            from lemmo.registry import simulated_task
            from lemmo.scene import default_scene_path, load_scene

            path = Path(scratch) / "cable_seed0.h5"
            simulated_task("cable").simulator.record(load_scene(default_scene_path("cable")), path, seed=0)
        load_start = os.getloadavg()
        runs = [bench_segment(path, c, args.workers) for c in args.classifiers.split(",")]
    result = {
        "machine": {
            "cpus": os.cpu_count(),
            "python": platform.python_version(),
            "load_avg_start": load_start,
            "load_avg_end": os.getloadavg(),
        },
        "demo": str(args.demo or "cable seed 0 (recorded for the run)"),
        "runs": runs,
    }
    for r in runs:
        print(
            f"{r['classifier']:<12} {r['sensors']} sensors at {r['fps']:.0f} fps, {r['recorded_s']:.1f} s recorded: "
            f"{r['wall_s']:.1f} s wall, {r['ms_per_frame']:.2f} ms/frame, {r['realtime_factor']:.2f}x real time "
            f"({r['workers']} workers, {r['events']} events)"
        )
    print(f"load average {result['machine']['load_avg_start']} -> {result['machine']['load_avg_end']}")
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(json.dumps(result, indent=2))
    print(f"wrote {RESULTS}")


if __name__ == "__main__":
    main()
