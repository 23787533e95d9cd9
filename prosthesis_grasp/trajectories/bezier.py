"""Bezier curves of any order (seed 004, Eq. 5.1), evaluated vectorised, and arc length."""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.special import comb

from prosthesis_grasp._checks import as_array
from prosthesis_grasp.errors import ConfigError

__all__ = [
    "arc_length_table",
    "bernstein_basis",
    "bezier",
    "bezier_derivative",
    "random_control_points",
]


def _params(u: ArrayLike) -> NDArray[np.float64]:
    values = as_array("curve parameter", u)
    if np.any(values < 0.0) or np.any(values > 1.0):
        raise ConfigError(
            f"curve parameter must lie in [0, 1]; got values in "
            f"[{values.min():g}, {values.max():g}]"
        )
    return values


def bernstein_basis(order: int, u: ArrayLike) -> NDArray[np.float64]:
    """Return the Bernstein basis ``C(n, i) u^i (1 - u)^(n - i)``, shape ``u.shape + (n + 1,)``.

    At ``u = 0`` and ``u = 1`` the basis is exactly ``e_0`` and ``e_n`` (``0.0 ** 0 == 1``), so a
    curve starts and ends exactly on its first and last control points.
    """
    if int(order) != order or order < 0:
        raise ConfigError(f"Bezier order must be a non-negative integer; got {order!r}")
    return _basis(int(order), _params(u))


@functools.cache
def _exponents(order: int) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """``i``, ``order - i`` and ``C(order, i)`` as float arrays, once per order (scipy's comb is
    a ufunc call with argument handling: 3 us a call)."""
    i = np.arange(order + 1, dtype=np.float64)
    for array in (i, order - i, coefficients := comb(order, i, exact=False)):
        array.flags.writeable = False
    return i, order - i, coefficients


