"""Viewing demonstrations in Rerun: every stream, marker arrows and tactile events on one timeline."""

from lemmo.viz.recording import APPLICATION_ID, TIMELINE, Logged, log_demonstration, log_segmentation, view_demonstration

__all__ = ["APPLICATION_ID", "TIMELINE", "Logged", "log_demonstration", "log_segmentation", "view_demonstration"]
