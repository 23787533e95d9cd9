"""Rigid transforms in MuJoCo's conventions, pure numpy (usable on a device without MuJoCo).

Quaternions are unit quaternions in MuJoCo's scalar-first order ``(w, x, y, z)``. A :class:`Pose`
maps points from its child frame into its parent frame: ``p_parent = R @ p_child + t``.
``scipy.spatial.transform.Rotation`` uses scalar-last order; convert with :func:`quat_to_scipy`
and :func:`quat_from_scipy`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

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
    "unit_matrix_to_quat",
    "unit_quat_multiply",
    "unit_quat_slerp",
    "unit_quat_to_matrix",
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


# ------------------------------------------------------------------ unchecked, for hot paths
# The functions below compute what the checked ones above do (to rounding, < 1e-15; not to the
# last bit) on values the caller has already checked: unit quaternions, proper rotation
# matrices. They skip the input checks and scipy's Rotation objects, whose construction
# dominates on the short arrays of one trajectory, and work on one quaternion in plain floats
# (numpy's per-call overhead, about 1 us an operation, is most of the cost on 4 numbers).
# Measured on this machine (min of repeats): on a 60-sample trajectory quat_to_matrix 30 us,
# unit_quat_to_matrix 14 us, quat_multiply 32 us, unit_quat_multiply 16 us; of one quaternion
# quat_to_matrix 25 us, unit_quat_to_matrix 1 us; matrix_to_quat of one matrix 94 us,
# unit_matrix_to_quat 1 us; scipy's Slerp at 40 fractions 270 us, unit_quat_slerp 24 us. Keep
# the checked functions at public boundaries and use these inside, after the check.


def _canonical(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """``q / |q|`` with ``w >= 0``, the operations of :func:`quat_normalize` without its
    checks (the caller's quaternions are finite and of non-zero norm)."""
    # np.linalg.norm(q, axis=-1, keepdims=True) is this expression for real arrays.
    q = q / np.sqrt(np.add.reduce(q * q, axis=-1, keepdims=True))
    return np.where(q[..., :1] < 0.0, -q, q)


def _canonical_one(w: float, x: float, y: float, z: float) -> NDArray[np.float64]:
    """:func:`_canonical` of one quaternion given as floats."""
    n = math.sqrt(w * w + x * x + y * y + z * z)
    sign = -1.0 if w / n < 0.0 else 1.0
    return np.array([sign * (w / n), sign * (x / n), sign * (y / n), sign * (z / n)])


def unit_quat_to_matrix(quat: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`quat_to_matrix` of unit w-x-y-z quaternion(s) ``(..., 4)``, without checks."""
    q = np.asarray(quat, dtype=np.float64)
    if q.ndim == 1:
        w, x, y, z = q.tolist()
    else:
        w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    x2, y2, z2, w2 = x * x, y * y, z * z, w * w
    xy, zw, xz, yw, yz, xw = x * y, z * w, x * z, y * w, y * z, x * w
    # scipy's as_matrix, term for term.
    elements = (
        x2 - y2 - z2 + w2,
        2 * (xy - zw),
        2 * (xz + yw),
        2 * (xy + zw),
        -x2 + y2 - z2 + w2,
        2 * (yz - xw),
        2 * (xz - yw),
        2 * (yz + xw),
        -x2 - y2 + z2 + w2,
    )
    if q.ndim == 1:
        return np.array(elements).reshape(3, 3)
    return np.stack(elements, axis=-1).reshape(*q.shape[:-1], 3, 3)


def unit_matrix_to_quat(matrix: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`matrix_to_quat` of one proper rotation matrix ``(3, 3)``, without checks:
    scipy's branch on the largest of the diagonal and the trace, in plain floats."""
    m = np.asarray(matrix, dtype=np.float64).tolist()
    m00, m11, m22 = m[0][0], m[1][1], m[2][2]
    trace = m00 + m11 + m22
    decision = (m00, m11, m22, trace)
    choice = decision.index(max(decision))  # the first of equals, as numpy's argmax
    if choice == 3:
        x, y, z, w = m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1], 1 + trace
    else:
        i = choice
        j, k = (i + 1) % 3, (i + 2) % 3
        xyz = [0.0, 0.0, 0.0]
        xyz[i] = 1 - trace + 2 * m[i][i]
        xyz[j] = m[j][i] + m[i][j]
        xyz[k] = m[k][i] + m[i][k]
        x, y, z = xyz
        w = m[k][j] - m[j][k]
    return _canonical_one(w, x, y, z)


def _product(
    w1: Any, x1: Any, y1: Any, z1: Any, w2: Any, x2: Any, y2: Any, z2: Any
) -> tuple[Any, Any, Any, Any]:
    """The Hamilton product's components, for floats or arrays alike."""
    return (
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    )


def unit_quat_multiply(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`quat_multiply` of unit quaternions (broadcast over ``(..., 4)``), without checks."""
    if a.ndim == 1 and b.ndim == 1:
        return _canonical_one(*_product(*a.tolist(), *b.tolist()))
    w1, x1, y1, z1 = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    w2, x2, y2, z2 = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return _canonical(np.stack(_product(w1, x1, y1, z1, w2, x2, y2, z2), axis=-1))


def _rotation_angle_axis(q: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
    """Angle (rad, in [0, pi]) and unit axis of one unit quaternion, the shorter way round
    (scipy's ``as_rotvec`` convention); axis zero for no rotation."""
    w, x, y, z = q.tolist()
    if w < 0.0:
        w, x, y, z = -w, -x, -y, -z
    sin_half = math.sqrt(x * x + y * y + z * z)
    if sin_half == 0.0:
        return 0.0, np.zeros(3)
    return 2.0 * math.atan2(sin_half, w), np.array([x / sin_half, y / sin_half, z / sin_half])


def unit_quat_slerp(
    q0: NDArray[np.float64], q1: NDArray[np.float64], fractions: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Slerp between two unit quaternions at ``fractions`` (``(N,)``, in [0, 1]), without
    checks; what ``scipy.spatial.transform.Slerp([0, 1], ...)(fractions)`` gives (the shorter
    way round), as ``(N, 4)`` w-x-y-z with ``w >= 0``, and the whole turn's rotation vector in
    the world frame (axis times angle, rad: ``q1 q0^-1`` as a rotation vector)."""
    conj0 = q0 * np.array([1.0, -1.0, -1.0, -1.0])
    # The turn in q0's frame: q0^-1 q1 (scipy's r0.inv() * r1), applied as a fraction of it.
    angle, axis = _rotation_angle_axis(unit_quat_multiply(conj0, q1))
    half = 0.5 * angle * np.asarray(fractions, dtype=np.float64)
    partial = np.empty((len(half), 4))
    partial[:, 0] = np.cos(half)
    partial[:, 1:] = np.sin(half)[:, None] * axis
    quats = unit_quat_multiply(q0, partial)
    world_angle, world_axis = _rotation_angle_axis(unit_quat_multiply(q1, conj0))
    return quats, world_angle * world_axis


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
