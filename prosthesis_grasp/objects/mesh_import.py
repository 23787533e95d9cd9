"""Mesh import (STL, OBJ, PLY, GLB, OFF): read, repair, validate, decompose, mass.

:func:`import_mesh` turns a file into :class:`~prosthesis_grasp.objects.assets.ObjectAssets`
entirely in memory; nothing is written except the CoACD cache entry. Writing into a catalog is
:meth:`prosthesis_grasp.objects.catalog.Catalog.add`, which is atomic.

Repairs: duplicate vertices merged, degenerate and duplicate faces and unreferenced vertices
dropped, winding and normals made consistent, holes filled with fans. Holes whose total area is
at most :data:`SMALL_HOLE_FRACTION` of the surface (scan gaps) are filled and logged; larger
holes change what solid the file describes (an open cup filled across its rim becomes a full
cylinder) and are refused unless ``fill_holes=True``, which fills them with a warning that gives
the holes' size and the mass of the closed solid.

Rejections (each a :class:`~prosthesis_grasp.errors.MeshError` naming the file): not a readable
mesh, no triangles, non-finite vertices, a large hole (see above), more than one separate body
(unless ``largest_body=True``), zero volume (flat), out-of-range size (wrong units), smallest
graspable dimension wider than the hand's aperture, mass above
:data:`~prosthesis_grasp.objects.spec.MAX_MASS`.

Bodies: a catalog object is one rigid body. Connected pieces of the mesh whose surfaces come
within :data:`TOUCH_DISTANCE` of each other (or interpenetrate) form one body; a file holding
bodies farther apart (two objects in one GLB) is refused with their count and separation.

Mass from density: a single closed shell gives its volume exactly. Otherwise (overlapping shells,
a non-manifold mesh) the volume is that of the union of the convex collision hulls, computed by
:func:`~prosthesis_grasp.objects.geometry.solid_of_hulls`; hulls overlap, so their summed volume
would overstate the mass, and an overlap above :data:`OVERLAP_WARN_FRACTION` is reported.
"""

from __future__ import annotations

import hashlib
import logging
import re
import warnings
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import networkx as nx
import numpy as np
import trimesh
from numpy.typing import NDArray
from tqdm.auto import tqdm

from prosthesis_grasp._checks import check_positive, check_range
from prosthesis_grasp.errors import ConfigError, MeshError
from prosthesis_grasp.objects.assets import DEFAULT_FRICTION, ObjectAssets
from prosthesis_grasp.objects.decompose import CoacdParams, decompose
from prosthesis_grasp.objects.geometry import (
    Solid,
    closed_solid,
    critical_dimension,
    hull_mesh,
    solid_of,
    solid_of_hulls,
)
from prosthesis_grasp.objects.spec import (
    DEFAULT_MAX_APERTURE,
    MAX_MASS,
    MIN_OBJECT_EXTENT,
    ContactParams,
    check_finite_vertices,
    check_object_extent,
)

__all__ = [
    "CONVEX_RATIO",
    "DEFAULT_DENSITY",
    "MAX_EXACT_PIECES",
    "OVERLAP_WARN_FRACTION",
    "SMALL_HOLE_FRACTION",
    "SUPPORTED_SUFFIXES",
    "TOUCH_DISTANCE",
    "Hole",
    "find_holes",
    "import_mesh",
    "read_mesh",
]

logger = logging.getLogger(__name__)

#: Default density (kg/m^3): water, i.e. a full drink container. Scanned meshes are closed solids
#: while most real objects are hollow, so this overestimates them: pass a measured mass instead.
DEFAULT_DENSITY = 1000.0

#: File suffixes accepted (trimesh readers).
SUPPORTED_SUFFIXES = (".glb", ".obj", ".off", ".ply", ".stl")

#: A watertight mesh whose volume is at least this fraction of its convex hull's is taken as
#: convex (one hull) without running CoACD.
CONVEX_RATIO = 0.97

#: Holes whose total area is at most this fraction of the mesh's surface are filled without
#: asking (a scan's pin-holes); larger ones need ``fill_holes=True``. 1 %: a 3 mm gap on a
#: 70 mm can is 0.02 %, a missing lid of the same can 12 %.
SMALL_HOLE_FRACTION = 0.01

#: Pieces of a mesh whose surfaces come this close (m) belong to one body: 1 mm, the OBJ files'
#: resolution is 1 um and a fingertip's contact patch several mm, so a 1 mm seam is one object.
TOUCH_DISTANCE = 0.001

