"""Stage times of a trial: wall time (what the run waits for) and this process's CPU time (what the stage itself
cost, on a host other processes share)."""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def timed(name: str, wall_s: dict[str, float], cpu_s: dict[str, float]) -> Iterator[None]:
    """Record the block's wall and CPU seconds under `name` (also when it raises)."""
    wall, cpu = time.perf_counter(), time.process_time()
    try:
        yield
    finally:
        wall_s[name] = time.perf_counter() - wall
        cpu_s[name] = time.process_time() - cpu
