"""The run folder: runs/<UTC time>/ holding every artifact of one `lemmo demo`, each written atomically."""

from __future__ import annotations

from datetime import UTC, datetime
from pathlib import Path

from pydantic import BaseModel

from lemmo.errors import LemmoError
from lemmo.utils.atomic import atomic_path, write_text_atomic


class RunFolder:
    """One run's directory; names are relative to it."""

    def __init__(self, path: Path):
        self.path = path

    def file(self, name: str) -> Path:
        target = (self.path / name).resolve()
        if self.path.resolve() not in target.parents:
            raise LemmoError(f"run file '{name}' would lie outside the run folder {self.path}")
        return target

    def write_text(self, name: str, text: str) -> Path:
        return write_text_atomic(self.file(name), text)

    def write_bytes(self, name: str, data: bytes) -> Path:
        target = self.file(name)
        with atomic_path(target) as tmp:
            tmp.write_bytes(data)
        return target

    def write_model(self, name: str, model: BaseModel) -> Path:
        """A pydantic artifact as indented JSON."""
        return self.write_text(name, model.model_dump_json(indent=2) + "\n")


def create_run(root: str | Path = "runs", now: datetime | None = None) -> RunFolder:
    """A new, empty folder `root/<UTC time>` (e.g. runs/20261213T112233Z); a suffix keeps two runs apart."""
    stamp = (now or datetime.now(UTC)).strftime("%Y%m%dT%H%M%SZ")
    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    for n in range(100):
        path = root / (stamp if n == 0 else f"{stamp}-{n}")
        try:
            path.mkdir()
        except FileExistsError:
            continue
        return RunFolder(path)
    raise LemmoError(f"{root}: 100 runs named {stamp}* exist already")
