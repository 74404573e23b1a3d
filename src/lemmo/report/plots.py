"""Figures of a run: each executed skill's F/T trace with its learned thresholds, the demonstration's status
timeline, and the execution video (frames passed in by the caller: the simulator's renderer or a robot camera)."""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lemmo.planning.log import SkillRecord  # noqa: E402
from lemmo.tactile.segment import Segmentation  # noqa: E402
from lemmo.utils.atomic import atomic_path  # noqa: E402

_STATUS_COLOURS = {
    "grasped": "#4c9be8",
    "released": "#bbbbbb",
    "under_linear_force": "#e8a33c",
    "under_torque": "#9b59b6",
    "no_contact": "#eeeeee",
    "gap": "#ffffff",
}


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    return buf.getvalue()


def force_thresholds(record: SkillRecord) -> dict[str, float]:
    """The learned condition's force thresholds (named constants ending in `_n`), to draw as lines."""
    return {k: v for k, v in record.condition_thresholds.items() if k.endswith("_n")}


def skill_forces_png(record: SkillRecord) -> bytes | None:
    """Resistance force over time in each monitored action of the skill; the learned thresholds as dashed lines,
    the stop as a marker. None when the skill had no monitored action."""
    actions = [a for a in record.actions if a.samples_t_s]
    if not actions:
        return None
    fig, ax = plt.subplots(figsize=(6.4, 2.8))
    for a in actions:
        label = f"{a.kind}: {a.condition}" + (" (learned)" if a.learned_condition else "")
        ax.plot(a.samples_t_s, a.samples_force_n, lw=1.2, label=label)
        ax.plot(a.samples_t_s[-1], a.samples_force_n[-1], "o", color="black", ms=4)
    for name, value in force_thresholds(record).items():
        ax.axhline(value, ls="--", lw=1, color="crimson")
        ax.annotate(
            f"{name} = {value:g} N", (actions[0].samples_t_s[0], value), color="crimson", fontsize=8, va="bottom"
        )
    ax.set_xlabel("time (s)")
    ax.set_ylabel("resistance force f_r (N)")
    ax.set_title(f"{record.step} attempt {record.attempt}: {record.outcome}", fontsize=10)
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return _png(fig)


def segmentation_png(segmentation: Segmentation) -> bytes:
    """Object status per robot over the demonstration, with the key timestamps."""
    robots = sorted({i.robot for i in segmentation.timeline})
    fig, ax = plt.subplots(figsize=(8.0, 0.6 + 0.5 * max(1, len(robots))))
    for row, robot in enumerate(robots):
        for i in (i for i in segmentation.timeline if i.robot == robot):
            ax.barh(
                row,
                i.end_s - i.start_s,
                left=i.start_s,
                color=_STATUS_COLOURS.get(i.status.value, "#888"),
                edgecolor="white",
                height=0.6,
            )
    for t in segmentation.key_timestamps_s:
        ax.axvline(t, color="black", lw=0.6, alpha=0.6)
    ax.set_yticks(range(len(robots)), robots)
    ax.set_xlabel("time (s)")
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in _STATUS_COLOURS.values()]
    ax.legend(handles, list(_STATUS_COLOURS), fontsize=7, ncol=5, loc="upper center", bbox_to_anchor=(0.5, 1.45))
    fig.tight_layout()
    return _png(fig)


def png(image: np.ndarray) -> bytes:
    """An RGB uint8 image as PNG bytes."""
    buf = io.BytesIO()
    plt.imsave(buf, np.ascontiguousarray(image), format="png")
    return buf.getvalue()


def write_video(frames: Sequence[np.ndarray], fps: float, path: str | Path) -> Path:
    """Frames (RGB uint8, one size) as an H.264 MP4, written atomically."""
    import imageio.v2 as imageio

    path = Path(path)
    with atomic_path(path) as tmp:
        mp4 = tmp.with_suffix(".mp4")
        with imageio.get_writer(mp4, fps=fps, codec="libx264", macro_block_size=1, quality=6) as writer:
            for frame in frames:
                writer.append_data(np.asarray(frame, dtype=np.uint8))
        mp4.replace(tmp)
    return path
