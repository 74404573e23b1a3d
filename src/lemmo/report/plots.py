"""Figures of a run: each executed skill's F/T trace (the signal its condition reads, with its thresholds), the
demonstration's status timeline, and the execution video (frames passed in by the caller: the simulator's renderer
or a robot camera)."""

from __future__ import annotations

import io
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lemmo.conditions.builtin import FORCE_SIGNAL, TORQUE_SIGNAL  # noqa: E402
from lemmo.planning.log import ActionRecord, SkillRecord  # noqa: E402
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


@dataclass(frozen=True)
class Signal:
    """What a skill plot shows: the signal its condition reads, in which unit, and which thresholds belong to it."""

    name: str  # the Perception method, e.g. 'resistance_torque_nm'
    label: str  # for axes and captions
    unit: str
    suffix: str  # a threshold in this unit is a named constant ending in it ('_nm')

    def samples(self, action: ActionRecord) -> list[float]:
        return action.samples_torque_nm if self.name == TORQUE_SIGNAL else action.samples_force_n


FORCE = Signal(FORCE_SIGNAL, "resistance force f_r", "N", "_n")
TORQUE = Signal(TORQUE_SIGNAL, "resistance torque tau_r", "N*m", "_nm")


def skill_signal(record: SkillRecord) -> Signal:
    """The signal the skill's condition reads (its declared signal; a threshold named in N*m means torque);
    force where the condition says nothing of it."""
    if record.condition_signal == TORQUE_SIGNAL or (
        record.condition_signal is None and any(k.endswith("_nm") for k in record.condition_thresholds)
    ):
        return TORQUE
    return FORCE


def signal_thresholds(record: SkillRecord) -> dict[str, float]:
    """The condition's thresholds in the plotted signal's unit (named constants ending in `_n`, or `_nm`)."""
    suffix = skill_signal(record).suffix
    return {k: v for k, v in record.condition_thresholds.items() if k.endswith(suffix)}


def signal_caption(record: SkillRecord) -> str:
    """What a skill plot shows, in words: the signal and unit, the thresholds, the markers."""
    signal = skill_signal(record)
    lines = ", ".join(f"{k} = {v:g} {signal.unit}" for k, v in signal_thresholds(record).items())
    return (
        f"{signal.label} ({signal.unit}) in each monitored action"
        + (f"; dashed: {lines}" if lines else "")
        + "; dotted: where the skill's condition first held; black dot: each action's stop"
        + ("; triangle: the peak the condition's drop is measured from" if _reads_peak(record) else "")
    )


def _reads_peak(record: SkillRecord) -> bool:
    return "peak" in (record.condition or "")


def skill_signal_png(record: SkillRecord) -> bytes | None:
    """The signal the skill's condition reads over time in each monitored action: its thresholds as dashed lines,
    where the condition first held, the peak a drop is measured from, the stop. None with no monitored action."""
    actions = [a for a in record.actions if a.samples_t_s]
    if not actions:
        return None
    signal = skill_signal(record)
    judged = [a for a in actions if a.learned_condition] or actions  # the markers belong to the skill's condition
    fig, ax = plt.subplots(figsize=(6.4, 2.8))
    for a in actions:
        values = signal.samples(a)
        if len(values) != len(a.samples_t_s):
            continue
        label = f"{a.kind}: {a.condition}" + (" (learned)" if a.learned_condition else "")
        (line,) = ax.plot(a.samples_t_s, values, lw=1.2, label=label)
        ax.plot(a.samples_t_s[-1], values[-1], "o", color="black", ms=4)
        if a not in judged:
            continue
        if a.condition_first_held_s is not None:
            ax.axvline(a.start_s + a.condition_first_held_s, ls=":", lw=1, color=line.get_color())
        if _reads_peak(record) and values:
            k = int(np.argmax(values))
            ax.plot(a.samples_t_s[k], values[k], "v", color=line.get_color(), ms=6)
    for name, value in signal_thresholds(record).items():
        ax.axhline(value, ls="--", lw=1, color="crimson")
        ax.annotate(
            f"{name} = {value:g} {signal.unit}",
            (actions[0].samples_t_s[0], value),
            color="crimson",
            fontsize=8,
            va="bottom",
        )
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"{signal.label} ({signal.unit})")
    ax.set_title(f"{record.step} attempt {record.attempt}: {record.outcome}", fontsize=10)
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return _png(fig)


def segmentation_png(segmentation: Segmentation) -> bytes:
    """Object status per robot over the demonstration, with the key timestamps."""
    robots = sorted({i.robot for i in segmentation.timeline})
    fig, ax = plt.subplots(figsize=(8.0, 1.6 + 0.7 * max(1, len(robots))), layout="constrained")
    for row, robot in enumerate(robots):
        for i in (i for i in segmentation.timeline if i.robot == robot):
            ax.barh(
                row,
                i.end_s - i.start_s,
                left=i.start_s,
                color=_STATUS_COLOURS.get(i.status.value, "#888"),
                edgecolor="white",
                height=0.7,
            )
    for t in segmentation.key_timestamps_s:
        ax.axvline(t, color="black", lw=0.6, alpha=0.6)
    ax.set_yticks(range(len(robots)), robots)
    ax.set_ylim(-0.6, len(robots) - 0.4)
    ax.set_xlabel("time (s)")
    handles = [plt.Rectangle((0, 0), 1, 1, color=c, ec="#999", lw=0.5) for c in _STATUS_COLOURS.values()]
    fig.legend(handles, list(_STATUS_COLOURS), fontsize=7, ncol=6, loc="outside upper center")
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
