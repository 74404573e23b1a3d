"""What a bench result was measured on, written beside its numbers."""

from __future__ import annotations

import os
import platform


def machine() -> dict:
    """The platform, the Python version, the CPU count and the 1-minute load average now."""
    return {
        "platform": platform.platform(),
        "python": platform.python_version(),
        "cpus": os.cpu_count(),
        "load_1min": os.getloadavg()[0],
    }
