"""Why a real clip's marker is missing from a frame: beyond the image's edge, cut by it, or not found inside it."""

from __future__ import annotations

import numpy as np

from lemmo.tactile.dropped import Dropped, drop_reasons, expected_positions, found_in_image_share
from lemmo.tactile.lattice import Lattice
from lemmo.tactile.markers import MarkerField
from lemmo.tactile.realclip import RealTrack, Reference


def _track(displacement_px: np.ndarray, issues: list[str]) -> RealTrack:
    """A 2 x 3 grid 30 px apart whose top row rests 2 px below the image's top edge (320 x 240 px, markers 5 px in
    radius), moved as `displacement_px` (N, 6, 2) says, NaN where a marker was not found."""
    rest = np.array([[u, v] for v in (2.0, 32.0) for u in (100.0, 130.0, 160.0)])
    field = MarkerField(
        np.arange(len(issues)) / 25.0, rest, 30.0, displacement_px.astype(np.float32), issues, (320, 240)
    )
    index = np.array([[r, c] for r in range(2) for c in range(3)])
    lattice = Lattice(np.zeros((6, 2)), 0.0, np.ones(6, bool))
    return RealTrack(field, index, np.ones(6, bool), 2, 3, lattice, Reference.AT_REST, 0.0, np.pi * 25.0)


def test_a_missing_marker_moves_with_its_neighbours_and_says_why():
    shift = np.zeros((4, 6, 2))
    shift[1:, :, 1] = [[-3.0], [-9.0], [0.0]]  # frame 1: the gel 3 px up; frame 2: 9 px up; frame 3: at rest
    shift[1:3, 0] = np.nan  # the top-left marker is gone in frames 1 and 2 ...
    shift[3, 4] = np.nan  # ... and an interior one in frame 3
    track = _track(shift, ["", "", "", ""])
    expected = expected_positions(track)
    assert np.allclose(expected[1, 0], [100.0, -1.0])  # 2 px at rest, moved 3 px up as its neighbours were
    reasons = drop_reasons(track)
    assert reasons == [
        {},
        {0: Dropped.CUT_BY_BORDER},  # its centre 1 px beyond the edge: part of it shows
        {0: Dropped.OUTSIDE_IMAGE},  # 7 px beyond, more than its radius: none of it does
        {4: Dropped.NOT_FOUND},
    ]
    share = found_in_image_share(track)
    assert share[0] == 1.0 and share[1] == 1.0 and share[2] == 1.0  # a marker out of the image is not counted
    assert share[3] == 5 / 6


def test_an_unusable_frame_drops_every_marker_as_such():
    shift = np.zeros((2, 6, 2))
    shift[1] = np.nan
    reasons = drop_reasons(_track(shift, ["", "blank"]))
    assert reasons[1] == {m: Dropped.FRAME_UNUSABLE for m in range(6)}
    assert np.isnan(found_in_image_share(_track(shift, ["", "blank"]))[1])
