"""Field-of-view check: is the object inside the wrist camera's image at every sample?"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array, check_range
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.transforms import Pose, quat_to_scipy

__all__ = ["CameraView", "in_field_of_view"]


@dataclass(frozen=True)
class CameraView:
    """A wrist camera as the trajectory sampler needs it.

    Attributes:
        pose: the camera frame in the hand-root frame. Like a MuJoCo camera it looks along its
            local -z, with +y up in the image and +x to the right.
        hfov_deg: full horizontal field of view (deg), e.g. 65 for the RealSense D415
            (seed 004 Table 4.2, docs/MIA_HAND.md).
        vfov_deg: full vertical field of view (deg), e.g. 40 for the D415.
    """

    pose: Pose
    hfov_deg: float
    vfov_deg: float

    def __post_init__(self) -> None:
        if not isinstance(self.pose, Pose):
            raise ConfigError(f"camera pose must be a Pose; got {self.pose!r}")
        object.__setattr__(self, "hfov_deg", check_range("hfov_deg", self.hfov_deg, 1.0, 179.0))
        object.__setattr__(self, "vfov_deg", check_range("vfov_deg", self.vfov_deg, 1.0, 179.0))


def in_field_of_view(
    camera: CameraView,
    positions: ArrayLike,
    quaternions: ArrayLike,
    points: ArrayLike,
    *,
    margin_deg: float = 0.0,
) -> NDArray[np.bool_]:
    """Return, per hand-root pose, whether every point lies inside the camera's view pyramid.

    A point at camera coordinates ``(x, y, z)`` is visible if ``z < 0`` (in front),
    ``atan2(|x|, -z) <= hfov / 2 - margin`` and ``atan2(|y|, -z) <= vfov / 2 - margin``.
    Depth range is not checked.

    Args:
        camera: the camera in the hand-root frame and its field of view.
        positions: root positions (m, world), ``(N, 3)``.
        quaternions: root orientations (w-x-y-z, world), ``(N, 4)``.
        points: points that must be seen (m, world), ``(M, 3)`` or ``(3,)``.
        margin_deg: angular margin (deg) kept inside the image border.

    Returns:
        Boolean array of shape ``(N,)``.
    """
    p = as_array("root positions", positions, (None, 3))
    r_root = quat_to_scipy(as_array("root quaternions", quaternions, (p.shape[0], 4))).as_matrix()
    targets = as_array("points", points).reshape(-1, 3)
    margin = check_range("margin_deg", margin_deg, 0.0, 45.0, unit="deg")
    r_cam = r_root @ camera.pose.rotation  # (N, 3, 3) camera axes in world
    p_cam = p + r_root @ camera.pose.pos  # (N, 3)
    # Camera coordinates of every target at every sample: (N, M, 3).
    local = np.einsum("nji,nmj->nmi", r_cam, targets[None, :, :] - p_cam[:, None, :])
    depth = -local[..., 2]
    half_h = np.radians(camera.hfov_deg / 2.0 - margin)
    half_v = np.radians(camera.vfov_deg / 2.0 - margin)
    with np.errstate(divide="ignore", invalid="ignore"):
        ok = (
            (depth > 0.0)
            & (np.arctan2(np.abs(local[..., 0]), depth) <= half_h)
            & (np.arctan2(np.abs(local[..., 1]), depth) <= half_v)
        )
    return np.all(ok, axis=1)
