"""Plots of a demonstrated resistance signal as PNG bytes, the image the LLM reasoner updates thresholds from."""

from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from lemmo.reasoning.signals import ResistanceSignal  # noqa: E402


def signal_png(signal: ResistanceSignal, title: str, thresholds: dict[str, float] | None = None) -> bytes:
    """The signal against time from the segment's start, with the current thresholds as dashed lines."""
    fig, ax = plt.subplots(figsize=(6.0, 3.0), dpi=100)
    try:
        ax.plot(signal.t_s - signal.t_s[0], signal.values, lw=1.0)
        for name, value in (thresholds or {}).items():
            ax.axhline(value, ls="--", lw=0.8, color="tab:red")
            ax.annotate(f"{name} = {value:g}", (0.0, value), fontsize=7, color="tab:red", va="bottom")
        ax.set_xlabel("time in segment (s)")
        ax.set_ylabel(f"{signal.name} ({signal.unit})")
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png")
        return buffer.getvalue()
    finally:
        plt.close(fig)
