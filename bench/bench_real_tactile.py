"""Real GelSight Mini clips: marker tracking against the recording tool's own positions, patterns, speed.

Usage: python bench/bench_real_tactile.py [--data DIR]. DIR defaults to ../shared/data/real/gelsight-mini relative to
the repository root. Prints a table and writes bench/results/real_tactile.json.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

import numpy as np

from lemmo.tactile.agreement import agreement, read_marker_locations
from lemmo.tactile.clip import classify_track, track_clip
from lemmo.tactile.field import field_stats
from lemmo.tactile.realclip import Reference, track_real
from lemmo.tactile.video import read_video

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / ".." / "shared" / "data" / "real" / "gelsight-mini"
RESULTS = ROOT / "bench" / "results" / "real_tactile.json"


def lattice_from_contact(clip, track, every: int = 10) -> dict | None:
    """Rest positions estimated as a lattice from single frames in contact (rms field >= 2 px), against the first
    frame's: median distance per frame, px. What `--no-reference` costs where a clip starts in contact."""
    stats = field_stats(track.seen_field())
    frames = [k for k in range(0, len(clip.t_s), every) if stats.magnitude_px[k] >= 2.0]
    if not frames:
        return None
    rest = track.field.reference_px[track.seen_first]
    errors = []
    for k in frames:
        one = track_real(clip.t_s[k : k + 1], clip.frames[k : k + 1], Reference.LATTICE)
        estimate = one.field.reference_px[one.seen_first]
        errors.append(float(np.median(np.min(np.linalg.norm(estimate[:, None] - rest[None], axis=2), axis=1))))
    return {"frames": frames, "median_rest_error_px": errors}


def bench_clip(video: Path) -> dict:
    clip = read_video(video)
    start = time.perf_counter()
    track = track_clip(clip)
    ms = (time.perf_counter() - start) / len(clip.t_s) * 1e3
    row = {
        "clip": video.name,
        "frames": len(clip.t_s),
        "grid": f"{track.rows}x{track.cols}",
        "drawn_share": track.drawn_fraction,
        "ms_per_frame": ms,
        "runs": [r.pattern.value for r in classify_track(track).runs],
        "window": classify_track(track, window=True).pattern.value,
        "lattice_from_contact": lattice_from_contact(clip, track),
    }
    csv = video.with_name(video.stem.replace("video", "marker_locations") + ".csv")
    if csv.is_file():
        reference = read_marker_locations(csv)
        row["first_frame"] = agreement(track, reference).model_dump()
        row["lattice"] = agreement(track_clip(clip, Reference.LATTICE), reference).model_dump()
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=DATA)
    args = parser.parse_args()
    rows = [bench_clip(video) for video in sorted(args.data.glob("*.avi"))]
    print(
        f"{'clip':<17} {'frames':>6} {'grid':>5} {'drawn':>6} {'ms/fr':>6} {'found min':>9} {'median px':>9} "
        f"{'p95 px':>6} {'rest px':>7} {'lattice rest px':>15}  runs (window)"
    )
    for r in rows:
        a, lat = r.get("first_frame"), r.get("lattice")
        cells = (
            (
                f"{a['min_found_share']:9.3f} {a['median_error_px']:9.2f} {a['p95_error_px']:6.2f} "
                f"{a['median_rest_error_px']:7.2f} {lat['median_rest_error_px']:15.2f}"
            )
            if a
            else f"{'-':>9} {'-':>9} {'-':>6} {'-':>7} {'-':>15}"
        )
        print(
            f"{r['clip']:<17} {r['frames']:>6} {r['grid']:>5} {r['drawn_share']:6.3f} {r['ms_per_frame']:6.2f} "
            f"{cells}  {' > '.join(r['runs'])} ({r['window']})"
        )
    for r in rows:
        if r["lattice_from_contact"]:
            errors = r["lattice_from_contact"]["median_rest_error_px"]
            print(
                f"{r['clip']}: lattice from one frame in contact vs the first frame's rest positions, median "
                f"{min(errors):.2f}-{max(errors):.2f} px over {len(errors)} frames"
            )
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    meta = {"host": platform.node(), "cpus": os.cpu_count(), "load_avg": os.getloadavg()[0]}
    RESULTS.write_text(json.dumps({"meta": meta, "clips": rows}, indent=2))
    print(f"wrote {RESULTS.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
