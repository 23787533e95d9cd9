"""Build a HandSpec from a URDF package (``package://`` paths resolved against the package).

Every revolute or continuous joint without a ``<mimic>`` becomes a motor of its own (position
servo, range and speed from the joint's limits); a ``<mimic>`` joint becomes an equality
constraint on the joint it mimics. Fixed joints attach links rigidly. Collision primitives (box,
cylinder, sphere) and meshes are kept, visual meshes become visual geoms. Sphere collisions named
``collision_<finger>_tip`` (Prensilia's convention) become ``<finger>_tip`` sites.

URDF facts worth knowing: ``rpy`` rotates about the fixed parent axes x, y, z; boxes give full
extents and cylinders full lengths (MJCF wants halves); inertia is given in the inertial
``origin`` frame, rotated here into the link frame.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import trimesh

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp.errors import MeshError, ModelError
from prosthesis_grasp.hands.spec import (
    Coupling,
    GeomRole,
    GeomSpec,
    HandSpec,
    Inertia6,
    Inertial,
    JointSpec,
    LinkSpec,
    MotorSpec,
    SiteSpec,
)
from prosthesis_grasp.transforms import Pose

__all__ = ["balance_inertia", "from_urdf", "resolve_package_uri"]

#: Joint types the importer turns into hinges; fixed joints become rigid attachments.
_HINGE_TYPES = ("revolute", "continuous")


def _floats(text: str | None, default: Sequence[float]) -> tuple[float, ...]:
    return tuple(float(v) for v in text.split()) if text else tuple(default)


def _origin(element: ET.Element | None) -> Pose:
    if element is None:
        return Pose()
    origin = element.find("origin")
    if origin is None:
        return Pose()
    return Pose.from_urdf(
        _floats(origin.get("xyz"), (0, 0, 0)), _floats(origin.get("rpy"), (0, 0, 0))
    )


def _find_package(name: str, start: Path, package_dirs: Sequence[Path]) -> Path:
    """The folder of ROS package ``name``: given folders first, then the URDF's ancestors."""
    candidates = [*package_dirs, *start.parents]
    for folder in candidates:
        for root in (folder, folder / name):
            manifest = root / "package.xml"
            if manifest.is_file():
                try:
                    found = ET.parse(manifest).getroot().findtext("name")
                except ET.ParseError:
                    found = None
                if (found or root.name).strip() == name:
                    return root
    searched = ", ".join(str(c) for c in candidates)
    raise ModelError(f"ROS package {name!r} not found (looked for package.xml in {searched})")


def resolve_package_uri(uri: str, urdf_path: Path, package_dirs: Sequence[Path] = ()) -> Path:
    """Resolve a URDF file reference: ``package://pkg/rel``, ``file://...`` or a relative path."""
    if uri.startswith("package://"):
        package, _, rel = uri.removeprefix("package://").partition("/")
        return _find_package(package, urdf_path.parent, package_dirs) / rel
    if uri.startswith("file://"):
        return Path(uri.removeprefix("file://"))
    path = Path(uri)
    return path if path.is_absolute() else urdf_path.parent / path


def balance_inertia(
    inertia: tuple[float, float, float, float, float, float],
) -> tuple[float, float, float, float, float, float]:
    """Make an inertia tensor physical (triangle inequality of its principal moments).

    The two smaller principal moments are each raised by half the deficit (plus 1e-10), the
    principal axes kept. Returns the tensor unchanged when it already holds.
    """
    ixx, iyy, izz, ixy, ixz, iyz = inertia
    tensor = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    moments, axes = np.linalg.eigh(tensor)
    deficit = moments[2] - moments[0] - moments[1]
    if deficit <= 0.0:
        return inertia
    moments[:2] += 0.5 * deficit + 1e-10
    fixed = axes @ np.diag(moments) @ axes.T
    return (fixed[0, 0], fixed[1, 1], fixed[2, 2], fixed[0, 1], fixed[0, 2], fixed[1, 2])


