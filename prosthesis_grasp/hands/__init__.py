"""Hands: HandSpec (any hand), the Mia right and left hands, a tripod hand, URDF import, MJCF.

Quick use::

    from prosthesis_grasp.hands import get_hand, MotorModel, hand_scene
    spec = get_hand("mia_right")
    scene = hand_scene(spec)          # free-floating hand behind a mocap weld
    model = scene.compile()
    motors = MotorModel(spec)
    motors.set_preset("cylindrical")  # then each step: motors.step(dt); data.ctrl[:] = ...
"""

from __future__ import annotations

from collections.abc import Callable

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp.hands.mia import mia_left, mia_right
from prosthesis_grasp.hands.mjcf import HandMJCF, build_mjcf, build_xml
from prosthesis_grasp.hands.motors import MotorModel
from prosthesis_grasp.hands.scene import HandScene, hand_scene
from prosthesis_grasp.hands.spec import (
    Coupling,
    GeomSpec,
    HandSpec,
    Inertial,
    JointSpec,
    LinkSpec,
    MotorSpec,
    Mount,
    SiteSpec,
)
from prosthesis_grasp.hands.tripod import tripod_hand
from prosthesis_grasp.hands.urdf import from_urdf

__all__ = [
    "HANDS",
    "Coupling",
    "GeomSpec",
    "HandMJCF",
    "HandScene",
    "HandSpec",
    "Inertial",
    "JointSpec",
    "LinkSpec",
    "MotorModel",
    "MotorSpec",
    "Mount",
    "SiteSpec",
    "build_mjcf",
    "build_xml",
    "from_urdf",
    "get_hand",
    "hand_scene",
    "mia_left",
    "mia_right",
    "tripod_hand",
]

#: The hands shipped with the library, by name.
HANDS: dict[str, Callable[[], HandSpec]] = {
    "mia_right": mia_right,
    "mia_left": mia_left,
    "tripod_right": tripod_hand,
}


def get_hand(name: str) -> HandSpec:
    """A shipped hand by name (``mia_right``, ``mia_left``, ``tripod_right``).

    Raises:
        UnknownNameError: listing the hands that exist.
    """
    check_choice("hand", name, HANDS)
    return HANDS[name]()