#: Up to this many connected pieces, which pieces touch is decided on their surfaces; above it
#: on their bounding boxes (the exact test runs a boolean per pair: about 7 s for 100 pieces).
MAX_EXACT_PIECES = 128

#: Collision hulls whose summed volume exceeds their union's by more than this fraction are
#: reported (the mass uses the union either way).
OVERLAP_WARN_FRACTION = 0.01

Decompose = Literal["auto", "always", "never"]

#: Stages of :func:`import_mesh` shown by its progress bar.
_STAGES = ("read and repair", "check", "convex decomposition", "mass")


@dataclass(frozen=True)
class Hole:
    """One boundary loop of an open mesh.

    Attributes:
        edges: number of boundary edges around it.
        perimeter: length of the loop (m).
        area: area of the loop (m^2; its vector area, exact for a planar loop).
    """

    edges: int
    perimeter: float
    area: float


def find_holes(mesh: trimesh.Trimesh) -> list[Hole]:
    """Return the holes (boundary loops) of ``mesh``, largest area first."""
    edges = np.asarray(mesh.edges)
    boundary = trimesh.grouping.group_rows(np.asarray(mesh.edges_sorted), require_count=1)
    if len(boundary) == 0:
        return []
    directed = edges[boundary]
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    graph = nx.Graph()
    graph.add_edges_from((int(a), int(b), {"i": i}) for i, (a, b) in enumerate(directed))
    holes = []
    for component in nx.connected_components(graph):
        index = [d["i"] for _, _, d in graph.subgraph(component).edges(data=True)]
        a = vertices[directed[index, 0]]
        b = vertices[directed[index, 1]]
        centre = a.mean(axis=0)
        # Vector area of a closed polygon: half the sum of (a - c) x (b - c) over its edges.
        area = 0.5 * float(np.linalg.norm(np.cross(a - centre, b - centre).sum(axis=0)))
        perimeter = float(np.linalg.norm(b - a, axis=1).sum())
        holes.append(Hole(edges=len(index), perimeter=perimeter, area=area))
    return sorted(holes, key=lambda h: -h.area)


def _describe_holes(holes: Sequence[Hole], surface: float) -> str:
    total = sum(h.area for h in holes)
    big = holes[0]
    return (
        f"{len(holes)} hole{'s' if len(holes) != 1 else ''} of {1e6 * total:.0f} mm^2 in all, "
        f"{100 * total / surface:.1f} % of the surface (largest: {big.edges} edges, "
        f"{1e6 * big.area:.0f} mm^2, perimeter {1000 * big.perimeter:.0f} mm)"
    )


def _repair(path: Path, scale: float) -> trimesh.Trimesh:
    """Read ``path`` and apply the repairs that do not change the solid (no hole filling)."""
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
    check_finite_vertices(vertices, str(path), remedy="all coordinates must be finite")
    mesh = trimesh.Trimesh(vertices * scale, np.asarray(loaded.faces), process=False)
    if float(np.ptp(vertices, axis=0).max()) * scale < MIN_OBJECT_EXTENT:
        # Before merging: at that size merging and repair erase the mesh and would hide the
        # unit error behind "degenerate" or "open" (the too-large side waits for the largest
        # body to be chosen).
        _unit_check(path, mesh)
    mesh.merge_vertices()
    mesh.update_faces(mesh.nondegenerate_faces() & mesh.unique_faces())
    mesh.remove_unreferenced_vertices()
    if len(mesh.faces) == 0:
        raise MeshError(f"{path}: every face is degenerate (zero area)")
    # A flat sheet is refused as flat before its outline is taken for a hole.
    centred = np.asarray(mesh.vertices) - np.asarray(mesh.vertices).mean(axis=0)
    thinnest = float(np.linalg.svd(centred, compute_uv=False)[-1] / np.sqrt(len(centred)))
    if thinnest < 1e-6:
        raise MeshError(f"{path}: zero volume (the mesh is flat); a closed solid is needed")
    trimesh.repair.fix_winding(mesh)
    trimesh.repair.fix_inversion(mesh)
    return mesh


@dataclass(frozen=True)
class _Filled:
    """Holes :func:`_fill` closed: ``text`` describes them, ``large`` says they needed asking."""

    holes: tuple[Hole, ...]
    text: str
    large: bool