def _basis(order: int, u: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`bernstein_basis` of checked parameters (same operations, no checks)."""
    i, rest, coefficients = _exponents(order)
    values = u[..., None]
    return coefficients * np.power(values, i) * np.power(1.0 - values, rest)


@functools.cache
def _grid_basis(order: int, n_samples: int) -> NDArray[np.float64]:
    """The Bernstein basis at ``np.linspace(0, 1, n_samples)``, ``(n_samples, order + 1)``,
    computed once per (order, samples) and read-only. A trajectory evaluates its curve on the
    same grids every time (the arc-length table, the table check): 513 powers per control
    point, 78 us a call, now a cached matrix (the same numbers, so the same curve)."""
    basis = _basis(order, np.linspace(0.0, 1.0, n_samples))
    basis.flags.writeable = False
    return basis


def _controls(control_points: ArrayLike) -> NDArray[np.float64]:
    points = as_array("control points", control_points, (None, None))
    if points.shape[0] < 2:
        raise ConfigError(f"a Bezier curve needs at least 2 control points; got {points.shape[0]}")
    return points


def bezier(control_points: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
    """Evaluate Eq. 5.1, ``p(u) = sum_i C(n, i) u^i (1 - u)^(n - i) C_i``.

    Args:
        control_points: ``(n + 1, d)`` control points ``C_0 .. C_n`` (m, any frame).
        u: curve parameter(s) in [0, 1], any shape.

    Returns:
        Points of shape ``u.shape + (d,)``, in the control points' frame.
    """
    points = _controls(control_points)
    return bernstein_basis(points.shape[0] - 1, u) @ points


def bezier_derivative(control_points: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
    """Return ``dp/du`` (m per unit parameter) of the curve of :func:`bezier`, same shape."""
    points = _controls(control_points)
    order = points.shape[0] - 1
    hodograph = order * np.diff(points, axis=0)
    return bernstein_basis(order - 1, u) @ hodograph


def arc_length_table(
    control_points: ArrayLike, n_samples: int = 513
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Return ``(u, s)``: parameters and the cumulative chord length (m) at them.

    ``u`` holds ``n_samples`` evenly spaced values in [0, 1]; ``s[0] == 0`` and ``s[-1]`` is
    the curve's length (chord approximation; error falls with ``n_samples**-2``).
    """
    if n_samples < 2:
        raise ConfigError(f"n_samples must be at least 2; got {n_samples!r}")
    points = _controls(control_points)
    return _arc_length_table(points, int(n_samples))


def _arc_length_table(
    points: NDArray[np.float64], n_samples: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """:func:`arc_length_table` of checked control points, on the cached grid basis."""
    u = np.linspace(0.0, 1.0, n_samples)
    curve = _grid_basis(points.shape[0] - 1, n_samples) @ points
    steps = np.linalg.norm(np.diff(curve, axis=0), axis=1)
    return u, np.concatenate([[0.0], np.cumsum(steps)])


def random_control_points(
    start: ArrayLike,
    goal: ArrayLike,
    n_intermediate: int,
    spread: float,
    rng: np.random.Generator,
    *,
    approach_axis: ArrayLike | None = None,
    approach_length: float = 0.0,
) -> NDArray[np.float64]:
    """Return control points from ``start`` to ``goal`` with random intermediate ones.

    The intermediate points sit at evenly spaced fractions of the straight segment plus
    isotropic normal offsets of standard deviation ``spread * |goal - start|`` (m). With
    ``approach_length > 0`` one more point is put at ``goal - approach_length * approach_axis``
    so the curve arrives along ``approach_axis`` (its end tangent is parallel to it).

    Args:
        start: start position (m), shape ``(3,)``, world frame.
        goal: goal position (m), shape ``(3,)``, world frame.
        n_intermediate: number of random intermediate points (>= 0).
        spread: offset standard deviation as a fraction of the start-goal distance (>= 0).
        rng: the generator every draw comes from.
        approach_axis: unit direction (world) the curve arrives along; needed with
            ``approach_length > 0``.
        approach_length: distance (m) of the approach point behind the goal.

    Returns:
        ``(n_intermediate + 2 [+ 1], 3)`` control points, first ``start``, last ``goal``.
    """
    p0 = as_array("start position", start, (3,))
    p1 = as_array("goal position", goal, (3,))
    if int(n_intermediate) != n_intermediate or n_intermediate < 0:
        raise ConfigError(f"n_intermediate must be a non-negative integer; got {n_intermediate!r}")
    if not np.isfinite(spread) or spread < 0.0:
        raise ConfigError(f"spread must be finite and non-negative; got {spread!r}")
    axis = None
    if approach_length > 0.0:
        if approach_axis is None:
            raise ConfigError("approach_axis is required when approach_length > 0")
        axis = as_array("approach axis", approach_axis, (3,))
    return _random_control_points(p0, p1, int(n_intermediate), spread, rng, axis, approach_length)


def _random_control_points(
    p0: NDArray[np.float64],
    p1: NDArray[np.float64],
    n_intermediate: int,
    spread: float,
    rng: np.random.Generator,
    approach_axis: NDArray[np.float64] | None,
    approach_length: float,
) -> NDArray[np.float64]:
    """:func:`random_control_points` of checked arguments (the same operations and draws,
    without the checks: 38 us -> 22 us a call)."""
    distance = float(np.linalg.norm(p1 - p0))
    fractions = np.arange(1, n_intermediate + 1) / (n_intermediate + 1)
    middle = p0 + fractions[:, None] * (p1 - p0)
    middle = middle + rng.normal(0.0, spread * distance, size=(n_intermediate, 3))
    parts = [p0[None], middle]
    if approach_length > 0.0:
        assert approach_axis is not None  # checked by the caller
        axis = approach_axis / np.linalg.norm(approach_axis)
        parts.append((p1 - approach_length * axis)[None])
    parts.append(p1[None])
    return np.concatenate(parts, axis=0)
