"""Reading a JSON artifact into its pydantic model, with errors that name the file and each bad field."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TypeVar

from pydantic import BaseModel, ValidationError

from lemmo.errors import LemmoError, field_path

M = TypeVar("M", bound=BaseModel)


def validation_problems(err: ValidationError, top: str = "(top level)") -> str:
    """'field.path: what was expected' for each problem, joined by '; ' (`top` names the document itself)."""
    return "; ".join(f"{field_path(e['loc'], top)}: {e['msg']}" for e in err.errors(include_url=False))


def read_json_model(path: str | Path, model: type[M], error: type[LemmoError], what: str) -> M:
    """Read `path` as a `model`; `error(message)` says which file, and which field, is wrong. `what` names the artifact."""
    path = Path(path)
    if not path.is_file():
        raise error(f"{path}: no such file (expected {what})")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, RecursionError) as err:  # not JSON, not UTF-8, an integer past Python's digit limit, too deep
        reason = "nested too deep" if isinstance(err, RecursionError) else " ".join(str(err).split())[:300]
        raise error(f"{path}: not valid JSON ({what}): {reason}") from None
    try:
        return model.model_validate(data)
    except ValidationError as err:
        raise error(f"{path}: not {what}: {validation_problems(err)}") from None