def _fill(path: Path, mesh: trimesh.Trimesh, fill_holes: bool) -> _Filled | None:
    """Fill ``mesh``'s holes in place (see the module docstring); ``None`` when it had none."""
    holes = find_holes(mesh)
    if not holes:
        return None
    surface = float(mesh.area)
    total = sum(h.area for h in holes)
    text = _describe_holes(holes, surface)
    large = total > SMALL_HOLE_FRACTION * surface
    if large and not fill_holes:
        raise MeshError(
            f"{path}: the mesh is open: {text}, above the {100 * SMALL_HOLE_FRACTION:g} % "
            "filled without asking; filling closes the solid across the opening (an open cup "
            "becomes a full one) and changes its mass. Close the mesh, or pass fill_holes=True "
            "(CLI: --fill-holes) to fill it with flat fans"
        )
    trimesh.repair.fill_holes(mesh, use_fan=True)
    trimesh.repair.fix_winding(mesh)
    trimesh.repair.fix_inversion(mesh)
    logger.info("%s: filled %s", path, text)
    return _Filled(tuple(holes), text, large)


def read_mesh(path: Path, *, scale: float = 1.0, fill_holes: bool = False) -> trimesh.Trimesh:
    """Read and repair a mesh file, scaled by ``scale`` (file units to m).

    Args:
        path: the mesh file.
        scale: factor from file units to m.
        fill_holes: fill holes larger than :data:`SMALL_HOLE_FRACTION` of the surface (see the
            module docstring) instead of refusing the file.

    Raises:
        MeshError: the file is missing, not a mesh, has no triangles, non-finite vertices or a
            large hole.
    """
    mesh = _repair(path, scale)
    _fill(Path(path), mesh, fill_holes)
    return mesh


def _bodies(mesh: trimesh.Trimesh) -> list[trimesh.Trimesh]:
    """Return the bodies of ``mesh``: groups of pieces that touch or overlap (largest first)."""
    pieces = list(mesh.split(only_watertight=False))
    if len(pieces) <= 1:
        return [mesh]
    graph = nx.Graph()
    graph.add_nodes_from(range(len(pieces)))
    lower = np.array([p.bounds[0] for p in pieces])
    upper = np.array([p.bounds[1] for p in pieces])
    for i in range(len(pieces)):
        for j in range(i + 1, len(pieces)):
            # Boxes farther apart than the touch distance cannot touch.
            if np.any(lower[i] - upper[j] > TOUCH_DISTANCE) or np.any(
                lower[j] - upper[i] > TOUCH_DISTANCE
            ):
                continue
            # Many pieces (a scan's debris): near boxes are taken as touching, which only errs
            # towards one body; the exact test is for the few pieces of a modelled object.
            if len(pieces) > MAX_EXACT_PIECES or _gap(pieces[i], pieces[j]) <= TOUCH_DISTANCE:
                graph.add_edge(i, j)
    groups = [_concatenate([pieces[k] for k in sorted(c)]) for c in nx.connected_components(graph)]
    return sorted(groups, key=lambda g: -float(hull_mesh(np.asarray(g.vertices)).volume))


def _concatenate(parts: Sequence[trimesh.Trimesh]) -> trimesh.Trimesh:
    """One mesh of ``parts`` (trimesh's ``concatenate`` is typed for any geometry)."""
    joined = trimesh.util.concatenate(list(parts))
    if not isinstance(joined, trimesh.Trimesh):
        raise MeshError(f"cannot join {len(parts)} mesh pieces into one triangle mesh")
    return joined


def _gap(a: trimesh.Trimesh, b: trimesh.Trimesh) -> float:
    """Distance (m) between the surfaces of ``a`` and ``b``, 0 when they overlap.

    Closed pieces overlap when their intersection has volume (manifold3d); otherwise the
    distance is the smallest from a vertex or face centre of one to the other's surface.
    """
    if a.is_watertight and b.is_watertight:
        try:
            common = trimesh.boolean.intersection([a, b], engine="manifold")
        except Exception:  # manifold3d raises its own types; fall back to distances
            common = None
        if isinstance(common, trimesh.Trimesh) and float(common.volume) > 0.0:
            return 0.0
    gaps = []
    for source, target in ((a, b), (b, a)):
        points = np.vstack([np.asarray(source.vertices), np.asarray(source.triangles_center)])
        _, distance, _ = trimesh.proximity.closest_point(target, points)
        gaps.append(float(np.min(distance)))
    return min(gaps)


