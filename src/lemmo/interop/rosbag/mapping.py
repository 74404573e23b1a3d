"""The mapping file: which bag topic feeds which demonstration stream, and what the bag lacks for the meta record.

A bag knows topics, message types and stamps; a demonstration also needs its task, object descriptions, camera
calibration and sensor frames. The mapping (YAML, documented in docs/ros.md) carries both.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from lemmo.demonstration.meta import CameraCalibration
from lemmo.errors import field_path
from lemmo.interop.rosbag.errors import MappingError
from lemmo.interop.rosbag.fields import Layout, parse_field
from lemmo.utils.atomic import write_text_atomic
from lemmo.utils.yamlio import YamlProblem, load_yaml

MAPPING_VERSION = 1
Disorder = Literal["error", "drop"]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class TopicSource(_Strict):
    """One stream read from one topic. `on_disorder` overrides the import-wide policy for this topic."""

    topic: str = Field(min_length=1)
    rate_hz: float | None = Field(default=None, gt=0, description="nominal rate for meta.rates_hz; default: measured")
    sensor: dict[str, Any] = Field(default_factory=dict, description="free-form sensor details for meta.sensors")
    on_disorder: Disorder | None = None


class CameraSource(TopicSource):
    """A camera (`sensor_msgs/Image` or `CompressedImage`). Calibration: given here, or intrinsics from a
    `sensor_msgs/CameraInfo` topic plus `table_from_camera` (the bag has no table frame)."""

    calibration: CameraCalibration | None = None
    info_topic: str | None = None
    table_from_camera: list[list[float]] | None = Field(default=None, min_length=4, max_length=4)

    @model_validator(mode="after")
    def _one_calibration_source(self) -> CameraSource:
        if self.calibration is not None and self.info_topic is not None:
            raise ValueError("give either 'calibration' or 'info_topic', not both")
        if (self.info_topic is None) != (self.table_from_camera is None):
            raise ValueError("'info_topic' and 'table_from_camera' go together (CameraInfo has no camera pose)")
        return self


class TactileSource(TopicSource):
    """A fingertip tactile sensor (`Image`/`CompressedImage`); its no-contact reference from the first message of
    `reference_topic`, or the stream's first frame when `reference_first_frame`."""

    reference_topic: str | None = None
    reference_first_frame: bool = False

    @model_validator(mode="after")
    def _one_reference_source(self) -> TactileSource:
        if self.reference_topic is not None and self.reference_first_frame:
            raise ValueError("give either 'reference_topic' or 'reference_first_frame', not both")
        return self


class FieldSource(TopicSource):
    """A stream that may be read from a field inside the topic's messages (`field`, a dotted path such as
    `O_F_ext_hat_K` or `o_t_ee.pose`); a plain array field is read in `layout`, which defaults to the one layout
    the stream takes. `frame` overrides the frame_id of the header that stamps the value."""

    field: str | None = None
    layout: Layout | None = None
    frame: str | None = None

    @field_validator("field")
    @classmethod
    def _field_path(cls, value: str | None) -> str | None:
        if value is not None:
            parse_field(value)
        return value

    @model_validator(mode="after")
    def _layout_with_field(self) -> FieldSource:
        if self.layout is not None and self.field is None:
            raise ValueError("'layout' says how to read a plain array 'field'; give the 'field'")
        return self


class WrenchSource(FieldSource):
    """Wrist F/T: a `geometry_msgs/WrenchStamped` topic, or `field` of any message: a Wrench, a WrenchStamped or
    a 6-vector in layout `wrench6` ([fx, fy, fz, tx, ty, tz], N and N*m)."""

    layout: Literal["wrench6"] | None = None


FRANKA_FINGERS = ["panda_finger_joint1", "panda_finger_joint2"]


class JointWidth(_Strict):
    """A width from `sensor_msgs/JointState`: scale x the sum of the named joints' positions (Franka Hand: each finger
    joint is half the opening, so the defaults give the width in metres)."""

    topic: str = Field(min_length=1)
    joints: list[str] = Field(default_factory=lambda: list(FRANKA_FINGERS), min_length=1)
    scale: float = 1.0


class GripperSource(TopicSource):
    """Measured width from `topic` (JointState). `command`: a JointState topic (it may be the same topic with other
    joints) held sample-and-hold onto the measured stamps; when absent, the command width is the measured width."""

    joints: list[str] = Field(default_factory=lambda: list(FRANKA_FINGERS), min_length=1)
    scale: float = 1.0
    command: JointWidth | None = None


class PoseSource(FieldSource):
    """A pose: a `geometry_msgs/PoseStamped` topic, a `tf2_msgs/TFMessage` topic with `parent` and `child` naming
    the one direct transform to take, or `field` of any message: a Pose, PoseStamped, Transform, TransformStamped or
    a 16-vector in layout `column_major_4x4` (a 4x4 homogeneous transform column by column, metres).
    `frame` overrides the header's frame_id (or `parent`, for TF)."""

    layout: Literal["column_major_4x4"] | None = None
    parent: str | None = None
    child: str | None = None

    @model_validator(mode="after")
    def _parent_with_child(self) -> PoseSource:
        if (self.parent is None) != (self.child is None):
            raise ValueError("'parent' and 'child' go together (they pick one transform of a TF topic)")
        if self.parent is not None and self.field is not None:
            raise ValueError("give either 'parent'/'child' (a TF topic) or 'field', not both")
        return self


