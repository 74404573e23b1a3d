"""Log a demonstration to Rerun on one timeline ('time', seconds of the demonstration's own clock).

Entity paths follow the file's stream paths:
  camera/<name>                         RGB frames (Image)
  tactile/<robot>/<finger>              marker images (Image); .../markers: marker displacement (Arrows2D)
An image stream the file stores as H.264 is logged as that video instead of its frames: one AssetVideo (the stored
packets in an MP4, not re-encoded) and a VideoFrameReference per timestamp, so an .rrd file is about as small as the
demonstration file (docs/formats.md).
  wrench/<robot>/force, .../torque      F/T in N and N*m (Scalars, three series each)
  gripper/<robot>/width, .../command    measured and commanded width in m (Scalars)
  ee_pose/<robot>, objects/<name>       poses (Transform3D)
  events/<robot>                        tactile events (TextLog), when a segmentation is given
  events/key_timestamps                 one TextLog per key timestamp
Under a `prefix` (e.g. 'demonstration' in a run's recording) every path starts with '<prefix>/'.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import rerun as rr

from lemmo.demonstration.hdf5 import load
from lemmo.demonstration.model import Demonstration
from lemmo.demonstration.streams import Stream
from lemmo.errors import LemmoError
from lemmo.tactile.markers import MarkerField, marker_field
from lemmo.tactile.pipeline import segment_demonstration
from lemmo.tactile.segment import Segmentation
from lemmo.utils.atomic import atomic_path
from lemmo.viz.video import is_h264, mp4_of

TIMELINE = "time"
APPLICATION_ID = "lemmo"
_FRAMES_PER_READ = 32


@dataclass
class Logged:
    """What was logged: entity paths and how many rows each got (images: frames; series: samples), and the inputs
    that were left out (e.g. a run file the folder does not have)."""

    rows: dict[str, int] = field(default_factory=dict)
    left_out: list[str] = field(default_factory=list)

    def add(self, entity: str, n: int) -> None:
        self.rows[entity] = self.rows.get(entity, 0) + n


def under(prefix: str, entity: str) -> str:
    """`entity` below `prefix` ('' for the root)."""
    return f"{prefix}/{entity}" if prefix else entity


@contextmanager
def recording(name: str, save: str | Path | None) -> Iterator[rr.RecordingStream]:
    """A recording named `name`, sent to a viewer it spawns, or to the `.rrd` file `save`: written beside it and
    renamed into place once every row is flushed, so a failed view never replaces an existing file."""
    rec = rr.RecordingStream(APPLICATION_ID)
    if save is None:
        rec.spawn()
        rec.send_recording_name(name)
        try:
            yield rec
            rec.flush()
        finally:
            rec.disconnect()
        return
    with atomic_path(save) as tmp:
        rec.save(tmp)
        rec.send_recording_name(name)
        try:
            yield rec
            rec.flush()
        finally:
            rec.disconnect()


def _times(t_s: np.ndarray) -> list[rr.TimeColumn]:
    return [rr.TimeColumn(TIMELINE, duration=np.asarray(t_s, dtype=np.float64))]


def _frames(stream: Stream) -> Iterator[tuple[int, float, np.ndarray]]:
    for start in range(0, len(stream), _FRAMES_PER_READ):
        block = np.asarray(stream.frames[start : start + _FRAMES_PER_READ])
        for k, (t, frame) in enumerate(zip(stream.t_s[start : start + _FRAMES_PER_READ], block), start):
            yield k, float(t), frame


def _log_images(rec: rr.RecordingStream, entity: str, stream: Stream, logged: Logged) -> None:
    """An image stream: its H.264 video as it is stored where it is one, else every frame as an Image."""
    if is_h264(stream) and len(stream):
        _log_video(rec, entity, stream)
    else:
        for _, t, frame in _frames(stream):
            rec.set_time(TIMELINE, duration=t)
            rec.log(entity, rr.Image(frame))
    logged.add(entity, len(stream))


def _log_video(rec: rr.RecordingStream, entity: str, stream: Stream) -> None:
    """The stream's MP4 as a static AssetVideo, and at each timestamp a VideoFrameReference to its frame."""
    video = rr.AssetVideo(contents=mp4_of(stream.frames, stream.t_s), media_type="video/mp4")
    rec.log(entity, video, static=True)
    frames_ns = video.read_frame_timestamps_nanos()
    if len(frames_ns) != len(stream):
        raise LemmoError(f"{entity}: its MP4 presents {len(frames_ns)} frames, the stream has {len(stream)}")
    rec.send_columns(entity, indexes=_times(stream.t_s), columns=rr.VideoFrameReference.columns_nanos(frames_ns))


