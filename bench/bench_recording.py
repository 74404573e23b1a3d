"""Recording benchmark: one simulated cable demonstration stored raw, as video (the lossy default) and lossless.

For each: file size (MB, MB per recorded minute), what the images change against raw (marker positions, px, and
tactile event F1 against the simulator's pad loads, analytic classifier) and the wall time of `lemmo segment`'s work
(`segment_demonstration`, analytic: wall and CPU seconds, best of `--repeats` interleaved runs).

Usage: python bench/bench_recording.py [--demo RAW.h5] [--repeats 2]. Without --demo it records the cable task's
demonstration (seed 3) raw first. Prints a table and writes bench/results/recording.json.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

from lemmo.demonstration import DemonstrationWriter, load
from lemmo.demonstration.ground_truth import read_ground_truth
from lemmo.eval.tactile import evaluate_demonstration
from lemmo.tactile.markers import marker_field
from lemmo.tactile.pipeline import segment_demonstration, tracker_input

RESULTS = Path(__file__).parent / "results" / "recording.json"
TASK, SEED = "cable", 3
STORAGES = ("raw", "video", "lossless")


def record_raw(out: Path) -> None:
    os.environ.setdefault("MUJOCO_GL", "egl")
    from lemmo.registry import simulated_task
    from lemmo.scene import default_scene_path, load_scene

    simulated_task(TASK).simulator.record(load_scene(default_scene_path(TASK)), out, seed=SEED, images="raw")


def transcode(raw: Path, out: Path, images: str) -> float:
    """Copy `raw` into `out` with its images stored as `images` (ground truth kept); returns the wall time, s."""
    started = time.perf_counter()
    with load(raw) as demo, DemonstrationWriter(out, demo.meta, images=images) as writer:
        for stream in demo.streams.all():
            writer.write_stream(stream)
        writer.set_ground_truth(read_ground_truth(raw))
    return time.perf_counter() - started


def marker_error_px(raw: Path, other: Path) -> dict:
    """Marker positions tracked in `other`'s tactile frames against those tracked in `raw`'s, over every sensor."""
    errors, tracked = [], [0, 0]
    with load(raw) as a, load(other) as b:
        for name, stream in a.tactile.items():
            fa = marker_field(stream.t_s, stream.frames, stream.reference, where=name)
            frames, reference = tracker_input(b.tactile[name], b.tactile[name].reference, name)  # as segment reads
            fb = marker_field(stream.t_s, frames, reference, where=name)
            d = np.linalg.norm(fa.displacement_px - fb.displacement_px, axis=-1)
            errors.append(d[fa.tracked & fb.tracked])
            tracked[0] += int(fa.tracked.sum())
            tracked[1] += int(fb.tracked.sum())
    e = np.concatenate(errors)
    return {
        "median_px": float(np.median(e)),
        "p95_px": float(np.percentile(e, 95)),
        "max_px": float(e.max()),
        "markers_compared": int(e.size),
        "tracked_raw": tracked[0],
        "tracked": tracked[1],
    }


def segment_s(path: Path) -> tuple[float, float]:
    """Wall and CPU (every thread of the process) seconds of segmenting `path`."""
    wall, cpu = time.perf_counter(), time.process_time()
    with load(path) as demo:
        segment_demonstration(demo, "analytic")
    return time.perf_counter() - wall, time.process_time() - cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--demo", type=Path, help="a raw simulated recording with ground truth (default: record one)")
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--work", type=Path, help="keep the files here and reuse them (default: a temporary folder)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="lemmo-bench-recording-") as tmp:
        scratch = args.work or Path(tmp)
        scratch.mkdir(parents=True, exist_ok=True)
        raw = args.demo or scratch / "raw.h5"
        if not raw.exists():
            record_raw(raw)
        with load(raw) as demo:
            duration_min = demo.duration_s / 60
        files = {"raw": raw}
        rows = {"raw": {"transcode_s": 0.0}}
        for images in STORAGES[1:]:
            files[images] = scratch / f"{images}.h5"
            rows[images] = {"transcode_s": None if files[images].exists() else transcode(raw, files[images], images)}
        for images in STORAGES:
            size_mb = files[images].stat().st_size / 1e6
            result = evaluate_demonstration(files[images], TASK, SEED, "analytic")
            rows[images] |= {
                "size_mb": size_mb,
                "mb_per_min": size_mb / duration_min,
                "event_f1": result.events.f1,
                "event_precision": result.events.precision,
                "event_recall": result.events.recall,
                "clip_accuracy": result.clip_accuracy,
            }
            if images != "raw":
                rows[images]["marker_error"] = marker_error_px(raw, files[images])
        runs = {images: [] for images in STORAGES}
        for _ in range(args.repeats):  # interleaved, so a change in the machine's load touches every storage alike
            for images in STORAGES:
                runs[images].append(segment_s(files[images]))
        for images in STORAGES:
            rows[images]["segment_s"] = min(wall for wall, _ in runs[images])
            rows[images]["segment_cpu_s"] = min(cpu for _, cpu in runs[images])
    print(
        f"{'storage':10} {'MB':>8} {'MB/min':>8} {'F1':>6} {'seg s':>7} {'cpu s':>7} {'marker err median/p95/max px':>30}"
    )
    for images, r in rows.items():
        m = r.get("marker_error")
        err = f"{m['median_px']:.3f}/{m['p95_px']:.3f}/{m['max_px']:.2f}" if m else "-"
        print(
            f"{images:10} {r['size_mb']:8.1f} {r['mb_per_min']:8.1f} {r['event_f1']:6.3f} {r['segment_s']:7.2f} {r['segment_cpu_s']:7.2f} {err:>30}"
        )
    RESULTS.parent.mkdir(exist_ok=True)
    RESULTS.write_text(
        json.dumps(
            {
                "task": TASK,
                "seed": SEED,
                "duration_s": duration_min * 60,
                "repeats": args.repeats,
                "machine": platform.platform(),
                "cpus": os.cpu_count(),
                "load_average_1_5_15_min": os.getloadavg(),
                "storages": rows,
            },
            indent=2,
        )
    )
    print(f"wrote {RESULTS}")


if __name__ == "__main__":
    main()
