"""Depth sensor noise: distance-dependent depth error, dropout, flying pixels, mount error.

All draws come from the ``numpy.random.Generator`` passed in, so a seed fixes the noise. The
depth error's standard deviation is the camera's (``CameraSpec.depth_sigma``, from the accuracy
figures of docs/MIA_HAND.md) times ``depth_noise_scale``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from prosthesis_grasp._checks import check_positive, check_range
from prosthesis_grasp.perception.camera import CameraSpec

__all__ = ["NO_NOISE", "NoiseConfig", "apply_depth_noise", "sample_mount_offset"]


@dataclass(frozen=True)
class NoiseConfig:
    """Noise applied to a simulated depth image and to the camera mount.

    Attributes:
        depth_noise_scale: multiplies the camera's depth error sigma; 0 turns it off.
        dropout: probability that a pixel returns no depth.
        flying_pixels: probability that a pixel at a depth edge takes a depth between its own and
            its neighbour's (mixed pixels of real sensors).
        edge_threshold: depth jump (m) between neighbours that marks an edge.
        mount_translation: standard deviation (m) per axis of the per-episode mount offset.
        mount_rotation: standard deviation (rad) per axis of the per-episode mount rotation
            (a rotation vector in the camera frame).
    """

    depth_noise_scale: float = 1.0
    dropout: float = 0.0
    flying_pixels: float = 0.0
    edge_threshold: float = 0.05
    mount_translation: float = 0.0
    mount_rotation: float = 0.0

    def __post_init__(self) -> None:
        check_range("depth noise scale", self.depth_noise_scale, 0.0, 100.0)
        check_range("dropout probability", self.dropout, 0.0, 1.0)
        check_range("flying-pixel probability", self.flying_pixels, 0.0, 1.0)
        check_positive("edge threshold", self.edge_threshold, unit="m")
        check_range("mount translation sigma", self.mount_translation, 0.0, 0.1, unit="m")
        check_range("mount rotation sigma", self.mount_rotation, 0.0, 0.5, unit="rad")

    @property
    def mount_perturbed(self) -> bool:
        """Whether a reset draws a mount offset."""
        return self.mount_translation > 0.0 or self.mount_rotation > 0.0


#: No noise at all (ground-truth depth, still clipped to the camera's range).
NO_NOISE = NoiseConfig(depth_noise_scale=0.0)


def _flying(depth: NDArray[np.float64], axis: int, config: NoiseConfig, rng) -> None:
    """Mix depths across edges along one image axis, in place."""
    a = depth[:, :-1] if axis == 1 else depth[:-1, :]
    b = depth[:, 1:] if axis == 1 else depth[1:, :]
    edge = (np.abs(a - b) > config.edge_threshold) & (a > 0.0) & (b > 0.0)
    chosen = edge & (rng.random(edge.shape) < config.flying_pixels)
    t = rng.random(edge.shape)
    # The nearer pixel of each chosen pair is pulled part of the way toward the farther one.
    move_a = chosen & (a < b)
    move_b = chosen & (b <= a)
    mixed = a + t * (b - a)
    # a and b overlap (shifted views of one image): write only the moved pixels.
    a[move_a] = mixed[move_a]
    b[move_b] = mixed[move_b]


def apply_depth_noise(
    depth: NDArray[np.float64],
    spec: CameraSpec,
    config: NoiseConfig,
    rng: np.random.Generator,
) -> NDArray[np.float64]:
    """Add noise to a depth image in place, then clip it to the camera's range.

    Order: flying pixels, Gaussian depth error ``sigma(Z)``, range clipping (depths outside
    ``[near, far]`` become ``0.0``), dropout. Pixels without depth (``0.0``) stay without.

    Args:
        depth: planar depth (m), ``(height, width)``, modified in place.
        spec: the camera (range and error figures).
        config: the noise settings.
        rng: the source of every draw.

    Returns:
        ``depth``, for chaining.
    """
    if config.flying_pixels > 0.0:
        _flying(depth, 1, config, rng)
        _flying(depth, 0, config, rng)
    if config.depth_noise_scale > 0.0 and spec.depth_accuracy > 0.0:
        hit = depth > 0.0
        noise = rng.standard_normal(depth.shape)
        sigma = spec.depth_sigma(depth)
        # Scaling by exactly 1 (the default) changes no value: skip the pass.
        noise *= sigma if config.depth_noise_scale == 1.0 else sigma * config.depth_noise_scale
        depth += np.where(hit, noise, 0.0)
    # copyto with a mask is the boolean assignment without building the index.
    # Measured with the skipped scaling: 17 -> 14 us per 64 x 48 frame (bench/env.py).
    outside = depth < spec.near
    outside |= depth > spec.far
    np.copyto(depth, 0.0, where=outside)
    if config.dropout > 0.0:
        depth[rng.random(depth.shape) < config.dropout] = 0.0
    return depth


def sample_mount_offset(
    config: NoiseConfig, rng: np.random.Generator
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Draw a mount offset: translation (m) and rotation matrix, both in the camera frame.

    The true camera frame is the nominal one composed with this offset; processing keeps
    assuming the nominal mount (an extrinsic calibration error). Zero sigmas give the identity
    without drawing.
    """
    if not config.mount_perturbed:
        return np.zeros(3), np.eye(3)
    translation = rng.standard_normal(3) * config.mount_translation
    rotvec = rng.standard_normal(3) * config.mount_rotation
    return translation, Rotation.from_rotvec(rotvec).as_matrix()