def log_marker_field(rec: rr.RecordingStream, entity: str, markers: MarkerField, logged: Logged) -> None:
    """Arrows from each marker's reference position to where it is in each frame (lost markers left out)."""
    for k, t in enumerate(markers.t_s):
        ok = np.isfinite(markers.displacement_px[k, :, 0])
        rec.set_time(TIMELINE, duration=float(t))
        rec.log(entity, rr.Arrows2D(origins=markers.reference_px[ok], vectors=markers.displacement_px[k, ok]))
    logged.add(entity, len(markers.t_s))


def _log_series(
    rec: rr.RecordingStream, entity: str, t_s: np.ndarray, values: np.ndarray, names: list[str], logged: Logged
) -> None:
    rec.log(entity, rr.SeriesLines(names=names), static=True)
    rec.send_columns(entity, indexes=_times(t_s), columns=rr.Scalars.columns(scalars=np.asarray(values, np.float64)))
    logged.add(entity, len(t_s))


def log_segmentation(rec: rr.RecordingStream, segmentation: Segmentation, logged: Logged, prefix: str = "") -> None:
    """Each event as a TextLog on events/<robot>, each key timestamp on events/key_timestamps."""
    for event in segmentation.events:
        entity = under(prefix, f"events/{event.robot}")
        rec.set_time(TIMELINE, duration=event.t_s)
        text = (
            f"{event.robot}: {event.status.value} (fingers {', '.join(event.fingers) or '-'}, "
            f"confidence {event.confidence:.2f}{', after a gap' if event.after_gap else ''})"
        )
        rec.log(entity, rr.TextLog(text, level="INFO"))
        logged.add(entity, 1)
    keys = under(prefix, "events/key_timestamps")
    for i, t in enumerate(segmentation.key_timestamps_s):
        rec.set_time(TIMELINE, duration=t)
        rec.log(keys, rr.TextLog(f"key timestamp {i}: {t:.3f} s", level="INFO"))
        logged.add(keys, 1)


def log_demonstration(
    rec: rr.RecordingStream,
    demo: Demonstration,
    *,
    markers: bool = True,
    segmentation: Segmentation | None = None,
    prefix: str = "",
) -> Logged:
    """Log every stream of `demo` (and marker arrows of tactile streams that have a reference, and `segmentation`)
    below `prefix`."""
    logged = Logged()
    for name, cam in demo.cameras.items():
        _log_images(rec, under(prefix, f"camera/{name}"), cam, logged)
    for name, tac in demo.tactile.items():
        _log_images(rec, under(prefix, f"tactile/{name}"), tac, logged)
        if markers and tac.reference is not None and len(tac):
            field_ = marker_field(np.asarray(tac.t_s), tac.frames, tac.reference, where=f"tactile/{name}")
            log_marker_field(rec, under(prefix, f"tactile/{name}/markers"), field_, logged)
    for name, ft in demo.wrench.items():
        _log_series(
            rec, under(prefix, f"wrench/{name}/force"), ft.t_s, ft.force_n, ["fx (N)", "fy (N)", "fz (N)"], logged
        )
        _log_series(
            rec,
            under(prefix, f"wrench/{name}/torque"),
            ft.t_s,
            ft.torque_nm,
            ["tx (N*m)", "ty (N*m)", "tz (N*m)"],
            logged,
        )
    for name, gr in demo.gripper.items():
        _log_series(
            rec, under(prefix, f"gripper/{name}/width"), gr.t_s, np.asarray(gr.width_m)[:, None], ["width (m)"], logged
        )
        _log_series(
            rec,
            under(prefix, f"gripper/{name}/command"),
            gr.t_s,
            np.asarray(gr.command_width_m)[:, None],
            ["command (m)"],
            logged,
        )
    for entity, stream in [
        *((under(prefix, f"ee_pose/{n}"), s) for n, s in demo.ee_pose.items()),
        *((under(prefix, f"objects/{n}"), s) for n, s in demo.objects.items()),
    ]:
        pose = np.asarray(stream.pose)
        quaternion_xyzw = pose[:, [4, 5, 6, 3]]  # lemmo stores (w, x, y, z)
        rec.send_columns(
            entity,
            indexes=_times(stream.t_s),
            columns=rr.Transform3D.columns(translation=pose[:, :3], quaternion=quaternion_xyzw),
        )
        logged.add(entity, len(stream))
    if segmentation is not None:
        log_segmentation(rec, segmentation, logged, prefix)
    return logged


def view_demonstration(
    path: str | Path, *, save: str | Path | None = None, events: bool = False, markers: bool = True
) -> Logged:
    """Log the demonstration file at `path` to a Rerun viewer it spawns, or to the `.rrd` file `save`.

    `events` runs the tactile segmentation (lemmo.tactile, analytic classifier) and logs its events.
    """
    with load(path) as demo:
        segmentation = segment_demonstration(demo) if events else None
        with recording(f"{demo.meta.task}: {Path(path).name}", save) as rec:
            logged = log_demonstration(rec, demo, markers=markers, segmentation=segmentation)
    return logged
