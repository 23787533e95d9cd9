"""Mesh import (STL, OBJ, PLY, GLB, OFF): read, repair, validate, decompose, mass.

:func:`import_mesh` turns a file into :class:`~prosthesis_grasp.objects.assets.ObjectAssets`
entirely in memory; nothing is written except the CoACD cache entry. Writing into a catalog is
:meth:`prosthesis_grasp.objects.catalog.Catalog.add`, which is atomic.

Repairs: duplicate vertices merged, degenerate and duplicate faces and unreferenced vertices
dropped, winding and normals made consistent, small holes filled. Rejections (each a
:class:`~prosthesis_grasp.errors.MeshError` naming the file): not a readable mesh, no triangles,
non-finite vertices, zero volume (flat), out-of-range size (wrong units), smallest graspable
dimension wider than the hand's aperture, mass above
:data:`~prosthesis_grasp.objects.spec.MAX_MASS`.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path
from typing import Literal

import numpy as np
import trimesh

from prosthesis_grasp._checks import check_positive, check_range
from prosthesis_grasp.errors import ConfigError, MeshError
from prosthesis_grasp.objects.assets import DEFAULT_FRICTION, ObjectAssets
from prosthesis_grasp.objects.decompose import CoacdParams, decompose
from prosthesis_grasp.objects.geometry import critical_dimension, hull_mesh
from prosthesis_grasp.objects.spec import (
    DEFAULT_MAX_APERTURE,
    MAX_MASS,
    MAX_OBJECT_EXTENT,
    MIN_OBJECT_EXTENT,
    ContactParams,
)

__all__ = ["CONVEX_RATIO", "DEFAULT_DENSITY", "SUPPORTED_SUFFIXES", "import_mesh", "read_mesh"]

#: Default density (kg/m^3): water, i.e. a full drink container. Scanned meshes are closed solids
#: while most real objects are hollow, so this overestimates them: pass a measured mass instead.
DEFAULT_DENSITY = 1000.0

#: File suffixes accepted (trimesh readers).
SUPPORTED_SUFFIXES = (".glb", ".obj", ".off", ".ply", ".stl")

#: A watertight mesh whose volume is at least this fraction of its convex hull's is taken as
#: convex (one hull) without running CoACD.
CONVEX_RATIO = 0.97

Decompose = Literal["auto", "always", "never"]


def read_mesh(path: Path, *, scale: float = 1.0) -> trimesh.Trimesh:
    """Read and repair a mesh file, scaled by ``scale`` (file units to m).

    Raises:
        MeshError: the file is missing, not a mesh, has no triangles or non-finite vertices.
    """
    path = Path(path)
    scale = check_positive("mesh scale", scale)
    if path.suffix.lower() not in SUPPORTED_SUFFIXES:
        raise MeshError(
            f"{path}: unsupported mesh format {path.suffix!r}; "
            f"accepted: {', '.join(SUPPORTED_SUFFIXES)}"
        )
    if not path.is_file():
        raise MeshError(f"{path}: no such file")
    try:
        loaded = trimesh.load(path, force="mesh", process=False)
    except Exception as exc:  # trimesh's readers raise many types on garbage
        raise MeshError(f"{path}: not a readable mesh ({type(exc).__name__}: {exc})") from exc
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise MeshError(f"{path}: not a triangle mesh (no faces found)")
    vertices = np.asarray(loaded.vertices, dtype=np.float64)
    bad = ~np.isfinite(vertices).all(axis=1)
    if bad.any():
        raise MeshError(
            f"{path}: {int(bad.sum())} of {len(vertices)} vertices are not finite (NaN or inf); "
            "all coordinates must be finite"
        )
    mesh = trimesh.Trimesh(vertices * scale, np.asarray(loaded.faces), process=False)
    mesh.merge_vertices()
    mesh.update_faces(mesh.nondegenerate_faces() & mesh.unique_faces())
    mesh.remove_unreferenced_vertices()
    if len(mesh.faces) == 0:
        raise MeshError(f"{path}: every face is degenerate (zero area)")
    trimesh.repair.fix_winding(mesh)
    trimesh.repair.fix_inversion(mesh)
    if not mesh.is_watertight:
        trimesh.repair.fill_holes(mesh)
    return mesh


def _default_name(path: Path) -> str:
    name = re.sub(r"[^A-Za-z0-9_-]+", "_", path.stem).strip("_")
    return name or "object"


def import_mesh(
    path: Path,
    category: str,
    *,
    name: str | None = None,
    mass: float | None = None,
    density: float = DEFAULT_DENSITY,
    scale: float = 1.0,
    friction: tuple[float, float, float] = DEFAULT_FRICTION,
    contact: ContactParams | None = None,
    max_aperture: float = DEFAULT_MAX_APERTURE,
    decomposition: Decompose = "auto",
    coacd_params: CoacdParams | None = None,
    cache_dir: Path | None = None,
) -> ObjectAssets:
    """Read, repair and check a mesh file and return it as object assets (nothing written).

    Args:
        path: mesh file (STL, OBJ, PLY, GLB, OFF).
        category: object category recorded in the catalog.
        name: catalog name (default: the file's stem).
        mass: mass (kg); when ``None``, ``density`` times the solid volume.
        density: density (kg/m^3) used when ``mass`` is ``None``.
        scale: factor from file units to m (0.001 for a mesh in mm).
        friction: MuJoCo friction (sliding, torsional m, rolling m).
        contact: contact parameters (default :class:`ContactParams`).
        max_aperture: the hand's largest opening (m); objects whose smallest graspable dimension
            exceeds it are rejected. Default :data:`DEFAULT_MAX_APERTURE` (the Mia's).
        decomposition: ``"auto"`` runs CoACD unless the mesh is convex, ``"always"`` runs it,
            ``"never"`` uses the single convex hull.
        coacd_params: CoACD settings.
        cache_dir: CoACD cache folder (default: see ``decompose``).

    Raises:
        MeshError: the file cannot be used (message names the file and the problem).
        ConfigError: an argument is out of range.
    """
    path = Path(path)
    if decomposition not in ("auto", "always", "never"):
        raise ConfigError(
            f"decomposition must be one of 'auto', 'always', 'never'; got {decomposition!r}"
        )
    check_positive("max aperture", max_aperture, unit="m")
    density = check_range("density", density, 10.0, 20000.0, unit="kg/m^3")
    mesh = read_mesh(path, scale=scale)
    extents = np.asarray(mesh.extents, dtype=np.float64)
    largest = float(extents.max())
    if largest > MAX_OBJECT_EXTENT:
        raise MeshError(
            f"{path}: largest extent {largest:.4g} m exceeds {MAX_OBJECT_EXTENT:g} m for a "
            f"hand-held object; wrong units? pass a scale (0.001 for mm, 0.01 for cm)"
        )
    if largest < MIN_OBJECT_EXTENT:
        raise MeshError(
            f"{path}: largest extent {largest:.4g} m is below {MIN_OBJECT_EXTENT:g} m; "
            "wrong units? pass a scale (1000 for a mesh in km-scaled units)"
        )
    centred = np.asarray(mesh.vertices) - np.asarray(mesh.vertices).mean(axis=0)
    thinnest = float(np.linalg.svd(centred, compute_uv=False)[-1] / np.sqrt(len(centred)))
    if thinnest < 1e-6:
        raise MeshError(f"{path}: zero volume (the mesh is flat); a closed solid is needed")
    hull = hull_mesh(np.asarray(mesh.vertices))
    if not hull.volume > 1e-9:
        raise MeshError(
            f"{path}: zero volume (convex hull {hull.volume:.3g} m^3); a closed solid is needed"
        )
    bounds = np.asarray(mesh.bounds)
    shift = -np.array(
        [0.5 * (bounds[0, 0] + bounds[1, 0]), 0.5 * (bounds[0, 1] + bounds[1, 1]), bounds[0, 2]]
    )
    mesh.apply_translation(shift)
    width = critical_dimension(np.asarray(mesh.vertices))
    if width > max_aperture:
        raise MeshError(
            f"{path}: smallest graspable dimension {width:.4g} m exceeds the hand's maximum "
            f"aperture {max_aperture:g} m; the object does not fit any hand opening"
        )
    watertight = bool(mesh.is_watertight and mesh.volume > 0.0)
    convex = watertight and mesh.volume >= CONVEX_RATIO * hull.volume
    if decomposition == "never" or (decomposition == "auto" and convex):
        hulls = [np.asarray(mesh.convex_hull.vertices, dtype=np.float64)]
    else:
        try:
            result = decompose(mesh, coacd_params, cache_dir=cache_dir)
        except MeshError as exc:
            raise MeshError(f"{path}: convex decomposition failed ({exc})") from exc
        hulls = [np.asarray(h.vertices, dtype=np.float64) for h in result.hulls]
    if mass is None:
        volume = (
            float(mesh.volume) if watertight else float(sum(hull_mesh(h).volume for h in hulls))
        )
        mass = density * volume
        how = f"density {density:g} kg/m^3 x volume {volume:.4g} m^3"
    else:
        how = "given"
    if not 1e-3 <= mass <= MAX_MASS:
        raise MeshError(
            f"{path}: mass {mass:.4g} kg ({how}) is outside [0.001, {MAX_MASS:g}] kg; "
            "pass the measured mass or a lower density"
        )
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    assets = ObjectAssets(
        name=name or _default_name(path),
        category=category,
        visual=mesh,
        hulls=tuple(hulls),
        mass=float(mass),
        friction=friction,
        contact=contact or ContactParams(),
        source={"file": path.name, "sha256": digest, "scale": scale, "mass_from": how},
    )
    return assets
