"""Statistics of a marker field per frame: expansion, rotation and translation, the quantities the patterns rest on.

Each frame's displacement d_i at reference position p_i is fitted (least squares over the markers found) with
d_i = t + a (p_i - p_mean) + b R90 (p_i - p_mean) + residual, R90 turning +u onto +v; a is half the divergence and
b half the curl of the best linear field, and the translation is that field at the grid's centre (the mean
displacement when every marker is found). Scaled by the grid's rms
radius L, they become displacements in px at a typical marker: `expansion_px` = a L (outward: sourcing),
`rotation_px` = b L (positive: turning from +u towards +v).

`contact_rotation_px` is the rotation about the contact's centre instead: the moment of the raw displacements
about c, sum (p_i - c) x d_i / sum |p_i - c|^2, times L. A normal load's radial field about c has no moment about
c wherever the contact is and however much of it is off the grid, whereas the linear fit about the grid's centre
turns by the contact's lever times its net displacement (0.3 px per mm a contact 6 mm off centre slides, as much as
a 25 mN*m twist). c is the centroid of the markers weighted by the square of their displacement less the mean one
(the mean taken off, so that a shear shifts it little). A shear off the contact's centre still gives a moment
(of the other sign than the grid fit's), and a contact that jumps misplaces c for a frame, so neither statistic is
enough alone: `lemmo.tactile.analytic` can (`edge_offset_px`) take a twist near the pad's edge to be what both show.

`dense_field` turns the scattered marker displacements into an image-aligned (u, v) field, e.g. as a learned
classifier's input channels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lemmo.tactile.markers import MarkerField

MIN_MARKERS_FOR_STATS = 6  # fewer found markers cannot pin translation, expansion and rotation


@dataclass
class FieldStats:
    """Per-frame field statistics of one sensor; NaN where the frame is unusable (`valid` False)."""

    t_s: np.ndarray  # (N,)
    translation_px: np.ndarray  # (N, 2) mean displacement (u, v)
    expansion_px: np.ndarray  # (N,) outward displacement at the rms radius (half divergence x L)
    rotation_px: np.ndarray  # (N,) tangential displacement at the rms radius (half curl x L)
    magnitude_px: np.ndarray  # (N,) rms marker displacement
    valid: np.ndarray  # (N,) bool
    contact_rotation_px: np.ndarray | None = None  # (N,) rotation about the contact's centre; None: rotation_px

    def __post_init__(self) -> None:
        if self.contact_rotation_px is None:
            self.contact_rotation_px = self.rotation_px.copy()

    def __len__(self) -> int:
        return len(self.t_s)


def field_stats(field: MarkerField) -> FieldStats:
    """Translation, expansion, rotation and rms magnitude of every frame of `field`."""
    d = field.displacement_px.astype(np.float64)  # (N, M, 2)
    w = field.tracked & field.frame_ok[:, None]  # (N, M)
    count = w.sum(1)
    valid = count >= MIN_MARKERS_FOR_STATS
    safe = np.maximum(count, 1)[:, None]
    d0 = np.where(w[..., None], d, 0.0)
    p = np.broadcast_to(field.reference_px, d.shape)
    p_mean = np.einsum("nm,nmk->nk", w, p) / safe
    t = d0.sum(1) / safe
    q = np.where(w[..., None], p - p_mean[:, None], 0.0)
    e = np.where(w[..., None], d0 - t[:, None], 0.0)
    qq = np.maximum(np.sum(q * q, axis=(1, 2)), 1e-9)
    a = np.sum(e * q, axis=(1, 2)) / qq
    b = np.sum(e[..., 1] * q[..., 0] - e[..., 0] * q[..., 1], axis=1) / qq
    centre = field.reference_px.mean(0)
    centred = field.reference_px - centre
    rms_radius = float(np.sqrt(np.mean(np.sum(centred**2, 1))))
    # The fitted field at the grid's centre, so that markers lost on one side do not shift the translation.
    offset = centre - p_mean
    t = t + a[:, None] * offset + b[:, None] * np.stack([-offset[:, 1], offset[:, 0]], 1)
    magnitude = np.sqrt(np.sum(d0 * d0, axis=(1, 2)) / safe[:, 0])
    # The contact's centre c and the moment about it, sum (p_i - c) x d_i / sum |p_i - c|^2 over the found markers.
    ref = field.reference_px
    weight = np.sum(e * e, axis=2)  # (N, M): squared displacement less the mean, 0 for markers not found
    c = (weight @ ref) / np.maximum(weight.sum(1), 1e-12)[:, None]
    sum_d = d0.sum(1)
    moment = d0[..., 1] @ ref[:, 0] - d0[..., 0] @ ref[:, 1] - c[:, 0] * sum_d[:, 1] + c[:, 1] * sum_d[:, 0]
    spread = w @ np.sum(ref * ref, 1) - 2.0 * np.sum(c * (w @ ref), 1) + count * np.sum(c * c, 1)
    contact_b = moment / np.maximum(spread, 1e-9)
    nan = np.where(valid, 1.0, np.nan)
    return FieldStats(
        t_s=field.t_s,
        translation_px=t * nan[:, None],
        expansion_px=a * rms_radius * nan,
        rotation_px=b * rms_radius * nan,
        magnitude_px=magnitude * nan,
        valid=valid,
        contact_rotation_px=contact_b * rms_radius * nan,
    )


def dense_field(field: MarkerField, size_px: tuple[int, int]) -> np.ndarray:
    """(N, h, w, 2) float32 (u, v) displacement of every frame on an h x w grid (`size_px` = (w, h)) over the image.

    Gaussian-kernel regression over the markers found (width: the marker pitch), so lost markers leave no hole;
    zeros for an unusable frame.
    """
    w_out, h_out = size_px
    width, height = field.image_size_px
    uu, vv = np.meshgrid((np.arange(w_out) + 0.5) * width / w_out, (np.arange(h_out) + 0.5) * height / h_out)
    cells = np.stack([uu.ravel(), vv.ravel()], 1)
    d2 = np.sum((cells[:, None, :] - field.reference_px[None, :, :]) ** 2, axis=2)
    kernel = np.exp(-d2 / (2.0 * field.pitch_px**2)).astype(np.float32)  # (h*w, M)
    found = (field.tracked & field.frame_ok[:, None]).astype(np.float32)  # (N, M)
    values = np.nan_to_num(field.displacement_px) * found[..., None]
    weight = found @ kernel.T  # (N, h*w)
    dense = np.einsum("cm,nmk->nck", kernel, values) / np.maximum(weight, 1e-6)[..., None]
    dense[weight < 1e-3] = 0.0
    return dense.reshape(len(found), h_out, w_out, 2).astype(np.float32)
