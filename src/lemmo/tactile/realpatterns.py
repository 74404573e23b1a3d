"""Patterns of a real clip: which flow the marker field shows, frame by frame or for the whole clip as one window.

The simulator's classifier (`lemmo.tactile.analytic`) is made for a robot's grip: a firm, steady contact on which
a pull of 1 N (about 1 px) stands out. A real clip pressed by hand (or an unknown gripper) wobbles: the contact
slides and rolls by several px as it is pressed. Here the pattern is the flow that *dominates* the field, as the
paper defines the four patterns: a change of load first (the expansion rising: sourcing; the field emptying:
sinking, both over the same centred window as the simulator's classifier), then, in contact, uniform flow where
the translation is larger than both the radial expansion and the rotation (and at least `shear_px`), twisted flow
where the rotation is (and at least `torsion_px`), sourcing otherwise. All statistics are against the clip's
reference (no grip baseline: a real clip's first frames need not show the grip closing).

A clip that starts in contact and is taken at rest (its first frame the reference) shows a release the other way
round: the gel going back from the load the first frame carried is a field that grows *inward* (the negative of the
press's outward field), where a release seen from rest empties an outward one. Markers converging is what the paper
calls sinking, so an expansion that falls below zero (by the thresholds a rising one needs to be sourcing) is
sinking, and so is a contact whose inward expansion dominates its field: the mirror of the sourcing rules, with no
setting of its own.

`RealPatternParams` are this path's own settings; the simulator's `AnalyticParams` are not touched.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lemmo.tactile.analytic import AnalyticParams, _despiked, _logistic, _touches, _window_ends, pattern_stream
from lemmo.tactile.field import FieldStats
from lemmo.tactile.patterns import Pattern, PatternStream


@dataclass(frozen=True)
class RealPatternParams:
    """Thresholds in px of marker displacement at GelSight Mini scale (320 x 240 px, 30 px marker pitch)."""

    window_s: float = 0.3  # change window, centred on the frame (as the simulator's classifier)
    max_hole_s: float = 0.1
    contact_px: float = 1.0  # rms displacement of a contact: twice a real frame's marker error (about 0.5 px)
    load_change_px: float = 0.6  # expansion rise (sourcing) or drop (sinking) over the window ...
    load_change_fraction: float = 0.3  # ... and at least this fraction of the loaded end's expansion / rms field
    min_contact_s: float = 0.15  # a shorter contact is a touch
    shear_px: float = 2.0  # the least translation that is uniform flow (when it also dominates the field)
    torsion_px: float = 1.0  # the least rotation that is twisted flow (when it also dominates the field)
    spike_frames: int = 3  # median filter over this many frames
    softness: float = 0.25  # logistic width, relative to the threshold


def _as_analytic(params: RealPatternParams) -> AnalyticParams:
    """The shared helpers' settings (window, holes, touches) in the simulator classifier's parameter type."""
    return AnalyticParams(
        window_s=params.window_s,
        max_hole_s=params.max_hole_s,
        contact_px=params.contact_px,
        min_contact_s=params.min_contact_s,
    )


def classify_real(stats: FieldStats, params: RealPatternParams = RealPatternParams()) -> PatternStream:
    """Per-frame pattern probabilities of a real clip from its field statistics."""
    shared = _as_analytic(params)
    stats = _despiked(stats, params.spike_frames)
    s = params.softness
    e_before, e_after = _window_ends(stats, stats.expansion_px, shared)
    m_before, m_after = _window_ends(stats, stats.magnitude_px, shared)
    e_change = np.nan_to_num(e_after - e_before)
    floor = params.load_change_px
    e_drop = -e_change / np.maximum(floor, params.load_change_fraction * np.abs(np.nan_to_num(e_before)))
    m_drop = -np.nan_to_num(m_after - m_before) / np.maximum(
        floor, params.load_change_fraction * np.nan_to_num(m_before)
    )
    e_rise = e_change / np.maximum(floor, params.load_change_fraction * np.abs(np.nan_to_num(e_after)))
    inward_end = np.nan_to_num(e_after) < 0.0  # the field at the window's end converges: a load let go of
    p_sink = np.fmax(
        _logistic((np.minimum(e_drop, m_drop) - 1.0) / s), np.where(inward_end, _logistic((-e_rise - 1.0) / s), 0.0)
    )
    p_load = _logistic((e_rise - 1.0) / s)
    p_contact = _logistic((stats.magnitude_px / params.contact_px - 1.0) / s)

    expansion = np.abs(stats.expansion_px)
    shear = np.linalg.norm(stats.translation_px, axis=1)
    rotation = np.abs(stats.rotation_px)
    shear_ratio = shear / np.maximum.reduce([np.full(len(stats), params.shear_px), expansion, rotation])
    twist_ratio = rotation / np.maximum.reduce([np.full(len(stats), params.torsion_px), expansion, shear])
    q_shear = _logistic((shear_ratio - 1.0) / s)
    q_twist = _logistic((twist_ratio - 1.0) / s) * (1.0 - q_shear)
    # A contact whose field converges (against a reference that carried a load) is one let go of: sinking.
    converging = _inward(stats, params) & (expansion >= np.maximum(shear, rotation))
    p_sink = np.where(converging & (p_contact > 0.5), np.fmax(p_sink, 1.0 - q_shear - q_twist), p_sink)

    touch = _touches(stats, p_contact > 0.5, shared)
    return pattern_stream(stats, p_sink, p_load, p_contact, q_twist, q_shear, touch)


def _inward(stats: FieldStats, params: RealPatternParams) -> np.ndarray:
    """(N,) frames whose field converges: the expansion at least `load_change_px` below zero and at least
    `load_change_fraction` of the rms field (as a rising one must be to be sourcing)."""
    expansion = np.nan_to_num(stats.expansion_px)
    least = np.maximum(params.load_change_px, params.load_change_fraction * np.nan_to_num(stats.magnitude_px))
    return stats.valid & (-expansion >= least)


def window_pattern(stats: FieldStats, params: RealPatternParams = RealPatternParams()) -> Pattern:
    """The whole clip as one window (the paper classifies short clips so): a clip whose field turns inward (a
    decompression: the gel going back from a load its first frame carried) is sinking; otherwise the flow that
    dominates over the clip's contact frames (median translation, expansion and rotation over the frames whose rms
    field reaches `contact_px`); a clip without such a flow is sinking where it starts loaded and ends unloaded (it
    shows a release), sourcing otherwise; no contact where no frame is in contact."""
    contact = stats.valid & (np.nan_to_num(stats.magnitude_px) >= params.contact_px)
    if not contact.any():
        return Pattern.NO_CONTACT
    if (_inward(stats, params) & contact).any():
        return Pattern.SINKING
    shear = float(np.median(np.linalg.norm(stats.translation_px[contact], axis=1)))
    expansion = float(np.median(np.abs(stats.expansion_px[contact])))
    rotation = float(np.median(np.abs(stats.rotation_px[contact])))
    if shear >= params.shear_px and shear > max(expansion, rotation):
        return Pattern.UNIFORM_FLOW
    if rotation >= params.torsion_px and rotation > max(expansion, shear):
        return Pattern.TWISTED_FLOW
    valid = np.flatnonzero(stats.valid)
    if contact[valid[0]] and not contact[valid[-1]]:
        return Pattern.SINKING
    return Pattern.SOURCING
