"""On-disk answer cache: a re-run of the same request is free and gives the identical answer.

The key is the SHA-256 of the request as canonical JSON (model, messages with their images, schema, structured
mode, sampling parameters). Nothing secret is part of a request, so nothing secret reaches a cache file.
"""

from __future__ import annotations

import hashlib
import json
import logging
from pathlib import Path

from pydantic import BaseModel, ValidationError

from lemmo.utils.atomic import write_text_atomic

log = logging.getLogger(__name__)
CACHE_FORMAT = 1


class CacheEntry(BaseModel):
    """One accepted answer: its raw text (validated again on a hit) and what it cost when it was first asked."""

    format: int = CACHE_FORMAT
    key: str
    stage: str
    model: str
    content: str
    prompt_tokens: int
    completion_tokens: int


def request_key(request: dict) -> str:
    """SHA-256 hex digest of the request as canonical JSON (sorted keys, no whitespace)."""
    canonical = json.dumps(request, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()


class ResponseCache:
    """Entries as `<dir>/<key[:2]>/<key>.json`, written atomically; an unreadable entry (damaged, not UTF-8, not an entry) counts as a miss."""

    def __init__(self, directory: str | Path):
        self.directory = Path(directory)

    def path(self, key: str) -> Path:
        return self.directory / key[:2] / f"{key}.json"

    def get(self, key: str) -> CacheEntry | None:
        path = self.path(key)
        if not path.is_file():
            return None
        try:
            entry = CacheEntry.model_validate_json(path.read_text(encoding="utf-8"))
        except (OSError, ValidationError, UnicodeDecodeError) as exc:
            log.warning("ignoring unreadable cache entry %s: %s", path, exc)
            return None
        return entry if entry.key == key and entry.format == CACHE_FORMAT else None

    def put(self, entry: CacheEntry) -> Path:
        return write_text_atomic(self.path(entry.key), entry.model_dump_json(indent=1) + "\n")
