"""Mia hand motor units <-> joint radians through the published transmissions.

The Mia firmware speaks integer *motor units*: positions in [0, 255] for the thumb and MRL motors
and a signed [-255, 255] for the index motor; speeds in [-90, 90]. Arrays here are ordered
``(thumb, mrl, index)`` along their last axis (:data:`MOTOR_NAMES`). Joint angles are the URDF's
``j_thumb_fle``, ``j_mrl_fle`` and ``j_index_fle`` (rad); joint speeds in rad/s.

Sources (cited per constant): Prensilia ``mia_hand_ros_pkgs`` (BSD),
``mia_hand_ros_control/src/mia_{mrl,thfle,index}_transmission.cpp``, and ``docs/MIA_HAND.md``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array, check_choice
from prosthesis_grasp.errors import ConfigError

__all__ = [
    "JOINT_LIMITS_RAD",
    "MAX_SPEED_UNITS",
    "MOTOR_IDS",
    "MOTOR_NAMES",
    "POSITION_LIMITS_UNITS",
    "UNITS_PER_S_PER_SPEED",
    "motor_index",
    "rad_s_to_speed_units",
    "rad_to_units",
    "speed_units_to_rad_s",
    "units_to_rad",
]

#: Motor names in array order; the firmware's motor ids are 1, 2, 3 in this order
#: (docs/MIA_HAND.md).
MOTOR_NAMES: tuple[str, str, str] = ("thumb", "mrl", "index")
#: Serial protocol motor id of each motor (docs/MIA_HAND.md: 1 thumb, 2 MRL, 3 index).
MOTOR_IDS: dict[str, int] = {"thumb": 1, "mrl": 2, "index": 3}

#: Position command range per motor, motor units, rows (thumb, mrl, index) x (low, high)
#: (docs/MIA_HAND.md: [-255, 255] for the index, [0, 255] for the others).
POSITION_LIMITS_UNITS: NDArray[np.float64] = np.array([[0.0, 255.0], [0.0, 255.0], [-255.0, 255.0]])
#: Largest speed command magnitude, motor speed units (docs/MIA_HAND.md: |v| <= 90).
MAX_SPEED_UNITS = 90
#: Joint ranges, rad: j_thumb_fle 0..1.1345, j_mrl_fle 0..1.39626, j_index_fle -1.4..1.4
#: (reference URDF, docs/MIA_HAND.md table).
JOINT_LIMITS_RAD: NDArray[np.float64] = np.array([[0.0, 1.1345], [0.0, 1.39626], [-1.4, 1.4]])

# Motor shaft speed per speed unit, rad/s (mia_*_transmission.cpp: omega_m = 65.4167 * spe).
_MOTOR_RAD_S_PER_SPEED = 65.4167
# Motor shaft angle per position unit, rad: MRL 7.0074 (mia_mrl_transmission.cpp), thumb 11.3895
# (mia_thfle_transmission.cpp), index 8.673 with an offset of 580.8284 rad
# (mia_index_transmission.cpp, h_i: mu = -8.673 * pos + 580.8284).
_MOTOR_RAD_PER_UNIT = np.array([11.3895, 7.0074, 8.673])
# Gear reductions: thumb 2560, MRL 1280, index 1280 (64 * 20) (same files).
_REDUCTION = np.array([2560.0, 1280.0, 1280.0])
_INDEX_MU_SCALE = -8.673
_INDEX_MU_OFFSET = 580.8284

#: Position units per second per speed unit, (thumb, mrl, index): 65.4167 / motor rad per unit.
#: At speed 90: thumb 517, MRL 840, index 679 units/s, i.e. a 255-unit closure in about 0.5 s,
#: 0.3 s and 0.38 s (docs/MIA_HAND.md: "roughly 0.3 s and 0.5 s").
UNITS_PER_S_PER_SPEED: NDArray[np.float64] = _MOTOR_RAD_S_PER_SPEED / _MOTOR_RAD_PER_UNIT

# Index transmission: the distal angle delta = f(alpha) of the pulley angle alpha = mu / 1280 is
# published as 12 linear segments ending at these alpha values (rad), delta = scale * alpha +
# offset (mia_index_transmission.cpp, x_intervals_f, f_scale, f_offset).
_F_BOUNDS = np.array([-0.85, -0.60, -0.28, -0.09, 0.04, 0.17, 0.58, 0.88, 1.16, 1.49, 1.88, 2.20])
_F_SCALE = np.array(
    [
        -0.782148766201303,
        -1.03058374167863,
        -1.22368755900872,
        -1.16847142154607,
        -0.911231289024396,
        -0.601663029243979,
        -0.197880519756952,
        -0.520051295462516,
        -0.719741468813803,
        -0.839379324439599,
        -0.942927436665641,
        -1.08442452979925,
    ]
)
_F_OFFSET = np.array(
    [
        0.439866538741061,
        0.227645536860170,
        0.111052936781279,
        0.126181750141350,
        0.150182742690696,
        0.138771586278833,
        0.0711398396794130,
        0.256841159134046,
        0.431658128795775,
        0.569988622722396,
        0.723948798521761,
        0.989586451199345,
    ]
)


def _index_knots() -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Return (motor units, rad) knots of the index map, increasing in both.

    The published segments meet within 1.1e-3 rad; each interior knot takes the mean of the two
    segments there, so the forward and inverse maps are exact inverses of one another (one
    piecewise-linear curve) instead of two separately fitted tables.
    """
    units_ends = np.array([255.0, -255.0])
    alpha_ends = (_INDEX_MU_SCALE * units_ends + _INDEX_MU_OFFSET) / 1280.0
    interior = _F_BOUNDS[:-1]
    left = _F_SCALE[:-1] * interior + _F_OFFSET[:-1]
    right = _F_SCALE[1:] * interior + _F_OFFSET[1:]
    alphas = np.concatenate([[alpha_ends[0]], interior, [alpha_ends[1]]])
    deltas = np.concatenate(
        [
            [_F_SCALE[0] * alpha_ends[0] + _F_OFFSET[0]],
            0.5 * (left + right),
            [_F_SCALE[-1] * alpha_ends[1] + _F_OFFSET[-1]],
        ]
    )
    units = (alphas * 1280.0 - _INDEX_MU_OFFSET) / _INDEX_MU_SCALE
    order = np.argsort(units)
    return units[order], deltas[order]


