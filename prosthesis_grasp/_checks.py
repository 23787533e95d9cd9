"""Argument checks shared by every module, with messages in the library's one format.

Each check returns the validated value as a new ``numpy`` array (callers keep a copy, never the
caller's buffer) and raises :class:`~prosthesis_grasp.errors.ConfigError` saying what was wrong,
the value given and what is accepted.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp.errors import ConfigError, UnknownNameError

__all__ = ["as_array", "check_choice", "check_positive", "check_range"]

T = TypeVar("T")


def as_array(
    name: str,
    value: ArrayLike,
    shape: Sequence[int | None] | None = None,
    *,
    finite: bool = True,
    dtype: type = np.float64,
) -> NDArray[np.float64]:
    """Return ``value`` as a new float array, checking its shape and finiteness.

    Args:
        name: what the value is, for the message (``"motor command"``).
        value: anything ``numpy`` turns into an array.
        shape: the expected shape; ``None`` entries match any length.
        finite: reject NaN and infinity.
        dtype: the array's dtype.

    Raises:
        ConfigError: the value is not numeric, has the wrong shape, or is not finite.
    """
    try:
        array: NDArray[Any] = np.array(value, dtype=dtype, copy=True)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{name} must be numeric; got {value!r}") from exc
    if shape is not None:
        expected = tuple(shape)
        ok = array.ndim == len(expected) and all(
            e is None or e == g for e, g in zip(expected, array.shape, strict=True)
        )
        if not ok:
            shown = tuple("N" if e is None else e for e in expected)
            raise ConfigError(f"{name} must have shape {shown}; got shape {array.shape}")
    if finite and not np.all(np.isfinite(array)):
        raise ConfigError(f"{name} must be finite; got {array.tolist()}")
    return array


def _as_float(name: str, value: Any) -> float:
    """``float(value)``, or a ConfigError naming the value when it is not a number."""
    try:
        return float(value)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{name} must be a number; got {value!r}") from exc


def check_range(name: str, value: float, low: float, high: float, *, unit: str = "") -> float:
    """Return ``value`` as a float after checking ``low <= value <= high``.

    Raises:
        ConfigError: the value is not a number, not finite, or lies outside the closed range.
    """
    value = _as_float(name, value)
    suffix = f" {unit}" if unit else ""
    if not np.isfinite(value) or not low <= value <= high:
        raise ConfigError(f"{name} must lie in [{low:g}, {high:g}]{suffix}; got {value!r}{suffix}")
    return value


def check_positive(name: str, value: float, *, unit: str = "", allow_zero: bool = False) -> float:
    """Return ``value`` as a float after checking that it is finite and positive.

    Raises:
        ConfigError: the value is not a number, not finite, or negative (or zero unless
            ``allow_zero``).
    """
    value = _as_float(name, value)
    suffix = f" {unit}" if unit else ""
    ok = np.isfinite(value) and (value >= 0.0 if allow_zero else value > 0.0)
    if not ok:
        what = "non-negative" if allow_zero else "positive"
        raise ConfigError(f"{name} must be finite and {what}; got {value!r}{suffix}")
    return value


def check_choice(kind: str, name: str, choices: Iterable[T]) -> str:
    """Return ``name`` if it is one of ``choices``.

    Raises:
        UnknownNameError: naming the kind of thing and listing the names that exist.
    """
    names = sorted(str(c) for c in choices)
    if name not in names:
        raise UnknownNameError(f"no {kind} {name!r}; {kind}s are: {', '.join(names)}")
    return name
