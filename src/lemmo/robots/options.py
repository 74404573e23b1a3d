"""A robot's typed options: the model OPTIONS of `--robot NAME:OPTIONS` is parsed into (`lemmo.robots.parse_robot`)."""

from __future__ import annotations

from typing import Any, ClassVar

from pydantic import BaseModel, ConfigDict


class RobotOptions(BaseModel):
    """The typed options of one robot: what OPTIONS in `--robot NAME:OPTIONS` stands for, parsed once by the
    registry (`lemmo.robots.parse_robot`) and handed to the robot's `connect`.

    A robot's model declares its fields (with units in their names), `SPELLING` (how OPTIONS is written, e.g.
    `HOST:PORT`), `EXAMPLE` (a whole `--robot` value), and `fields_of`, which splits the OPTIONS text into the
    fields; pydantic validates them, and a bad option is an error naming the robot, the option and what was
    expected. `str()` of the options writes them back in their spelling.
    """

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    SPELLING: ClassVar[str] = ""
    EXAMPLE: ClassVar[str] = ""

    @classmethod
    def fields_of(cls, text: str) -> dict[str, Any]:
        """The fields the OPTIONS `text` stands for, unvalidated ('' when none were given).

        Args:
            text: what follows the first colon of `--robot NAME:OPTIONS`.

        Returns:
            Field name -> value, for `model_validate`.
        """
        raise NotImplementedError(f"{cls.__name__} says no way to read its OPTIONS")