_INDEX_UNITS, _INDEX_RAD = _index_knots()
# Joint rad per position unit on each index segment (for speeds).
_INDEX_SLOPE = np.diff(_INDEX_RAD) / np.diff(_INDEX_UNITS)


def motor_index(motor: str) -> int:
    """Return the array position (0, 1, 2) of a motor name.

    Raises:
        UnknownNameError: the name is not one of ``thumb``, ``mrl``, ``index``.
    """
    check_choice("motor", motor, MOTOR_NAMES)
    return MOTOR_NAMES.index(motor)


def _as_motor_array(name: str, value: ArrayLike) -> NDArray[np.float64]:
    array = as_array(name, value)
    if array.shape[-1:] != (3,):
        raise ConfigError(
            f"{name} must have shape (..., 3) ordered (thumb, mrl, index); got shape {array.shape}"
        )
    return array


def units_to_rad(units: ArrayLike) -> NDArray[np.float64]:
    """Return joint angles (rad) of motor positions (motor units, shape ``(..., 3)``).

    Thumb and MRL are linear (angle = motor rad per unit * pos / reduction); the index follows the
    published piecewise-linear map. Values outside the command range are extrapolated linearly
    for thumb and MRL and held at the end knots for the index.
    """
    u = _as_motor_array("motor positions", units)
    rad = u * (_MOTOR_RAD_PER_UNIT / _REDUCTION)
    rad[..., 2] = np.interp(u[..., 2], _INDEX_UNITS, _INDEX_RAD)
    return rad


def rad_to_units(rad: ArrayLike) -> NDArray[np.float64]:
    """Return motor positions (motor units, float, not rounded) of joint angles (rad).

    The exact inverse of :func:`units_to_rad` inside the command range; the index angle is held
    to the map's ends (-1.375 .. 1.436 rad at -255 .. 255 units).
    """
    q = _as_motor_array("joint angles", rad)
    units = q * (_REDUCTION / _MOTOR_RAD_PER_UNIT)
    units[..., 2] = np.interp(q[..., 2], _INDEX_RAD, _INDEX_UNITS)
    return units


def _rad_per_unit(units: NDArray[np.float64]) -> NDArray[np.float64]:
    """Joint rad per motor unit at the given positions, shape like ``units``."""
    slope = np.broadcast_to(_MOTOR_RAD_PER_UNIT / _REDUCTION, units.shape).copy()
    segment = np.clip(np.searchsorted(_INDEX_UNITS, units[..., 2]) - 1, 0, _INDEX_SLOPE.size - 1)
    slope[..., 2] = _INDEX_SLOPE[segment]
    return slope


def speed_units_to_rad_s(speed: ArrayLike, units: ArrayLike) -> NDArray[np.float64]:
    """Return joint speeds (rad/s) of motor speeds (speed units) at motor positions (units).

    joint speed = 65.4167 * spe / reduction for thumb and MRL (about 2.3 and 4.6 rad/s at 90);
    the index adds the local slope of its non-linear map, so its speed depends on position.
    """
    spe = _as_motor_array("motor speeds", speed)
    pos = _as_motor_array("motor positions", units)
    return spe * UNITS_PER_S_PER_SPEED * _rad_per_unit(np.broadcast_to(pos, spe.shape))


def rad_s_to_speed_units(omega: ArrayLike, units: ArrayLike) -> NDArray[np.float64]:
    """Return motor speeds (speed units, float, not rounded or clamped) of joint speeds (rad/s)
    at motor positions (units); the inverse of :func:`speed_units_to_rad_s`."""
    w = _as_motor_array("joint speeds", omega)
    pos = _as_motor_array("motor positions", units)
    return w / (UNITS_PER_S_PER_SPEED * _rad_per_unit(np.broadcast_to(pos, w.shape)))
