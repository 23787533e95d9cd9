"""The :class:`Trajectory` of the hand root: times, poses, velocities and interpolation."""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import CubicHermiteSpline
from scipy.spatial.transform import Rotation, Slerp

from prosthesis_grasp._checks import as_array
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.transforms import (
    Pose,
    quat_from_scipy,
    quat_multiply,
    quat_to_scipy,
    unit_quat_multiply,
    unit_quat_to_matrix,
)

__all__ = [
    "UNIT_QUAT_TOL",
    "WORKSPACE_LIMIT",
    "Trajectory",
    "TrajectorySample",
    "check_workspace",
    "first_outside_workspace",
    "root_from_tool",
    "tool_from_root",
]

#: Largest |norm - 1| of a stored quaternion (dimensionless).
UNIT_QUAT_TOL = 1e-9

#: Largest |coordinate| (m) of a hand position in the world frame. The simulated scene spans
#: about a metre around the origin and a motion-capture room a few metres; a coordinate beyond
#: 10 m is a recording in another unit (mm) or a corrupt value.
WORKSPACE_LIMIT = 10.0


def first_outside_workspace(positions: NDArray[np.float64]) -> int | None:
    """Return the index of the first row of ``positions`` (m, ``(N, 3)``) with a coordinate
    beyond :data:`WORKSPACE_LIMIT`, or ``None`` when all lie within it."""
    outside = np.flatnonzero(np.any(np.abs(positions) > WORKSPACE_LIMIT, axis=-1))
    return int(outside[0]) if len(outside) else None


def check_workspace(what: str, positions: NDArray[np.float64]) -> None:
    """Check that every coordinate of ``positions`` (m, ``(N, 3)``) is within
    :data:`WORKSPACE_LIMIT` of the world origin.

    Raises:
        ConfigError: naming the first sample outside, its position and the bound.
    """
    k = first_outside_workspace(positions)
    if k is not None:
        raise ConfigError(
            f"{what} must lie within {WORKSPACE_LIMIT:g} m of the world origin in x, y and z "
            f"(the scene and a motion-capture room fit; farther is another unit such as mm, "
            f"or a corrupt value); sample {k} is at {positions[k].tolist()} m"
        )


def _frozen(array: NDArray[np.float64]) -> NDArray[np.float64]:
    array.flags.writeable = False
    return array


def root_from_tool(
    tool_positions: ArrayLike, tool_quaternions: ArrayLike, tool_frame: Pose
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Return hand-root poses ``(positions, quaternions)`` putting the tool frame at the given ones.

    ``root = tool @ tool_frame^-1``, vectorised over ``(N, 3)`` and ``(N, 4)`` (w-x-y-z, world).
    """
    inverse = tool_frame.inverse()
    q = quat_multiply(as_array("tool quaternions", tool_quaternions, (None, 4)), inverse.quat)
    r = quat_to_scipy(as_array("tool quaternions", tool_quaternions, (None, 4))).as_matrix()
    p = as_array("tool positions", tool_positions, (None, 3)) + r @ inverse.pos
    return p, q


def _root_from_tool(
    tool_positions: NDArray[np.float64], tool_quaternions: NDArray[np.float64], tool_frame: Pose
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """:func:`root_from_tool` of checked arrays (unit quaternions), without the checks and
    scipy's Rotation (the same operations to rounding, < 1e-15; 225 us a 60-sample
    trajectory with them, 39 us without)."""
    inverse_rotation = unit_quat_to_matrix(tool_frame.quat).T
    inverse_pos = -inverse_rotation @ tool_frame.pos
    inverse_quat = tool_frame.quat * np.array([1.0, -1.0, -1.0, -1.0])
    q = unit_quat_multiply(tool_quaternions, inverse_quat)
    p = tool_positions + unit_quat_to_matrix(tool_quaternions) @ inverse_pos
    return p, q


def tool_from_root(
    positions: ArrayLike, quaternions: ArrayLike, tool_frame: Pose
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Return tool-frame poses ``(positions, quaternions)`` of hand-root poses: ``root @ tool``."""
    q_root = as_array("root quaternions", quaternions, (None, 4))
    r = quat_to_scipy(q_root).as_matrix()
    p = as_array("root positions", positions, (None, 3)) + r @ tool_frame.pos
    return p, quat_multiply(q_root, tool_frame.quat)


