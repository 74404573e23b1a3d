"""Draw the README's pipeline picture (docs/images/pipeline.png): lemmo's five steps, left to right.

python scripts/pipeline_diagram.py [--out docs/images/pipeline.png]
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch  # noqa: E402

STEPS = [
    ("1  record", "one demonstration:\ncamera, fingertip tactile\nimages, wrist force/torque", "lemmo record"),
    ("2  segment", "tactile events:\ngrasped, released,\nunder force, under torque", "lemmo segment"),
    ("3  reason", "skills in order and\nsuccess conditions\nfrom the F/T signals", "lemmo analyze"),
    ("4  plan", "a new scene:\nPDDL plan from the\nlearned task plan", "lemmo plan"),
    ("5  execute", "each skill watched by\nits success condition;\nre-plan on failure", "lemmo execute"),
]
BOX_W, BOX_H, GAP = 2.6, 2.0, 0.5


def draw(out: Path) -> Path:
    """Draw the five steps as boxes joined by arrows, with the re-planning loop, into `out` (PNG)."""
    width = len(STEPS) * BOX_W + (len(STEPS) - 1) * GAP
    fig, ax = plt.subplots(figsize=(width * 0.95, 3.6), dpi=110)
    ax.set_xlim(-0.2, width + 0.2)
    ax.set_ylim(-1.25, BOX_H + 0.35)
    ax.axis("off")
    for i, (title, body, command) in enumerate(STEPS):
        x = i * (BOX_W + GAP)
        ax.add_patch(
            FancyBboxPatch(
                (x, 0),
                BOX_W,
                BOX_H,
                boxstyle="round,pad=0.04,rounding_size=0.15",
                facecolor="#eef3fb",
                edgecolor="#2b5797",
                linewidth=1.6,
            )
        )
        ax.text(x + BOX_W / 2, BOX_H - 0.32, title, ha="center", va="center", fontsize=13, weight="bold")
        ax.text(x + BOX_W / 2, BOX_H / 2 - 0.12, body, ha="center", va="center", fontsize=9.5, linespacing=1.35)
        ax.text(x + BOX_W / 2, 0.2, command, ha="center", va="center", fontsize=9, family="monospace", color="#2b5797")
        if i + 1 < len(STEPS):
            ax.add_patch(
                FancyArrowPatch(
                    (x + BOX_W + 0.04, BOX_H / 2),
                    (x + BOX_W + GAP - 0.04, BOX_H / 2),
                    arrowstyle="-|>",
                    mutation_scale=18,
                    linewidth=1.6,
                    color="#333333",
                )
            )
    plan_x, execute_x = 3 * (BOX_W + GAP) + BOX_W / 2, 4 * (BOX_W + GAP) + BOX_W / 2
    ax.add_patch(
        FancyArrowPatch(
            (execute_x, -0.05),
            (plan_x, -0.05),
            connectionstyle="arc3,rad=-0.45",
            arrowstyle="-|>",
            mutation_scale=18,
            linewidth=1.4,
            color="#a33b20",
        )
    )
    ax.text(
        (plan_x + execute_x) / 2,
        -1.0,
        "a skill fails: retry or re-plan from the abstract state",
        ha="center",
        va="center",
        fontsize=9.5,
        color="#a33b20",
    )
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, bbox_inches="tight", facecolor="white")
    plt.close(fig)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).parents[1] / "docs" / "images" / "pipeline.png")
    print(draw(parser.parse_args().out))


if __name__ == "__main__":
    main()
