"""Demonstrations recorded once per seed: a content-addressed cache of a trial's recording and its segmentation.

A trial's demonstration depends only on the task's shipped demonstration scene, the demonstration seed, whether it
holds the camera stream and the code that records and segments it. The key is a hash of exactly that (the scene's
content, the seed, the camera, and the source of
every package the recording and the segmentation run through), so a cached file is reused only where recording
again would write the same file; any change to that code makes new keys. Files are written atomically (a crash
leaves no half file under a key; the report and the segmentation are written after the file, and a key counts as
cached only when all three are there).
"""

from __future__ import annotations

import hashlib
import json
from functools import cache
from pathlib import Path
from typing import Any

from lemmo import pipeline
from lemmo.eval.timing import timed
from lemmo.scene import default_scene_path, load_scene
from lemmo.tactile.errors import SegmentationFileError
from lemmo.tactile.segment import Segmentation
from lemmo.utils.atomic import write_text_atomic
from lemmo.utils.jsonio import read_json, read_json_model

RECORDING_PACKAGES = (
    "conditions",
    "demonstration",
    "planning",
    "scene",
    "sim",
    "skills",
    "tactile",
    "tasks",
)
"""lemmo's packages (folders under src/lemmo) whose source decides a recording and its segmentation."""


@cache
def code_digest() -> str:
    """A hash of the source of RECORDING_PACKAGES (and lemmo's top-level modules they import)."""
    root = Path(__file__).resolve().parents[1]
    files = sorted(p for pkg in RECORDING_PACKAGES for p in (root / pkg).rglob("*.py")) + sorted(root.glob("*.py"))
    digest = hashlib.sha256()
    for path in files:
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def demonstration_key(task: str, seed: int, camera: bool = True) -> str:
    """The content key of `task`'s demonstration with `seed` (and the camera stream, or without it)."""
    scene = load_scene(default_scene_path(task)).model_dump(mode="json")
    text = json.dumps(
        {"task": task, "scene": scene, "seed": seed, "camera": camera, "code": code_digest()}, sort_keys=True
    )
    return hashlib.sha256(text.encode()).hexdigest()[:20]


class Recorded:
    """A demonstration file, what its recording reported (`simulated_s`, `seated`) and its segmentation."""

    def __init__(self, path: Path, report: dict[str, Any], segmentation: Segmentation, cached: bool):
        self.path = path
        self.report = report
        self.segmentation = segmentation
        self.cached = cached


def record_and_segment(
    task: str,
    seed: int,
    folder: Path,
    stage_s: dict[str, float] | None = None,
    keep: bool = True,
    stage_cpu_s: dict[str, float] | None = None,
    camera: bool = True,
) -> Recorded:
    """Record and segment `task`'s demonstration with `seed` into `folder`, or (with `keep`: `folder` is a cache)
    take it from there when a file of the same key is present; `camera` False records no camera stream (for
    reasoners that read no image). `stage_s` and `stage_cpu_s` get the wall and CPU seconds of the stages run
    ('record', 'segment')."""
    folder.mkdir(parents=True, exist_ok=True)
    key = demonstration_key(task, seed, camera)
    demo = folder / f"{task}-{seed}-{key}{'' if camera else '-nocamera'}.h5"
    report_file = demo.with_suffix(".report.json")
    segmentation_file = demo.with_suffix(".segmentation.json")
    if keep and demo.is_file() and report_file.is_file() and segmentation_file.is_file():
        report = read_json(report_file, SegmentationFileError, "a recording's report")
        segmentation = read_json_model(segmentation_file, Segmentation, SegmentationFileError, "a segmentation")
        return Recorded(demo, report, segmentation, cached=True)
    wall = stage_s if stage_s is not None else {}
    cpu = stage_cpu_s if stage_cpu_s is not None else {}
    with timed("record", wall, cpu):  # the writer renames a finished file into place
        recorded = pipeline.record_demonstration(task, demo, seed, camera)
    report = {"simulated_s": round(recorded.duration_s, 3), "seated": dict(recorded.seated)}
    with timed("segment", wall, cpu):
        segmentation = pipeline.segment(demo)
    if keep:
        write_text_atomic(segmentation_file, segmentation.model_dump_json())
        write_text_atomic(report_file, json.dumps(report))
    return Recorded(demo, report, segmentation, cached=False)
