"""report.html as a person sees it: rendered in headless Chromium, for a cable and a cap run, every image loads with a
size and nothing is wider than the page."""

from __future__ import annotations

import json
import re
import shutil
import subprocess

import numpy as np
import pytest

from lemmo.report import plots
from lemmo.report.html import ReportInputs, render_report
from lemmo.report.run import create_run
from lemmo.tactile.segment import EventStatus, ObjectStatus, Segmentation, StatusInterval, TactileEvent

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = pytest.mark.skipif(
    CHROMIUM is None, reason="no headless Chromium here (Debian's `chromium` package; .ci/run installs it when root)"
)
WIDTH_PX = 1280
# Run in the page once it has loaded: every image, and whether anything is wider than the window.
CHECK = """<script>window.addEventListener("load", () => {
  const images = [...document.images].map(i => ({src: i.getAttribute("src"), w: i.naturalWidth, h: i.naturalHeight,
                                                 shown: i.getBoundingClientRect().width}));
  const wide = [...document.querySelectorAll("body *")].filter(e => e.getBoundingClientRect().right > innerWidth + 1)
                                                      .map(e => e.tagName + (e.getAttribute("src") ? " " + e.getAttribute("src") : ""));
  document.body.setAttribute("data-check", JSON.stringify({images, wide, scroll: document.documentElement.scrollWidth,
                                                           inner: innerWidth}));
});</script>"""


def _timeline(robots: list[str]) -> Segmentation:
    intervals, events = [], []
    for robot in robots:
        for start, end, status in (
            (0.0, 1.0, "no_contact"),
            (1.0, 4.0, "grasped"),
            (4.0, 6.0, "under_torque"),
            (6.0, 7.0, "released"),
        ):
            intervals.append(StatusInterval(robot=robot, status=ObjectStatus(status), start_s=start, end_s=end))
        events.append(TactileEvent(t_s=1.0, robot=robot, status=EventStatus.GRASPED, fingers=["left"], confidence=0.9))
    return Segmentation(
        classifier="analytic",
        sensors=[f"{r}/left" for r in robots],
        events=events,
        timeline=intervals,
        key_timestamps_s=[1.0, 4.0, 6.0],
    )


def _report(tmp_path, name: str, run, robots: list[str]) -> tuple:
    scene, demo, plan, log = run
    folder = create_run(tmp_path / name)
    skill_plots = {}
    for record in log.skills:
        figure = plots.skill_signal_png(record)
        if figure is not None:
            skill_plots[record.index] = f"plots/skill_{record.index + 1:03d}.png"
            folder.write_bytes(skill_plots[record.index], figure)
    folder.write_bytes("plots/segmentation.png", plots.segmentation_png(_timeline(robots)))
    folder.write_bytes("scene.png", plots.png(np.full((240, 320, 3), 120, np.uint8)))
    page = render_report(
        ReportInputs(
            title=f"lemmo demo: {name}",
            scene_description=scene.description,
            demo_plan=demo,
            plan=plan,
            log=log,
            outcome={"success": True, "done": {g: True for g in scene.goal_order}},
            timeline_png="plots/segmentation.png",
            skill_plots=skill_plots,
            scene_image="scene.png",
        )
    )
    report = folder.write_text("report.html", page)
    checked = folder.write_text("checked.html", page.replace("</body>", CHECK + "</body>"))
    return report, checked, skill_plots


def _chromium(*args: str) -> str:
    done = subprocess.run(
        [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            f"--window-size={WIDTH_PX},2400",
            *args,
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout


@pytest.mark.parametrize(
    ("name", "fixture", "robots"), [("cable", "executed", ["follower", "leader"]), ("cap", "tightened", ["robot"])]
)
def test_the_report_renders_with_every_image_and_nothing_wider_than_the_page(tmp_path, request, name, fixture, robots):
    report, checked, skill_plots = _report(tmp_path, name, request.getfixturevalue(fixture), robots)
    dom = _chromium("--virtual-time-budget=10000", "--dump-dom", checked.as_uri())
    found = re.search(r'data-check="([^"]*)"', dom)
    assert found, "the page's check did not run"
    check = json.loads(found.group(1).replace("&quot;", '"').replace("&amp;", "&"))
    sources = {i["src"] for i in check["images"]}
    assert {"scene.png", "plots/segmentation.png", *skill_plots.values()} <= sources
    assert all(i["w"] > 0 and i["h"] > 0 and i["shown"] > 0 for i in check["images"]), check["images"]
    assert check["scroll"] <= check["inner"] and not check["wide"], check["wide"]
    screenshot = tmp_path / f"{name}.png"
    _chromium(f"--screenshot={screenshot}", report.as_uri())
    assert screenshot.stat().st_size > 10_000
