"""Why a real clip's marker is missing from a frame, and the share of markers found among those the image shows.

A gel pushed by a press can carry the row of markers nearest the image's edge out of it (a row that rests within a
marker's radius of the edge is cut at rest already), leaving a sliver of a pixel or two, or nothing. The tracker
follows a cut marker as long as its visible part is a blob (`MarkerParams.min_area_px`); a sliver's centroid says
nothing of where the marker's centre is, so it is not matched, and each missing marker is given a reason here
instead (measured on real clips: docs/tactile.md, "Markers at the image's border"):

- `outside_image`: its expected centre (where its found neighbours' displacement takes its rest position) is at
  least one marker radius beyond the image's edge: no part of it is in the image;
- `cut_by_border`: its expected centre is within one marker radius of the edge: part of it shows, too little to be
  a marker's blob (or the blob is a sliver taken for none);
- `not_found`: inside the image, no blob where it should be (covered, merged with another, or too faint);
- `frame_unusable`: the whole frame was flagged (blank, saturated, or most markers lost).

The share of markers found per frame (`found_in_image_share`) counts only the grid's markers whose expected centre
is in the image: a marker the gel has carried out of the image is not one the tracker could have found.
"""

from __future__ import annotations

from enum import Enum

import numpy as np

from lemmo.tactile.realclip import RealTrack

NEIGHBOUR_PITCHES = 1.5  # a missing marker moves as the found markers within this many pitches of it do


class Dropped(str, Enum):
    """Why a marker has no position in a frame."""

    OUTSIDE_IMAGE = "outside_image"
    CUT_BY_BORDER = "cut_by_border"
    NOT_FOUND = "not_found"
    FRAME_UNUSABLE = "frame_unusable"


def expected_positions(track: RealTrack) -> np.ndarray:
    """Where each marker is, or should be, in each frame.

    Args:
        track: A tracked real clip (`lemmo.tactile.realclip.track_real`).

    Returns:
        (N, M, 2) px, OpenCV's pixel-centre convention: each marker's tracked position where found; elsewhere its
        rest position moved as the found markers within `NEIGHBOUR_PITCHES` of it moved (their median displacement;
        all found markers' where none is that near); NaN in frames where none is found.
    """
    field = track.field
    rest = field.reference_px
    found = field.tracked & field.frame_ok[:, None]
    out = rest[None] + field.displacement_px.astype(np.float64)
    near = np.linalg.norm(rest[:, None] - rest[None], axis=2) <= NEIGHBOUR_PITCHES * field.pitch_px
    for k in range(len(field.t_s)):
        if not found[k].any():
            out[k] = np.nan
            continue
        shift = field.displacement_px[k].astype(np.float64)
        everyone = np.median(shift[found[k]], axis=0)
        for m in np.flatnonzero(~found[k]):
            neighbours = near[m] & found[k]
            out[k, m] = rest[m] + (np.median(shift[neighbours], axis=0) if neighbours.any() else everyone)
    return out


def _edge_distance_px(position: np.ndarray, size_px: tuple[int, int]) -> np.ndarray:
    """(..., ) signed distance from the image's nearest edge (positive inside), pixel-centre convention."""
    width, height = size_px
    u, v = position[..., 0], position[..., 1]
    return np.minimum.reduce([u + 0.5, width - 0.5 - u, v + 0.5, height - 0.5 - v])


def drop_reasons(track: RealTrack, expected: np.ndarray | None = None) -> list[dict[int, Dropped]]:
    """Why each marker of the grid is missing from each frame.

    Args:
        track: A tracked real clip.
        expected: `expected_positions(track)` where the caller has it already (computed here otherwise).

    Returns:
        Per frame, {marker index: `Dropped`} for each marker the reference showed that has no position there.
    """
    field = track.field
    expected = expected_positions(track) if expected is None else expected
    inside = _edge_distance_px(expected, field.image_size_px)
    radius = track.marker_radius_px
    out = []
    for k in range(len(field.t_s)):
        if not field.frame_ok[k]:
            out.append({int(m): Dropped.FRAME_UNUSABLE for m in np.flatnonzero(track.seen_first)})
            continue
        missing = np.flatnonzero(track.seen_first & ~field.tracked[k])
        reasons = {}
        for m in missing:
            d = inside[k, m]
            reasons[int(m)] = (
                Dropped.OUTSIDE_IMAGE if d <= -radius else Dropped.CUT_BY_BORDER if d < radius else Dropped.NOT_FOUND
            )
        out.append(reasons)
    return out


def found_in_image_share(track: RealTrack) -> np.ndarray:
    """The share of markers found among those the image shows.

    Args:
        track: A tracked real clip.

    Returns:
        (N,) per frame: the share of the grid's markers (those the reference showed) found, among those whose
        expected centre is in the image; NaN in an unusable frame.
    """
    field = track.field
    inside = _edge_distance_px(expected_positions(track), field.image_size_px) > 0.0
    grid = track.seen_first[None] & inside
    found = (field.tracked & grid).sum(1)
    share = found / np.maximum(grid.sum(1), 1)
    return np.where(field.frame_ok, share, np.nan)
