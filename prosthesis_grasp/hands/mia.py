"""The Prensilia Mia hand (right and left) as a HandSpec, every figure with its source.

Sources, cited by key next to each figure:

- [URDF] Prensilia's ``mia_hand_description`` v1.0.2, ``urdf/mia_hand.urdf`` (BSD): joint
  origins, axes, ranges, efforts, damping, link inertials, collision primitives. Numbers are
  facts; the project's geometry (visual meshes) is its own, derived below.
- [T4.1] seed 004, Table 4.1: 480 g, 82 x 40 x 190 mm, 70 N grasp force, 3 motors, 5 presets.
- [DRV] Prensilia's public ``mia_hand_driver``, as summarised in ``docs/MIA_HAND.md``: motor
  transmissions (MRL angle = 7.0074 pos / 1280 rad, thumb angle = 11.3895 pos / 2560 rad, index
  with a 1280 reduction; speed = 65.4167 spe / reduction rad/s, spe <= 90), the thumb opposition
  law ``thumb_opp = 0.95238 q_index - 0.0052884`` clamped to the joint range less 0.02 rad.

Frames (palm frame, the URDF's root link): +y runs from the wrist to the fingertips, +z leaves
the palm on the palmar side (the fingers flex towards +z), +x points to the thumb's side.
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
from prosthesis_grasp.transforms import Pose, matrix_to_quat

__all__ = ["MIA_MASS_KG", "mia_left", "mia_right"]

#: Total mass of the hand [T4.1], kg.
MIA_MASS_KG = 0.480

# --------------------------------------------------------------------------------- transmissions
#: Motor speed at the driver's largest speed command: 65.4167 * 90 / reduction rad/s [DRV].
_SPEED_GAIN = 65.4167  # rad/s per speed unit, times the reduction
_MAX_SPEED_UNITS = 90.0  # largest speed command [DRV]
_REDUCTION_MRL = 1280.0  # [DRV]
_REDUCTION_THUMB = 2560.0  # [DRV]
_REDUCTION_INDEX = 1280.0  # [DRV]
MRL_MAX_SPEED = _SPEED_GAIN * _MAX_SPEED_UNITS / _REDUCTION_MRL  # 4.60 rad/s
THUMB_MAX_SPEED = _SPEED_GAIN * _MAX_SPEED_UNITS / _REDUCTION_THUMB  # 2.30 rad/s
INDEX_MAX_SPEED = _SPEED_GAIN * _MAX_SPEED_UNITS / _REDUCTION_INDEX  # 4.60 rad/s
#: Position units per rad: MRL angle = 7.0074 pos / 1280, thumb angle = 11.3895 pos / 2560 [DRV].
#: The driver maps the index through a piecewise-linear table with the MRL's 1280 reduction; the
#: linear MRL factor is used here (its 255 units give 1.396 rad against the URDF's 1.4 rad).
MRL_UNITS_PER_RAD = _REDUCTION_MRL / 7.0074
THUMB_UNITS_PER_RAD = _REDUCTION_THUMB / 11.3895
INDEX_UNITS_PER_RAD = _REDUCTION_MRL / 7.0074
#: Largest position command: [-255, 255] for the index, [0, 255] for the others [DRV].
_FULL_UNITS = 255.0

#: Thumb opposition law [DRV]: thumb_opp = gain * q_index + offset, clamped to the joint range
#: shrunk by a margin at both ends.
THUMB_OPP_GAIN = 0.95238
THUMB_OPP_OFFSET = -0.0052884  # rad
THUMB_OPP_MARGIN = 0.02  # rad

#: Rotor inertia reflected to each joint (kg m^2). Not published; the smallest value for which
#: the stiff position servos integrate stably at the 2 ms step (tests/test_hands.py steps every
#: scene under random commands and fails on any instability warning).
ARMATURE = 1e-4
#: Offsets (m) of the grasp site from the palm face's centre: towards the fingertips (+y) and
#: towards the thumb (+x). See the grasp site below for why.
GRASP_SITE_DISTAL = 0.06
GRASP_SITE_RADIAL = 0.02


def _joint(name: str, lower: float, upper: float, effort: float, velocity: float, damping: float):
    # Every URDF joint turns about its local z axis [URDF].
    return JointSpec(
        name=name,
        axis=(0.0, 0.0, 1.0),
        range=(lower, upper),
        damping=damping,
        armature=ARMATURE,
        effort=effort,
        velocity=velocity,
    )


def _cyl(name: str, xyz, rpy, length: float, radius: float) -> GeomSpec:
    # URDF cylinders give the full length; MJCF wants the half length.
    return GeomSpec(name, "cylinder", (radius, length / 2.0), Pose.from_urdf(xyz, rpy))


def _sphere(name: str, xyz, rpy, radius: float) -> GeomSpec:
    return GeomSpec(name, "sphere", (radius,), Pose.from_urdf(xyz, rpy))


def _box(name: str, xyz, rpy, size) -> GeomSpec:
    # URDF boxes give full extents; MJCF wants half extents.
    return GeomSpec(name, "box", tuple(0.5 * s for s in size), Pose.from_urdf(xyz, rpy))


# Collision primitives, link inertials and joint origins of the reference model [URDF].
# (name, parent, origin xyz, origin rpy, joint or None, inertial, collision geoms)
_PALM_COLLISIONS = (
    _box(
        "palm_collision_0",
        (0.000396326, 0.095129304, -0.021126958),
        (-0.260977566, 0.024364362, 0.046443645),
        (0.072641067, 0.047533765, 0.033261035),
    ),
    _box(
        "palm_collision_1",
        (0.001288421, 0.04622658, -0.005689064),
        (-0.265261889, -0.179528236, 0.101421639),
        (0.062414549, 0.056382477, 0.028578509),
    ),
)


def _links() -> list[LinkSpec]:
    """The kinematic tree of the reference URDF, root first [URDF]."""
    return [
        LinkSpec(
            "palm",
            None,
            Pose(),
            None,
            # Palm inertial [URDF]; its mass is raised below so that the total is 480 g [T4.1].
            Inertial(
                0.273999989,
                (0.00268, 0.067100011, -0.015999995),
                (0.000301, 0.00013, 0.000343, 0.0, 0.0, 0.0),
            ),
            _PALM_COLLISIONS,
        ),
        LinkSpec(
            "index_fle",
            "palm",
            Pose.from_urdf(
                (0.026305504, 0.11021702, -0.021520771), (-0.596919358, 1.415553689, -0.749806523)
            ),
            # The index joint is signed in the URDF (-1.4..1.4); the finger itself flexes by
            # |q| [DRV], so the modelled joint spans 0..1.4 and the sign goes to the thumb.
            _joint("j_index_fle", 0.0, 1.399999976, 1.75, 3.140000105, 0.1),
            # [URDF] gives ixx 1.486e-6, iyy 2e-7, izz 8.31e-7, which breaks the triangle
            # inequality (iyy + izz < ixx) that every rigid body satisfies and MuJoCo enforces.
            # iyy and izz are each raised by half the deficit (2.28e-7) plus 1e-10.
            Inertial(
                0.0113,
                (-0.000420165, 0.007306039, 0.000122778),
                (1.486e-06, 4.2760e-07, 1.0586e-06, 0.0, 0.0, 0.0),
            ),
            (
                _cyl(
                    "index_collision_0",
                    (0.000159719, 0.023606986, 0.001508433),
                    (1.611356378, -1.479902387, -0.009164433),
                    0.016970539,
                    0.007128498,
                ),
            ),
        ),
        LinkSpec(
            "index_sensor",
            "index_fle",
            Pose.from_urdf(
                (-0.000399255, 0.024237007, -0.000183955), (0.000630725, -0.000209123, 0.172082633)
            ),
            None,
            Inertial(
                0.0132,
                (0.000343341, 0.026805416, 0.000475764),
                (4.063e-06, 1.01e-06, 4.81e-06, 9.32e-07, 0.0, -5e-09),
            ),
            (
                _cyl(
                    "index_collision_1",
                    (-0.001899783, 0.0412638, 0.001381427),
                    (1.826135755, -1.502358675, 0.115027599),
                    0.030371133,
                    0.007957385,
                ),
                _cyl(
                    "index_collision_2",
                    (0.00270223, 0.014599754, 0.001277816),
                    (1.307256699, -1.502358675, 0.115027107),
                    0.014262123,
                    0.007128498,
                ),
                _sphere(
                    "index_collision_tip",
                    (-0.010449275, 0.059659205, 0.000670571),
                    (-0.714037061, -1.367512941, 1.09491086),
                    0.006627175,
                ),
            ),
        ),
        LinkSpec(
            "middle_fle",
            "palm",
            Pose.from_urdf(
                (0.00514942, 0.113555029, -0.024345273), (-1.570794106, 1.483529925, -1.570793986)
            ),
            _joint("j_mrl_fle", 0.0, 1.396260023, 1.75, 3.140000105, 0.1),
            Inertial(
                0.0123,
                (-6.3783e-05, 0.006498255, -0.000197619),
                (9.81e-07, 2.03e-07, 9.33e-07, 0.0, 0.0, 0.0),
            ),
            (
                _cyl(
                    "middle_collision_0",
                    (5.4862e-05, 0.02009861, 0.000735957),
                    (1.572342396, -1.570796132, 0.0),
                    0.01782351,
                    0.006834491,
                ),
            ),
        ),
        LinkSpec(
            "middle_sensor",
            "middle_fle",
            Pose.from_urdf((0.000444004, 0.025497464, 5.81e-07), (1.8e-08, 2.07e-07, -3e-08)),
            None,
            Inertial(
                0.0132,
                (-0.003752992, 0.025330022, 7.9151e-05),
                (4.326e-06, 7.47e-07, 4.82e-06, 0.0, 0.0, 0.0),
            ),
            (
                _cyl(
                    "middle_collision_1",
                    (-0.008653791, 0.039425109, 0.000735376),
                    (2.091221809, -1.570796371, 0.0),
                    0.038238756,
                    0.008127632,
                ),
                _cyl(
                    "middle_collision_2",
                    (-0.000414368, 0.010920909, 0.000735376),
                    (1.572342396, -1.570796371, 0.0),
                    0.011829435,
                    0.00683449,
                ),
                _sphere(
                    "middle_collision_tip",
                    (-0.020539736, 0.056403738, 0.000735376),
                    (0.525144994, -1.570796371, 0.0),
                    0.005627529,
                ),
            ),
        ),
        LinkSpec(
            "ring_fle",
            "palm",
            Pose.from_urdf(
                (-0.012250358, 0.112028912, -0.023936352), (1.150808096, 1.681244493, 1.321779966)
            ),
            _joint("j_ring_fle", 0.0, 1.396260023, 1.75, 3.140000105, 0.1),
            Inertial(
                0.0263,
                (-0.001120002, 0.026399991, 0.000203993),
                (1.577e-05, 9.02e-07, 1.61e-05, 0.0, 0.0, 0.0),
            ),
            (
                _cyl(
                    "ring_collision_0",
                    (-0.008521391, 0.063275322, 0.000219088),
                    (2.099160433, -1.578026533, 0.020510485),
                    0.029933617,
                    0.00760354,
                ),
                _cyl(
                    "ring_collision_1",
                    (0.001186912, 0.028925091, 0.000219103),
                    (1.570796132, -1.570796251, 0.0),
                    0.03682825,
                    0.007827824,
                ),
                _sphere(
                    "ring_collision_tip",
                    (-0.018231211, 0.076642096, -0.000189718),
                    (-1.047197104, -1.745329261, 1.570796132),
                    0.004873112,
                ),
            ),
        ),
        LinkSpec(
            "little_fle",
            "palm",
            Pose.from_urdf(
                (-0.027859999, 0.107325219, -0.020605115), (1.278342605, 1.775918841, 1.627186179)
            ),
            _joint("j_little_fle", 0.0, 1.396260023, 1.75, 3.140000105, 0.1),
            Inertial(
                0.0207,
                (-0.00155, 0.020800009, -3.5793e-05),
                (7.686e-06, 6.52e-07, 7.9e-06, 0.0, 0.0, 0.0),
            ),
            (
                _cyl(
                    "little_collision_0",
                    (-0.009071616, 0.052363321, 0.000405859),
                    (2.012047291, -1.547703743, 0.014830198),
                    0.029933602,
                    0.007603541,
                ),
                _cyl(
                    "little_collision_1",
                    (-0.001978738, 0.027301736, -4.4674e-05),
                    (1.639323592, -1.540506959, -0.010816745),
                    0.030442052,
                    0.007827824,
                ),
                _sphere(
                    "little_collision_tip",
                    (-0.016595591, 0.064731956, -0.000363789),
                    (-1.135860085, -1.918640018, 1.561329722),
                    0.00484472,
                ),
            ),
        ),
        LinkSpec(
            "thumb_opp",
            "palm",
            Pose.from_urdf(
                (0.013073999, 0.068108179, -0.001949422), (1.43719089, 0.369162768, 0.318591952)
            ),
            _joint("j_thumb_opp", -0.628318548, 0.0, 3.5, 4.0, 0.2),
            Inertial(
                0.013,
                (0.00026099, 0.007620003, 0.001220003),
                (1.12e-06, 1.2e-07, 1.15e-06, 0.0, 0.0, 0.0),
            ),
            (),
        ),
        LinkSpec(
            "thumb_sensor",
            "thumb_opp",
            Pose.from_urdf((-5.942e-06, 0.008997655, 2.453e-06), (-1.56e-07, 4.8e-08, -6e-08)),
            None,
            Inertial(
                0.000643, (-1.5e-08, -4e-09, -7e-09), (1.5e-08, 8e-09, 1.5e-08, 0.0, 0.0, 0.0)
            ),
            (),
        ),
        LinkSpec(
            "thumb_fle",
            "thumb_sensor",
            Pose.from_urdf(
                (-2.7433e-05, 0.008989773, -1.0513e-05), (-1.570600271, -1.132572651, 1.570515633)
            ),
            _joint("j_thumb_fle", 0.0, 1.134500027, 3.5, 1.570000052, 0.1),
            Inertial(
                0.0592,
                (0.012771527, 0.029501937, 0.000170536),
                (4e-05, 3e-06, 4.1e-05, 1.3e-08, 0.0, 4e-09),
            ),
            (
                _cyl(
                    "thumb_collision_0",
                    (0.015668903, 0.047384609, 0.001403898),
                    (1.470562696, 0.195132345, -0.047180671),
                    0.055018306,
                    0.011694112,
                ),
                _cyl(
                    "thumb_collision_1",
                    (0.014877385, 0.032638103, 0.000324026),
                    (1.543844342, 0.238666207, -0.08005818),
                    0.059818476,
                    0.012714384,
                ),
                _sphere(
                    "thumb_collision_tip",
                    (0.015702197, 0.069963992, -0.00075978),
                    (-0.38282904, 0.583412588, 0.648222327),
                    0.010514782,
                ),
            ),
        ),
    ]


# ------------------------------------------------------------------------ the project's geometry
#: Visual shells are the convex hull of each link's collision primitives, grown by this much (m),
#: so that what the camera sees encloses what collides. The project's own geometry, not
#: Prensilia's meshes.
VISUAL_INFLATION = 0.001
#: The real hand is black with a light thumb cover; the greys are lifted so renders stay legible.
_VISUAL_RGBA = {
    "palm": (0.22, 0.22, 0.24, 1.0),
    "finger": (0.30, 0.30, 0.32, 1.0),
    "thumb": (0.80, 0.80, 0.82, 1.0),
}


def _primitive_points(geom: GeomSpec, inflate: float) -> np.ndarray:
    """Surface points of a collision primitive in its link frame (for the hull)."""
    if geom.kind == "box":
        mesh = trimesh.creation.box(extents=2.0 * np.asarray(geom.size) + 2 * inflate)
    elif geom.kind == "sphere":
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=geom.size[0] + inflate)
    else:  # cylinder
        radius, half = geom.size
        mesh = trimesh.creation.cylinder(
            radius=radius + inflate, height=2.0 * half + 2 * inflate, sections=24
        )
    return Pose(geom.pose.pos, geom.pose.quat).apply(mesh.vertices)


def _visual_meshes(links: list[LinkSpec]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    meshes = {}
    for link in links:
        collisions = [g for g in link.geoms if g.role == "collision"]
        if not collisions:
            continue
        points = np.vstack([_primitive_points(g, VISUAL_INFLATION) for g in collisions])
        hull = trimesh.PointCloud(points).convex_hull
        meshes[link.name] = (np.asarray(hull.vertices), np.asarray(hull.faces, dtype=np.int64))
    return meshes


def _with_visuals(links: list[LinkSpec]) -> list[LinkSpec]:
    out = []
    for link in links:
        if link.geoms:
            colour = _VISUAL_RGBA[
                "palm" if link.name == "palm" else "thumb" if "thumb" in link.name else "finger"
            ]
            visual = GeomSpec(
                f"{link.name}_visual", "mesh", (), mesh=link.name, role="visual", rgba=colour
            )
            link = LinkSpec(
                link.name, link.parent, link.pose, link.joint, link.inertial, (visual, *link.geoms)
            )
        out.append(link)
    return out


def _raise_palm_mass(links: list[LinkSpec]) -> list[LinkSpec]:
    """Give the palm the mass the URDF's links lack against the 480 g spec [T4.1].

    The URDF's links sum to 0.444 kg; the wrist adaptor and electronics it leaves out sit in the
    palm. The palm's inertia is scaled with its mass (same distribution).
    """
    others = sum(link.inertial.mass for link in links[1:])
    palm = links[0]
    mass = MIA_MASS_KG - others
    scale = mass / palm.inertial.mass
    ixx, iyy, izz, ixy, ixz, iyz = (scale * i for i in palm.inertial.inertia)
    scaled: Inertia6 = (ixx, iyy, izz, ixy, ixz, iyz)
    inertial = Inertial(mass, palm.inertial.com, scaled)
    return [LinkSpec(palm.name, None, palm.pose, None, inertial, palm.geoms), *links[1:]]


def _palm_surface_point() -> np.ndarray:
    """Centre of the palmar face of the distal palm box (palm frame, m) [URDF geometry]."""
    box = _PALM_COLLISIONS[0]
    return box.pose.apply(np.array([0.0, 0.0, box.size[2]]))


def _camera_mount() -> Pose:
    """A depth camera on the radial (thumb) side of the wrist, level with the palm face, looking
    out of the palm along the approach axis, tilted 20 deg towards the fingertips.

    Seed 004 (2.3.3: Castro et al.) puts the sensor on the dorsal side; on the Mia a dorsal
    camera looking along the fingers sees the object in none of the approach (measured: 0 of
    the approach samples of 8 trajectories to a can had the object in a D415's view, because the
    approach runs along the palm normal, 75 deg off such a camera's axis). Here the camera looks
    along the approach, beside the palm (whose box ends at x = 0.036 m), clear of the thumb.
    MuJoCo camera convention: looks along -z, +y (image up) towards the thumb's side (+x).
    """
    tilt = np.deg2rad(20.0)
    look = np.array([0.0, np.sin(tilt), np.cos(tilt)])
    up = np.array([1.0, 0.0, 0.0])
    rotation = np.column_stack([np.cross(up, -look), up, -look])
    return Pose((0.045, 0.04, 0.005), matrix_to_quat(rotation))


#: Preset grasps as motor targets (rad). Prensilia's firmware references are not public; these
#: are the project's closed poses for an empty hand, chosen from the grasp taxonomy and the
#: Mia's kinematics: a negative index motor opposes the thumb (cylindrical, spherical, pinch,
#: tridigital), a positive one leaves it lateral for the key grip [DRV]. Each is reachable on an
#: empty hand without self-contact (the thumb stops about 0.05 rad short of the index finger;
#: tests/test_hands.py checks it), so closing times follow the motor speeds. On an object the
#: fingers stop at contact and the servos press with their torque limits.
MIA_PRESETS: dict[str, dict[str, float]] = {
    "open": {"thumb": 0.0, "mrl": 0.0, "index": 0.0},
    "cylindrical": {"thumb": 0.55, "mrl": 1.30, "index": -1.25},
    "spherical": {"thumb": 0.50, "mrl": 1.05, "index": -1.05},
    "pinch": {"thumb": 0.55, "mrl": 0.0, "index": -0.95},
    "tridigital": {"thumb": 0.55, "mrl": 0.95, "index": -0.95},
    "lateral": {"thumb": 0.30, "mrl": 1.30, "index": 1.00},
}


@cache
def mia_right() -> HandSpec:
    """The right Mia hand."""
    links = _with_visuals(_raise_palm_mass(_links()))
    opp = next(link.joint for link in links if link.name == "thumb_opp")
    assert opp is not None
    opp_clip = (opp.range[0] + THUMB_OPP_MARGIN, opp.range[1] - THUMB_OPP_MARGIN)
    surface = _palm_surface_point()
    return HandSpec(
        name="mia_right",
        side="right",
        links=tuple(links),
        # Motor ranges: the driver's 255 position units through the transmissions [DRV]
        # (thumb 1.1345, MRL and index 1.3960 rad), inside the joints' ranges [URDF].
        motors=(
            MotorSpec(
                "thumb",
                (0.0, _FULL_UNITS / THUMB_UNITS_PER_RAD),
                THUMB_MAX_SPEED,
                THUMB_UNITS_PER_RAD,
                "thumb",
            ),
            MotorSpec(
                "mrl",
                (0.0, _FULL_UNITS / MRL_UNITS_PER_RAD),
                MRL_MAX_SPEED,
                MRL_UNITS_PER_RAD,
                "mrl",
            ),
            MotorSpec(
                "index",
                (-_FULL_UNITS / INDEX_UNITS_PER_RAD, _FULL_UNITS / INDEX_UNITS_PER_RAD),
                INDEX_MAX_SPEED,
                INDEX_UNITS_PER_RAD,
                "index",
            ),
        ),
        couplings=(
            Coupling("j_thumb_fle", "thumb"),
            Coupling("j_mrl_fle", "mrl"),
            # Ring and little follow the MRL 1:1 (URDF <mimic multiplier="1">) [URDF].
            Coupling("j_ring_fle", "mrl", mechanism="mimic", mimic_of="j_mrl_fle"),
            Coupling("j_little_fle", "mrl", mechanism="mimic", mimic_of="j_mrl_fle"),
            Coupling("j_index_fle", "index", absolute=True),
            Coupling(
                "j_thumb_opp", "index", gain=THUMB_OPP_GAIN, offset=THUMB_OPP_OFFSET, clip=opp_clip
            ),
        ),
        presets=MIA_PRESETS,
        tip_sites=(
            # Centres of the URDF's fingertip collision spheres [URDF].
            SiteSpec("index_tip", "index_sensor", Pose((-0.010449275, 0.059659205, 0.000670571))),
            SiteSpec("middle_tip", "middle_sensor", Pose((-0.020539736, 0.056403738, 0.000735376))),
            SiteSpec("ring_tip", "ring_fle", Pose((-0.018231211, 0.076642096, -0.000189718))),
            SiteSpec("little_tip", "little_fle", Pose((-0.016595591, 0.064731956, -0.000363789))),
            SiteSpec("thumb_tip", "thumb_fle", Pose((0.015702197, 0.069963992, -0.00075978))),
        ),
        # On the palmar plane at the height of the palm face, between thumb and fingers:
        # 6 cm distal of the palm face's centre (over the proximal phalanges, so an object's
        # surface there clears the open thumb, whose tip stands 77 mm off the palm at
        # y = 0.104 m) and 2 cm towards the thumb (so the thumb and the fingers' forces on a
        # cylinder balance about its centre instead of tilting it). Measured: close-at-goal on
        # the catalog's cans succeeded in 12 of 16 episodes here against 7 at the palm face's
        # centre line (tests/test_envs.py checks the rule-based baseline). +z out of the palm
        # (the approach axis), +x towards the little finger (pointed down: thumb up).
        grasp_site=SiteSpec(
            "grasp_site",
            "palm",
            Pose(
                (surface[0] + GRASP_SITE_RADIAL, surface[1] + GRASP_SITE_DISTAL, surface[2]),
                (0.0, 0.0, 0.0, 1.0),
            ),
        ),
        mounts={"wrist_camera": Mount("palm", _camera_mount())},
        finger_links={
            "thumb": ("thumb_opp", "thumb_sensor", "thumb_fle"),
            "index": ("index_fle", "index_sensor"),
            "mrl": ("middle_fle", "middle_sensor", "ring_fle", "little_fle"),
        },
        contact_excludes=(
            # Finger bases sit in the palm (the little finger's proximal cylinder overlaps the
            # palm box by 1.3 mm at rest); MuJoCo filters parent-child pairs only when the
            # parent moves, so a hand fixed in a scene needs these explicitly.
            ("palm", "index_fle"),
            ("palm", "middle_fle"),
            ("palm", "ring_fle"),
            ("palm", "little_fle"),
            ("palm", "thumb_opp"),
            ("palm", "thumb_fle"),
            ("palm", "thumb_sensor"),
            ("index_fle", "middle_fle"),
            ("index_fle", "middle_sensor"),
            ("index_sensor", "middle_fle"),
            ("index_sensor", "middle_sensor"),
            ("middle_fle", "ring_fle"),
            ("middle_sensor", "ring_fle"),
            ("ring_fle", "little_fle"),
        ),
        meshes=_visual_meshes(links),
        # Thumb tip to index tip surface distance with the hand open and the thumb fully
        # abducted (forward kinematics of [URDF]; tests/test_hands.py recomputes it).
        max_aperture=0.105,
        sources="Prensilia mia_hand_description v1.0.2 URDF; seed 004 Table 4.1; mia_hand_driver.",
    )


@cache
def mia_left() -> HandSpec:
    """The left Mia hand: the right hand mirrored through the palm's x = 0 plane."""
    from prosthesis_grasp.hands.mirror import mirror_hand

    return mirror_hand(mia_right(), name="mia_left")
