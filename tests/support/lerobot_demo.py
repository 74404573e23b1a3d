"""A tiny synthetic demonstration on one 20 Hz clock, so a LeRobot export at 20 fps holds every sample."""

from __future__ import annotations

import numpy as np

from lemmo.demonstration import (
    CameraCalibration,
    CameraStream,
    Demonstration,
    DemonstrationMeta,
    GripperStream,
    PoseStream,
    TactileStream,
    WrenchStream,
)

FPS = 20.0
FRAMES = 30


def smooth_frames(n: int, height: int = 32, width: int = 48, grey: bool = False) -> np.ndarray:
    y, x = np.mgrid[0:height, 0:width]
    frames = np.stack(
        [np.clip(50 + 2 * x + y + 60 * np.exp(-((x - 8 - k) ** 2 + (y - 16) ** 2) / 20.0), 0, 255) for k in range(n)]
    ).astype(np.uint8)
    return frames if grey else np.stack([frames, 255 - frames, frames // 2 + 60], axis=-1)


def tiny_demonstration() -> Demonstration:
    rng = np.random.default_rng(1)
    t_s = 3.25 + np.arange(FRAMES) / FPS
    pose = np.tile([0.5, 0.0, 0.2, 1.0, 0.0, 0.0, 0.0], (FRAMES, 1))
    pose[:, 0] += np.linspace(0.0, 0.05, FRAMES)
    calibration = CameraCalibration(
        width_px=48, height_px=32, fx_px=40, fy_px=40, cx_px=24, cy_px=16, table_from_camera=np.eye(4).tolist()
    )
    rates = dict.fromkeys(
        ["camera/top", "tactile/leader/left", "wrench/leader", "gripper/leader", "ee_pose/leader"], FPS
    )
    demo = Demonstration(
        meta=DemonstrationMeta(
            task="cable",
            task_description="mount the cable",
            robots=["leader"],
            rates_hz=rates,
            cameras={"top": calibration},
            source="test",
        )
    )
    demo.add(CameraStream("top", t_s, frames=smooth_frames(FRAMES)))
    grey = smooth_frames(FRAMES, grey=True)
    demo.add(TactileStream("leader/left", t_s, frames=grey, reference=grey[0]))
    demo.add(WrenchStream("leader", t_s, wrench=rng.normal(0, 3, (FRAMES, 6)), frame="leader_wrist"))
    demo.add(GripperStream("leader", t_s, width_m=np.linspace(0.08, 0.0, FRAMES), command_width_m=np.zeros(FRAMES)))
    demo.add(PoseStream("leader", t_s, pose=pose))
    return demo