def _one_body(path: Path, mesh: trimesh.Trimesh, largest_body: bool) -> trimesh.Trimesh:
    """Return ``mesh`` if it is one body, else its largest body (``largest_body``) or refuse."""
    bodies = _bodies(mesh)
    if len(bodies) == 1:
        return mesh
    gaps = [_gap(bodies[0], other) for other in bodies[1:]]
    extents = ", ".join(
        " x ".join(f"{1000 * e:.0f}" for e in np.asarray(b.extents)) + " mm" for b in bodies[:4]
    )
    text = (
        f"{len(bodies)} separate bodies ({extents}{', ...' if len(bodies) > 4 else ''}); "
        f"the nearest is {1000 * min(gaps):.1f} mm from the largest"
    )
    if not largest_body:
        raise MeshError(
            f"{path}: the file holds {text}, more than {1000 * TOUCH_DISTANCE:g} mm apart; a "
            "catalog object is one rigid body. Export one object per file, or pass "
            "largest_body=True (CLI: --largest-body) to keep the largest"
        )
    warnings.warn(
        f"{path}: the file holds {text}; kept the largest ({len(bodies[0].faces)} faces) and "
        f"dropped {len(bodies) - 1}",
        UserWarning,
        stacklevel=3,
    )
    return bodies[0]


def _unit_check(path: Path, mesh: trimesh.Trimesh) -> None:
    check_object_extent(
        float(np.asarray(mesh.extents, dtype=np.float64).max()),
        str(path),
        too_large="wrong units? pass a scale (0.001 for mm, 0.01 for cm)",
        too_small="wrong units? pass a scale (1000 for a mesh in km-scaled units)",
    )


@contextmanager
def _stages(path: Path, progress: bool | None) -> Iterator[tqdm[str]]:
    """A progress bar over the import's stages (``progress=None``: shown on a terminal only)."""
    bar: tqdm[str] = tqdm(
        total=len(_STAGES),
        desc=f"import {path.name}",
        unit="stage",
        disable=None if progress is None else not progress,
        leave=False,
    )
    try:
        yield bar
    finally:
        bar.close()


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
    fill_holes: bool = False,
    largest_body: bool = False,
    progress: bool | None = None,
) -> ObjectAssets:
    """Read, repair and check a mesh file and return it as object assets (nothing written).

    Args:
        path: mesh file (STL, OBJ, PLY, GLB, OFF).
        category: object category recorded in the catalog (the catalog checks it is known).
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
        fill_holes: fill holes above :data:`SMALL_HOLE_FRACTION` of the surface (with a warning
            giving their size and the closed solid's mass) instead of refusing the file.
        largest_body: keep the largest of several separate bodies (with a warning) instead of
            refusing the file.
        progress: show a progress bar over the stages; ``None`` shows it on a terminal only.

    Raises:
        MeshError: the file cannot be used (message names the file and the problem).
        ConfigError: an argument is out of range.

    Warns:
        UserWarning: large holes were filled (``fill_holes``), bodies dropped (``largest_body``),
            or the collision hulls overlap by more than :data:`OVERLAP_WARN_FRACTION` (their
            union gives the mass).
    """
    path = Path(path)
    if decomposition not in ("auto", "always", "never"):
        raise ConfigError(
            f"decomposition must be one of 'auto', 'always', 'never'; got {decomposition!r}"
        )
    check_positive("max aperture", max_aperture, unit="m")
    density = check_range("density", density, 10.0, 20000.0, unit="kg/m^3")
    with _stages(path, progress) as bar:
        bar.set_postfix_str(_STAGES[0])
        mesh = _repair(path, scale)
        filled = _fill(path, mesh, fill_holes)
        bar.update()
        bar.set_postfix_str(_STAGES[1])
        mesh = _one_body(path, mesh, largest_body)
        _unit_check(path, mesh)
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
        bar.update()
        bar.set_postfix_str(_STAGES[2])
        # Convex when the solid the mesh bounds (several shells: their union) fills its hull.
        closed = closed_solid(mesh)
        convex = closed is not None and closed.mesh.volume >= CONVEX_RATIO * hull.volume
        if decomposition == "never" or (decomposition == "auto" and convex):
            hulls = [np.asarray(mesh.convex_hull.vertices, dtype=np.float64)]
        else:
            try:
                result = decompose(mesh, coacd_params, cache_dir=cache_dir)
            except MeshError as exc:
                raise MeshError(f"{path}: convex decomposition failed ({exc})") from exc
            hulls = [np.asarray(h.vertices, dtype=np.float64) for h in result.hulls]
        bar.update()
        bar.set_postfix_str(_STAGES[3])
        volume = _solid_volume(path, closed, mesh, hulls, density, mass)
        if mass is None:
            mass = density * volume
            how = f"density {density:g} kg/m^3 x volume {volume:.4g} m^3"
        else:
            how = "given"
        if filled is not None and filled.large and how != "given":
            warnings.warn(
                f"{path}: filled {filled.text} with flat fans; "
                f"the closed solid is {volume:.4g} m^3, so mass {mass:.3f} kg at "
                f"{density:g} kg/m^3. If the object is open or hollow (a cup, a bowl) it is "
                "lighter: pass its measured mass",
                UserWarning,
                stacklevel=2,
            )
        if not 1e-3 <= mass <= MAX_MASS:
            raise MeshError(
                f"{path}: mass {mass:.4g} kg ({how}) is outside [0.001, {MAX_MASS:g}] kg; "
                "pass the measured mass or a lower density"
            )
        bar.update()
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    source: dict[str, object] = {
        "file": path.name,
        "sha256": digest,
        "scale": scale,
        "mass_from": how,
    }
    if filled is not None:
        source["filled_holes_mm2"] = round(1e6 * sum(h.area for h in filled.holes), 1)
    assets = ObjectAssets(
        name=name or _default_name(path),
        category=category,
        visual=mesh,
        hulls=tuple(hulls),
        mass=float(mass),
        friction=friction,
        contact=contact or ContactParams(),
        source=source,
    )
    return assets