@dataclass(frozen=True, eq=False)
class TrajectorySample:
    """The trajectory at query time(s); leading shape is that of the times given.

    Attributes:
        time: query times (s).
        position: hand-root position (m, world), shape ``(..., 3)``.
        quaternion: hand-root orientation, unit w-x-y-z (world), shape ``(..., 4)``.
        velocity: linear velocity of the root origin (m/s, world), shape ``(..., 3)``.
        angular_velocity: angular velocity (rad/s, world axes), shape ``(..., 3)``.
    """

    time: NDArray[np.float64]
    position: NDArray[np.float64]
    quaternion: NDArray[np.float64]
    velocity: NDArray[np.float64]
    angular_velocity: NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A hand-root trajectory sampled at a fixed or recorded set of times.

    The root is the frame a MuJoCo mocap body follows (the hand's wrist frame). Quaternions are
    MuJoCo's w-x-y-z order. ``tool_frame`` is the palm's grasp frame in the root frame, so the
    tool poses are ``root @ tool_frame`` (see :attr:`tool_positions`).

    Attributes:
        times: strictly increasing times (s), shape ``(N,)``, starting at 0.
        positions: root positions (m, world), ``(N, 3)``.
        quaternions: root orientations (w-x-y-z, world), unit, ``(N, 4)``.
        velocities: root linear velocities (m/s, world), ``(N, 3)``.
        angular_velocities: angular velocities (rad/s, world axes), ``(N, 3)``.
        tool_frame: the tool (grasp) frame in the root frame.
        events: named times (s): ``"goal"`` (end of the approach), ``"lift_start"``,
            ``"lift_end"``, ``"end"`` for sampled trajectories; at least ``"end"``.
        metadata: JSON-compatible facts about how it was made (object centre, surface point...).
    """

    times: NDArray[np.float64]
    positions: NDArray[np.float64]
    quaternions: NDArray[np.float64]
    velocities: NDArray[np.float64]
    angular_velocities: NDArray[np.float64]
    tool_frame: Pose = field(default_factory=Pose)
    events: Mapping[str, float] = field(default_factory=dict)
    metadata: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        times = as_array("trajectory times", self.times, (None,))
        n = times.shape[0]
        if n < 2:
            raise ConfigError(f"a trajectory needs at least 2 samples; got {n}")
        if np.any(np.diff(times) <= 0.0):
            k = int(np.flatnonzero(np.diff(times) <= 0.0)[0])
            raise ConfigError(
                f"trajectory times must increase strictly; got {float(times[k])!r} then "
                f"{float(times[k + 1])!r} s at samples {k} and {k + 1}"
            )
        positions = as_array("trajectory positions", self.positions, (n, 3))
        check_workspace("trajectory positions", positions)
        quats = as_array("trajectory quaternions", self.quaternions, (n, 4))
        error = np.abs(np.linalg.norm(quats, axis=1) - 1.0)
        if np.any(error > UNIT_QUAT_TOL):
            k = int(np.argmax(error))
            raise ConfigError(
                f"trajectory quaternions must be unit (w-x-y-z); sample {k} has norm "
                f"{float(np.linalg.norm(quats[k]))!r}"
            )
        velocities = as_array("trajectory velocities", self.velocities, (n, 3))
        omegas = as_array("trajectory angular velocities", self.angular_velocities, (n, 3))
        if not isinstance(self.tool_frame, Pose):
            raise ConfigError(f"tool_frame must be a Pose; got {self.tool_frame!r}")
        events = {str(k): float(v) for k, v in self.events.items()}
        events.setdefault("end", float(times[-1]))
        set_ = object.__setattr__
        set_(self, "times", _frozen(times))
        set_(self, "positions", _frozen(positions))
        set_(self, "quaternions", _frozen(quats))
        set_(self, "velocities", _frozen(velocities))
        set_(self, "angular_velocities", _frozen(omegas))
        set_(self, "events", events)
        set_(self, "metadata", dict(self.metadata))

    @classmethod
    def _from_sampler(
        cls,
        times: NDArray[np.float64],
        positions: NDArray[np.float64],
        quaternions: NDArray[np.float64],
        velocities: NDArray[np.float64],
        angular_velocities: NDArray[np.float64],
        tool_frame: Pose,
        events: dict[str, float],
        metadata: dict[str, Any],
    ) -> Trajectory:
        """A trajectory of arrays the sampler has just built, taken over (made read-only, not
        copied) and checked only where the construction does not guarantee the checks: the
        workspace (a goal can lie anywhere). The shapes (``(N,)``, ``(N, 3)``, ``(N, 4)``),
        float dtype, finite values, increasing times (``k / rate``) and unit quaternions
        (normalised products) hold by construction. Measured: 9 us against 37 us for the
        checks and copies of :meth:`__post_init__` on a 60-sample trajectory."""
        check_workspace("trajectory positions", positions)
        out = object.__new__(cls)
        set_ = object.__setattr__
        set_(out, "times", _frozen(times))
        set_(out, "positions", _frozen(positions))
        set_(out, "quaternions", _frozen(quaternions))
        set_(out, "velocities", _frozen(velocities))
        set_(out, "angular_velocities", _frozen(angular_velocities))
        set_(out, "tool_frame", tool_frame)
        event_times = {str(k): float(v) for k, v in events.items()}
        event_times.setdefault("end", float(times[-1]))
        set_(out, "events", event_times)
        set_(out, "metadata", dict(metadata))
        return out

    def __len__(self) -> int:
        return int(self.times.shape[0])

    @property
    def duration(self) -> float:
        """Time (s) from the first to the last sample."""
        return float(self.times[-1] - self.times[0])

    @property
    def speeds(self) -> NDArray[np.float64]:
        """Root speed (m/s) at each sample."""
        return np.linalg.norm(self.velocities, axis=1)

    @property
    def tool_positions(self) -> NDArray[np.float64]:
        """Tool (palm grasp) frame positions (m, world), ``(N, 3)``."""
        return self._tool[0]

    @property
    def tool_quaternions(self) -> NDArray[np.float64]:
        """Tool frame orientations (w-x-y-z, world), ``(N, 4)``."""
        return self._tool[1]

    @functools.cached_property
    def _tool(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        p, q = tool_from_root(self.positions, self.quaternions, self.tool_frame)
        return _frozen(p), _frozen(q)

    def pose(self, index: int) -> Pose:
        """The root pose (world) of sample ``index``."""
        return Pose(self.positions[index], self.quaternions[index])

    @functools.cached_property
    def _position_spline(self) -> CubicHermiteSpline:
        return CubicHermiteSpline(self.times, self.positions, self.velocities, axis=0)

    @functools.cached_property
    def _slerp(self) -> Slerp:
        return Slerp(self.times, quat_to_scipy(self.quaternions))

    def sample(self, t: ArrayLike, *, hold: bool = False) -> TrajectorySample:
        """Return the trajectory at time(s) ``t`` (s), any shape.

        Positions use the cubic Hermite spline through the samples and their velocities (exact
        at the samples, continuous velocity); orientations use slerp between neighbouring
        samples (scipy); angular velocities are interpolated linearly.

        Args:
            t: query time(s) (s).
            hold: clip times outside ``[times[0], times[-1]]`` to the ends (the hand holds
                still, zero velocities there); if False such times raise.

        Raises:
            ConfigError: a time is outside the trajectory and ``hold`` is False.
        """
        query = as_array("query time", t)
        t0, t1 = float(self.times[0]), float(self.times[-1])
        outside = (query < t0) | (query > t1)
        if np.any(outside) and not hold:
            bad = float(query[outside].flat[0])
            raise ConfigError(
                f"query time must lie in [{t0:g}, {t1:g}] s (or pass hold=True); got {bad!r} s"
            )
        clipped = np.clip(query, t0, t1)
        flat = clipped.reshape(-1)
        position = self._position_spline(flat)
        velocity = self._position_spline(flat, 1)
        rotation: Rotation = self._slerp(flat)
        quaternion = quat_from_scipy(rotation).reshape(-1, 4)
        omega = np.stack(
            [np.interp(flat, self.times, self.angular_velocities[:, i]) for i in range(3)],
            axis=-1,
        )
        still = outside.reshape(-1)[:, None]
        velocity = np.where(still, 0.0, velocity)
        omega = np.where(still, 0.0, omega)
        shape = query.shape
        return TrajectorySample(
            time=query,
            position=position.reshape(*shape, 3),
            quaternion=quaternion.reshape(*shape, 4),
            velocity=velocity.reshape(*shape, 3),
            angular_velocity=omega.reshape(*shape, 3),
        )

    def equals(self, other: Trajectory) -> bool:
        """True if every array, the tool frame, the events and the metadata are identical."""
        arrays = ("times", "positions", "quaternions", "velocities", "angular_velocities")
        return (
            all(np.array_equal(getattr(self, a), getattr(other, a)) for a in arrays)
            and np.array_equal(self.tool_frame.pos, other.tool_frame.pos)
            and np.array_equal(self.tool_frame.quat, other.tool_frame.quat)
            and dict(self.events) == dict(other.events)
            and dict(self.metadata) == dict(other.metadata)
        )
