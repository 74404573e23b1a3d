"""A bench result file: the numbers, and what they were measured on."""

from __future__ import annotations

import json
import os
import platform
from pathlib import Path

from lemmo.utils.atomic import write_text_atomic


def machine() -> dict:
    """The platform, the Python version, the CPU count and the 1-minute load average now."""
    return {
        "platform": platform.platform(),
        "python": platform.python_version(),
        "cpus": os.cpu_count(),
        "load_1min": os.getloadavg()[0],
    }


def write_results(path: Path, **fields) -> None:
    """`{"machine": ..., **fields}` as indented JSON at `path` (written atomically), and say so."""
    write_text_atomic(path, json.dumps({"machine": machine(), **fields}, indent=2) + "\n")
    print(f"wrote {path}")
