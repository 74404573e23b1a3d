"""Agreement of a tracked real clip with the marker positions another tracker measured on it.

The reference format is gsrobotics' `marker_locations_N.csv` (the real GelSight Mini data in shared/data/real):
one line per marker per frame, no header, `frame, row, col, x0, y0, x, y` — frame 1-based, pixels with the origin
at the image's top-left corner. Each reference marker is paired with the tracked marker whose rest position is
nearest its own (within half a pitch); then per frame: the share of reference markers the tracker found and the
distance between the two positions.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from pydantic import BaseModel

from lemmo.tactile.clip import PIXEL_CORNER_ORIGIN_PX
from lemmo.tactile.errors import TactileError
from lemmo.tactile.realclip import RealTrack

REFERENCE_COLUMNS = 7


class ReferenceAgreement(BaseModel):
    """How a tracked clip agrees with reference positions: errors in px, shares of reference markers found."""

    frames: int
    reference_markers: int  # per frame
    paired_markers: int  # reference markers with a tracked marker at their rest position
    median_error_px: float
    p95_error_px: float
    min_found_share: float  # the frame with the fewest reference markers found
    mean_found_share: float
    median_rest_error_px: float  # rest positions (x0, y0) against the reference's first frame: the reference's error
    median_signed_error_px: tuple[float, float]  # (u, v): a constant offset shows a pixel-convention difference


def read_marker_locations(path: str | Path) -> np.ndarray:
    """(F, M, 4) x0, y0, x, y per frame and marker, markers in the file's order (frame, then row, column)."""
    path = Path(path)
    try:
        table = np.loadtxt(path, delimiter=",", ndmin=2)
    except (OSError, ValueError) as err:
        raise TactileError(str(path), f"unreadable ({err}); expected lines of frame, row, col, x0, y0, x, y") from None
    if table.shape[1] != REFERENCE_COLUMNS or not len(table):
        raise TactileError(
            str(path), f"{table.shape[1]} columns, expected {REFERENCE_COLUMNS}: frame, row, col, x0, y0, x, y"
        )
    frames = np.unique(table[:, 0])
    per_frame = len(table) // len(frames)
    if per_frame * len(frames) != len(table):
        raise TactileError(str(path), "frames list different numbers of markers, expected the same markers in each")
    order = np.lexsort((table[:, 2], table[:, 1], table[:, 0]))
    return table[order, 3:].reshape(len(frames), per_frame, 4)


def agreement(track: RealTrack, reference: np.ndarray) -> ReferenceAgreement:
    """Agreement of `track` with reference positions (F, M, 4) from `read_marker_locations`."""
    field = track.field
    if len(reference) != len(field.t_s):
        raise TactileError("reference", f"{len(reference)} frames, expected the clip's {len(field.t_s)}")
    rest = field.reference_px + PIXEL_CORNER_ORIGIN_PX
    d = np.linalg.norm(reference[0, :, None, :2] - rest[None], axis=2)
    nearest = np.argmin(d, axis=1)
    paired = d[np.arange(len(nearest)), nearest] < 0.5 * field.pitch_px
    now = rest[None] + field.displacement_px  # (F, M_tracked, 2)
    ours = now[:, nearest]  # (F, M_reference, 2)
    delta = ours - reference[..., 2:]
    error = np.linalg.norm(delta, axis=2)
    found = np.isfinite(error) & paired[None] & field.frame_ok[:, None]
    share = found.mean(axis=1)
    errors, signed = error[found], delta[found]
    return ReferenceAgreement(
        frames=len(reference),
        reference_markers=reference.shape[1],
        paired_markers=int(paired.sum()),
        median_error_px=float(np.median(errors)),
        p95_error_px=float(np.percentile(errors, 95)),
        median_rest_error_px=float(np.median(d[np.arange(len(nearest)), nearest][paired])),
        min_found_share=float(share.min()),
        mean_found_share=float(share.mean()),
        median_signed_error_px=tuple(float(v) for v in np.median(signed, axis=0)),
    )
