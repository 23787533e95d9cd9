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
    "MassProperties",
    "critical_dimension",
    "hull_mesh",
    "mass_properties",
    "metadata_of",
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
        from_hulls: True when the visual mesh was not watertight and the convex hulls gave the
            volume (overlaps between hulls are counted twice).
    """

    volume: float
    com: NDArray[np.float64]
    inertia: NDArray[np.float64]
    from_hulls: bool


def hull_mesh(vertices: NDArray[np.float64]) -> trimesh.Trimesh:
    """Return the convex hull of ``vertices`` ((N, 3), m) as a watertight mesh."""
    return trimesh.convex.convex_hull(np.asarray(vertices, dtype=np.float64))


def _six(tensor: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array(
        [tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[0, 1], tensor[0, 2], tensor[1, 2]]
    )


def mass_properties(
    visual: trimesh.Trimesh, hulls: Sequence[NDArray[np.float64]], mass: float
) -> MassProperties:
    """Return volume, centre of mass and inertia of a uniform solid of total ``mass`` (kg).

    The watertight visual mesh gives them exactly; an open visual mesh (common in scanned sets)
    falls back to the union of the convex hulls, each a uniform solid of the same density.

    Raises:
        MeshError: the solid has no positive volume.
    """
    if visual.is_watertight and visual.is_winding_consistent and visual.volume > 0.0:
        volume = float(visual.volume)
        com = np.asarray(visual.center_mass, dtype=np.float64)
        # trimesh's moment_inertia is about the centre of mass for density 1.
        tensor = np.asarray(visual.moment_inertia, dtype=np.float64) * (mass / volume)
        return MassProperties(volume, com, _six(tensor), from_hulls=False)
    pieces = [hull_mesh(h) for h in hulls]
    volumes = np.array([p.volume for p in pieces])
    volume = float(volumes.sum())
    if not volume > 0.0:
        raise MeshError(f"solid has no volume (got {volume!r} m^3)")
    centres = np.array([p.center_mass for p in pieces])
    com = (volumes[:, None] * centres).sum(axis=0) / volume
    density = mass / volume
    tensor = np.zeros((3, 3))
    for piece, vol, centre in zip(pieces, volumes, centres, strict=True):
        d = centre - com
        # Parallel-axis theorem moves each hull's inertia to the common centre of mass.
        tensor += piece.moment_inertia * density + density * vol * (
            np.dot(d, d) * np.eye(3) - np.outer(d, d)
        )
    return MassProperties(volume, com, _six(tensor), from_hulls=True)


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
        bbox_min=tuple(bounds[0]),  # type: ignore[arg-type]
        bbox_max=tuple(bounds[1]),  # type: ignore[arg-type]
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
