"""The report of a `lemmo demo` run: every picture it shows is a file in the run folder, and the page names each."""

from __future__ import annotations

import numpy as np

from lemmo.report.demo import KEY_FRAMES_MAX, write_demo_report
from lemmo.report.run import create_run
from lemmo.tactile.segment import Segmentation


def _segmentation(key_timestamps_s: list[float]) -> Segmentation:
    return Segmentation(
        classifier="analytic", sensors=["leader/left"], events=[], timeline=[], key_timestamps_s=key_timestamps_s
    )


def _write(tmp_path, executed, demo_file, key_timestamps_s, **video):
    scene, demo, plan, log = executed
    run = create_run(tmp_path / "runs")
    page = write_demo_report(
        run,
        title="lemmo demo: <cable>",
        demonstration=demo_file,
        segmentation=_segmentation(key_timestamps_s),
        demo_plan=demo,
        scene=scene,
        plan=plan,
        log=log,
        outcome={"success": True, "done": {g: True for g in scene.goal_order}},
        stage_seconds={"record": 1.25},
        **video,
    )
    return run, page, page.read_text()


def test_every_picture_of_the_page_is_written_beside_it(tmp_path, executed, demo_file):
    frames = [np.full((24, 32, 3), 10 * i, np.uint8) for i in range(5)]
    run, page, text = _write(
        tmp_path, executed, demo_file, [0.5, 1.0], video_frames=frames, video_fps=5.0, video_note="5 frames per s"
    )
    assert page == run.path.resolve() / "report.html"
    written = {p.relative_to(run.path).as_posix() for p in run.path.rglob("*") if p.is_file()}
    skill_plots = {name for name in written if name.startswith("plots/skill_")}
    assert skill_plots, "a monitored skill has its F/T plot"
    assert {"plots/segmentation.png", "frames/key_01.png", "frames/key_02.png", "execution.mp4"} <= written
    for name in written - {"report.html"}:
        assert f"'{name}'" in text, f"{name} is written but the page does not show it"
    assert "lemmo demo: &lt;cable&gt;" in text and f"<code>{demo_file.name}</code>" in text


def test_the_page_shows_at_most_a_row_of_key_frames_and_no_video_without_frames(tmp_path, executed, demo_file):
    run, _, text = _write(tmp_path, executed, demo_file, [0.1 * (i + 1) for i in range(KEY_FRAMES_MAX + 3)])
    frames = sorted(p.name for p in (run.path / "frames").iterdir())
    assert frames == [f"key_{i + 1:02d}.png" for i in range(KEY_FRAMES_MAX)]
    assert not (run.path / "execution.mp4").exists() and "<video" not in text
