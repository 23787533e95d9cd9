"""Build a Menagerie-style MJCF model of a :class:`~prosthesis_grasp.hands.spec.HandSpec`.

The XML is written by hand (not by dm_control's exporter) so that the file a user opens reads
like a Menagerie model: one root default class named after the hand, ``visual`` (group 2, no
contacts) and ``collision`` (group 3) classes, a class per servo that sets the joint range and the
matching actuator ``ctrlrange`` together, ``<contact><exclude>`` for neighbouring links, mimic
joints as equality constraints, a joint position sensor per joint. No keyframes in the hand file
(they would break once objects add degrees of freedom); presets live in the spec.

Actuation: each ``servo`` coupling becomes a position actuator named after the coupling's servo
(the motor's name for a motor's primary joint, the joint's name otherwise). Its torque limit is
the joint's effort times the number of joints it moves (itself plus its mimics), its stiffness
``kp = torque limit / HandSpec.servo_saturation``. The motors' speed limits and non-linear
couplings (the Mia's signed index motor) are applied by
:class:`~prosthesis_grasp.hands.motors.MotorModel`, which writes the servo targets.
"""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np
import trimesh
from dm_control import mjcf

from prosthesis_grasp.hands.spec import Coupling, GeomSpec, HandSpec
from prosthesis_grasp.transforms import Pose

__all__ = ["HandMJCF", "build_mjcf", "build_xml", "servo_name"]

#: Contact parameters of collision geoms. condim 4 adds torsional friction, which keeps a
#: cylinder from spinning in a two-finger grasp; sliding friction 1.0 is typical of rubber on
#: plastic or glass (the Mia's fingertips are rubber-covered, seed 004 Table 4.1; coefficient an
#: assumption of the usual rubber range 0.8-1.2). solref time constant 5 ms = 2.5 physics steps
#: of 2 ms, the stiffest MuJoCo integrates stably; damping ratio 1 (no bounce).
COLLISION_DEFAULTS = {
    "condim": "4",
    "friction": "1.0 0.02 0.0002",
    "solref": "0.005 1",
    "solimp": "0.95 0.99 0.001 0.5 2",
    "margin": "0",
}


#: Joint limits as the rigid end stops of the hand's mechanisms. MuJoCo's default limit
#: (solref 0.02 s, solimp 0.9-0.95) is a soft constraint whose stiffness scales with the joint's
#: effective inertia; on these light fingers (armature 1e-4 kg m^2) it is a spring of about
#: 9 N m/rad, and the object pushed the closing thumb 0.13 rad past its stop (median of 324
#: close-at-goal episodes on the seen objects; 0.54 rad at most), where it gave way and let
#: the object slip out. A time constant of twice the physics step (the stiffest MuJoCo integrates
#: stably, as for the contacts above) and an impedance of 0.99-0.999 hold every hand joint within
#: 0.021 rad of its range on the same episodes. The time constant is written per model from its
#: timestep (``solreflimit``); the impedance is fixed.
LIMIT_SOLIMP = "0.99 0.999 0.001 0.5 2"
#: Physics steps per limit time constant.
LIMIT_TIME_CONSTANT_STEPS = 2


#: Physics options for grasping. Elliptic friction cones with impratio 10 are MuJoCo's advice
#: against slip in grasps (MuJoCo documentation, "Computation: friction cones"): measured here,
#: a free 66 mm cylinder squeezed by the Mia slid out of every tried grasp with the default
#: pyramidal cone and impratio 1, and was held with these settings
#: (tests/test_hands.py::test_free_cylinder_is_held_against_gravity).
SOLVER_OPTIONS = {"integrator": "implicitfast", "cone": "elliptic", "impratio": "10"}


def _fmt(values: object) -> str:
    """Format numbers for XML: shortest exact-enough representation, space separated."""
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    return " ".join(f"{v:.9g}" for v in arr)


def _pose_attrs(pose: Pose) -> dict[str, str]:
    attrs: dict[str, str] = {}
    if np.any(pose.pos != 0.0):
        attrs["pos"] = _fmt(pose.pos)
    if not np.allclose(pose.quat, (1.0, 0.0, 0.0, 0.0), atol=0.0):
        attrs["quat"] = _fmt(pose.quat)
    return attrs


