"""Plots, video and report.html from a real (kinematic bench) execution."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.planning import SymbolicPlanner, execute
from lemmo.report import plots
from lemmo.report.html import ReportInputs, render_report
from lemmo.tasks.cable.scene import random_cable_scene
from planning.doubles import CableBench
from planning.fixtures import cable_demo_plan

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def executed():
    scene = random_cable_scene(31, 3)
    demo = cable_demo_plan()
    demo.conditions[
        0
    ].updated.source = "def stretch(p, s):\n    threshold_n = 9.5\n    return p.resistance_force_n() > threshold_n\n"
    demo.conditions[0].updated.thresholds = {"threshold_n": 9.5}
    planner = SymbolicPlanner(demo)
    plan = planner.plan(scene)
    return scene, demo, plan, execute(plan, CableBench(scene), scene, planner)


def test_a_skill_plot_draws_its_learned_force_thresholds(executed):
    *_, log = executed
    stretch = next(r for r in log.skills if r.skill == "stretch")
    assert plots.force_thresholds(stretch) == {"threshold_n": 9.5}
    assert plots.skill_forces_png(stretch).startswith(PNG)
    assert plots.skill_forces_png(next(r for r in log.skills if r.skill == "release")) is None  # nothing monitored


def test_the_video_is_an_mp4_of_the_frames(tmp_path):
    frames = [np.full((48, 64, 3), i * 20, np.uint8) for i in range(10)]
    path = plots.write_video(frames, 10.0, tmp_path / "v.mp4")
    import imageio.v2 as imageio

    with imageio.get_reader(path) as reader:
        assert sum(1 for _ in reader) == 10
    assert [p.name for p in tmp_path.iterdir()] == ["v.mp4"]


def test_the_report_reads_top_to_bottom(executed):
    scene, demo, plan, log = executed
    page = render_report(
        ReportInputs(
            title="demo <cable>",
            scene_description=scene.description,
            demo_plan=demo,
            plan=plan,
            log=log,
            outcome={"success": False, "done": {"clip1": True, "clip2": False, "clip3": False}},
            skill_plots={2: "plots/skill_003.png"},
            video="execution.mp4",
        )
    )
    headings = [
        "1. The task",
        "2. The demonstration",
        "3. What was learned",
        "4. The plan",
        "5. Execution",
        "6. Outcome",
    ]
    positions = [page.index(h) for h in headings]
    assert positions == sorted(positions)
    assert "demo &lt;cable&gt;" in page and "<cable>" not in page
    assert page.count("<tr>") >= len(log.skills) + len(plan.steps) + len(demo.steps)
    assert "plots/skill_003.png" in page and "<video controls" in page and 'task <span class="bad">failed' in page
    assert "dropped_from_peak" in page  # the learned condition, as executed
