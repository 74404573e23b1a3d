"""Draw the simulated hand's geometry and reach (docs/images/hand_geometry.png) from the simulator's own model.

Every size is read from a compiled MuJoCo model of one hand (`lemmo.sim.robot.add_hand` with the default `HandSpec`),
the fingers fully open; the reach boxes are `lemmo.sim.sim_robot.REACH` (where a TCP set-point may go) and
`lemmo.scene.workspace.REACHABLE` (where scene objects may stand).

PYTHONPATH=src python scripts/hand_geometry.py [--out docs/images/hand_geometry.png]
"""

import argparse
from pathlib import Path

import matplotlib
import mujoco
import numpy as np

from lemmo.geometry import Pose
from lemmo.scene.workspace import REACHABLE
from lemmo.sim.robot import FINGERS, HandSpec, add_hand, downward_grasp_rotation, mat_to_quat
from lemmo.sim.sim_robot import REACH

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

HOME_M = (0.45, 0.0, 0.20)  # the single-arm tasks' home (peg, the simulated skeleton)


def hand_boxes(spec: HandSpec = HandSpec()) -> tuple[dict[str, tuple[np.ndarray, np.ndarray]], np.ndarray]:
    """Each box of one hand, opened fully, as (centre, half size) in the hand frame with the TCP at the origin
    (x along the pads, y the closing axis, z pointing from the TCP back to the flange: up when the hand points
    down), and the flange's position in that frame."""
    mj = mujoco.MjSpec()
    home = Pose(np.array(HOME_M), mat_to_quat(downward_grasp_rotation(0.0)))
    add_hand(mj, "robot", home, spec)
    model = mj.compile()
    data = mujoco.MjData(model)
    for finger in FINGERS:
        data.qpos[model.jnt_qposadr[model.joint(f"robot_{finger}_finger").id]] = spec.max_width_m / 2
    mujoco.mj_forward(model, data)
    tcp = model.site("robot_tcp").id
    rotation, origin = data.site_xmat[tcp].reshape(3, 3), data.site_xpos[tcp]
    to_hand = np.diag([1.0, 1.0, -1.0]) @ rotation.T  # hand z points down to the fingertips: flip it to point up
    boxes = {}
    for g in range(model.ngeom):
        body = model.body(model.geom_bodyid[g]).name
        if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_BOX or not body.startswith("robot_"):
            continue
        name = model.geom(g).name or f"{body}_beam"
        centre = to_hand @ (data.geom_xpos[g] - origin)
        axes = to_hand @ data.geom_xmat[g].reshape(3, 3)
        boxes[name] = (centre, np.abs(axes) @ model.geom_size[g])
    flange = to_hand @ (data.site_xpos[model.site("robot_ft").id] - origin)
    return boxes, flange


def _view(ax, boxes, flange, across: int, title: str, label: str) -> None:
    """One view of the hand: the box extents along axis `across` (0: x, 1: y) against height, in mm."""
    colours = {"palm": "#c9cdd6", "pad": "#4a4f5c", "beam": "#2b2d33"}
    for name, (centre, half) in boxes.items():
        kind = next(k for k in colours if k in name)
        corner = (1000 * (centre[across] - half[across]), 1000 * (centre[2] - half[2]))
        ax.add_patch(
            Rectangle(corner, 2000 * half[across], 2000 * half[2], facecolor=colours[kind], edgecolor="black", lw=0.6)
        )
    ax.plot([0], [0], marker="+", color="#d1495b", ms=14, mew=2)
    ax.annotate("TCP", (0, 0), (6, -12), textcoords="offset points", color="#d1495b")
    ax.plot([0], [1000 * flange[2]], marker="o", color="#2e86ab")
    ax.annotate("flange (F/T)", (0, 1000 * flange[2]), (6, 4), textcoords="offset points", color="#2e86ab")
    ax.set_title(title, fontsize=10)
    ax.set_xlabel(label)
    ax.set_ylabel("height above the TCP (mm)")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)


