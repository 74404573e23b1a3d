"""The report of one `lemmo demo` run: the skill plots, the segmentation timeline, the demonstration's key frames and
the execution video go into the run folder, report.html (`lemmo.report.html`) beside them."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from lemmo.demonstration import load
from lemmo.planning.log import ExecutionLog
from lemmo.planning.plan import Plan
from lemmo.reasoning.demo_plan import DemoTaskPlan
from lemmo.reasoning.frames import key_frames
from lemmo.report import plots
from lemmo.report.html import ReportInputs, render_report
from lemmo.report.run import RunFolder
from lemmo.scene import Scene
from lemmo.tactile.segment import Segmentation

KEY_FRAMES_MAX = 8
"""Key frames the page shows at most: the first key timestamps of the segmentation, one row of thumbnails."""


def _skill_plots(run: RunFolder, log: ExecutionLog) -> dict[int, str]:
    """One F/T plot per executed skill whose condition reads a signal: execution index -> file in the run."""
    written = {}
    for record in log.skills:
        figure = plots.skill_signal_png(record)
        if figure is not None:
            name = f"plots/skill_{record.index + 1:03d}.png"
            run.write_bytes(name, figure)
            written[record.index] = name
    return written


def _key_frames(run: RunFolder, demonstration: Path, segmentation: Segmentation) -> list[tuple[str, str]]:
    """The demonstration's camera at the first key timestamps: (file in the run, caption) each."""
    times = segmentation.key_timestamps_s[:KEY_FRAMES_MAX]
    written = []
    with load(demonstration) as demo:
        for i, frame in enumerate(key_frames(demo, times, [None] * len(times))):
            run.write_bytes(f"frames/key_{i + 1:02d}.png", plots.png(frame.image))
            written.append((f"frames/key_{i + 1:02d}.png", f"t = {frame.t_s:.2f} s"))
    return written


def write_demo_report(
    run: RunFolder,
    title: str,
    demonstration: Path,
    segmentation: Segmentation,
    demo_plan: DemoTaskPlan,
    scene: Scene,
    plan: Plan,
    log: ExecutionLog,
    outcome: dict | None,
    video_frames: Sequence[np.ndarray] = (),
    video_fps: float = 0.0,
    video_note: str = "",
    scene_image: str | None = None,
    stage_seconds: Mapping[str, float] | None = None,
) -> Path:
    """Write the pictures of a run and its report.html into the run folder.

    Args:
        run: the run's folder; every file goes into it.
        title: the page's title.
        demonstration: the recorded demonstration file (in the run folder), read for its key frames.
        segmentation: the demonstration's tactile segmentation (the timeline and the key timestamps).
        demo_plan: what was learned from the demonstration.
        scene: the new scene.
        plan: the plan for the new scene.
        log: its execution.
        outcome: the world's ground truth (`{"success": .., "done": {..}}`), None where the robot has none.
        video_frames: the execution camera's frames (RGB uint8); none: no video.
        video_fps: their frame rate.
        video_note: what the video shows, under its heading.
        scene_image: the file of the new scene's picture in the run folder, if there is one.
        stage_seconds: the wall time of each stage so far.

    Returns:
        The path of report.html.
    """
    skill_plots = _skill_plots(run, log)
    run.write_bytes("plots/segmentation.png", plots.segmentation_png(segmentation))
    frames = _key_frames(run, demonstration, segmentation)
    video = None
    if video_frames:
        plots.write_video(video_frames, video_fps, run.file("execution.mp4"))
        video = "execution.mp4"
    page = ReportInputs(
        title=title,
        scene_description=scene.description,
        demo_plan=demo_plan,
        plan=plan,
        log=log,
        outcome=outcome,
        demonstration_file=demonstration.name,
        key_frames=frames,
        timeline_png="plots/segmentation.png",
        skill_plots=skill_plots,
        video=video,
        video_note=video_note,
        scene_image=scene_image,
        stage_seconds=dict(stage_seconds or {}),
    )
    return run.write_text("report.html", render_report(page))