def _inertial(link: ET.Element, fix_inertia: bool) -> Inertial:
    name = link.get("name")
    element = link.find("inertial")
    mass_el = None if element is None else element.find("mass")
    if element is None or mass_el is None:
        raise ModelError(f"URDF link {name!r} has no <inertial> mass; MuJoCo needs one per body")
    mass = float(mass_el.get("value", "nan"))
    pose = _origin(element)
    i = element.find("inertia")
    if i is None:
        raise ModelError(f"URDF link {name!r} has no <inertia>")
    values = {k: float(i.get(k, "0")) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")}
    local = np.array(
        [
            [values["ixx"], values["ixy"], values["ixz"]],
            [values["ixy"], values["iyy"], values["iyz"]],
            [values["ixz"], values["iyz"], values["izz"]],
        ]
    )
    rotated = pose.rotation @ local @ pose.rotation.T
    tensor: Inertia6 = (
        rotated[0, 0],
        rotated[1, 1],
        rotated[2, 2],
        rotated[0, 1],
        rotated[0, 2],
        rotated[1, 2],
    )
    moments = np.linalg.eigvalsh(rotated)
    if moments[0] + moments[1] < moments[2] * (1 - 1e-9):
        if not fix_inertia:
            raise ModelError(
                f"URDF link {name!r} has an unphysical inertia (principal moments "
                f"{moments.tolist()} break the triangle inequality); pass balance_inertia=True "
                "to raise the smaller moments"
            )
        tensor = balance_inertia(tensor)
    cx, cy, cz = (float(c) for c in pose.pos)
    return Inertial(mass, (cx, cy, cz), tensor)


def _load_mesh(path: Path, scale: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
    if not path.is_file():
        raise MeshError(f"mesh file {path} does not exist")
    try:
        mesh = trimesh.load(path, force="mesh", process=True)
    except Exception as exc:  # trimesh raises many kinds; name the file
        raise MeshError(f"mesh file {path} cannot be read: {exc}") from exc
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise MeshError(f"mesh file {path} holds no triangles")
    vertices = np.asarray(mesh.vertices) * np.asarray(scale)
    return vertices, np.asarray(mesh.faces, dtype=np.int64)


def _geoms(
    link: ET.Element,
    urdf_path: Path,
    package_dirs: Sequence[Path],
    meshes: dict[str, tuple[np.ndarray, np.ndarray]],
) -> list[GeomSpec]:
    link_name = str(link.get("name"))
    geoms: list[GeomSpec] = []
    # A geom's role is the URDF element it comes from.
    roles: tuple[GeomRole, ...] = ("collision", "visual")
    for role in roles:
        for index, element in enumerate(link.findall(role)):
            geometry = element.find("geometry")
            if geometry is None or len(geometry) == 0:
                raise ModelError(f"URDF link {link_name!r}: a <{role}> has no geometry")
            shape = geometry[0]
            pose = _origin(element)
            name = f"{link_name}_{role}_{index}"
            if shape.tag == "box":
                size = tuple(0.5 * v for v in _floats(shape.get("size"), ()))
                geoms.append(GeomSpec(name, "box", size, pose, role=role))
            elif shape.tag == "cylinder":
                size = (float(shape.get("radius", "nan")), 0.5 * float(shape.get("length", "nan")))
                geoms.append(GeomSpec(name, "cylinder", size, pose, role=role))
            elif shape.tag == "sphere":
                geoms.append(
                    GeomSpec(name, "sphere", (float(shape.get("radius", "nan")),), pose, role=role)
                )
            elif shape.tag == "mesh":
                path = resolve_package_uri(str(shape.get("filename")), urdf_path, package_dirs)
                meshes[name] = _load_mesh(path, _floats(shape.get("scale"), (1.0, 1.0, 1.0)))
                geoms.append(GeomSpec(name, "mesh", (), pose, mesh=name, role=role))
            else:
                raise ModelError(
                    f"URDF link {link_name!r}: geometry <{shape.tag}> is not supported; "
                    "supported: box, cylinder, sphere, mesh"
                )
    return geoms


def from_urdf(
    path: str | Path,
    *,
    package_dirs: Sequence[str | Path] = (),
    name: str | None = None,
    side: str = "right",
    balance_inertia: bool = False,
    armature: float = 1e-4,
    joint_aliases: Mapping[str, str] | None = None,
) -> HandSpec:
    """Import a hand from a URDF file.

    Args:
        path: the ``.urdf`` file.
        package_dirs: folders to search for ``package://`` packages before the URDF's
            ancestors (a folder holding ``package.xml``, or the parent of such folders).
        name: the hand's model name (default: the URDF robot name).
        side: ``right`` or ``left``.
        balance_inertia: repair inertias that break the triangle inequality (some exported
            URDFs do: Prensilia's ``index_fle``); otherwise such a link raises ``ModelError``.
        armature: reflected rotor inertia given to every joint (kg m^2); URDF has none.
        joint_aliases: optional motor names for actuated joints (joint name -> motor name).

    Returns:
        A HandSpec with one motor per actuated joint and an ``open`` preset (joints at 0,
        clipped into their ranges).

    Raises:
        ModelError: the file is not a URDF, names an unknown link, uses unsupported joints or
            geometry, has a missing or unphysical inertial, or a package cannot be found.
        MeshError: a mesh file is missing or unreadable.
    """
    urdf_path = Path(path)
    if not urdf_path.is_file():
        raise ModelError(f"URDF file {urdf_path} does not exist")
    try:
        robot = ET.parse(urdf_path).getroot()
    except ET.ParseError as exc:
        raise ModelError(f"URDF file {urdf_path} is not valid XML: {exc}") from exc
    if robot.tag != "robot":
        raise ModelError(f"URDF file {urdf_path} has root <{robot.tag}>, expected <robot>")
    check_choice("side", side, ("right", "left"))
    dirs = [Path(p) for p in package_dirs]
    aliases = dict(joint_aliases or {})

    links = {str(el.get("name")): el for el in robot.findall("link")}
    joints = robot.findall("joint")
    child_joint: dict[str, ET.Element] = {}
    children: dict[str, list[str]] = {}
    for joint in joints:
        jname = joint.get("name")
        parent = joint.find("parent")
        child = joint.find("child")
        if parent is None or child is None:
            raise ModelError(f"URDF joint {jname!r} lacks <parent> or <child>")
        p, c = str(parent.get("link")), str(child.get("link"))
        for link_name in (p, c):
            if link_name not in links:
                raise ModelError(
                    f"URDF joint {jname!r} names unknown link {link_name!r}; links are: "
                    f"{', '.join(sorted(links))}"
                )
        kind = joint.get("type")
        if kind not in (*_HINGE_TYPES, "fixed"):
            raise ModelError(
                f"URDF joint {jname!r} has type {kind!r}; supported: revolute, continuous, fixed"
            )
        child_joint[c] = joint
        children.setdefault(p, []).append(c)
    roots = [n for n in links if n not in child_joint]
    if len(roots) != 1:
        raise ModelError(f"URDF must have exactly one root link; found {roots}")

    order: list[str] = []
    queue = [roots[0]]
    while queue:
        current = queue.pop(0)
        order.append(current)
        queue.extend(children.get(current, []))

    meshes: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    link_specs: list[LinkSpec] = []
    motors: list[MotorSpec] = []
    couplings: list[Coupling] = []
    tips: list[SiteSpec] = []
    motor_of_joint: dict[str, str] = {}
    mimic_pending: list[tuple[str, ET.Element]] = []
    for link_name in order:
        element = links[link_name]
        joint_el = child_joint.get(link_name)
        joint_spec = None
        pose = Pose()
        parent_name = None
        if joint_el is not None:
            # Every joint's <parent> was checked to exist while the tree was built.
            parent_el = joint_el.find("parent")
            assert parent_el is not None
            parent_name = str(parent_el.get("link"))
            pose = _origin(joint_el)
            if joint_el.get("type") in _HINGE_TYPES:
                jname = str(joint_el.get("name"))
                limit = joint_el.find("limit")
                if joint_el.get("type") == "continuous" or limit is None:
                    low, high = -np.pi, np.pi
                else:
                    low, high = float(limit.get("lower", "0")), float(limit.get("upper", "0"))
                effort = float(limit.get("effort", "1")) if limit is not None else 1.0
                velocity = float(limit.get("velocity", "1")) if limit is not None else 1.0
                dynamics = joint_el.find("dynamics")
                damping = float(dynamics.get("damping", "0")) if dynamics is not None else 0.0
                axis_el = joint_el.find("axis")
                # URDF's default axis is x.
                axis = np.array(_floats(None if axis_el is None else axis_el.get("xyz"), (1, 0, 0)))
                if axis.shape != (3,) or not np.all(np.isfinite(axis)) or not axis.any():
                    raise ModelError(
                        f"URDF joint {jname!r} has axis {axis.tolist()}; expected three finite "
                        "numbers, not all zero"
                    )
                ax, ay, az = (float(a) for a in axis / np.linalg.norm(axis))
                joint_spec = JointSpec(
                    jname, (ax, ay, az), (low, high), damping, armature, effort, velocity
                )
                mimic = joint_el.find("mimic")
                if mimic is not None:
                    mimic_pending.append((jname, mimic))
                else:
                    motor = aliases.get(jname, jname)
                    motors.append(MotorSpec(motor, (low, high), velocity, 1.0, motor))
                    couplings.append(Coupling(jname, motor))
                    motor_of_joint[jname] = motor
        geoms = _geoms(element, urdf_path, dirs, meshes)
        for collision in element.findall("collision"):
            cname = collision.get("name", "")
            sphere = collision.find("geometry/sphere")
            if sphere is not None and cname.startswith("collision_") and cname.endswith("_tip"):
                tips.append(
                    SiteSpec(
                        cname.removeprefix("collision_"), link_name, Pose(_origin(collision).pos)
                    )
                )
        link_specs.append(
            LinkSpec(
                link_name,
                parent_name,
                pose,
                joint_spec,
                _inertial(element, balance_inertia),
                tuple(geoms),
            )
        )
    for jname, mimic in mimic_pending:
        target = str(mimic.get("joint"))
        if target not in motor_of_joint:
            raise ModelError(f"URDF joint {jname!r} mimics {target!r}, which is not actuated")
        couplings.append(
            Coupling(
                jname,
                motor_of_joint[target],
                gain=float(mimic.get("multiplier", "1")),
                offset=float(mimic.get("offset", "0")),
                mechanism="mimic",
                mimic_of=target,
            )
        )
    if not motors:
        raise ModelError(f"URDF file {urdf_path} has no actuated joint")

    finger_links: dict[str, tuple[str, ...]] = {}
    for link in link_specs:
        if link.joint is not None and link.joint.name in motor_of_joint:
            subtree = [link.name]
            queue = list(children.get(link.name, []))
            while queue:
                current = queue.pop(0)
                subtree.append(current)
                queue.extend(children.get(current, []))
            finger_links[motor_of_joint[link.joint.name]] = tuple(subtree)

    open_preset = {m.name: float(np.clip(0.0, *m.range)) for m in motors}
    return HandSpec(
        name=name or str(robot.get("name", urdf_path.stem)),
        side="left" if side == "left" else "right",  # narrowed for the type checker
        links=tuple(link_specs),
        motors=tuple(motors),
        couplings=tuple(couplings),
        presets={"open": open_preset},
        tip_sites=tuple(tips),
        grasp_site=SiteSpec("grasp_site", roots[0]),
        mounts={},
        finger_links=finger_links,
        meshes=meshes,
        sources=f"imported from {urdf_path}",
    )
