"""HandSpec: a description of any hand (links, joints, motors, couplings, presets, sites, mounts).

A :class:`HandSpec` is plain data. :func:`prosthesis_grasp.hands.mjcf.build_mjcf` turns it into an
MJCF model and :class:`prosthesis_grasp.hands.motors.MotorModel` turns motor commands into joint
targets through its couplings. Nothing downstream (environment, perception, training) assumes the
Mia hand: they read motors, presets, tip sites, finger groups and mounts from the spec.

Frames: every pose is a :class:`~prosthesis_grasp.transforms.Pose` of a child frame in its parent
frame; link poses are given in the parent link's frame at zero joint angle (URDF style), joints
turn about an axis given in the link's own frame. Lengths in m, angles in rad, masses in kg,
inertias in kg m^2 about the centre of mass, torques in N m, speeds in rad/s.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import as_array, check_choice, check_positive
from prosthesis_grasp.errors import ConfigError, ModelError
from prosthesis_grasp.transforms import Pose

__all__ = [
    "Coupling",
    "GeomKind",
    "GeomRole",
    "GeomSpec",
    "HandSpec",
    "Inertia6",
    "Inertial",
    "JointSpec",
    "LinkSpec",
    "MotorSpec",
    "Mount",
    "SiteSpec",
]

GeomKind = Literal["box", "sphere", "cylinder", "capsule", "mesh"]

#: Inertia tensor entries ``(ixx, iyy, izz, ixy, ixz, iyz)`` in kg m^2.
Inertia6 = tuple[float, float, float, float, float, float]

#: What a geom is for: ``collision`` (makes contacts) or ``visual`` (drawn only).
GeomRole = Literal["collision", "visual"]
GEOM_KINDS: tuple[str, ...] = ("box", "sphere", "cylinder", "capsule", "mesh")


@dataclass(frozen=True)
class Inertial:
    """Mass properties of a link.

    Attributes:
        mass: kg.
        com: centre of mass in the link frame (m).
        inertia: full inertia tensor entries ``(ixx, iyy, izz, ixy, ixz, iyz)`` (kg m^2) about the
            centre of mass, in the link frame's axes (URDF's convention and MuJoCo's
            ``fullinertia``).
    """

    mass: float
    com: tuple[float, float, float]
    inertia: Inertia6

    def __post_init__(self) -> None:
        check_positive("link mass", self.mass, unit="kg")
        as_array("centre of mass", self.com, (3,))
        as_array("inertia", self.inertia, (6,))


@dataclass(frozen=True)
class GeomSpec:
    """A geometry attached to a link.

    Attributes:
        name: unique within the hand.
        kind: ``box`` (size = half extents), ``sphere`` (radius), ``cylinder`` and ``capsule``
            (radius, half length of the straight part, along the local z axis), or ``mesh``.
        size: as above (m); empty for meshes.
        pose: the geom frame in the link frame.
        mesh: for meshes, the asset name (a key of ``HandSpec.meshes``).
        role: ``collision`` (group 3, makes contacts) or ``visual`` (group 2, no contacts).
        rgba: colour of visual geoms.
    """

    name: str
    kind: GeomKind
    size: tuple[float, ...]
    pose: Pose = field(default_factory=Pose)
    mesh: str | None = None
    role: GeomRole = "collision"
    rgba: tuple[float, float, float, float] = (0.5, 0.5, 0.5, 1.0)

    def __post_init__(self) -> None:
        check_choice("geom kind", self.kind, GEOM_KINDS)
        expected = {"box": 3, "sphere": 1, "cylinder": 2, "capsule": 2, "mesh": 0}[self.kind]
        if len(self.size) != expected:
            raise ConfigError(
                f"geom {self.name!r} of kind {self.kind!r} needs {expected} size values; "
                f"got {self.size}"
            )
        if any(not np.isfinite(s) or s <= 0 for s in self.size):
            raise ConfigError(f"geom {self.name!r} sizes must be positive; got {self.size}")
        if (self.kind == "mesh") != (self.mesh is not None):
            raise ConfigError(f"geom {self.name!r}: a mesh asset is given exactly for kind 'mesh'")


@dataclass(frozen=True)
class JointSpec:
    """A revolute joint between a link and its parent.

    Attributes:
        name: joint name (kept from the source model, e.g. the URDF).
        axis: unit axis in the child link frame.
        range: (lower, upper) in rad.
        damping: viscous damping (N m s/rad).
        armature: reflected rotor inertia (kg m^2), stabilises stiff servos.
        effort: torque limit (N m).
        velocity: speed limit of the source model (rad/s); the motors' speed limits are in
            :class:`MotorSpec`.
    """

    name: str
    axis: tuple[float, float, float]
    range: tuple[float, float]
    damping: float
    armature: float
    effort: float
    velocity: float

    def __post_init__(self) -> None:
        axis = as_array(f"joint {self.name!r} axis", self.axis, (3,))
        if abs(np.linalg.norm(axis) - 1.0) > 1e-6:
            raise ConfigError(f"joint {self.name!r} axis must be a unit vector; got {self.axis}")
        low, high = self.range
        if not low < high:
            raise ConfigError(
                f"joint {self.name!r} range must have lower < upper; got {self.range}"
            )
        check_positive(f"joint {self.name!r} effort", self.effort, unit="N m")
        check_positive(f"joint {self.name!r} damping", self.damping, allow_zero=True)
        check_positive(f"joint {self.name!r} armature", self.armature, allow_zero=True)


@dataclass(frozen=True)
class SiteSpec:
    """A named point (and frame) on a link: fingertips, the grasp site, camera mounts."""

    name: str
    link: str
    pose: Pose = field(default_factory=Pose)


@dataclass(frozen=True)
class LinkSpec:
    """A rigid link: its pose in the parent link at zero joint angle, its joint, mass and geoms.

    Attributes:
        name: link (MJCF body) name.
        parent: the parent link's name; ``None`` for the root (the palm).
        pose: this link's frame in the parent's frame at zero joint angle.
        joint: the joint moving it relative to the parent; ``None`` for a rigid attachment.
        inertial: mass properties.
        geoms: collision and visual geometry.
    """

    name: str
    parent: str | None
    pose: Pose
    joint: JointSpec | None
    inertial: Inertial
    geoms: tuple[GeomSpec, ...] = ()


@dataclass(frozen=True)
class Coupling:
    """How one motor drives one joint.

    The joint target is ``clip(gain * f(q_motor) + offset, *clip)`` where ``f`` is the identity or
    the absolute value (``absolute=True``; the Mia's signed index motor flexes the index by
    ``|q|``).

    Attributes:
        joint: the driven joint's name.
        motor: the driving motor's name.
        gain: dimensionless.
        offset: rad.
        absolute: apply ``|q_motor|`` before the gain.
        clip: optional (low, high) limits of the target (rad).
        mechanism: ``servo`` (a position actuator on the joint follows the target) or ``mimic``
            (an equality constraint ties the joint to ``mimic_of``, like a URDF ``<mimic>``; only
            linear laws without ``absolute`` or ``clip``).
        mimic_of: for ``mimic``, the joint it follows (``target = gain * q + offset``).
    """

    joint: str
    motor: str
    gain: float = 1.0
    offset: float = 0.0
    absolute: bool = False
    clip: tuple[float, float] | None = None
    mechanism: Literal["servo", "mimic"] = "servo"
    mimic_of: str | None = None

    def __post_init__(self) -> None:
        check_choice("coupling mechanism", self.mechanism, ("servo", "mimic"))
        if self.mechanism == "mimic" and (
            self.mimic_of is None or self.absolute or self.clip is not None
        ):
            raise ConfigError(
                f"mimic coupling of {self.joint!r} needs mimic_of and a linear law "
                "(no absolute, no clip)"
            )

    def joint_target(self, motor_position: NDArray[np.float64] | float) -> NDArray[np.float64]:
        """The joint target (rad) for motor position(s) (rad)."""
        q = np.asarray(motor_position, dtype=float)
        value = self.gain * (np.abs(q) if self.absolute else q) + self.offset
        if self.clip is not None:
            value = np.clip(value, *self.clip)
        return value


@dataclass(frozen=True)
class MotorSpec:
    """One of the hand's motors.

    Attributes:
        name: motor name (``thumb``, ``mrl``, ``index`` on the Mia).
        range: (lower, upper) position in rad of the motor's output.
        max_speed: no-load speed limit (rad/s).
        units_per_rad: the hand's own motor units per rad (1.0 when the hand has none).
        finger_group: the contact group the motor's fingers belong to (``thumb``, ``index``,
            ``mrl``); a grasp needs the thumb and another group on the object.
    """

    name: str
    range: tuple[float, float]
    max_speed: float
    units_per_rad: float = 1.0
    finger_group: str = ""

    def __post_init__(self) -> None:
        if not self.range[0] < self.range[1]:
            raise ConfigError(
                f"motor {self.name!r} range must have lower < upper; got {self.range}"
            )
        check_positive(f"motor {self.name!r} max_speed", self.max_speed, unit="rad/s")
        check_positive(f"motor {self.name!r} units_per_rad", self.units_per_rad)


@dataclass(frozen=True)
class Mount:
    """Where something (a camera, a wrist adaptor) is fixed on the hand: a frame on a link.

    Camera mounts follow MuJoCo's camera convention: the camera looks along the frame's -z axis
    with +y up in the image.
    """

    link: str
    pose: Pose


@dataclass(frozen=True)
class HandSpec:
    """Everything needed to build, actuate and reason about a hand.

    Attributes:
        name: model name (``mia_right``); also the MJCF root default class.
        side: ``right`` or ``left``.
        links: the kinematic tree, root first; each parent listed before its children.
        motors: the actuators a controller commands, in action order.
        couplings: how motors drive joints (every joint has exactly one coupling).
        presets: named grasps as motor targets (rad), ``open`` included.
        tip_sites: fingertip sites (``index_tip``, ..., ``thumb_tip``).
        grasp_site: a frame in the palm between thumb and fingers: +z leaves the palm towards
            the object (the approach axis), +x is the axis pointed down during an approach
            (seed 004 Eq. 5.2); trajectories place this frame, not the wrist.
        mounts: named frames for attachments (``wrist_camera``).
        finger_links: contact group name -> link names (``thumb``, ``index``, ``mrl``).
        contact_excludes: link pairs that never collide (neighbouring fingers, finger bases).
        meshes: mesh asset name -> (vertices (n, 3) m, faces (m, 3)) in the geom frame.
        material_rgba: default colours by role.
        max_aperture: the largest opening between thumb and fingers (m), for object checks.
        servo_saturation: tracking error (rad) at which a joint servo reaches its torque limit;
            sets the servo stiffness ``kp = torque limit / servo_saturation``.
        timestep: the physics step the model is tuned for (s).
        sources: free text naming where the figures come from (goes into the model card).
    """

    name: str
    side: Literal["right", "left"]
    links: tuple[LinkSpec, ...]
    motors: tuple[MotorSpec, ...]
    couplings: tuple[Coupling, ...]
    presets: Mapping[str, Mapping[str, float]]
    tip_sites: tuple[SiteSpec, ...]
    grasp_site: SiteSpec
    mounts: Mapping[str, Mount]
    finger_links: Mapping[str, tuple[str, ...]]
    contact_excludes: tuple[tuple[str, str], ...] = ()
    meshes: Mapping[str, tuple[NDArray[np.float64], NDArray[np.int64]]] = field(
        default_factory=dict
    )
    max_aperture: float = 0.1
    servo_saturation: float = 0.1
    timestep: float = 0.002
    sources: str = ""

    def __post_init__(self) -> None:
        self.validate()

    # ----------------------------------------------------------------------------- look-ups
    @property
    def link_names(self) -> tuple[str, ...]:
        """Link names in tree order."""
        return tuple(link.name for link in self.links)

    @property
    def joints(self) -> tuple[JointSpec, ...]:
        """Joints in tree order."""
        return tuple(link.joint for link in self.links if link.joint is not None)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names in tree order."""
        return tuple(j.name for j in self.joints)

    @property
    def motor_names(self) -> tuple[str, ...]:
        """Motor names in action order."""
        return tuple(m.name for m in self.motors)

    @property
    def total_mass(self) -> float:
        """Sum of link masses (kg)."""
        return float(sum(link.inertial.mass for link in self.links))

    def link(self, name: str) -> LinkSpec:
        """The link called ``name``.

        Raises:
            UnknownNameError: listing the links that exist.
        """
        check_choice("link", name, self.link_names)
        return next(link for link in self.links if link.name == name)

    def joint(self, name: str) -> JointSpec:
        """The joint called ``name`` (raises UnknownNameError listing those that exist)."""
        check_choice("joint", name, self.joint_names)
        return next(j for j in self.joints if j.name == name)

    def motor(self, name: str) -> MotorSpec:
        """The motor called ``name`` (raises UnknownNameError listing those that exist)."""
        check_choice("motor", name, self.motor_names)
        return next(m for m in self.motors if m.name == name)

    def preset(self, name: str) -> dict[str, float]:
        """Motor targets (rad) of the preset grasp ``name``.

        Raises:
            UnknownNameError: listing the presets that exist.
        """
        check_choice("preset", name, self.presets)
        return dict(self.presets[name])

    def servo_couplings(self) -> tuple[Coupling, ...]:
        """Couplings realised by a position actuator (one MJCF actuator each)."""
        return tuple(c for c in self.couplings if c.mechanism == "servo")

    def primary_joint(self, motor: str) -> str:
        """The joint a motor drives directly (its first servo coupling)."""
        for c in self.servo_couplings():
            if c.motor == motor:
                return c.joint
        raise ModelError(f"motor {motor!r} drives no joint through a servo")

    # ----------------------------------------------------------------------------- checks
    def validate(self) -> None:
        """Check the spec's internal consistency.

        Raises:
            ModelError: naming the first inconsistency found.
        """
        names = self.link_names
        if len(set(names)) != len(names):
            raise ModelError(f"hand {self.name!r}: duplicate link names in {names}")
        if not self.links or self.links[0].parent is not None:
            raise ModelError(f"hand {self.name!r}: the first link must be the root (no parent)")
        seen: set[str] = set()
        for link in self.links:
            if link.parent is not None and link.parent not in seen:
                raise ModelError(
                    f"hand {self.name!r}: link {link.name!r} lists parent {link.parent!r} "
                    "before it is defined"
                )
            seen.add(link.name)
        geom_names = [g.name for link in self.links for g in link.geoms]
        if len(set(geom_names)) != len(geom_names):
            raise ModelError(f"hand {self.name!r}: duplicate geom names")
        for link in self.links:
            for g in link.geoms:
                if g.mesh is not None and g.mesh not in self.meshes:
                    raise ModelError(f"geom {g.name!r} uses unknown mesh {g.mesh!r}")
        joints = set(self.joint_names)
        motors = set(self.motor_names)
        coupled = [c.joint for c in self.couplings]
        if sorted(coupled) != sorted(joints):
            raise ModelError(
                f"hand {self.name!r}: every joint needs exactly one coupling; joints "
                f"{sorted(joints)}, couplings for {sorted(coupled)}"
            )
        for c in self.couplings:
            if c.motor not in motors:
                raise ModelError(f"coupling of {c.joint!r} names unknown motor {c.motor!r}")
            if c.mimic_of is not None and c.mimic_of not in joints:
                raise ModelError(f"coupling of {c.joint!r} mimics unknown joint {c.mimic_of!r}")
        for preset, targets in self.presets.items():
            if set(targets) != motors:
                raise ModelError(
                    f"preset {preset!r} must give a target for every motor {sorted(motors)}; "
                    f"got {sorted(targets)}"
                )
            for motor_name, value in targets.items():
                low, high = self.motor(motor_name).range
                if not low <= value <= high:
                    raise ModelError(
                        f"preset {preset!r}: motor {motor_name!r} target {value} rad lies outside "
                        f"[{low}, {high}]"
                    )
        if "open" not in self.presets:
            raise ModelError(f"hand {self.name!r} needs an 'open' preset")
        for site in (*self.tip_sites, self.grasp_site):
            if site.link not in names:
                raise ModelError(f"site {site.name!r} is on unknown link {site.link!r}")
        for mount_name, mount in self.mounts.items():
            if mount.link not in names:
                raise ModelError(f"mount {mount_name!r} is on unknown link {mount.link!r}")
        for group, group_links in self.finger_links.items():
            for link_name in group_links:
                if link_name not in names:
                    raise ModelError(f"finger group {group!r} names unknown link {link_name!r}")
        for a, b in self.contact_excludes:
            if a not in names or b not in names:
                raise ModelError(f"contact exclude ({a!r}, {b!r}) names an unknown link")
