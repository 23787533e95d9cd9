"""Depth image to points (seed 004, Eqs. 5.5-5.6) and the rigid maps between camera, hand, world.

Eq. 5.5 turns a stereo disparity ``d`` (px) into depth ``Z = f b / d``; Eq. 5.6 back-projects
pixel ``(u, v)`` at depth ``Z`` to ``X = Z (u - cx) / fx``, ``Y = Z (v - cy) / fy`` in the image
frame (``X`` right, ``Y`` down, ``Z`` forward; see :mod:`prosthesis_grasp.perception.intrinsics`).
With the per-pixel rays of :meth:`Intrinsics.rays` computed once, a point is ``Z * ray``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array, check_positive
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.perception.camera import IMAGE_FROM_MUJOCO_CAMERA
from prosthesis_grasp.perception.intrinsics import Intrinsics

__all__ = [
    "depth_to_points",
    "disparity_to_depth",
    "image_to_frame",
    "transform_points",
    "valid_depth_mask",
]


def disparity_to_depth(disparity: ArrayLike, focal: float, baseline: float) -> NDArray[np.float64]:
    """Eq. 5.5: depth ``Z = f b / d`` (m) from disparity (px); ``0.0`` where ``d <= 0``.

    Args:
        disparity: disparities ``x_left - x_right`` (px), any shape.
        focal: focal length (px).
        baseline: stereo baseline (m).

    Raises:
        ConfigError: non-positive focal length or baseline.
    """
    f = check_positive("focal length", focal, unit="px")
    b = check_positive("stereo baseline", baseline, unit="m")
    d = np.asarray(disparity, dtype=np.float64)
    depth = np.zeros(d.shape)
    ok = d > 0.0
    depth[ok] = f * b / d[ok]
    return depth


def valid_depth_mask(depth: NDArray[np.float64], near: float, far: float) -> NDArray[np.bool_]:
    """Pixels whose depth (m) lies in the sensor's range ``[near, far]`` (0 is never valid)."""
    return (depth >= near) & (depth <= far)


def depth_to_points(
    depth: ArrayLike,
    intrinsics: Intrinsics,
    *,
    near: float = 0.0,
    far: float = np.inf,
    rays: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """Eq. 5.6: back-project the pixels with depth in ``[near, far]`` to image-frame points.

    Args:
        depth: planar depth ``Z`` (m), shape ``(height, width)``; ``0`` or NaN means no data.
        intrinsics: the image's intrinsics.
        near: smallest depth kept (m); a zero depth is dropped even when ``near`` is 0.
        far: largest depth kept (m).
        rays: the rays of ``intrinsics.rays()``, passed to avoid recomputing them.

    Returns:
        Points ``(n, 3)`` (m) in the image frame, in row-major pixel order.

    Raises:
        ConfigError: the depth's shape does not match the intrinsics.
    """
    z = np.asarray(depth, dtype=np.float64)
    if z.shape != intrinsics.shape:
        raise ConfigError(
            f"depth image must have shape {intrinsics.shape} (height, width) for these "
            f"intrinsics; got {z.shape}"
        )
    if rays is None:
        rays = intrinsics.rays()
    flat = z.reshape(-1)
    keep = (flat >= max(near, np.finfo(float).tiny)) & (flat <= far)
    return rays[keep] * flat[keep, None]


def image_to_frame(
    cam_pos: ArrayLike,
    cam_rot: ArrayLike,
    frame_pos: ArrayLike | None = None,
    frame_rot: ArrayLike | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The affine map ``p_frame = p_image @ A + b`` from the image frame into a frame.

    Args:
        cam_pos: world position (m) of the MuJoCo camera frame (``data.cam_xpos``).
        cam_rot: 3 x 3 rotation, MuJoCo camera frame to world (``data.cam_xmat``).
        frame_pos: world position (m) of the target frame (a hand body's ``xpos``); world if
            ``None``.
        frame_rot: 3 x 3 rotation, target frame to world (``xmat``); world if ``None``.

    Returns:
        ``(A, b)``: ``A`` (3 x 3) acts on row vectors, ``b`` (3,) in metres.
    """
    r_cam = as_array("camera rotation", cam_rot).reshape(3, 3)
    t_cam = as_array("camera position", cam_pos, (3,))
    if frame_pos is None or frame_rot is None:
        return image_to_world(t_cam, r_cam)
    r_world = r_cam @ IMAGE_FROM_MUJOCO_CAMERA  # image frame to world
    r_frame = as_array("frame rotation", frame_rot).reshape(3, 3)
    t_frame = as_array("frame position", frame_pos, (3,))
    rot = r_frame.T @ r_world
    return rot.T.copy(), r_frame.T @ (t_cam - t_frame)


def image_to_world(
    cam_pos: NDArray[np.float64], cam_rot: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """:func:`image_to_frame` into the world frame without the argument checks, for MuJoCo's own
    (finite, well-shaped) ``data.cam_xpos`` / ``data.cam_xmat`` rows: the same copies and
    products. Measured: 26 -> 4 us per frame (bench/env.py)."""
    r_world = np.array(cam_rot, dtype=np.float64).reshape(3, 3) @ IMAGE_FROM_MUJOCO_CAMERA
    return r_world.T.copy(), np.array(cam_pos, dtype=np.float64)


def transform_points(
    points: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Apply ``p @ a + b`` to points ``(n, 3)`` (see :func:`image_to_frame`)."""
    out = points @ a
    out += b
    return out
