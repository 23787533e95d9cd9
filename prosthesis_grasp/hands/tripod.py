"""A one-motor, three-digit prosthetic hand defined only through HandSpec.

It exists to show that nothing downstream assumes the Mia (seed 004, requirement 1(c)): one motor
closes thumb, index and middle together, as in classic single-DOF myoelectric hands (thumb,
index and middle driven, ring and little absent). It is an illustrative design, not a product:
dimensions are those of a medium adult hand and are assumptions; the closing time sits inside the
0.37-1 s range of commercial prosthetic hands (PMC4663252, Table 1).
"""

from __future__ import annotations

from functools import cache

import numpy as np
import trimesh

from prosthesis_grasp.hands.spec import (
    Coupling,
    GeomSpec,
    HandSpec,
    Inertia6,
    Inertial,
    JointSpec,
    LinkSpec,
    MotorSpec,
    Mount,
    SiteSpec,
)
from prosthesis_grasp.transforms import Pose, quat_from_rpy

__all__ = ["tripod_hand"]

#: Full closure 1.1 rad in 0.5 s (inside the 0.37-1 s of PMC4663252 Table 1): 2.2 rad/s.
_CLOSE_RANGE = 1.1  # rad
_SPEED = _CLOSE_RANGE / 0.5  # rad/s
_FINGER_LENGTH = 0.075  # m, assumed (medium adult index finger is about 75 mm)
_FINGER_RADIUS = 0.009  # m, assumed
_THUMB_LENGTH = 0.06  # m, assumed
_EFFORT = 2.0  # N m per driven joint, assumed (about 30 N at the fingertip)


def _box_inertia(mass: float, size: tuple[float, float, float]) -> Inertia6:
    x, y, z = (2 * s for s in size)
    return (
        mass * (y * y + z * z) / 12,
        mass * (x * x + z * z) / 12,
        mass * (x * x + y * y) / 12,
        0.0,
        0.0,
        0.0,
    )


def _rod_inertia(mass: float, length: float, radius: float) -> Inertia6:
    # A solid rod along its local y axis, about its centre.
    axial = 0.5 * mass * radius**2
    transverse = mass * (3 * radius**2 + length**2) / 12
    return (transverse, axial, transverse, 0.0, 0.0, 0.0)


def _digit(
    name: str,
    parent: str,
    pos: tuple[float, float, float],
    rpy: tuple[float, ...],
    length: float,
    mass: float,
    flex_axis: float = 1.0,
) -> LinkSpec:
    # Capsule along the link's +y; the joint turns about local +x (fingers: flexion towards the
    # palmar side +z) or -x (the thumb, which swings back towards the fingertips).
    capsule_pose = Pose((0.0, length / 2, 0.0), quat_from_rpy((np.pi / 2, 0.0, 0.0)))
    half = length / 2 - _FINGER_RADIUS
    return LinkSpec(
        name,
        parent,
        Pose(pos, quat_from_rpy(rpy)),
        JointSpec(
            f"j_{name}", (flex_axis, 0.0, 0.0), (0.0, _CLOSE_RANGE), 0.05, 1e-4, _EFFORT, _SPEED
        ),
        Inertial(mass, (0.0, length / 2, 0.0), _rod_inertia(mass, length, _FINGER_RADIUS)),
        (
            GeomSpec(
                f"{name}_visual", "mesh", (), mesh=name, role="visual", rgba=(0.85, 0.75, 0.65, 1.0)
            ),
            GeomSpec(f"{name}_collision", "capsule", (_FINGER_RADIUS, half), capsule_pose),
        ),
    )


def _capsule_mesh(length: float) -> tuple[np.ndarray, np.ndarray]:
    mesh = trimesh.creation.capsule(height=length - 2 * _FINGER_RADIUS, radius=_FINGER_RADIUS)
    mesh.apply_transform(Pose((0.0, length / 2, 0.0), quat_from_rpy((np.pi / 2, 0, 0))).matrix())
    return np.asarray(mesh.vertices), np.asarray(mesh.faces, dtype=np.int64)


@cache
def tripod_hand() -> HandSpec:
    """The one-motor tripod hand (right side)."""
    palm_half = (0.04, 0.05, 0.015)
    palm_mesh = trimesh.creation.box(extents=[2 * s for s in palm_half])
    palm_mesh.apply_translation((0.0, 0.05, 0.0))
    links = (
        LinkSpec(
            "palm",
            None,
            Pose(),
            None,
            # 0.35 kg: assumed, light end of commercial hands.
            Inertial(0.35, (0.0, 0.05, 0.0), _box_inertia(0.35, palm_half)),
            (
                GeomSpec(
                    "palm_visual",
                    "mesh",
                    (),
                    mesh="palm",
                    role="visual",
                    rgba=(0.85, 0.75, 0.65, 1.0),
                ),
                GeomSpec("palm_collision", "box", palm_half, Pose((0.0, 0.05, 0.0))),
            ),
        ),
        _digit("index", "palm", (0.02, 0.1, 0.0), (0.0, 0.0, 0.0), _FINGER_LENGTH, 0.03),
        _digit("middle", "palm", (-0.01, 0.1, 0.0), (0.0, 0.0, 0.0), _FINGER_LENGTH, 0.03),
        # The thumb sits on the palmar side, pointing towards the fingers' tips when closed.
        _digit(
            "thumb",
            "palm",
            (0.03, 0.035, 0.02),
            (np.pi / 3, 0.0, 0.3),
            _THUMB_LENGTH,
            0.03,
            flex_axis=-1.0,
        ),
    )
    return HandSpec(
        name="tripod_right",
        side="right",
        links=links,
        motors=(MotorSpec("grasp", (0.0, _CLOSE_RANGE), _SPEED, 1.0, "index"),),
        couplings=(
            Coupling("j_index", "grasp"),
            Coupling("j_middle", "grasp", mechanism="mimic", mimic_of="j_index"),
            Coupling("j_thumb", "grasp", gain=0.8),
        ),
        presets={"open": {"grasp": 0.0}, "tripod": {"grasp": 0.9}},
        tip_sites=(
            SiteSpec("index_tip", "index", Pose((0.0, _FINGER_LENGTH - _FINGER_RADIUS, 0.0))),
            SiteSpec("middle_tip", "middle", Pose((0.0, _FINGER_LENGTH - _FINGER_RADIUS, 0.0))),
            SiteSpec("thumb_tip", "thumb", Pose((0.0, _THUMB_LENGTH - _FINGER_RADIUS, 0.0))),
        ),
        grasp_site=SiteSpec("grasp_site", "palm", Pose((0.0, 0.07, 0.015), (0.0, 0.0, 0.0, 1.0))),
        mounts={
            "wrist_camera": Mount(
                "palm", Pose((0.0, 0.0, -0.04), quat_from_rpy((np.pi / 2, 0.0, np.pi)))
            )
        },
        finger_links={"thumb": ("thumb",), "index": ("index", "middle")},
        contact_excludes=(
            ("palm", "index"),
            ("palm", "middle"),
            ("palm", "thumb"),
            ("index", "middle"),
        ),
        meshes={
            "palm": (np.asarray(palm_mesh.vertices), np.asarray(palm_mesh.faces, dtype=np.int64)),
            "index": _capsule_mesh(_FINGER_LENGTH),
            "middle": _capsule_mesh(_FINGER_LENGTH),
            "thumb": _capsule_mesh(_THUMB_LENGTH),
        },
        max_aperture=0.105,  # thumb to index tip surfaces when open (124.5 mm - 2 radii)
        sources="Illustrative design; closing time inside PMC4663252 Table 1's range.",
    )
