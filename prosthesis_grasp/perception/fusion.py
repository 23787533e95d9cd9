"""Fusion of observed and imagined points into one fixed-shape cloud, and a memory of frames.

Layout of a fused cloud ``(n_observed + n_imagined, 3 + L)``: rows ``[0, n_observed)`` are
observed points, the rest imagined; columns 0-2 are ``x, y, z`` (m) in the output frame, then the
label channel(s):

- ``"onehot"`` (L = 2): ``[1, 0]`` observed, ``[0, 1]`` imagined, ``[0, 0]`` an empty row
  (padding with zero coordinates, when the camera saw nothing).
- ``"scalar"`` (L = 1): ``+1`` observed, ``-1`` imagined, ``0`` an empty row.
"""

from __future__ import annotations

from collections import deque

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp.errors import ConfigError

__all__ = ["LABEL_MODES", "PointMemory", "fuse", "label_channels"]

#: Label encodings of a fused cloud (module docstring).
LABEL_MODES = ("onehot", "scalar")


def label_channels(mode: str) -> int:
    """The number of label columns of ``mode`` (2 for one-hot, 1 for scalar).

    Raises:
        UnknownNameError: unknown mode.
    """
    check_choice("label mode", mode, LABEL_MODES)
    return 2 if mode == "onehot" else 1


def fuse(
    observed: NDArray[np.float64],
    observed_filled: NDArray[np.bool_],
    imagined: NDArray[np.float64],
    *,
    mode: str = "onehot",
    out: NDArray[np.float32] | None = None,
) -> NDArray[np.float32]:
    """Stack observed and imagined points with their labels (layout in the module docstring).

    Args:
        observed: ``(n_observed, 3)`` points (m), padded already.
        observed_filled: which observed rows hold a point.
        imagined: ``(n_imagined, 3)`` points (m), same frame.
        mode: ``"onehot"`` or ``"scalar"``.
        out: optional float32 array of the result's shape to write into.

    Returns:
        The fused cloud, float32.

    Raises:
        UnknownNameError: unknown mode.
        ConfigError: ``out`` or ``observed_filled`` of the wrong shape.
    """
    n_labels = label_channels(mode)
    n_obs, n_img = len(observed), len(imagined)
    shape = (n_obs + n_img, 3 + n_labels)
    if out is None:
        out = np.empty(shape, dtype=np.float32)
    elif out.shape != shape:
        raise ConfigError(f"fused cloud output must have shape {shape}; got {out.shape}")
    if observed_filled.shape != (n_obs,):
        raise ConfigError(f"observed mask must have shape ({n_obs},); got {observed_filled.shape}")
    out[:, 3:] = 0.0
    return fuse_into(observed, observed_filled, imagined, mode == "onehot", out)


def fuse_into(
    observed: NDArray[np.float64],
    observed_filled: NDArray[np.bool_],
    imagined: NDArray[np.float64],
    onehot: bool,
    out: NDArray[np.float32],
) -> NDArray[np.float32]:
    """:func:`fuse` into ``out`` of the right shape whose label columns are zero already (the
    checks done by the caller)."""
    n_obs = len(observed)
    out[:n_obs, :3] = observed
    out[n_obs:, :3] = imagined
    out[:n_obs, 3] = observed_filled
    out[n_obs:, 4 if onehot else 3] = 1.0 if onehot else -1.0
    return out


class PointMemory:
    """World-frame observed points of the last ``frames`` frames (oldest dropped first).

    Args:
        frames: how many earlier frames to keep (>= 1).
    """

    def __init__(self, frames: int) -> None:
        if isinstance(frames, bool) or int(frames) != frames or frames < 1:
            raise ConfigError(f"memory frames must be an integer >= 1; got {frames!r}")
        self.frames = int(frames)
        self._store: deque[NDArray[np.float64]] = deque(maxlen=self.frames)

    def clear(self) -> None:
        """Forget every frame (at a reset)."""
        self._store.clear()

    def add(self, world_points: NDArray[np.float64]) -> None:
        """Remember a frame's world points (m), copied."""
        self._store.append(np.array(world_points, dtype=np.float64, copy=True).reshape(-1, 3))

    def __len__(self) -> int:
        return len(self._store)

    def stored(self) -> tuple[NDArray[np.float64], ...]:
        """The remembered frames' world points (m), oldest first, each ``(m_i, 3)`` (the stored
        arrays themselves: do not modify them)."""
        return tuple(self._store)

    def points(self) -> NDArray[np.float64]:
        """All remembered world points (m), oldest frame first, ``(m, 3)``."""
        if not self._store:
            return np.empty((0, 3))
        return np.concatenate(list(self._store))
