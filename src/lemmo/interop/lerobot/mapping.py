"""Which LeRobot feature becomes which lemmo stream (YAML): `lemmo import lerobot DIR --map MAPPING.yaml`."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from lemmo.demonstration.streams import stream_type
from lemmo.interop.lerobot.errors import LeRobotError
from lemmo.utils.atomic import write_text_atomic
from lemmo.utils.jsonio import validation_problems
from lemmo.utils.yamlio import YamlProblem, load_yaml


class StreamMapping(BaseModel):
    """One lemmo stream from one LeRobot feature."""

    model_config = ConfigDict(extra="forbid")

    feature: str = Field(description="the feature key in meta/info.json, e.g. observation.images.top")
    names: list[str] | None = Field(
        default=None,
        description="for a vector feature: which of its named values, in the stream's order (default: all of them)",
    )
    channels: Literal[1, 3] | None = Field(
        default=None, description="for a video feature: read the frames grey (1) or RGB (3, the default)"
    )
    frame: str | None = Field(default=None, description="wrench and pose streams: the frame the values are in")
    reference: str | None = Field(
        default=None, description="tactile streams: the no-contact image (PNG), a path inside the data set"
    )


class LeRobotMapping(BaseModel):
    """The streams of one episode of a LeRobot data set, keyed by lemmo stream path ('wrench/leader')."""

    model_config = ConfigDict(extra="forbid")

    version: Literal[1] = 1
    task: str = Field(
        default="unknown", description="meta.task of the demonstration (the episode's text is its task_description)"
    )
    episode: int = Field(default=0, ge=0, description="episode_index of the episode to read")
    streams: dict[str, StreamMapping] = Field(min_length=1)

    @field_validator("streams")
    @classmethod
    def _stream_paths(cls, streams: dict[str, StreamMapping]) -> dict[str, StreamMapping]:
        for path in streams:
            try:
                kind = stream_type(path)
            except KeyError as err:
                raise ValueError(str(err).strip("'\"")) from None
            if len(path.split("/")) != kind.NAME_PARTS + 1:
                raise ValueError(f"'{path}': a {kind.GROUP} stream path has {kind.NAME_PARTS} name part(s)")
        return streams


def load_mapping(path: str | Path) -> LeRobotMapping:
    """Read a mapping file; LeRobotError names the file and each bad field."""
    path = Path(path)
    if not path.is_file():
        raise LeRobotError(path, "no such mapping file; expected YAML with `streams:` (docs/formats.md)")
    try:
        data = load_yaml(path)
    except (YamlProblem, OSError) as err:
        raise LeRobotError(path, str(err)) from None
    try:
        return LeRobotMapping.model_validate(data)
    except ValidationError as err:
        raise LeRobotError(path, validation_problems(err)) from None


def save_mapping(mapping: LeRobotMapping, path: str | Path) -> Path:
    return write_text_atomic(path, yaml.safe_dump(mapping.model_dump(exclude_none=True), sort_keys=False))