class BagMapping(_Strict):
    """A whole mapping file: the meta record's content and one source per stream, keyed as in the file's groups."""

    version: Literal[1] = MAPPING_VERSION
    task: str = Field(min_length=1)
    task_description: str = ""
    object_descriptions: dict[str, str] = Field(default_factory=dict)
    scene: Path | None = Field(default=None, description="scene YAML file, relative to the mapping file")
    robots: list[str] | None = Field(default=None, description="default: the robots named by the streams")
    time_origin: Literal["stamp", "bag_start"] = Field(
        default="stamp", description="'stamp': t_s is the header stamp; 'bag_start': minus the bag's first receive time"
    )
    ignore_topics: list[str] = Field(default_factory=list, description="bag topics not mapped, without a warning")
    camera: dict[str, CameraSource] = Field(default_factory=dict)
    tactile: dict[str, TactileSource] = Field(default_factory=dict)
    wrench: dict[str, WrenchSource] = Field(default_factory=dict)
    gripper: dict[str, GripperSource] = Field(default_factory=dict)
    ee_pose: dict[str, PoseSource] = Field(default_factory=dict)
    objects: dict[str, PoseSource] = Field(default_factory=dict)

    @field_validator("tactile")
    @classmethod
    def _tactile_names(cls, value: dict[str, TactileSource]) -> dict[str, TactileSource]:
        for name in value:
            if len(name.split("/")) != 2 or not all(name.split("/")):
                raise ValueError(f"tactile stream '{name}' must be named '<robot>/<finger>'")
        return value

    @field_validator("camera", "wrench", "gripper", "ee_pose", "objects")
    @classmethod
    def _plain_names(cls, value: dict[str, TopicSource]) -> dict[str, TopicSource]:
        for name in value:
            if not name or "/" in name:
                raise ValueError(f"stream name '{name}' must be one non-empty word without '/'")
        return value

    @model_validator(mode="after")
    def _some_stream(self) -> BagMapping:
        if not self.sources():
            raise ValueError("maps no topic: give at least one of camera, tactile, wrench, gripper, ee_pose, objects")
        return self

    def sources(self) -> dict[str, TopicSource]:
        """Every source keyed by its stream path ('camera/top', 'tactile/leader/left', ...)."""
        return {
            f"{group}/{name}": source
            for group in ("camera", "tactile", "wrench", "gripper", "ee_pose", "objects")
            for name, source in getattr(self, group).items()
        }

    def topics(self) -> set[str]:
        """Every topic the mapping reads, auxiliary ones (camera info, references, commands) included."""
        out = set()
        for source in self.sources().values():
            out.add(source.topic)
            for extra in ("info_topic", "reference_topic"):
                if getattr(source, extra, None):
                    out.add(getattr(source, extra))
            if isinstance(source, GripperSource) and source.command is not None:
                out.add(source.command.topic)
        return out

    def robot_names(self) -> list[str]:
        """`robots` if given, else the robots the streams name, in order of appearance."""
        if self.robots is not None:
            return list(self.robots)
        names = [
            p.split("/")[1] for p in self.sources() if p.split("/")[0] in ("tactile", "wrench", "gripper", "ee_pose")
        ]
        return list(dict.fromkeys(names))


def mapping_from_dict(data: object, source: str | Path | None = None) -> BagMapping:
    """Validate a parsed mapping; MappingError names the (first bad) field and what was expected."""
    if not isinstance(data, dict):
        raise MappingError(source, "(top level)", f"expected a mapping, got {type(data).__name__}")
    try:
        return BagMapping.model_validate(data)
    except ValidationError as err:
        first, *more = err.errors()
        problem = first["msg"].removeprefix("Value error, ")
        if more:
            problem += "; also " + "; ".join(
                f"{field_path(e['loc'])}: {e['msg'].removeprefix('Value error, ')}" for e in more
            )
        raise MappingError(source, field_path(first["loc"]), problem) from None


def load_mapping(path: str | Path) -> BagMapping:
    """Read and validate a mapping YAML file. A relative `scene` path is resolved against the file's folder."""
    path = Path(path)
    if not path.is_file():
        raise MappingError(path, "(file)", "no such file")
    try:
        data = load_yaml(path)
    except (YamlProblem, OSError) as err:
        raise MappingError(path, "(file)", str(err)) from None
    mapping = mapping_from_dict(data, path)
    if mapping.scene is not None and not mapping.scene.is_absolute():
        mapping = mapping.model_copy(update={"scene": path.parent / mapping.scene})
    return mapping


class _Dumper(yaml.SafeDumper):
    """Writes lists of numbers inline ([1.0, 0.0, 0.0, 0.0]), as people write matrices."""


_Dumper.add_representer(
    list,
    lambda d, data: d.represent_sequence(
        "tag:yaml.org,2002:seq", data, flow_style=all(isinstance(v, (int, float)) for v in data)
    ),
)


def mapping_to_yaml(mapping: BagMapping) -> str:
    """The mapping as YAML text, unset optional fields left out."""
    return yaml.dump(mapping.model_dump(mode="json", exclude_none=True), Dumper=_Dumper, sort_keys=False, width=120)


def save_mapping(mapping: BagMapping, path: str | Path) -> Path:
    """Write a mapping YAML file atomically."""
    return write_text_atomic(path, mapping_to_yaml(mapping))
