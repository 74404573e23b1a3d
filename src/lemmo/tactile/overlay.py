"""Drawn overlays off a real tactile frame: flow arrows or dots another tool drew over the markers.

Recording tools commonly draw their tracker's result into the frames they save (gsrobotics draws red arrows from
each marker's rest position, and a red dot on it). Those strokes are flat, bright, pure colours that gel lighting
does not make: one channel far above the other two. They are masked (grown by a pixel for the codec's colour bleeding) and
filled in from their surroundings with OpenCV's inpainting, on the grey image, so that a marker under an arrow is
dark again and the background around it is background.
"""

from __future__ import annotations

import cv2
import numpy as np

OVERLAY_CHANNEL_GAP = 80  # a pixel whose strongest colour channel exceeds the next by this many grey levels is drawn
OVERLAY_MIN_LEVEL = 150  # ... and whose strongest channel is at least this bright (a LED's deep colour at the
# gel's rim is pure too, but dim)
OVERLAY_GROW_PX = 1  # the mask grows by this much (compression smears a drawn colour into its neighbours)
INPAINT_RADIUS_PX = 3


def overlay_mask(rgb: np.ndarray) -> np.ndarray:
    """(H, W) uint8 mask (255) of the drawn pixels of an (H, W, 3) uint8 frame."""
    r, g, b = cv2.split(rgb)
    low, high = cv2.min(cv2.min(r, g), b), cv2.max(cv2.max(r, g), b)
    middle = r.astype(np.int16) + g + b - low - high  # the second strongest channel
    mask = (((high - middle) >= OVERLAY_CHANNEL_GAP) & (high >= OVERLAY_MIN_LEVEL)).astype(np.uint8) * 255
    if OVERLAY_GROW_PX > 0 and mask.any():
        size = 2 * OVERLAY_GROW_PX + 1
        mask = cv2.dilate(mask, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (size, size)))
    return mask


def gray_without_overlay(rgb: np.ndarray) -> tuple[np.ndarray, float]:
    """The grey image of an RGB frame with any drawn overlay inpainted, and the fraction of pixels that were drawn."""
    gray = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
    mask = overlay_mask(rgb)
    drawn = float(np.count_nonzero(mask)) / mask.size
    if drawn == 0.0:
        return gray, 0.0
    return cv2.inpaint(gray, mask, INPAINT_RADIUS_PX, cv2.INPAINT_TELEA), drawn
