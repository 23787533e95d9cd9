"""ObjectSpec: one graspable object (meshes, mass, friction, contact parameters, metadata).

Frames and units: every quantity is in the object frame, whose origin is the centre of the
bottom face of the object's axis-aligned bounding box (so ``z = 0`` is where it stands on a
table) and whose z axis points up; lengths in m, mass in kg, inertia in kg m^2, volume in m^3.
Mesh files hold the geometry at scale 1; ``ObjectSpec.scale`` multiplies them, and the mass,
centre of mass, inertia and metadata stored in a spec describe the scaled object.

Contact parameters (documented defaults of :class:`ContactParams`, chosen for stable grasps and
checked by the drop test in ``tests/test_objects_scene.py``):

- ``condim = 4``: sliding plus torsional friction, so a two-finger pinch resists spinning about
  the contact normal (MuJoCo's ``condim 3`` lets a pinched object pivot freely). Round objects
  (balls) use ``condim = 6`` so that rolling friction stops them rolling away.
- ``friction = (0.8, 0.005, 0.0001)``: sliding 0.8 is within the 0.5-1.0 static friction of
  rubber finger pads on plastic, glass and cardboard (assumption; seed 004 2.1.1 cites a table
  of friction coefficients of daily objects without the figures); torsional 0.005 m and rolling
  0.0001 m are MuJoCo's defaults.
- ``solref = (0.005, 1.0)``: a 5 ms time constant, critically damped. MuJoCo needs the time
  constant to be at least twice the timestep (2 ms in :data:`DROP_TIMESTEP`); four times
  stiffer than MuJoCo's 20 ms default: dropped from 10 mm (0.44 m/s at impact) an object sinks
  0.87 mm into the table at impact and about 1 um at rest (measured; 10 ms gave 1.67 mm at
  impact, too close to the 2 mm bound). MuJoCo's contact softness is mass-normalised, so these
  depths do not depend on the object's mass.
- ``solimp = (0.95, 0.99, 0.001, 0.5, 2.0)``: impedance 0.95 rising to 0.99 within 1 mm of
  penetration (MuJoCo's default is 0.9-0.95), which keeps resting penetration well under the
  2 mm acceptance bound.
- ``margin = 0.0``, ``gap = 0.0``: contacts activate at touch; a positive margin would make
  fingers push on air and make penetration (negative distance) ambiguous.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import as_array, check_positive, check_range
from prosthesis_grasp.errors import ConfigError, MeshError

if TYPE_CHECKING:
    import trimesh
    from dm_control import mjcf

__all__ = [
    "CATEGORIES",
    "DEFAULT_MAX_APERTURE",
    "DROP_TIMESTEP",
    "MAX_MASS",
    "MAX_OBJECT_EXTENT",
    "MIN_OBJECT_EXTENT",
    "ContactParams",
    "ObjectMetadata",
    "ObjectSpec",
    "check_finite_vertices",
    "check_object_extent",
    "load_collision",
    "load_hulls",
]

#: Largest opening between the Mia's thumb and fingers (m): the thumb-tip to index-tip surface
#: distance of the open hand, ``HandSpec.max_aperture`` of ``mia_right`` (forward kinematics of
#: Prensilia's URDF). Kept here as a number so that the object library does not depend on the
#: hands package; tests/test_objects_catalog.py checks that the two agree. Other hands: pass
#: ``max_aperture`` (the CLI's ``--hand NAME`` reads it from the hand's spec).
DEFAULT_MAX_APERTURE = 0.105

#: Heaviest object accepted (kg). Seed 004 2.1.1: most objects of daily living weigh under 1 kg;
#: 2 kg leaves room for the heavy end of daily objects (YCB bleach cleanser 1.131 kg, Calli et al.
#: 2015 Table 1). The Mia's 70 N grasp force (seed 004 Table 4.1) does not bind first: with
#: friction 0.8 on two opposing pads it holds 2 * 0.8 * 70 / 9.81 = 11 kg statically.
MAX_MASS = 2.0

#: Largest bounding-box extent accepted (m): a 2 L PET bottle is about 0.33 m tall (assumption),
#: so anything past 0.5 m is taken as a unit error (a mesh in mm or cm).
MAX_OBJECT_EXTENT = 0.5

#: Smallest largest-extent accepted (m): a 5 mm object is below what the Mia can pick up (its
#: fingertips are about 10 mm wide, reference URDF collision spheres) or a mesh in the wrong unit.
MIN_OBJECT_EXTENT = 0.005


def check_object_extent(largest: float, name: str, *, too_large: str, too_small: str) -> None:
    """Refuse an object whose largest bounding-box extent (m) is outside the library's bounds.

    One check for every place an object enters (mesh import, trajectory sampling), so that
    they accept the same objects; each caller says what the user can do about it.

    Args:
        largest: the largest extent (m).
        name: what the object is, for the message (a file, an object spec).
        too_large: the remedy named when it exceeds :data:`MAX_OBJECT_EXTENT`.
        too_small: the remedy named when it is below :data:`MIN_OBJECT_EXTENT`.

    Raises:
        MeshError: out of bounds; the message gives the extent, the bound and its reason.
    """
    if largest > MAX_OBJECT_EXTENT:
        raise MeshError(
            f"{name}: largest extent {largest:.4g} m exceeds {MAX_OBJECT_EXTENT:g} m, the "
            f"largest hand-held object; {too_large}"
        )
    if largest < MIN_OBJECT_EXTENT:
        raise MeshError(
            f"{name}: largest extent {largest:.4g} m is below {MIN_OBJECT_EXTENT:g} m, the "
            f"smallest object the hand can pick up; {too_small}"
        )


def check_finite_vertices(vertices: NDArray[np.float64], name: str, *, remedy: str) -> None:
    """Refuse a mesh with a NaN or infinite vertex coordinate (mesh import, trajectory sampling).

    Args:
        vertices: the mesh's vertices, (N, 3).
        name: what the mesh is, for the message (a file, an object spec).
        remedy: what the message asks of the coordinates.

    Raises:
        MeshError: giving how many of the vertices are not finite.
    """
    bad = ~np.isfinite(vertices).all(axis=1)
    if bad.any():
        raise MeshError(
            f"{name}: {int(bad.sum())} of {len(vertices)} vertices are not finite (NaN or inf); "
            f"{remedy}"
        )


#: Physics timestep (s) for which the contact parameters are tuned (MuJoCo's default 2 ms).
DROP_TIMESTEP = 0.002

#: Object categories the library knows. A catalog addition of another category needs
#: ``new_category=True`` (CLI ``--new-category``): a new category becomes a training category.
CATEGORIES = ("ball", "bottle", "bowl", "box", "can", "cup", "cylinder", "irregular", "mug")


@dataclass(frozen=True)
class ContactParams:
    """MuJoCo contact parameters of an object's collision geoms (see the module docstring).

    Attributes:
        condim: contact dimensionality, 1, 3, 4 or 6.
        solref: (time constant s, damping ratio).
        solimp: (dmin, dmax, width m, midpoint, power).
        margin: distance (m) at which contacts activate.
        gap: distance (m) subtracted from the margin for force generation.
    """

    condim: int = 4
    solref: tuple[float, float] = (0.005, 1.0)
    solimp: tuple[float, float, float, float, float] = (0.95, 0.99, 0.001, 0.5, 2.0)
    margin: float = 0.0
    gap: float = 0.0

    def __post_init__(self) -> None:
        if self.condim not in (1, 3, 4, 6):
            raise ConfigError(f"condim must be one of 1, 3, 4, 6; got {self.condim!r}")
        solref = as_array("solref", self.solref, (2,))
        check_range("solref time constant", solref[0], 2 * DROP_TIMESTEP, 1.0, unit="s")
        check_range("solref damping ratio", solref[1], 0.1, 10.0)
        solimp = as_array("solimp", self.solimp, (5,))
        if not (0.0 < solimp[0] <= solimp[1] < 1.0):
            raise ConfigError(
                f"solimp needs 0 < dmin <= dmax < 1; got dmin={solimp[0]!r}, dmax={solimp[1]!r}"
            )
        check_positive("solimp width", solimp[2], unit="m")
        check_range("contact margin", self.margin, 0.0, 0.01, unit="m")
        check_range("contact gap", self.gap, 0.0, self.margin, unit="m")
        object.__setattr__(self, "solref", tuple(float(v) for v in solref))
        object.__setattr__(self, "solimp", tuple(float(v) for v in solimp))

    def to_dict(self) -> dict[str, Any]:
        """Return the parameters as plain YAML-ready values."""
        return {
            "condim": self.condim,
            "solref": list(self.solref),
            "solimp": list(self.solimp),
            "margin": self.margin,
            "gap": self.gap,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> ContactParams:
        """Build from :meth:`to_dict` output (missing keys take the defaults)."""
        known = {"condim", "solref", "solimp", "margin", "gap"}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ConfigError(
                f"unknown contact keys {unknown}; accepted keys are: {', '.join(sorted(known))}"
            )
        kwargs: dict[str, Any] = dict(data)
        for key in ("solref", "solimp"):
            if key in kwargs:
                kwargs[key] = tuple(kwargs[key])
        return cls(**kwargs)


@dataclass(frozen=True)
class ObjectMetadata:
    """Geometric summary of an object (object frame, m).

    Attributes:
        bbox_min: lower corner of the axis-aligned bounding box (m).
        bbox_max: upper corner of the axis-aligned bounding box (m).
        critical_dimension: the smallest graspable dimension (m): the minimum width of the
            convex hull over its face normals, i.e. the opening the hand needs to close around
            the object along its thinnest direction.
        volume: solid volume (m^3).
    """

    bbox_min: tuple[float, float, float]
    bbox_max: tuple[float, float, float]
    critical_dimension: float
    volume: float

    def __post_init__(self) -> None:
        lo = as_array("bbox_min", self.bbox_min, (3,))
        hi = as_array("bbox_max", self.bbox_max, (3,))
        if np.any(hi <= lo):
            raise ConfigError(f"bbox_max must exceed bbox_min; got {lo.tolist()}, {hi.tolist()}")
        check_positive("critical dimension", self.critical_dimension, unit="m")
        check_positive("volume", self.volume, unit="m^3")
        object.__setattr__(self, "bbox_min", tuple(float(v) for v in lo))
        object.__setattr__(self, "bbox_max", tuple(float(v) for v in hi))
        object.__setattr__(self, "critical_dimension", float(self.critical_dimension))
        object.__setattr__(self, "volume", float(self.volume))

    @property
    def extents(self) -> NDArray[np.float64]:
        """Bounding-box side lengths (m), shape (3,)."""
        return np.subtract(self.bbox_max, self.bbox_min)

    def scaled(self, factor: float) -> ObjectMetadata:
        """Return the metadata of the object scaled uniformly by ``factor``."""
        return ObjectMetadata(
            bbox_min=tuple(float(v) * factor for v in self.bbox_min),  # type: ignore[arg-type]
            bbox_max=tuple(float(v) * factor for v in self.bbox_max),  # type: ignore[arg-type]
            critical_dimension=self.critical_dimension * factor,
            volume=self.volume * factor**3,
        )

    def to_dict(self) -> dict[str, Any]:
        """Return the metadata as plain YAML-ready values."""
        return {
            "bbox_min": list(self.bbox_min),
            "bbox_max": list(self.bbox_max),
            "critical_dimension": self.critical_dimension,
            "volume": self.volume,
        }


def load_collision(path: Path) -> tuple[list[NDArray[np.float64]], list[NDArray[np.float64]]]:
    """Return the collision pieces stored in an ``.npz`` (object frame, m, scale 1).

    Returns:
        ``(hulls, spheres)``: convex hull vertex arrays ``hull_NNN`` (each (N >= 4, 3)) and
        sphere primitives ``sphere_NNN`` (each (4,): centre x, y, z and radius).

    Raises:
        MeshError: the file is missing, unreadable, holds no piece or a malformed one.
    """
    try:
        with np.load(path) as data:
            hulls = [
                np.asarray(data[k], dtype=np.float64)
                for k in sorted(data.files)
                if k.startswith("hull_")
            ]
            spheres = [
                np.asarray(data[k], dtype=np.float64)
                for k in sorted(data.files)
                if k.startswith("sphere_")
            ]
    except (OSError, ValueError) as exc:
        raise MeshError(f"{path}: cannot read collision pieces ({exc})") from exc
    if not hulls and not spheres:
        raise MeshError(f"{path}: holds no hull_NNN or sphere_NNN array")
    if any(h.ndim != 2 or h.shape[1] != 3 or len(h) < 4 for h in hulls):
        raise MeshError(f"{path}: expected hull_NNN arrays of shape (N >= 4, 3)")
    if any(s.shape != (4,) or s[3] <= 0.0 for s in spheres):
        raise MeshError(f"{path}: expected sphere_NNN arrays (x, y, z, radius > 0)")
    return hulls, spheres


def load_hulls(path: Path) -> list[NDArray[np.float64]]:
    """Return the convex hull vertex arrays stored in an ``.npz`` (see :func:`load_collision`)."""
    return load_collision(path)[0]


@dataclass(frozen=True)
class ObjectSpec:
    """One object of the catalog (see the module docstring for frames and units).

    Attributes:
        name: unique name in the catalog (letters, digits, ``_`` and ``-``).
        category: object category (``"bottle"``, ``"mug"``, ...).
        visual_mesh: path of the visual mesh file (OBJ/STL), object frame, scale 1.
        collision_file: path of the ``.npz`` holding the convex collision hulls.
        mass: mass (kg), at ``scale``.
        friction: MuJoCo friction (sliding, torsional m, rolling m).
        com: centre of mass in the object frame (m).
        inertia: inertia about the centre of mass in object-frame axes, MuJoCo ``fullinertia``
            order (Ixx, Iyy, Izz, Ixy, Ixz, Iyz), kg m^2.
        scale: uniform factor applied to the mesh files.
        metadata: bounding box, critical dimension and volume at ``scale``.
        contact: MuJoCo contact parameters of the collision geoms.
        source: provenance (generator and parameters, or imported file and its hash).
    """

    name: str
    category: str
    visual_mesh: Path
    collision_file: Path
    mass: float
    friction: tuple[float, float, float]
    com: tuple[float, float, float]
    inertia: tuple[float, float, float, float, float, float]
    metadata: ObjectMetadata
    scale: float = 1.0
    contact: ContactParams = field(default_factory=ContactParams)
    source: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not self.name or not all(c.isalnum() or c in "_-" for c in self.name):
            raise ConfigError(
                f"object name must be non-empty letters, digits, '_' or '-'; got {self.name!r}"
            )
        if not self.category or not all(c.isalnum() or c == "_" for c in self.category):
            raise ConfigError(
                f"object category must be non-empty letters, digits or '_'; got {self.category!r}"
            )
        check_range(f"mass of {self.name}", self.mass, 1e-3, MAX_MASS, unit="kg")
        friction = as_array("friction", self.friction, (3,))
        check_range("sliding friction", friction[0], 0.05, 3.0)
        check_range("torsional friction", friction[1], 0.0, 0.1, unit="m")
        check_range("rolling friction", friction[2], 0.0, 0.01, unit="m")
        com = as_array("centre of mass", self.com, (3,))
        inertia = as_array("inertia", self.inertia, (6,))
        matrix = _inertia_matrix(inertia)
        eig = np.linalg.eigvalsh(matrix)
        if eig[0] <= 0.0 or eig[0] + eig[1] < eig[2] * (1 - 1e-6):
            raise ConfigError(
                f"inertia of {self.name} must be positive definite and satisfy the triangle "
                f"inequality; got principal moments {eig.tolist()} kg m^2"
            )
        check_range("scale", self.scale, 0.1, 10.0)
        object.__setattr__(self, "visual_mesh", Path(self.visual_mesh))
        object.__setattr__(self, "collision_file", Path(self.collision_file))
        object.__setattr__(self, "mass", float(self.mass))
        object.__setattr__(self, "friction", tuple(float(v) for v in friction))
        object.__setattr__(self, "com", tuple(float(v) for v in com))
        object.__setattr__(self, "inertia", tuple(float(v) for v in inertia))
        object.__setattr__(self, "scale", float(self.scale))
        object.__setattr__(self, "source", dict(self.source))

    @property
    def inertia_matrix(self) -> NDArray[np.float64]:
        """The 3x3 inertia tensor about the centre of mass (kg m^2, object-frame axes)."""
        return _inertia_matrix(np.asarray(self.inertia))

    def with_scale(self, factor: float) -> ObjectSpec:
        """Return this object scaled uniformly by ``factor`` at the same density.

        Mass scales with ``factor**3``, the centre of mass with ``factor`` and the inertia with
        ``factor**5``.
        """
        factor = check_range("scale factor", factor, 0.1, 10.0)
        return replace(
            self,
            scale=self.scale * factor,
            mass=self.mass * factor**3,
            com=tuple(v * factor for v in self.com),  # type: ignore[arg-type]
            inertia=tuple(v * factor**5 for v in self.inertia),  # type: ignore[arg-type]
            metadata=self.metadata.scaled(factor),
        )

    def with_physics(
        self, *, mass: float | None = None, friction: tuple[float, float, float] | None = None
    ) -> ObjectSpec:
        """Return this object with another mass (inertia rescaled, same shape) or friction."""
        new_mass = self.mass if mass is None else float(mass)
        ratio = new_mass / self.mass
        return replace(
            self,
            mass=new_mass,
            inertia=tuple(v * ratio for v in self.inertia),  # type: ignore[arg-type]
            friction=self.friction if friction is None else friction,
        )

    def load_mesh(self) -> trimesh.Trimesh:
        """Return the visual mesh at ``scale`` in the object frame (m).

        Raises:
            MeshError: the file is missing or is not a triangle mesh.
        """
        import trimesh

        try:
            mesh = trimesh.load_mesh(self.visual_mesh, process=False)
        except (OSError, ValueError) as exc:
            raise MeshError(f"{self.visual_mesh}: cannot read visual mesh ({exc})") from exc
        if not isinstance(mesh, trimesh.Trimesh):
            raise MeshError(f"{self.visual_mesh}: not a single triangle mesh")
        if self.scale != 1.0:
            mesh.apply_scale(self.scale)
        return mesh

    def load_hulls(self) -> list[NDArray[np.float64]]:
        """Return the collision hulls' vertices at ``scale`` (each (N, 3), object frame, m)."""
        return [h * self.scale for h in load_hulls(self.collision_file)]

    def load_spheres(self) -> list[NDArray[np.float64]]:
        """Return the sphere collision primitives at ``scale`` (each (x, y, z, radius), m)."""
        return [s * self.scale for s in load_collision(self.collision_file)[1]]

    def mjcf_model(self) -> mjcf.RootElement:
        """Return an attachable MJCF model of this object (no free joint; the scene adds one).

        The model's worldbody holds one body, ``object``, with the explicit inertial of this
        spec, the visual mesh as a group-2 geom without contacts and one group-3 collision geom
        per convex hull or sphere (``collision_NNN``) carrying the friction and contact parameters.
        """
        from dm_control import mjcf

        root = mjcf.RootElement(model=self.name)
        c = self.contact
        root.default.add(
            "default",
            dclass="visual",
        ).geom.set_attributes(type="mesh", group=2, contype=0, conaffinity=0, density=0)
        root.default.add("default", dclass="collision").geom.set_attributes(
            type="mesh",
            group=3,
            condim=c.condim,
            friction=list(self.friction),
            solref=list(c.solref),
            solimp=list(c.solimp),
            margin=c.margin,
            gap=c.gap,
            density=0,
            rgba=[0.8, 0.3, 0.3, 0.5],
        )
        scale = [self.scale] * 3
        # "convex" inertia: MuJoCo's mesh inertia is unused (the body inertial is explicit) and the
        # convex variant never fails on an open visual mesh.
        root.asset.add(
            "mesh",
            name="visual",
            file=mjcf.Asset(self.visual_mesh.read_bytes(), self.visual_mesh.suffix.lower()),
            scale=scale,
            inertia="convex",
        )
        body = root.worldbody.add("body", name="object")
        body.add("inertial", pos=list(self.com), mass=self.mass, fullinertia=list(self.inertia))
        body.add("geom", name="visual", dclass="visual", mesh="visual", rgba=_rgba(self.category))
        hulls, spheres = load_collision(self.collision_file)
        for i, hull in enumerate(hulls):
            name = f"collision_{i:03d}"
            root.asset.add("mesh", name=name, vertex=hull.ravel().tolist(), scale=scale)
            body.add("geom", name=name, dclass="collision", mesh=name)
        for j, sphere in enumerate(spheres):
            body.add(
                "geom",
                name=f"collision_{len(hulls) + j:03d}",
                dclass="collision",
                type="sphere",
                pos=(sphere[:3] * self.scale).tolist(),
                size=[float(sphere[3] * self.scale)],
            )
        return root

    def to_dict(self, root: Path) -> dict[str, Any]:
        """Return the catalog entry (paths relative to the catalog folder ``root``)."""
        return {
            "name": self.name,
            "category": self.category,
            "visual_mesh": _relative(self.visual_mesh, root),
            "collision_file": _relative(self.collision_file, root),
            "mass": self.mass,
            "friction": list(self.friction),
            "com": list(self.com),
            "inertia": list(self.inertia),
            "scale": self.scale,
            "metadata": self.metadata.to_dict(),
            "contact": self.contact.to_dict(),
            "source": dict(self.source),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], root: Path) -> ObjectSpec:
        """Build from a catalog entry written by :meth:`to_dict`.

        Raises:
            ConfigError: a key is missing or a value is out of range.
        """
        required: tuple[str, ...] = ("name", "category", "visual_mesh", "collision_file")
        required += ("mass", "friction", "com", "inertia", "metadata")
        missing = [k for k in required if k not in data]
        if missing:
            raise ConfigError(
                f"catalog entry {data.get('name', '?')!r} lacks keys {missing}; "
                f"required keys are: {', '.join(required)}"
            )
        meta = data["metadata"]
        return cls(
            name=str(data["name"]),
            category=str(data["category"]),
            visual_mesh=root / str(data["visual_mesh"]),
            collision_file=root / str(data["collision_file"]),
            mass=float(data["mass"]),
            friction=tuple(data["friction"]),
            com=tuple(data["com"]),
            inertia=tuple(data["inertia"]),
            scale=float(data.get("scale", 1.0)),
            metadata=ObjectMetadata(
                bbox_min=tuple(meta["bbox_min"]),
                bbox_max=tuple(meta["bbox_max"]),
                critical_dimension=float(meta["critical_dimension"]),
                volume=float(meta["volume"]),
            ),
            contact=ContactParams.from_dict(data.get("contact", {})),
            source=dict(data.get("source", {})),
        )


def _inertia_matrix(six: NDArray[np.float64]) -> NDArray[np.float64]:
    ixx, iyy, izz, ixy, ixz, iyz = (float(v) for v in six)
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


def _relative(path: Path, root: Path) -> str:
    try:
        return Path(path).resolve().relative_to(Path(root).resolve()).as_posix()
    except ValueError:
        return Path(path).resolve().as_posix()


_PALETTE = (
    (0.85, 0.37, 0.01),
    (0.46, 0.44, 0.70),
    (0.11, 0.62, 0.47),
    (0.91, 0.16, 0.54),
    (0.40, 0.65, 0.12),
    (0.90, 0.67, 0.01),
    (0.65, 0.46, 0.11),
    (0.20, 0.50, 0.80),
    (0.60, 0.60, 0.60),
)


def _rgba(category: str) -> list[float]:
    """A fixed colour per category (for renders only)."""
    index = sum(category.encode()) % len(_PALETTE)
    return [*_PALETTE[index], 1.0]
