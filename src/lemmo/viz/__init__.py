"""Viewing demonstrations and execution runs in Rerun: every stream, marker arrows, tactile events, each executed
skill with its F/T samples and learned thresholds, on one timeline."""

from lemmo.viz.recording import (
    APPLICATION_ID,
    TIMELINE,
    Logged,
    log_demonstration,
    log_segmentation,
    view_demonstration,
)
from lemmo.viz.run import RunFolderError, log_execution, log_run, view_run

__all__ = [
    "APPLICATION_ID",
    "TIMELINE",
    "Logged",
    "RunFolderError",
    "log_demonstration",
    "log_execution",
    "log_run",
    "log_segmentation",
    "view_demonstration",
    "view_run",
]
