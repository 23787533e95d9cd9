"""Rigid transforms in MuJoCo's conventions, pure numpy (usable on a device without MuJoCo).

Quaternions are unit quaternions in MuJoCo's scalar-first order ``(w, x, y, z)``. A :class:`Pose`
maps points from its child frame into its parent frame: ``p_parent = R @ p_child + t``.
``scipy.spatial.transform.Rotation`` uses scalar-last order; convert with :func:`quat_to_scipy`
and :func:`quat_from_scipy`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from prosthesis_grasp._checks import as_array
from prosthesis_grasp.errors import ConfigError

__all__ = [
    "Pose",
    "matrix_to_quat",
    "quat_conjugate",
    "quat_from_rpy",
    "quat_from_scipy",
    "quat_multiply",
    "quat_normalize",
    "quat_to_matrix",
    "quat_to_scipy",
]

#: Largest deviation of a quaternion's norm from 1 that :func:`quat_normalize` accepts silently.
UNIT_TOLERANCE = 1e-6


def quat_normalize(quat: ArrayLike, *, name: str = "quaternion") -> NDArray[np.float64]:
    """Return ``quat`` (shape ``(..., 4)``, w-x-y-z) scaled to unit norm with ``w >= 0``.

    Raises:
        ConfigError: the quaternion is not finite or has (near) zero norm.
    """
    q = as_array(name, quat)
    if q.shape[-1:] != (4,):
        raise ConfigError(f"{name} must have shape (..., 4) in w-x-y-z order; got {q.shape}")
    norm = np.linalg.norm(q, axis=-1, keepdims=True)
    if np.any(norm < 1e-12):
        raise ConfigError(f"{name} must have a non-zero norm; got {q.tolist()}")
    q = q / norm
    # One sign per rotation keeps comparisons and saved files canonical.
    return np.where(q[..., :1] < 0.0, -q, q)


def quat_to_scipy(quat: ArrayLike) -> Rotation:
    """Return a scipy ``Rotation`` from w-x-y-z quaternion(s)."""
    q = quat_normalize(quat)
    return Rotation.from_quat(q[..., [1, 2, 3, 0]])


def quat_from_scipy(rotation: Rotation) -> NDArray[np.float64]:
    """Return the w-x-y-z quaternion(s) of a scipy ``Rotation`` (``w >= 0``)."""
    xyzw = rotation.as_quat()
    return quat_normalize(xyzw[..., [3, 0, 1, 2]])


def quat_from_rpy(rpy: ArrayLike) -> NDArray[np.float64]:
    """Return the quaternion of URDF roll-pitch-yaw angles (rad).

    URDF's ``rpy`` are rotations about the fixed parent axes x, then y, then z, so that
    ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)`` (scipy's extrinsic ``"xyz"``).
    """
    angles = as_array("rpy", rpy, (3,))
    return quat_from_scipy(Rotation.from_euler("xyz", angles))


def quat_to_matrix(quat: ArrayLike) -> NDArray[np.float64]:
    """Return the rotation matrix (shape ``(..., 3, 3)``) of w-x-y-z quaternion(s)."""
    return quat_to_scipy(quat).as_matrix()


def matrix_to_quat(matrix: ArrayLike) -> NDArray[np.float64]:
    """Return the w-x-y-z quaternion of rotation matri(x/ces) of shape ``(..., 3, 3)``."""
    m = as_array("rotation matrix", matrix)
    return quat_from_scipy(Rotation.from_matrix(m))


def quat_multiply(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """Return the Hamilton product ``a * b`` (apply ``b`` first, then ``a``), w-x-y-z."""
    qa, qb = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    w1, x1, y1, z1 = np.moveaxis(qa, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(qb, -1, 0)
    product = np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        axis=-1,
    )
    return quat_normalize(product)


def quat_conjugate(quat: ArrayLike) -> NDArray[np.float64]:
    """Return the inverse rotation of unit quaternion(s), w-x-y-z."""
    q = quat_normalize(quat)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


@dataclass(frozen=True)
class Pose:
    """A rigid transform from a child frame into its parent frame.

    Attributes:
        pos: translation (m), shape ``(3,)``, in the parent frame.
        quat: rotation, unit quaternion w-x-y-z.
    """

    pos: NDArray[np.float64]
    quat: NDArray[np.float64]

    def __init__(self, pos: ArrayLike = (0.0, 0.0, 0.0), quat: ArrayLike = (1.0, 0.0, 0.0, 0.0)):
        object.__setattr__(self, "pos", as_array("pose position", pos, (3,)))
        object.__setattr__(self, "quat", quat_normalize(as_array("pose quaternion", quat, (4,))))
        self.pos.flags.writeable = False
        self.quat.flags.writeable = False

    @classmethod
    def from_matrix(cls, matrix: ArrayLike) -> Pose:
        """Build a pose from a homogeneous 4 x 4 matrix."""
        m = as_array("homogeneous matrix", matrix, (4, 4))
        return cls(m[:3, 3], matrix_to_quat(m[:3, :3]))

    @classmethod
    def from_urdf(cls, xyz: ArrayLike, rpy: ArrayLike) -> Pose:
        """Build a pose from a URDF ``<origin xyz rpy>``."""
        return cls(xyz, quat_from_rpy(rpy))

    @property
    def rotation(self) -> NDArray[np.float64]:
        """The 3 x 3 rotation matrix (columns: the child axes in the parent frame)."""
        return quat_to_matrix(self.quat)

    def matrix(self) -> NDArray[np.float64]:
        """The homogeneous 4 x 4 matrix."""
        m = np.eye(4)
        m[:3, :3] = self.rotation
        m[:3, 3] = self.pos
        return m

    def __matmul__(self, other: Pose) -> Pose:
        """Compose: ``(self @ other)`` maps other's child frame into self's parent frame."""
        return Pose(self.rotation @ other.pos + self.pos, quat_multiply(self.quat, other.quat))

    def inverse(self) -> Pose:
        """The transform from the parent frame into the child frame."""
        r_t = self.rotation.T
        return Pose(-r_t @ self.pos, quat_conjugate(self.quat))

    def apply(self, points: ArrayLike) -> NDArray[np.float64]:
        """Map points of shape ``(..., 3)`` from the child frame into the parent frame."""
        p = as_array("points", points)
        return p @ self.rotation.T + self.pos
