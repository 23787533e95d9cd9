"""Mesh maths for objects: mass properties, critical dimension, metadata, compact file output."""

from __future__ import annotations

import io
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh
from numpy.typing import NDArray

from prosthesis_grasp.errors import MeshError
from prosthesis_grasp.objects.spec import ObjectMetadata

__all__ = [
    "SOLID_BASES",
    "MassProperties",
    "Solid",
    "closed_solid",
    "critical_dimension",
    "hull_mesh",
    "mass_properties",
    "metadata_of",
    "solid_of",
    "solid_of_hulls",
    "write_hulls",
    "write_obj",
]


@dataclass(frozen=True)
class MassProperties:
    """Solid mass properties of an object (object frame).

    Attributes:
        volume: solid volume (m^3).
        com: centre of mass (m), shape (3,).
        inertia: MuJoCo ``fullinertia`` (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) about the centre of mass
            for the given mass (kg m^2).
        basis: what gave the solid, one of :data:`SOLID_BASES`.
    """

    volume: float
    com: NDArray[np.float64]
    inertia: NDArray[np.float64]
    basis: str

    @property
    def from_hulls(self) -> bool:
        """True when the union of the convex hulls gave the solid (the visual mesh encloses
        none, see :func:`solid_of`)."""
        return self.basis == "hulls"


#: What :func:`solid_of` takes as an object's solid, in the order it tries them.
SOLID_BASES = ("visual mesh", "union of shells", "closed surface", "hulls")


@dataclass(frozen=True)
class Solid:
    """The solid an object's mass fills (see :func:`solid_of`).

    Attributes:
        mesh: a closed surface bounding the solid (object frame, m).
        basis: one of :data:`SOLID_BASES`.
        shells: volumes (m^3) of the visual mesh's closed shells when they overlap (their sum
            exceeds ``mesh``'s volume), else empty.
        non_manifold_edges: edges of the visual mesh shared by more than two faces.
        shell_count: connected pieces of the visual mesh.
    """

    mesh: trimesh.Trimesh
    basis: str
    shells: tuple[float, ...] = ()
    non_manifold_edges: int = 0
    shell_count: int = 1


def hull_mesh(vertices: NDArray[np.float64]) -> trimesh.Trimesh:
    """Return the convex hull of ``vertices`` ((N, 3), m) as a watertight mesh."""
    return trimesh.convex.convex_hull(np.asarray(vertices, dtype=np.float64))


def solid_of_hulls(hulls: Sequence[NDArray[np.float64]]) -> trimesh.Trimesh:
    """Return the union of the convex hulls of ``hulls`` (each (N, 3), m) as one closed mesh.

    Overlapping hulls (CoACD's pieces overlap) count once, so the union's volume, centre of mass
    and inertia are those of the solid they cover.

    Raises:
        MeshError: the union cannot be computed or has no volume.
    """
    pieces = [hull_mesh(h) for h in hulls]
    if len(pieces) == 1:
        return pieces[0]
    try:
        union = trimesh.boolean.union(pieces, engine="manifold")
    except Exception as exc:  # manifold3d raises its own types
        raise MeshError(f"cannot unite {len(pieces)} collision hulls ({exc})") from exc
    if not isinstance(union, trimesh.Trimesh) or not union.volume > 0.0:
        raise MeshError(f"the union of {len(pieces)} collision hulls has no volume")
    return union


def _is_closed_surface(mesh: trimesh.Trimesh) -> bool:
    """True when every directed edge has its reverse as often: a closed, consistently oriented
    surface (possibly non-manifold), whose divergence-theorem volume is exact."""
    edges = np.asarray(mesh.edges, dtype=np.int64)
    n = len(mesh.vertices)
    forward = np.sort(edges[:, 0] * n + edges[:, 1])
    backward = np.sort(edges[:, 1] * n + edges[:, 0])
    return bool(np.array_equal(forward, backward))


def _non_manifold_edges(mesh: trimesh.Trimesh) -> int:
    """Number of edges of ``mesh`` shared by more than two faces."""
    _, counts = np.unique(np.asarray(mesh.edges_sorted), axis=0, return_counts=True)
    return int(np.sum(counts > 2))


def closed_solid(visual: trimesh.Trimesh) -> Solid | None:
    """Return the solid a closed visual mesh bounds, or ``None`` when it encloses none (open).

    In order of preference:

    1. ``visual mesh``: the visual mesh is one closed, manifold shell;
    2. ``union of shells``: it is several closed shells (they may overlap: their union, by
       manifold3d, counts each point once);
    3. ``closed surface``: it is closed and consistently oriented but non-manifold (edges shared
       by four faces): its own volume integrals are exact.

    Raises:
        MeshError: the union of the shells cannot be computed.
    """
    if (
        visual.is_watertight
        and visual.is_winding_consistent
        and visual.body_count == 1
        and visual.volume > 0.0
    ):
        return Solid(visual, "visual mesh")
    non_manifold = _non_manifold_edges(visual)
    shells = list(visual.split(only_watertight=False))
    if len(shells) > 1 and all(p.is_watertight and p.volume > 0.0 for p in shells):
        try:
            union = trimesh.boolean.union(shells, engine="manifold")
        except Exception as exc:  # manifold3d raises its own types
            raise MeshError(f"cannot unite the {len(shells)} shells of the mesh ({exc})") from exc
        volumes = tuple(float(p.volume) for p in shells)
        overlap = sum(volumes) > float(union.volume) * (1.0 + 1e-9)
        return Solid(
            union,
            "union of shells",
            shells=volumes if overlap else (),
            non_manifold_edges=non_manifold,
            shell_count=len(shells),
        )
    if _is_closed_surface(visual) and visual.volume > 0.0:
        return Solid(
            visual, "closed surface", non_manifold_edges=non_manifold, shell_count=len(shells)
        )
    return None