def _solid_volume(
    path: Path,
    closed: Solid | None,
    mesh: trimesh.Trimesh,
    hulls: Sequence[NDArray[np.float64]],
    density: float,
    mass: float | None,
) -> float:
    """Volume (m^3) of the solid :func:`solid_of` takes (``closed``, else the hulls' union);
    warns (with figures) when the mesh's shells or hulls overlap by more than
    :data:`OVERLAP_WARN_FRACTION` or the mesh is non-manifold, where a plain sum of volumes
    would overstate it."""
    solid = closed if closed is not None else solid_of(mesh, hulls)
    volume = float(solid.mesh.volume)

    def mass_of(v: float) -> str:
        return f"{density * v:.3f} kg" if mass is None else f"(mass given: {mass:.3f} kg)"

    if (
        solid.basis == "union of shells"
        and sum(solid.shells) > (1.0 + OVERLAP_WARN_FRACTION) * volume
    ):
        total = sum(solid.shells)
        warnings.warn(
            f"{path}: the mesh's {len(solid.shells)} closed shells overlap: their volumes sum "
            f"to {total:.4g} m^3 but their union is {volume:.4g} m^3 "
            f"({100 * (total - volume) / volume:.1f} % counted twice); volume, centre of mass "
            f"and inertia use the union: {mass_of(volume)} (the sum would give "
            f"{mass_of(total)})",
            UserWarning,
            stacklevel=3,
        )
    elif solid.non_manifold_edges and solid.basis in ("union of shells", "closed surface"):
        covered = float(solid_of_hulls(hulls).volume)
        how = (
            "its closed surface"
            if solid.basis == "closed surface"
            else f"the union of its {solid.shell_count} closed shells"
        )
        edges = solid.non_manifold_edges
        warnings.warn(
            f"{path}: the mesh is non-manifold ({edges} edge{'s' if edges != 1 else ''} shared "
            f"by more than two faces); volume, centre of mass and inertia come from {how}: "
            f"{volume:.4g} m^3, {mass_of(volume)}. Its {len(hulls)} collision hulls cover "
            f"{covered:.4g} m^3 ({100 * (covered - volume) / volume:+.1f} %), which would "
            f"give {mass_of(covered)}",
            UserWarning,
            stacklevel=3,
        )
    elif solid.basis == "hulls":
        total = float(sum(hull_mesh(h).volume for h in hulls))
        if total > (1.0 + OVERLAP_WARN_FRACTION) * volume:
            warnings.warn(
                f"{path}: the mesh encloses no solid and its {len(hulls)} collision hulls "
                f"overlap: their volumes sum to {total:.4g} m^3 but their union is "
                f"{volume:.4g} m^3 ({100 * (total - volume) / volume:.1f} % counted twice); "
                f"volume, centre of mass and inertia use the union: {mass_of(volume)} (the sum "
                f"would give {mass_of(total)})",
                UserWarning,
                stacklevel=3,
            )
    return volume
