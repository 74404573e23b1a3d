"""A look at a simulated recording: a contact sheet (PNG) and a video of camera + tactile side by side (MP4).

The contact sheet has camera frames through the demonstration, the tactile images at the moment of the strongest
shear (in a recording with tighten segments: the strongest torsion within them, the twisted flow) with their marker
displacement arrows, and the wrist force of each robot with the ground-truth segments shaded. Arrows come from the pad loads the recorder synthesised the images from (sim-side knowledge).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import cv2
import imageio.v2 as imageio
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lemmo.demonstration import load  # noqa: E402
from lemmo.demonstration.ground_truth import GroundTruth  # noqa: E402
from lemmo.sim.tactile import PadLoad, TactileImageSynth  # noqa: E402

CAMERA_FRAMES = 6
ARROW_GAIN = 4.0  # arrows drawn this many times their displacement
SKILL_COLOURS = {
    "move_object": "#9ecae1",
    "move": "#deebf7",
    "grasp": "#a1d99b",
    "stretch": "#fdae6b",
    "insert": "#fc9272",
    "release": "#bcbddc",
    "tighten": "#fdd049",
}


def write_preview(
    demo_path: str | Path,
    out_dir: str | Path,
    truth: GroundTruth,
    loads: dict[str, list[tuple[float, PadLoad]]],
    synths: dict[str, TactileImageSynth],
) -> tuple[Path, Path]:
    """Write `contact_sheet.png` and `video.mp4` for a recording into `out_dir`; returns both paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    with load(demo_path) as demo:
        camera = next(iter(demo.cameras.values()))
        tactile = dict(sorted(demo.tactile.items()))
        sheet = _contact_sheet(demo, camera, tactile, truth, loads, synths, out / "contact_sheet.png")
        video = _video(camera, tactile, out / "video.mp4")
    return sheet, video


def _strongest_time(
    loads: dict[str, list[tuple[float, PadLoad]]],
    strength: Callable[[PadLoad], float],
    spans: list[tuple[float, float]] | None = None,
) -> float:
    """The time of the pad load with the largest `strength` (within `spans` where given)."""
    best_t, best = 0.0, -1.0
    for samples in loads.values():
        for t, pad in samples:
            if spans is not None and not any(a <= t <= b for a, b in spans):
                continue
            value = strength(pad)
            if value > best:
                best_t, best = t, value
    return best_t


def shown_time(loads: dict[str, list[tuple[float, PadLoad]]], truth: GroundTruth) -> float:
    """When the tactile images are shown: the strongest torsion within the tighten segments where there are any,
    else the strongest shear."""
    tighten = [(s.start_s, s.end_s) for s in truth.segments if s.skill == "tighten"]
    if tighten:
        return _strongest_time(loads, lambda pad: abs(pad.torsion_nm), tighten)
    return _strongest_time(loads, lambda pad: float(np.hypot(*pad.shear_force_n)))


def _contact_sheet(demo, camera, tactile, truth, loads, synths, path: Path) -> Path:
    fig = plt.figure(figsize=(18, 11))
    grid = fig.add_gridspec(3, max(CAMERA_FRAMES, len(tactile)), height_ratios=[1, 1, 1.1])
    picks = np.linspace(0, len(camera) - 1, CAMERA_FRAMES).astype(int)
    for col, i in enumerate(picks):
        ax = fig.add_subplot(grid[0, col])
        ax.imshow(camera.frames[i])
        ax.set_title(f"camera t = {camera.t_s[i]:.1f} s", fontsize=9)
        ax.axis("off")
    t_show = shown_time(loads, truth)
    for col, (name, stream) in enumerate(tactile.items()):
        i = int(np.argmin(np.abs(stream.t_s - t_show)))
        ax = fig.add_subplot(grid[1, col])
        ax.imshow(stream.frames[i])
        samples = loads[stream.path]
        pad = samples[int(np.argmin([abs(t - stream.t_s[i]) for t, _ in samples]))][1]
        rest = synths[stream.path].marker_rest_px
        d = synths[stream.path].marker_displacement_px(pad) * ARROW_GAIN
        ax.quiver(
            rest[:, 0],
            rest[:, 1],
            d[:, 0],
            d[:, 1],
            color="lime",
            angles="xy",
            scale_units="xy",
            scale=1.0,
            width=0.006,
        )
        ax.set_title(f"{name} t = {stream.t_s[i]:.1f} s (arrows x{ARROW_GAIN:g})", fontsize=9)
        ax.axis("off")
    ax = fig.add_subplot(grid[2, :])
    for name, stream in sorted(demo.wrench.items()):
        ax.plot(stream.t_s, np.linalg.norm(stream.force_n, axis=1), lw=0.6, label=f"|F| {name}")
    for seg in truth.segments:
        ax.axvspan(seg.start_s, seg.end_s, color=SKILL_COLOURS.get(seg.skill, "#eeeeee"), alpha=0.35, lw=0)
        ax.text(
            (seg.start_s + seg.end_s) / 2,
            ax.get_ylim()[1] * 0.97,
            f"{seg.skill}\n{seg.robot}",
            ha="center",
            va="top",
            fontsize=6,
        )
    ax.set_xlabel("t (s)")
    ax.set_ylabel("wrist force (N)")
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def _video(camera, tactile, path: Path) -> Path:
    """Camera frames with the four tactile images (nearest in time, half size, 2 x 2) beside them."""
    h, w = camera.frames.shape[1:3]
    with imageio.get_writer(path, fps=10, codec="libx264", macro_block_size=8) as writer:
        for i, t in enumerate(camera.t_s):
            tiles = []
            for stream in tactile.values():
                j = int(np.argmin(np.abs(stream.t_s - t)))
                tiles.append(cv2.resize(np.asarray(stream.frames[j]), (w // 2, h // 2)))
            while len(tiles) < 4:
                tiles.append(np.zeros((h // 2, w // 2, 3), np.uint8))
            panel = np.vstack([np.hstack(tiles[:2]), np.hstack(tiles[2:4])])
            writer.append_data(np.hstack([np.asarray(camera.frames[i]), panel]))
    return path
