"""Reading a JSON artifact into its pydantic model, within a size limit, with errors that name the file and each bad
field."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TypeVar

from pydantic import BaseModel, ValidationError

from lemmo.errors import LemmoError, field_path, join_problems

M = TypeVar("M", bound=BaseModel)

MAX_FILE_BYTES = 16 * 2**20
"""The largest JSON artifact read (plan, task plan, execution log, segmentation, evaluation cache): the shipped
tasks' are tens to hundreds of KB (docs/bad_input.md); parsing takes about ten times the file's size in memory, so
a larger file is refused before it is read."""


def validation_problems(err: ValidationError, top: str = "(top level)") -> str:
    """'field.path: what was expected' for each problem, joined by '; ' (`top` names the document itself); past
    `MAX_PROBLEMS` they are counted, not listed."""
    return join_problems(err.errors(include_url=False), lambda e: f"{field_path(e['loc'], top)}: {e['msg']}")


def read_json(path: str | Path, error: type[LemmoError], what: str) -> object:
    """Read `path` as JSON within the limits; `error(message)` names the file. `what` names the artifact.

    Raises:
        LemmoError: (`error`) no such file, a file larger than `MAX_FILE_BYTES` (refused before it is read), or a
            file that is not UTF-8 JSON (an integer past Python's digit limit and nesting past its recursion limit
            included).
    """
    path = Path(path)
    if not path.is_file():
        raise error(f"{path}: no such file (expected {what})")
    size = path.stat().st_size
    if size > MAX_FILE_BYTES:
        raise error(f"{path}: {size} bytes; {what} lemmo reads has at most {MAX_FILE_BYTES} bytes")
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, RecursionError) as err:  # not JSON, not UTF-8, an integer past Python's digit limit, too deep
        reason = "nested too deep" if isinstance(err, RecursionError) else " ".join(str(err).split())[:300]
        raise error(f"{path}: not valid JSON ({what}): {reason}") from None


def read_json_model(path: str | Path, model: type[M], error: type[LemmoError], what: str) -> M:
    """Read `path` as a `model`; `error(message)` says which file, and which field, is wrong. `what` names the artifact.

    Raises:
        LemmoError: (`error`) what `read_json` refuses, or a document that is not a `model` (its first
            `MAX_PROBLEMS` problems named, the rest counted).
    """
    data = read_json(path, error, what)
    try:
        return model.model_validate(data)
    except ValidationError as err:
        raise error(f"{path}: not {what}: {validation_problems(err)}") from None
