"""Key frames: camera images at key timestamps (or sampled uniformly), annotated for the skill-reasoning stage.

Scene objects with a position are projected through the camera calibration (`meta.cameras`, OpenCV axes) and
labelled where they appear; the target object's status at that time is written on the frame. Under ablations A and
B the status is withheld, so nothing of it is drawn.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from lemmo.demonstration.meta import CameraCalibration
from lemmo.reasoning.errors import ReasoningError
from lemmo.scene.model import Scene

_LABEL = (255, 255, 0)
_STATUS = (255, 255, 255)


@dataclass(frozen=True)
class KeyFrame:
    """One camera image at time `t_s`, with the statuses written on it (robot -> status, None when withheld)."""

    t_s: float
    camera: str
    image: np.ndarray  # annotated RGB, uint8 HxWx3
    statuses: dict[str, str] | None


def project(calibration: CameraCalibration, points_m: np.ndarray) -> np.ndarray:
    """Pixel coordinates (N, 2) of table-frame points (N, 3); NaN for points behind the camera."""
    table_from_camera = np.asarray(calibration.table_from_camera, dtype=float)
    camera_from_table = np.linalg.inv(table_from_camera)
    rvec, _ = cv2.Rodrigues(camera_from_table[:3, :3])
    k = np.array([[calibration.fx_px, 0, calibration.cx_px], [0, calibration.fy_px, calibration.cy_px], [0, 0, 1.0]])
    points = np.asarray(points_m, dtype=float).reshape(-1, 3)
    pixels, _ = cv2.projectPoints(points, rvec, camera_from_table[:3, 3], k, None)
    depth = (camera_from_table[:3, :3] @ points.T).T[:, 2] + camera_from_table[2, 3]
    pixels = pixels.reshape(-1, 2)
    pixels[depth <= 0] = np.nan
    return pixels


def annotate(
    image: np.ndarray, calibration: CameraCalibration, scene: Scene | None, t_s: float, statuses: dict[str, str] | None
) -> np.ndarray:
    """A copy of `image` with each placed object's name at its projected position and the statuses on top."""
    out = np.ascontiguousarray(np.asarray(image, dtype=np.uint8).copy())
    placed = [o for o in (scene.objects if scene else []) if hasattr(o, "position")]
    if placed:
        sx, sy = out.shape[1] / calibration.width_px, out.shape[0] / calibration.height_px
        for obj, (u, v) in zip(placed, project(calibration, np.array([o.position for o in placed]))):
            if np.isfinite(u) and np.isfinite(v):
                centre = (int(round(u * sx)), int(round(v * sy)))
                cv2.circle(out, centre, 3, _LABEL, -1)
                cv2.putText(
                    out,
                    obj.name,
                    (centre[0] + 4, centre[1] - 4),
                    cv2.FONT_HERSHEY_SIMPLEX,
                    0.35,
                    _LABEL,
                    1,
                    cv2.LINE_AA,
                )
    lines = [f"t = {t_s:.2f} s"]
    if statuses is not None:
        lines += [f"{robot}: {status}" for robot, status in sorted(statuses.items())]
    for i, text in enumerate(lines):
        cv2.putText(out, text, (4, 12 + 12 * i), cv2.FONT_HERSHEY_SIMPLEX, 0.35, _STATUS, 1, cv2.LINE_AA)
    return out


def frame_index(t_frames_s: np.ndarray, t_s: float) -> int:
    """The first frame at or after `t_s` (the new status has begun there); the last frame past the end."""
    return int(min(np.searchsorted(t_frames_s, t_s - 1e-9), len(t_frames_s) - 1))


def key_frames(
    demo, times_s: list[float], statuses: list[dict[str, str] | None], camera: str | None = None
) -> list[KeyFrame]:
    """Annotated frames of `camera` (default: the demonstration's first) at `times_s`, statuses one per time."""
    if not demo.cameras:
        raise ReasoningError(f"{demo.path or '(in memory)'}: camera: no camera stream; key frames need one")
    name = camera or sorted(demo.cameras)[0]
    if name not in demo.cameras:
        raise ReasoningError(
            f"{demo.path or '(in memory)'}: camera/{name}: no such stream; cameras: {sorted(demo.cameras)}"
        )
    calibration = demo.meta.cameras.get(name)
    if calibration is None:
        raise ReasoningError(
            f"{demo.path or '(in memory)'}: meta.cameras.{name}: missing calibration; "
            "key frames are annotated by projecting the scene through it"
        )
    stream = demo.cameras[name]
    t_frames = np.asarray(stream.t_s)
    frames = []
    for t, status in zip(times_s, statuses):
        image = np.asarray(stream.frames[frame_index(t_frames, t)])
        frames.append(KeyFrame(t, name, annotate(image, calibration, demo.meta.scene, t, status), status))
    return frames


def uniform_times(t_start_s: float, t_end_s: float, count: int) -> list[float]:
    """`count` times spread evenly over the demonstration, ends excluded (ablation B's frames)."""
    if count < 1:
        raise ReasoningError(f"uniform frames: count must be at least 1, got {count}")
    return [float(t) for t in np.linspace(t_start_s, t_end_s, count + 2)[1:-1]]