def solid_of(visual: trimesh.Trimesh, hulls: Sequence[NDArray[np.float64]]) -> Solid:
    """Return the solid an object's mass fills: :func:`closed_solid` of the visual mesh, or,
    when it encloses nothing (open), the union of the convex collision hulls (basis ``hulls``).

    Raises:
        MeshError: a union cannot be computed.
    """
    closed = closed_solid(visual)
    if closed is not None:
        return closed
    return Solid(
        solid_of_hulls(hulls),
        "hulls",
        non_manifold_edges=_non_manifold_edges(visual),
        shell_count=int(visual.body_count),
    )


def _six(tensor: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array(
        [tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[0, 1], tensor[0, 2], tensor[1, 2]]
    )


def mass_properties(
    visual: trimesh.Trimesh, hulls: Sequence[NDArray[np.float64]], mass: float
) -> MassProperties:
    """Return volume, centre of mass and inertia of a uniform solid of total ``mass`` (kg).

    The solid is :func:`solid_of`'s: the visual mesh when it is one closed shell, else the union
    of its shells, its closed non-manifold surface, or the union of the convex hulls.

    Raises:
        MeshError: the solid has no positive volume.
    """
    solid = solid_of(visual, hulls)
    volume = float(solid.mesh.volume)
    if not volume > 0.0:
        raise MeshError(f"solid has no volume (got {volume!r} m^3)")
    com = np.asarray(solid.mesh.center_mass, dtype=np.float64)
    # trimesh's moment_inertia is about the centre of mass for density 1.
    tensor = np.asarray(solid.mesh.moment_inertia, dtype=np.float64) * (mass / volume)
    return MassProperties(volume, com, _six(tensor), basis=solid.basis)


def critical_dimension(vertices: NDArray[np.float64]) -> float:
    """Return the minimum width (m) of the convex hull of ``vertices`` over its face normals.

    This is the smallest opening a parallel grasp needs (exact for prisms and cylinders, an
    upper bound within a few per cent for round shapes).
    """
    hull = hull_mesh(vertices)
    normals = np.asarray(hull.face_normals)
    projections = np.asarray(hull.vertices) @ normals.T
    widths = projections.max(axis=0) - projections.min(axis=0)
    return float(widths.min())


def metadata_of(visual: trimesh.Trimesh, volume: float) -> ObjectMetadata:
    """Return the bounding box, critical dimension and ``volume`` (m^3) of a visual mesh."""
    bounds = np.asarray(visual.bounds, dtype=np.float64)
    return ObjectMetadata(
        bbox_min=(float(bounds[0, 0]), float(bounds[0, 1]), float(bounds[0, 2])),
        bbox_max=(float(bounds[1, 0]), float(bounds[1, 1]), float(bounds[1, 2])),
        critical_dimension=critical_dimension(np.asarray(visual.vertices)),
        volume=volume,
    )


def write_obj(mesh: trimesh.Trimesh, path: Path) -> None:
    """Write ``mesh`` as a compact Wavefront OBJ (vertices to 1 um, no normals)."""
    buffer = io.StringIO()
    buffer.write("# prosthesis_grasp object mesh, metres\n")
    np.savetxt(buffer, np.asarray(mesh.vertices), fmt="v %.6f %.6f %.6f")
    np.savetxt(buffer, np.asarray(mesh.faces) + 1, fmt="f %d %d %d")
    Path(path).write_text(buffer.getvalue())


def write_hulls(
    hulls: Sequence[NDArray[np.float64]],
    path: Path,
    spheres: Sequence[NDArray[np.float64]] = (),
) -> None:
    """Write collision pieces to an ``.npz``: hull vertex arrays ((N, 3), m) as ``hull_NNN``,
    sphere primitives ((x, y, z, radius), m) as ``sphere_NNN``."""
    arrays = {
        f"hull_{i:03d}": np.round(np.asarray(h, dtype=np.float64), 6) for i, h in enumerate(hulls)
    }
    arrays.update(
        {f"sphere_{i:03d}": np.asarray(s, dtype=np.float64) for i, s in enumerate(spheres)}
    )
    with open(path, "wb") as handle:
        np.savez_compressed(handle, **arrays)  # type: ignore[arg-type]
