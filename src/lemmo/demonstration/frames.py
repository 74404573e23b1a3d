"""Image frames left on disk: an HDF5 dataset read lazily, whose decoding errors name the file, dataset and frames.

A damaged compressed chunk is found only when its frame is read (by segmentation, the viewer, an export), long
after the file was loaded; reading through `LazyFrames` turns h5py's OSError there into a DemonstrationError.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import h5py
import numpy as np

from lemmo.errors import DemonstrationError


class LazyFrames:
    """(N, H, W[, 3]) uint8 frames of an h5py dataset: index, slice, `len`, `shape`, `dtype`, `np.asarray`."""

    def __init__(self, path: str | Path, dataset: h5py.Dataset):
        self.path = Path(path)
        self.dataset = dataset

    @property
    def shape(self) -> tuple[int, ...]:
        return self.dataset.shape

    @property
    def dtype(self) -> np.dtype:
        return self.dataset.dtype

    @property
    def ndim(self) -> int:
        return self.dataset.ndim

    def __len__(self) -> int:
        return len(self.dataset)

    def __getitem__(self, key: Any) -> np.ndarray:
        try:
            return self.dataset[key]
        except (OSError, RuntimeError) as err:  # h5py's errors of a damaged chunk or heap
            raise DemonstrationError(
                self.path, self.dataset.name, f"frame(s) {_describe(key)} cannot be decoded (damaged chunk?): {err}"
            ) from None

    def __array__(self, dtype=None, copy=None) -> np.ndarray:
        frames = self[()]
        return frames if dtype is None else frames.astype(dtype)


def _describe(key: Any) -> str:
    if isinstance(key, slice):
        return f"{key.start or 0}:{'' if key.stop is None else key.stop}"
    return str(key)
