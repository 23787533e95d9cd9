"""Timing profiles along a path: constant speed and minimum jerk (Flash and Hogan 1985)."""

from __future__ import annotations

from typing import overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array, check_choice
from prosthesis_grasp.trajectories.config import PROFILES

__all__ = ["PEAK_SPEED_FACTOR", "minimum_jerk", "peak_speed", "phase", "phase_rate"]

#: Peak of ds/dtau of the minimum-jerk phase 10 tau^3 - 15 tau^4 + 6 tau^5, reached at
#: tau = 1/2: 30/16 = 1.875 (Flash and Hogan 1985, J Neurosci 5(7):1688-1703).
PEAK_SPEED_FACTOR = {"constant": 1.0, "minimum_jerk": 1.875}


def _tau(tau: ArrayLike) -> NDArray[np.float64]:
    # Normalised time outside [0, 1] holds the end values (before start, after arrival).
    return np.clip(as_array("normalised time", tau), 0.0, 1.0)


@overload
def minimum_jerk(tau: float) -> float: ...
@overload
def minimum_jerk(tau: ArrayLike) -> NDArray[np.float64]: ...


def minimum_jerk(tau: ArrayLike) -> float | NDArray[np.float64]:
    """Return the minimum-jerk path fraction ``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5``.

    The point-to-point profile of Flash and Hogan (1985, J Neurosci 5(7):1688-1703): ``s`` rises
    from 0 at ``tau = 0`` to 1 at ``tau = 1`` with zero speed and zero acceleration at both ends
    and a bell-shaped speed peaking at ``tau = 1/2`` (:data:`PEAK_SPEED_FACTOR`). A move from
    ``a`` to ``b`` over ``T`` seconds is ``a + (b - a) * minimum_jerk(t / T)``.

    Args:
        tau: normalised time(s) ``t / T``, a number or an array of any shape; values outside
            [0, 1] are clipped (the move holds its start before 0 and its end after 1).

    Returns:
        A float for a number ``tau`` (Python or numpy scalar), else an array of its shape.

    Raises:
        ConfigError: ``tau`` is not numeric or not finite.
    """
    s = _minimum_jerk(_tau(tau))
    return float(s) if isinstance(tau, int | float | np.number) else s


def _minimum_jerk(x: NDArray[np.float64]) -> NDArray[np.float64]:
    # Horner form of 10 x^3 - 15 x^4 + 6 x^5.
    return x**3 * (10.0 + x * (-15.0 + 6.0 * x))


def phase(profile: str, tau: ArrayLike) -> NDArray[np.float64]:
    """Return the path fraction ``s(tau)`` in [0, 1] at normalised time(s) ``tau = t / T``.

    ``"constant"``: ``s = tau``. ``"minimum_jerk"``: ``s = 10 tau^3 - 15 tau^4 + 6 tau^5``,
    the minimum-jerk point-to-point profile of Flash and Hogan (1985), whose speed is bell
    shaped and zero (with zero acceleration) at both ends. ``tau`` is clipped to [0, 1].
    """
    check_choice("profile", profile, PROFILES)
    x = _tau(tau)
    if profile == "constant":
        return x
    return _minimum_jerk(x)


def phase_rate(profile: str, tau: ArrayLike) -> NDArray[np.float64]:
    """Return ``ds/dtau`` at normalised time(s) ``tau`` (multiply by ``1 / T`` for 1/s).

    ``"minimum_jerk"``: ``30 tau^2 (1 - tau)^2``, exactly zero at ``tau = 0`` and ``1``.
    ``"constant"``: 1 inside [0, 1]. Both are 0 outside [0, 1].
    """
    check_choice("profile", profile, PROFILES)
    raw = as_array("normalised time", tau)
    x = np.clip(raw, 0.0, 1.0)
    inside = (raw >= 0.0) & (raw <= 1.0)
    rate = np.ones_like(x) if profile == "constant" else 30.0 * x**2 * (1.0 - x) ** 2
    return np.where(inside, rate, 0.0)


def _phase_and_rate(
    profile: str, tau: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """:func:`phase` and :func:`phase_rate` of a checked profile and float times, with the
    same operations and without the checks (the trajectory sampler's inner calls, three
    segments a trajectory: 15 us -> 7 us a segment)."""
    x = np.clip(tau, 0.0, 1.0)
    inside = (tau >= 0.0) & (tau <= 1.0)
    if profile == "constant":
        return x, np.where(inside, np.ones_like(x), 0.0)
    return _minimum_jerk(x), np.where(inside, 30.0 * x**2 * (1.0 - x) ** 2, 0.0)


def peak_speed(profile: str, length: float, duration: float) -> float:
    """Return the peak speed (m/s) of a path of ``length`` (m) covered in ``duration`` (s)."""
    check_choice("profile", profile, PROFILES)
    return PEAK_SPEED_FACTOR[profile] * float(length) / float(duration)
