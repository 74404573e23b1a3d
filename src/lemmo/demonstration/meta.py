"""What a demonstration file says about itself: task, objects, scene, sensor rates and calibration."""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, FiniteFloat

from lemmo import __version__
from lemmo.scene.model import Scene


class CameraCalibration(BaseModel):
    """Pinhole intrinsics (pixels) and the camera pose in the table frame (OpenCV axes: x right, y down, z forward)."""

    model_config = ConfigDict(extra="forbid")

    width_px: int = Field(gt=0)
    height_px: int = Field(gt=0)
    fx_px: float = Field(gt=0)
    fy_px: float = Field(gt=0)
    cx_px: float
    cy_px: float
    table_from_camera: list[Annotated[list[FiniteFloat], Field(min_length=4, max_length=4)]] = Field(
        min_length=4, max_length=4, description="4x4 homogeneous transform, camera frame -> table frame, metres"
    )


class DemonstrationMeta(BaseModel):
    """The `meta` record of a demonstration file (stored as JSON)."""

    model_config = ConfigDict(extra="forbid")

    task: str = Field(description="task name, e.g. 'cable' or 'cap'")
    task_description: str = ""
    object_descriptions: dict[str, str] = Field(default_factory=dict)
    scene: Scene | None = None
    robots: list[str] = Field(default_factory=list)
    rates_hz: dict[str, float] = Field(
        default_factory=dict, description="nominal rate of each stream, keyed by stream path; each must be in the file"
    )
    cameras: dict[str, CameraCalibration] = Field(default_factory=dict)
    sensors: dict[str, dict[str, Any]] = Field(
        default_factory=dict, description="free-form sensor details keyed by stream path (model, noise, grid ...)"
    )
    source: str = Field(default="unknown", description="where the recording came from: 'sim', 'ros2 bag', ...")
    created_utc: str = Field(default_factory=lambda: datetime.now(UTC).isoformat(timespec="seconds"))
    lemmo_version: str = __version__
