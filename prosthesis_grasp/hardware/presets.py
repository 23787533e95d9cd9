"""Preset grasp poses in firmware motor units, read from the hand spec (the single source).

The Mia firmware runs five preset grasps (``@C``, ``@L``, ``@P``, ``@S``, ``@T``; docs/MIA_HAND.md);
Prensilia does not publish their motor references. The project's closed poses live in the
hand spec (``prosthesis_grasp.hands.get_hand("mia_right").presets``, motor angles in rad); this
module converts them once through the published transmissions
(:func:`~prosthesis_grasp.hardware.transmission.rad_to_units`) to integer motor units, so the
simulated firmware, the scripted policies and the MuJoCo model all close to the same pose.
The firmware's units carry no hand side: the right and left Mia share their presets, and
:func:`preset_units` checks that they do.
"""

from __future__ import annotations

from functools import cache

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice, check_range
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hardware.serial_protocol import GRASP_CODES
from prosthesis_grasp.hardware.transmission import MOTOR_NAMES, rad_to_units

__all__ = ["GRASP_ACTIONS", "open_pose_units", "preset_targets", "preset_units"]

#: Actions of a preset grasp command (docs/MIA_HAND.md: close, open, partial with a percentage).
GRASP_ACTIONS: tuple[str, ...] = ("close", "open", "partial")


@cache
def _table() -> dict[str, tuple[float, float, float]]:
    from prosthesis_grasp.hands import get_hand

    right, left = get_hand("mia_right").presets, get_hand("mia_left").presets
    if dict(right) != dict(left):
        raise ConfigError(
            "the firmware's presets are side-free, but the mia_right and mia_left hand specs "
            f"differ: {dict(right)} vs {dict(left)}"
        )
    names = ("open", *GRASP_CODES)
    missing = [n for n in names if n not in right]
    if missing:
        raise ConfigError(
            f"the hand spec lacks the firmware presets {missing}; it has {sorted(right)}"
        )
    table = {}
    for name in names:
        rad = np.array([right[name][m] for m in MOTOR_NAMES], float)
        units = np.rint(rad_to_units(rad))
        table[name] = (float(units[0]), float(units[1]), float(units[2]))
    return table


def preset_units(grasp: str) -> NDArray[np.float64]:
    """Return the closed pose of a preset grasp (or ``open``), motor units (thumb, mrl, index).

    Raises:
        UnknownNameError: not ``open`` or one of the five presets.
    """
    table = _table()
    check_choice("preset", grasp, tuple(table))
    return np.array(table[grasp], float)


def open_pose_units() -> NDArray[np.float64]:
    """Return the open pose, motor units (the spec's ``open``: index 0 rad is 14 units)."""
    return preset_units("open")


def preset_targets(grasp: str, action: str, percent: int = 100) -> NDArray[np.float64]:
    """Return the motor targets (units) of a preset grasp command: the closed pose (``close``),
    the open pose (``open``) or ``percent`` (0-100) of the way from open to closed
    (``partial``), rounded to whole units.

    Raises:
        UnknownNameError: an unknown grasp or action.
        ConfigError: ``percent`` outside [0, 100].
    """
    check_choice("grasp", grasp, GRASP_CODES)
    check_choice("grasp action", action, GRASP_ACTIONS)
    check_range("percent", percent, 0.0, 100.0, unit="%")
    closed = preset_units(grasp)
    opened = open_pose_units()
    fraction = {"close": 1.0, "open": 0.0}.get(action, percent / 100.0)
    return np.rint(opened + fraction * (closed - opened))