def servo_name(spec: HandSpec, coupling: Coupling) -> str:
    """MJCF actuator name of a servo coupling: the motor for its primary joint, else the joint
    name without a leading ``j_``."""
    if spec.primary_joint(coupling.motor) == coupling.joint:
        return coupling.motor
    return coupling.joint.removeprefix("j_")


def _mesh_file(spec: HandSpec, name: str) -> str:
    # Prefixed by the hand so that a right and a left hand can share one assets/ folder.
    return f"{spec.name}_{name}.stl"


def _mesh_bytes(vertices: np.ndarray, faces: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    trimesh.Trimesh(vertices, faces, process=False).export(buffer, file_type="stl")
    return buffer.getvalue()


@dataclass(frozen=True)
class HandMJCF:
    """The built model: its XML text and the asset files it names (file name -> bytes)."""

    xml: str
    assets: dict[str, bytes]

    def mjcf_model(self) -> mjcf.RootElement:
        """A dm_control MJCF element tree for composition (attach it to an arena)."""
        return mjcf.from_xml_string(self.xml, assets=self.assets)


def _geom_element(parent: ET.Element, geom: GeomSpec) -> None:
    attrs = {"name": geom.name, "class": geom.role}
    if geom.kind == "mesh":
        attrs["type"] = "mesh"
        attrs["mesh"] = str(geom.mesh)
    else:
        attrs["type"] = geom.kind
        attrs["size"] = _fmt(geom.size)
    if geom.role == "visual":
        attrs["rgba"] = _fmt(geom.rgba)
    attrs.update(_pose_attrs(geom.pose))
    ET.SubElement(parent, "geom", attrs)


def build_xml(spec: HandSpec) -> HandMJCF:
    """Write the hand's MJCF XML and its mesh assets.

    Args:
        spec: the hand.

    Returns:
        The XML text (``meshdir="assets"``) and the mesh files it references.
    """
    root = ET.Element("mujoco", {"model": spec.name})
    ET.SubElement(root, "compiler", {"angle": "radian", "meshdir": "assets", "autolimits": "true"})
    ET.SubElement(root, "option", {"timestep": _fmt(spec.timestep), **SOLVER_OPTIONS})

    mimics: dict[str, list[str]] = {}
    for c in spec.couplings:
        if c.mechanism == "mimic" and c.mimic_of is not None:
            mimics.setdefault(c.mimic_of, []).append(c.joint)

    default = ET.SubElement(root, "default")
    hand_class = ET.SubElement(default, "default", {"class": spec.name})
    ET.SubElement(
        hand_class,
        "joint",
        {
            "type": "hinge",
            "solreflimit": _fmt((LIMIT_TIME_CONSTANT_STEPS * spec.timestep, 1.0)),
            "solimplimit": LIMIT_SOLIMP,
        },
    )
    ET.SubElement(hand_class, "site", {"size": "0.002", "rgba": "1 0.3 0.3 1", "group": "4"})
    visual = ET.SubElement(hand_class, "default", {"class": "visual"})
    ET.SubElement(visual, "geom", {"group": "2", "contype": "0", "conaffinity": "0"})
    collision = ET.SubElement(hand_class, "default", {"class": "collision"})
    ET.SubElement(collision, "geom", {"group": "3", **COLLISION_DEFAULTS})
    for coupling in spec.servo_couplings():
        joint = spec.joint(coupling.joint)
        torque = joint.effort * (1 + len(mimics.get(joint.name, [])))
        cls = ET.SubElement(hand_class, "default", {"class": servo_name(spec, coupling)})
        ET.SubElement(
            cls,
            "joint",
            {
                "axis": _fmt(joint.axis),
                "range": _fmt(joint.range),
                "damping": _fmt(joint.damping),
                "armature": _fmt(joint.armature),
            },
        )
        ET.SubElement(
            cls,
            "position",
            {
                "ctrlrange": _fmt(joint.range),
                "forcerange": _fmt((-torque, torque)),
                "kp": _fmt(torque / spec.servo_saturation),
            },
        )
    for coupling in spec.couplings:
        if coupling.mechanism != "mimic":
            continue
        joint = spec.joint(coupling.joint)
        cls = ET.SubElement(hand_class, "default", {"class": coupling.joint.removeprefix("j_")})
        ET.SubElement(
            cls,
            "joint",
            {
                "axis": _fmt(joint.axis),
                "range": _fmt(joint.range),
                "damping": _fmt(joint.damping),
                "armature": _fmt(joint.armature),
            },
        )

    asset = ET.SubElement(root, "asset")
    assets: dict[str, bytes] = {}
    for mesh_name, (vertices, faces) in sorted(spec.meshes.items()):
        ET.SubElement(asset, "mesh", {"name": mesh_name, "file": _mesh_file(spec, mesh_name)})
        assets[_mesh_file(spec, mesh_name)] = _mesh_bytes(vertices, faces)

    class_of_joint = {c.joint: servo_name(spec, c) for c in spec.servo_couplings()}
    class_of_joint.update(
        {c.joint: c.joint.removeprefix("j_") for c in spec.couplings if c.mechanism == "mimic"}
    )
    sites_by_link: dict[str, list[tuple[str, Pose]]] = {}
    for site in (*spec.tip_sites, spec.grasp_site):
        sites_by_link.setdefault(site.link, []).append((site.name, site.pose))
    for mount_name, mount in spec.mounts.items():
        sites_by_link.setdefault(mount.link, []).append((f"{mount_name}_mount", mount.pose))

    worldbody = ET.SubElement(root, "worldbody")
    elements: dict[str, ET.Element] = {}
    for link in spec.links:
        parent = worldbody if link.parent is None else elements[link.parent]
        attrs = {"name": link.name, **_pose_attrs(link.pose)}
        if link.parent is None:
            attrs["childclass"] = spec.name
        body = ET.SubElement(parent, "body", attrs)
        elements[link.name] = body
        inertia = link.inertial
        ET.SubElement(
            body,
            "inertial",
            {
                "pos": _fmt(inertia.com),
                "mass": _fmt(inertia.mass),
                "fullinertia": _fmt(inertia.inertia),
            },
        )
        if link.joint is not None:
            ET.SubElement(
                body, "joint", {"name": link.joint.name, "class": class_of_joint[link.joint.name]}
            )
        for geom in link.geoms:
            _geom_element(body, geom)
        for site_name, pose in sites_by_link.get(link.name, []):
            ET.SubElement(body, "site", {"name": site_name, **_pose_attrs(pose)})

    if spec.contact_excludes:
        contact = ET.SubElement(root, "contact")
        for a, b in spec.contact_excludes:
            ET.SubElement(contact, "exclude", {"body1": a, "body2": b})

    mimic_couplings = [c for c in spec.couplings if c.mechanism == "mimic"]
    if mimic_couplings:
        equality = ET.SubElement(root, "equality")
        for c in mimic_couplings:
            ET.SubElement(
                equality,
                "joint",
                {
                    "joint1": c.joint,
                    "joint2": str(c.mimic_of),
                    "polycoef": _fmt((c.offset, c.gain, 0, 0, 0)),
                    "solref": "0.005 1",
                },
            )

    actuator = ET.SubElement(root, "actuator")
    for coupling in spec.servo_couplings():
        name = servo_name(spec, coupling)
        ET.SubElement(actuator, "position", {"name": name, "joint": coupling.joint, "class": name})

    sensor = ET.SubElement(root, "sensor")
    for joint_name in spec.joint_names:
        ET.SubElement(sensor, "jointpos", {"name": f"{joint_name}_pos", "joint": joint_name})

    ET.indent(root, space="  ")
    header = (
        f"<!-- {spec.name}: generated by prosthesis_grasp.hands.mjcf from the HandSpec in "
        "prosthesis_grasp/hands. Figures and sources: README.md beside this file. -->\n"
    )
    return HandMJCF(header + ET.tostring(root, encoding="unicode") + "\n", assets)


def build_mjcf(spec: HandSpec) -> mjcf.RootElement:
    """The hand as a dm_control MJCF model, ready to attach to an arena."""
    return build_xml(spec).mjcf_model()
