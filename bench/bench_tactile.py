"""Tactile benchmark: synthesiser speed, analytic perception speed (4 sensors at 30 fps), event precision/recall.

Usage: python bench/bench_tactile.py [--episodes N]. Prints a table and writes bench/results/tactile.json.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

import numpy as np

from lemmo.sim.tactile import GelPadConfig, PadLoad, TactileImageSynth, status_changes, task_script
from lemmo.tactile.pipeline import classifier_by_name, sensor_patterns
from lemmo.tactile.segment import score_events, segment

FPS = 30.0
RESULTS = Path(__file__).parent / "results" / "tactile.json"


def bench_synth(frames: int = 600) -> dict:
    """ms per rendered image, over a grasp-pull-twist mix of loads."""
    synth = TactileImageSynth(seed=0)
    loads = [PadLoad(), PadLoad(20.0), PadLoad(20.0, (4.0, 1.0)), PadLoad(20.0, torsion_nm=0.1, center_m=(0.002, 0.0))]
    synth.render(loads[1], 0.0)  # warm-up
    start = time.perf_counter()
    for k in range(frames):
        synth.render(loads[k % len(loads)], k / FPS)
    ms = (time.perf_counter() - start) / frames * 1e3
    return {"ms_per_image": ms, "realtime_factor_4_sensors_30fps": 1e3 / (ms * 4 * FPS)}


def _four_sensors(seed: int, config: GelPadConfig = GelPadConfig(), centre_spread_m: float = 0.001, **script):
    """Two robots x two fingers: a cable-like task on one robot, a cap-like task on the other.

    Each finger's contact centre is drawn uniformly within +-`centre_spread_m` of the pad centre.
    """
    out = {}
    rng = np.random.default_rng(seed)
    for r, (robot, kind) in enumerate((("leader", "pull"), ("follower", "twist"))):
        for f, finger in enumerate(("left", "right")):
            synth = TactileImageSynth(config, seed=seed * 10 + 2 * r + f)
            centre = tuple(rng.uniform(-centre_spread_m, centre_spread_m, 2))
            load_script = task_script(kind, centre_m=centre, mirror=bool(f), **script)
            t_s, frames = load_script.render(synth, FPS)
            out[f"{robot}/{finger}"] = (t_s, frames, synth.reference_image(), load_script)
    return out


def bench_perception(classifier: str, repeats: int = 3) -> dict:
    """Wall time of the whole path (marker field, classifier, segmentation) for 4 sensors."""
    run = classifier_by_name(classifier)
    sensors = _four_sensors(seed=1, hold_s=2.0)
    recorded_s = max(float(v[0][-1]) + 1.0 / FPS for v in sensors.values())
    frames = sum(len(v[0]) for v in sensors.values())
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        segment({name: sensor_patterns(t, fr, ref, run) for name, (t, fr, ref, _) in sensors.items()})
        best = min(best, time.perf_counter() - start)
    return {
        "sensors": len(sensors),
        "recorded_s": recorded_s,
        "frames": frames,
        "wall_s": best,
        "ms_per_frame": best / frames * 1e3,
        "realtime_factor": recorded_s / best,
    }


def bench_events(episodes: int, classifier: str) -> dict:
    """Event precision and recall (tolerance 0.3 s) over randomised episodes: grip, load, hold time, contact centre
    (within +-3 mm), noise, blur and illumination drift."""
    run = classifier_by_name(classifier)
    rng = np.random.default_rng(2025)
    detected_total = hits_p = truth_total = hits_r = 0
    per_episode = []
    for k in range(episodes):
        config = GelPadConfig(
            noise_std_gray=float(rng.uniform(1.0, 4.0)),
            blur_sigma_px=float(rng.uniform(0.5, 1.3)),
            illumination_drift=float(rng.uniform(0.02, 0.12)),
            illumination_period_s=float(rng.uniform(4.0, 30.0)),
        )
        script = dict(
            grip_n=float(rng.uniform(8.0, 25.0)), load=float(rng.uniform(0.6, 1.5)), hold_s=float(rng.uniform(0.5, 1.2))
        )
        sensors = _four_sensors(seed=100 + k, config=config, centre_spread_m=0.003, **script)
        seg = segment({name: sensor_patterns(t, fr, ref, run) for name, (t, fr, ref, _) in sensors.items()})
        episode = {}
        for robot in ("leader", "follower"):
            truth = status_changes(sensors[f"{robot}/left"][3])
            found = [(e.t_s, e.status.value) for e in seg.events if e.robot == robot]
            precision, recall = score_events(found, truth, 0.3)
            detected_total += len(found)
            hits_p += round(precision * len(found))
            truth_total += len(truth)
            hits_r += round(recall * len(truth))
            episode[robot] = {"precision": precision, "recall": recall}
        per_episode.append({"config": config.__dict__ | script, **episode})
    return {
        "episodes": episodes,
        "tolerance_s": 0.3,
        "events_true": truth_total,
        "events_detected": detected_total,
        "precision": hits_p / max(detected_total, 1),
        "recall": hits_r / max(truth_total, 1),
        "per_episode": per_episode,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--episodes", type=int, default=16)
    parser.add_argument("--classifiers", default="analytic,timesformer", help="comma-separated")
    args = parser.parse_args()
    synth = bench_synth()
    rows = [
        (
            "synthesiser",
            f"{synth['ms_per_image']:.3f} ms/image",
            f"{synth['realtime_factor_4_sensors_30fps']:.1f}x real time (4 sensors, 30 fps)",
        )
    ]
    result = {
        "machine": {"cpus": os.cpu_count(), "python": platform.python_version(), "load_avg_start": os.getloadavg()},
        "synthesiser": synth,
    }
    for classifier in args.classifiers.split(","):
        perception = bench_perception(classifier)
        events = bench_events(args.episodes, classifier)
        rows += [
            (
                f"{classifier} path",
                f"{perception['ms_per_frame']:.3f} ms/frame",
                f"{perception['realtime_factor']:.1f}x real time ({perception['sensors']} sensors, {perception['recorded_s']:.1f} s)",
            ),
            (
                f"{classifier} events +-0.3 s",
                f"P {events['precision']:.3f} R {events['recall']:.3f}",
                f"{events['events_true']} true, {events['events_detected']} detected, {events['episodes']} episodes x 2 robots",
            ),
        ]
        result[classifier] = {"perception": perception, "events": events}
    result["machine"]["load_avg_end"] = os.getloadavg()
    width = max(len(r[0]) for r in rows)
    for name, value, note in rows:
        print(f"{name:<{width}}  {value:>20}  {note}")
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(json.dumps(result, indent=2))
    print(f"wrote {RESULTS}")


if __name__ == "__main__":
    main()