def draw(out: Path) -> Path:
    """The front and side views of the open hand, with its dimensions, and the reach boxes on the table."""
    spec = HandSpec()
    boxes, flange = hand_boxes(spec)
    palm_c, palm_h = boxes["robot_palm"]
    pad_c, pad_h = boxes["robot_left_pad"]
    fig, (front, side, top) = plt.subplots(
        1, 3, figsize=(15, 5.6), dpi=100, gridspec_kw={"width_ratios": [1.2, 1, 1.5]}
    )
    _view(front, boxes, flange, 1, "front: the fingers close along this axis", "closing axis, hand y (mm)")
    _view(side, boxes, flange, 0, "side: along the pads", "along the pads, hand x (mm)")
    palm_low = 1000 * (palm_c[2] - palm_h[2])
    fingertip = 1000 * (pad_c[2] - pad_h[2])
    gap = 1000 * (abs(pad_c[1]) - pad_h[1])  # the pads' inner faces, each side of the TCP
    front.annotate("", (-gap, -12), (gap, -12), arrowprops={"arrowstyle": "<->", "color": "#d1495b"})
    front.text(0, -17, f"{2 * gap:.0f} mm open", ha="center", va="top", color="#d1495b", fontsize=9)
    for ax in (front, side):
        ax.axhline(palm_low, color="#555", ls="--", lw=0.8)
        ax.axhline(fingertip, color="#555", ls=":", lw=0.8)
    front.text(-58, palm_low + 2, f"palm underside {palm_low:.1f} mm", fontsize=8, color="#333")
    notes = [
        f"palm {2000 * palm_h[0]:.0f} x {2000 * palm_h[1]:.0f} mm (along the pads x closing axis), "
        f"its underside {palm_low:.1f} mm above the TCP",
        f"opening up to {1000 * spec.max_width_m:.0f} mm between the pads; "
        f"pads {1000 * spec.pad_width_m:.1f} x {1000 * spec.pad_height_m:.0f} mm, {1000 * spec.pad_thickness_m:.0f} mm thick",
        f"fingertips {-fingertip:.0f} mm below the TCP; TCP {1000 * spec.tcp_offset_m:.1f} mm from the flange",
        f"impedance {spec.translational_stiffness_n_per_m:.0f} N/m: 10 N of load moves the TCP "
        f"{10 / spec.translational_stiffness_n_per_m * 1000:.0f} mm off its set-point",
    ]
    front.text(0.0, -0.30, "\n".join(notes), transform=front.transAxes, fontsize=9, va="top")
    for ax in (front, side):
        ax.set_ylim(-30, 1000 * flange[2] + 15)
    for box, colour, name in (
        (REACH, "#2e86ab", "REACH: where the TCP may go (z 0-0.5 m)"),
        (REACHABLE, "#3c9d5d", "REACHABLE: where scene objects may stand"),
    ):
        top.add_patch(
            Rectangle(
                (box.y_m[0], box.x_m[0]),
                box.y_m[1] - box.y_m[0],
                box.x_m[1] - box.x_m[0],
                fill=False,
                edgecolor=colour,
                lw=2,
                label=name,
            )
        )
    top.plot([HOME_M[1]], [HOME_M[0]], marker="+", color="#d1495b", ms=12, mew=2, label="home of a single-arm task")
    top.set_xlim(0.8, -0.8)  # table y to the left, seen from the robots
    top.set_ylim(0.0, 1.0)
    top.set_xlabel("table y (m), to the left seen from the robots")
    top.set_ylabel("table x (m), away from the robots")
    top.set_title("top: reach on the table", fontsize=10)
    top.set_aspect("equal")
    top.grid(alpha=0.3)
    top.legend(loc="upper center", fontsize=8)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, bbox_inches="tight")
    plt.close(fig)
    return out


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("docs/images/hand_geometry.png"))
    print(draw(parser.parse_args().out))
