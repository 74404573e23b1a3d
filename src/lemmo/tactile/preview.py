"""A look at a segmentation: the status timeline over the wrist force/torque plot, and the camera key frames."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from imageio import v3 as iio  # noqa: E402

from lemmo.tactile.segment import ObjectStatus, Segmentation  # noqa: E402
from lemmo.utils.atomic import atomic_path  # noqa: E402

STATUS_COLOURS = {
    ObjectStatus.NO_CONTACT: "#dddddd",
    ObjectStatus.GRASPED: "#4c9be8",
    ObjectStatus.RELEASED: "#9b59b6",
    ObjectStatus.UNDER_LINEAR_FORCE: "#e67e22",
    ObjectStatus.UNDER_TORQUE: "#27ae60",
    ObjectStatus.GAP: "#ffffff",
}


def plot_timeline(demo, segmentation: Segmentation, path: Path) -> Path:
    """PNG: per robot, |force| and |torque| of its wrist sensor with the status timeline and event lines over it."""
    robots = sorted({i.robot for i in segmentation.timeline})
    fig, axes = plt.subplots(len(robots), 1, figsize=(11, 2.6 * len(robots)), sharex=True, squeeze=False)
    for ax, robot in zip(axes[:, 0], robots):
        wrench = demo.wrench.get(robot)
        if wrench is not None and len(wrench):
            values = np.asarray(wrench.wrench)
            ax.plot(np.asarray(wrench.t_s), np.linalg.norm(values[:, :3], axis=1), color="k", lw=0.8, label="|force| N")
            twin = ax.twinx()
            twin.plot(np.asarray(wrench.t_s), np.linalg.norm(values[:, 3:], axis=1), color="0.5", lw=0.8)
            twin.set_ylabel("|torque| N*m", color="0.5")
        ax.set_ylabel(f"{robot}\n|force| N")
        for interval in (i for i in segmentation.timeline if i.robot == robot):
            ax.axvspan(
                interval.start_s,
                interval.end_s,
                color=STATUS_COLOURS[interval.status],
                alpha=0.35,
                lw=0,
                hatch="//" if interval.status is ObjectStatus.GAP else None,
            )
        for event in (e for e in segmentation.events if e.robot == robot):
            ax.axvline(event.t_s, color="crimson", lw=1.0, ls="--" if event.after_gap else "-")
            ax.annotate(
                event.status.value,
                (event.t_s, 1.0),
                xycoords=("data", "axes fraction"),
                rotation=90,
                va="top",
                ha="right",
                fontsize=7,
                color="crimson",
            )
    handles = [plt.Rectangle((0, 0), 1, 1, color=c, alpha=0.35) for c in STATUS_COLOURS.values()]
    axes[0, 0].legend(
        handles, [s.value for s in STATUS_COLOURS], ncol=6, fontsize=7, loc="lower left", bbox_to_anchor=(0, 1.02)
    )
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=110)
    plt.close(fig)
    return path


def write_key_frames(demo, segmentation: Segmentation, out_dir: Path) -> list[Path]:
    """PNG of each camera's frame nearest each event, named by event index, time, robot and status."""
    written = []
    for k, event in enumerate(segmentation.events):
        for name, camera in sorted(demo.cameras.items()):
            if not len(camera):
                continue
            t_cam = np.asarray(camera.t_s)
            index = int(np.argmin(np.abs(t_cam - event.t_s)))
            path = out_dir / f"key_{k:02d}_{event.t_s:07.2f}s_{event.robot}_{event.status.value}_{name}.png"
            with atomic_path(path) as tmp:
                iio.imwrite(tmp, np.asarray(camera.frames[index]), extension=".png")
            written.append(path)
    return written


def write_preview(demo, segmentation: Segmentation, out_dir: str | Path) -> list[Path]:
    """timeline.png and the key frames in `out_dir`; returns the files written."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return [plot_timeline(demo, segmentation, out_dir / "timeline.png"), *write_key_frames(demo, segmentation, out_dir)]
