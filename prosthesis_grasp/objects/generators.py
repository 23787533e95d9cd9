"""Procedural generators of daily-living objects with analytic convex collision pieces.

Each generator draws its parameters from :data:`PARAMETER_RANGES` with the given
``numpy.random.Generator`` (the same seed gives the same object, bit for bit), builds a
watertight visual mesh in the object frame (origin at the centre of the bottom of the bounding
box, z up, m) and cuts the solid into convex pieces analytically, so no convex decomposition runs
at load time: revolved profiles are split into slabs where the profile radius is a concave
function of height, hollow walls into angular sectors (and height bands for curved walls), the
mug's handle into tube segments.

Sizes follow seed 004 2.1.1 (most objects of daily living weigh under 1 kg and have a dimension
under 10 cm); the source of each range is in the comment beside it.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import replace

import numpy as np
import trimesh
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp.objects.assets import DEFAULT_FRICTION, ObjectAssets
from prosthesis_grasp.objects.spec import ContactParams

__all__ = ["GENERATORS", "PARAMETER_RANGES", "generate", "generate_params"]

#: Angular resolution of revolved meshes (sections around the axis).
SECTIONS = 32
#: Angular sectors of hollow walls (convex pieces around the axis).
WALL_SECTORS = 12

Range = tuple[float, float]

#: Parameter ranges (m, kg, kg/m^3) per category and where each comes from.
PARAMETER_RANGES: dict[str, dict[str, Range]] = {
    "bottle": {
        # 500 ml PET bottle ~65 mm x 205 mm (task brief); 330 ml bottles ~56 mm (assumption).
        "body_radius": (0.028, 0.034),
        "height": (0.17, 0.22),
        # PCO 28 mm neck finish: ~14 mm outer radius; 26 mm finishes 13 mm (assumption).
        "neck_radius": (0.0125, 0.0145),
        "neck_height": (0.018, 0.028),
        # Shoulder as a fraction of the height (assumption, from common 500 ml bottles).
        "shoulder_fraction": (0.15, 0.28),
        # Full 500 ml: 0.5 kg water + ~0.02 kg PET; partly drunk down to half (assumption).
        "mass": (0.25, 0.53),
    },
    "can": {
        # Standard 330 ml can 66 mm x 122 mm (task brief); slim 250 ml ~53 mm wide, 500 ml
        # 66 mm x 168 mm, food cans (YCB tomato soup 67 x 102 mm, Calli et al. 2015) (assumption).
        "radius": (0.026, 0.034),
        "height": (0.095, 0.17),
        # Full 330 ml can ~0.345 kg (330 g drink + ~15 g aluminium); YCB tomato soup can
        # 0.349 kg, tuna can 0.171 kg (Calli et al. 2015, Table 1); 500 ml ~0.52 kg.
        "mass": (0.17, 0.52),
    },
    "mug": {
        # Ceramic mugs 80-90 mm wide, 90-105 mm tall (assumption); YCB mug 117 x 93 x 81 mm
        # including the handle (its STL's extents).
        "radius": (0.038, 0.044),
        "height": (0.085, 0.105),
        "wall": (0.004, 0.006),
        "bottom": (0.006, 0.010),
        "handle_reach": (0.022, 0.030),
        "handle_span": (0.050, 0.065),
        "handle_radius": (0.005, 0.007),
        # YCB plastic mug 0.118 kg (Calli et al. 2015, Table 1); ceramic mugs ~0.3-0.4 kg
        # (assumption).
        "mass": (0.12, 0.40),
    },
    "cup": {
        # Drinking glasses and tumblers 70-90 mm at the rim, tapered, 90-140 mm tall, 2.5-4 mm
        # wall (assumption).
        "top_radius": (0.035, 0.044),
        "bottom_ratio": (0.70, 0.88),
        "height": (0.09, 0.14),
        "wall": (0.0025, 0.004),
        "bottom": (0.006, 0.012),
        # Glass tumblers ~0.2-0.35 kg empty, plastic cups lighter (assumption).
        "mass": (0.10, 0.35),
    },
    "bowl": {
        # Small bowls 120-150 mm across, 45-65 mm deep (assumption); YCB bowl 159 x 53 mm (its
        # STL's extents) is at the top end. The rim, not the width, is grasped.
        "top_radius": (0.058, 0.075),
        "foot_ratio": (0.45, 0.60),
        "height": (0.045, 0.065),
        "wall": (0.004, 0.006),
        "bottom": (0.005, 0.008),
        # YCB bowl 0.147 kg (Calli et al. 2015, Table 1); ceramic ~0.3-0.4 kg (assumption).
        "mass": (0.14, 0.40),
    },
    "box": {
        # YCB boxes (Calli et al. 2015): gelatin 28 x 85 x 73 mm 0.097 kg, pudding
        # 35 x 110 x 89 mm 0.187 kg, sugar 38 x 89 x 175 mm 0.514 kg; the smallest side must
        # fit the hand (seed 004 2.1.1: a dimension under 10 cm).
        "size_x": (0.028, 0.065),
        "size_y": (0.06, 0.12),
        "size_z": (0.07, 0.18),
        "mass": (0.09, 0.52),
    },
    "ball": {
        # Golf ball 42.7 mm, 45.9 g (Rules of Golf); tennis ball 65-69 mm, 56-59 g (ITF);
        # baseball 73-75 mm, 142-149 g (MLB rules); YCB softball 96 mm 0.191 kg (Calli et al.
        # 2015). Mass is drawn within this span independently of the size.
        "radius": (0.021, 0.047),
        "mass": (0.045, 0.19),
    },
    "cylinder": {
        # Markers, dowels, spray cans and jars: 20-70 mm wide, 80-180 mm long (assumption).
        "radius": (0.010, 0.035),
        "height": (0.08, 0.18),
        # Wood 500-800 kg/m^3 to water-filled plastic ~1000 kg/m^3 (assumption); mass from
        # density and volume.
        "density": (500.0, 1000.0),
    },
    "irregular": {
        # Fruit-like blobs of 2-3 lobes: YCB lemon 29 g, pear, banana 66 g (Calli et al. 2015);
        # lobe semi-axes 18-32 mm (assumption); fruit density ~800-1000 kg/m^3 (assumption).
        "lobe_radius": (0.018, 0.032),
        "lobes": (2.0, 3.99),
        "density": (800.0, 1000.0),
    },
}


def generate_params(category: str, rng: np.random.Generator) -> dict[str, float]:
    """Draw one parameter set of ``category`` uniformly within :data:`PARAMETER_RANGES`.

    Raises:
        UnknownNameError: the category has no generator.
    """
    check_choice("generator category", category, PARAMETER_RANGES)
    ranges = PARAMETER_RANGES[category]
    lows = np.array([r[0] for r in ranges.values()])
    highs = np.array([r[1] for r in ranges.values()])
    values = rng.uniform(lows, highs)
    return {k: float(v) for k, v in zip(ranges, values, strict=True)}


def _ring(radius: float, z: float, n: int = SECTIONS, offset: float = 0.0) -> NDArray[np.float64]:
    theta = offset + np.arange(n) * (2.0 * np.pi / n)
    return np.column_stack([radius * np.cos(theta), radius * np.sin(theta), np.full(n, z)])


def _revolve(profile: list[tuple[float, float]]) -> trimesh.Trimesh:
    """Revolve a closed (r, z) profile that starts and ends on the axis."""
    mesh = trimesh.creation.revolve(np.asarray(profile, dtype=np.float64), sections=SECTIONS)
    mesh.merge_vertices()
    return mesh


def _slab_hulls(profile: list[tuple[float, float]], cuts: list[float]) -> list[NDArray[np.float64]]:
    """Convex pieces of a solid of revolution: hulls of its rings between height cuts."""
    rz = np.asarray(profile, dtype=np.float64)
    rz = rz[rz[:, 0] > 0.0]
    pieces = []
    for z0, z1 in itertools.pairwise(cuts):
        inside = rz[(rz[:, 1] >= z0 - 1e-12) & (rz[:, 1] <= z1 + 1e-12)]
        pieces.append(np.vstack([_ring(r, z) for r, z in inside]))
    return pieces


def _wall_hulls(
    outer: Callable[[NDArray[np.float64]], NDArray[np.float64]],
    wall: float,
    levels: NDArray[np.float64],
    bands: int,
) -> list[NDArray[np.float64]]:
    """Convex pieces of a hollow wall of revolution: sectors x height bands.

    Args:
        outer: outer radius (m) as a function of height (m).
        wall: horizontal wall thickness (m).
        levels: heights (m) sampled along the wall, ascending, from the cavity floor to the rim.
        bands: number of height bands (1 for a straight wall).
    """
    edges = np.linspace(0, len(levels) - 1, bands + 1).round().astype(int)
    theta = np.arange(WALL_SECTORS + 1) * (2.0 * np.pi / WALL_SECTORS)
    pieces = []
    for b0, b1 in itertools.pairwise(edges):
        z = levels[b0 : b1 + 1]
        r_out = outer(z)
        r_in = r_out - wall
        # Inner points sit at r_in / cos(pi / n): the inner face of each piece is then tangent
        # to the cavity's wall at mid-sector and never cuts into the cavity.
        r_in = r_in / np.cos(np.pi / WALL_SECTORS)
        for k in range(WALL_SECTORS):
            angles = np.array([theta[k], 0.5 * (theta[k] + theta[k + 1]), theta[k + 1]])
            c, s = np.cos(angles), np.sin(angles)
            # Outer points at three angles (covers the arc), inner at the two sector edges.
            out = np.stack([np.outer(r_out, c), np.outer(r_out, s), np.repeat(z[:, None], 3, 1)])
            inn = np.stack(
                [np.outer(r_in, c[[0, 2]]), np.outer(r_in, s[[0, 2]]), np.repeat(z[:, None], 2, 1)]
            )
            pieces.append(np.vstack([out.reshape(3, -1).T, inn.reshape(3, -1).T]))
    return pieces


def _bottle(p: dict[str, float]) -> tuple[trimesh.Trimesh, list[NDArray[np.float64]]]:
    radius, height, rn = p["body_radius"], p["height"], p["neck_radius"]
    neck_h = p["neck_height"]
    shoulder_h = p["shoulder_fraction"] * height
    body_h = height - shoulder_h - neck_h
    chamfer = 0.003  # base chamfer (m), assumption: moulded PET base edge
    t = np.linspace(0.0, 1.0, 7)[1:]
    # r(z) = rn + (R - rn) cos(pi/2 t) is concave in z, so the shoulder slab is convex.
    shoulder = [
        (rn + (radius - rn) * np.cos(0.5 * np.pi * ti), body_h + shoulder_h * ti) for ti in t
    ]
    profile = [(0.0, 0.0), (radius - chamfer, 0.0), (radius, chamfer), (radius, body_h)]
    profile += [(float(r), float(z)) for r, z in shoulder]
    profile += [(rn, height), (0.0, height)]
    cuts = [0.0, body_h, body_h + shoulder_h, height]
    return _revolve(profile), _slab_hulls(profile, cuts)


def _can(p: dict[str, float]) -> tuple[trimesh.Trimesh, list[NDArray[np.float64]]]:
    radius, height = p["radius"], p["height"]
    chamfer = 0.004  # rolled rim and base dome edge (m), assumption
    profile = [
        (0.0, 0.0),
        (radius - chamfer, 0.0),
        (radius, chamfer),
        (radius, height - chamfer),
        (radius - chamfer, height),
        (0.0, height),
    ]
    return _revolve(profile), _slab_hulls(profile, [0.0, height])


def _hollow(
    p: dict[str, float],
    outer: Callable[[NDArray[np.float64]], NDArray[np.float64]],
    n: int,
    bands: int,
) -> tuple[trimesh.Trimesh, list[NDArray[np.float64]]]:
    """A hollow open vessel of revolution with outer radius ``outer(z)``."""
    height, wall, bottom = p["height"], p["wall"], p["bottom"]
    z_out = np.linspace(0.0, height, n)
    z_in = np.linspace(bottom, height, n)
    profile = [(0.0, 0.0)]
    profile += [(float(r), float(z)) for r, z in zip(outer(z_out), z_out, strict=True)]
    profile += [
        (float(r), float(z)) for r, z in zip(outer(z_in)[::-1] - wall, z_in[::-1], strict=True)
    ]
    profile += [(0.0, bottom)]
    base = np.vstack(
        [
            _ring(float(outer(np.array([0.0]))[0]), 0.0),
            _ring(float(outer(np.array([bottom]))[0]), bottom),
        ]
    )
    hulls = [base, *_wall_hulls(outer, wall, z_in, bands)]
    return _revolve(profile), hulls


def _cup(p: dict[str, float]) -> tuple[trimesh.Trimesh, list[NDArray[np.float64]]]:
    top, height = p["top_radius"], p["height"]
    bottom_r = top * p["bottom_ratio"]

    def outer(z: NDArray[np.float64]) -> NDArray[np.float64]:
        return bottom_r + (top - bottom_r) * z / height

    return _hollow(p, outer, 2, 1)


def _bowl(p: dict[str, float]) -> tuple[trimesh.Trimesh, list[NDArray[np.float64]]]:
    top, height = p["top_radius"], p["height"]
    foot = top * p["foot_ratio"]

    def outer(z: NDArray[np.float64]) -> NDArray[np.float64]:
        # Flares fast near the foot, vertical at the rim (quarter-sine profile).
        return foot + (top - foot) * np.sin(0.5 * np.pi * z / height)

    # Four height bands keep each piece's chord within ~0.6 mm of the curved inner wall.
    return _hollow(p, outer, 9, 4)


def _tube(
    centre: NDArray[np.float64], radius: float, n: int = 12
) -> tuple[trimesh.Trimesh, NDArray[np.float64]]:
    """A capped tube of ``radius`` (m) along a polyline in the x-z plane; returns mesh and rings."""
    tangent = np.gradient(centre, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    u = np.broadcast_to(np.array([0.0, 1.0, 0.0]), tangent.shape)
    v = np.cross(tangent, u)
    alpha = np.arange(n) * (2.0 * np.pi / n)
    rings = centre[:, None, :] + radius * (
        np.cos(alpha)[None, :, None] * u[:, None, :] + np.sin(alpha)[None, :, None] * v[:, None, :]
    )
    m = len(centre)
    idx = np.arange(m * n).reshape(m, n)
    a, b = idx[:-1], np.roll(idx[:-1], -1, axis=1)
    c, d = idx[1:], np.roll(idx[1:], -1, axis=1)
    faces = np.concatenate(
        [np.stack([a, b, d], -1).reshape(-1, 3), np.stack([a, d, c], -1).reshape(-1, 3)]
    )
    start, end = m * n, m * n + 1
    cap0 = np.column_stack([np.full(n, start), np.roll(idx[0], -1), idx[0]])
    cap1 = np.column_stack([np.full(n, end), idx[-1], np.roll(idx[-1], -1)])
    vertices = np.vstack([rings.reshape(-1, 3), centre[0], centre[-1]])
    mesh = trimesh.Trimesh(vertices, np.vstack([faces, cap0, cap1]), process=True)
    mesh.fix_normals()
    return mesh, rings


def _mug(p: dict[str, float]) -> tuple[trimesh.Trimesh, list[NDArray[np.float64]]]:
    radius, height, wall = p["radius"], p["height"], p["wall"]
    body, hulls = _hollow(p, lambda z: np.full_like(z, radius), 2, 1)
    phi = np.linspace(-0.5 * np.pi, 0.5 * np.pi, 13)
    # x = x0 + reach sqrt(cos phi): the tube leaves the wall horizontally, so its end discs sit
    # inside the wall and nothing pokes into the cavity.
    x0 = radius - 0.5 * wall
    centre = np.column_stack(
        [
            x0 + p["handle_reach"] * np.sqrt(np.clip(np.cos(phi), 0.0, None)),
            np.zeros_like(phi),
            0.55 * height + 0.5 * p["handle_span"] * np.sin(phi),
        ]
    )
    tube, rings = _tube(centre, p["handle_radius"])
    visual = trimesh.boolean.union([body, tube], engine="manifold")
    hulls += [np.vstack([rings[i], rings[i + 1]]) for i in range(len(rings) - 1)]
    return visual, hulls


def _box(p: dict[str, float]) -> tuple[trimesh.Trimesh, list[NDArray[np.float64]]]:
    mesh = trimesh.creation.box(extents=[p["size_x"], p["size_y"], p["size_z"]])
    return mesh, [np.asarray(mesh.vertices)]


def _ball(p: dict[str, float]) -> tuple[trimesh.Trimesh, list[NDArray[np.float64]]]:
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=p["radius"])
    return mesh, []


def _cylinder(p: dict[str, float]) -> tuple[trimesh.Trimesh, list[NDArray[np.float64]]]:
    mesh = trimesh.creation.cylinder(radius=p["radius"], height=p["height"], sections=SECTIONS)
    return mesh, [np.asarray(mesh.vertices)]


def _irregular(
    p: dict[str, float], rng: np.random.Generator
) -> tuple[trimesh.Trimesh, list[NDArray[np.float64]]]:
    lobes = int(p["lobes"])
    base = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    radii = p["lobe_radius"] * rng.uniform(0.8, 1.15, size=(lobes, 3))
    # Flattened lobes (height semi-axis below the width) whose bottoms all touch z = 0 rest
    # stably: the bottom's radius of curvature b^2/c exceeds the centre's height c.
    radii[:, 2] = np.minimum(radii[:, 0], radii[:, 1]) * rng.uniform(0.55, 0.8, size=lobes)
    # Lobes overlap by about a third of their size along a bent axis (a pear or a peanut).
    steps = rng.uniform(0.9, 1.3, size=lobes) * radii[:, 0]
    centres = np.column_stack(
        [
            np.cumsum(steps) - steps[0],
            rng.uniform(-0.4, 0.4, lobes) * radii[:, 1],
            radii[:, 2],
        ]
    )
    parts = []
    for r, c in zip(radii, centres, strict=True):
        lobe = base.copy()
        lobe.apply_scale(r)
        lobe.apply_translation(c)
        parts.append(lobe)
    visual = trimesh.boolean.union(parts, engine="manifold")
    return visual, [np.asarray(part.vertices) for part in parts]


GENERATORS: dict[
    str, Callable[[dict[str, float]], tuple[trimesh.Trimesh, list[NDArray[np.float64]]]]
] = {
    "bottle": _bottle,
    "can": _can,
    "mug": _mug,
    "cup": _cup,
    "bowl": _bowl,
    "box": _box,
    "ball": _ball,
    "cylinder": _cylinder,
}


def generate(category: str, rng: np.random.Generator, *, name: str | None = None) -> ObjectAssets:
    """Generate one object of ``category`` from ``rng`` (same generator state, same object).

    Args:
        category: one of :data:`PARAMETER_RANGES`.
        rng: the generator every random draw comes from.
        name: catalog name (default ``category``).

    Returns:
        The object with its visual mesh translated so that the centre of the bottom of its
        bounding box is at the origin, its convex pieces, and its mass (kg).

    Raises:
        UnknownNameError: the category has no generator.
    """
    params = generate_params(category, rng)
    if category == "irregular":
        visual, hulls = _irregular(params, rng)
    else:
        visual, hulls = GENERATORS[category](params)
    bounds = np.asarray(visual.bounds)
    shift = -np.array(
        [0.5 * (bounds[0, 0] + bounds[1, 0]), 0.5 * (bounds[0, 1] + bounds[1, 1]), bounds[0, 2]]
    )
    visual = visual.copy()
    visual.apply_translation(shift)
    hulls = [np.asarray(h, dtype=np.float64) + shift for h in hulls]
    # Density-based categories (cylinder, irregular) get their mass from the solid volume.
    mass = params["density"] * float(visual.volume) if "density" in params else params["mass"]
    contact = ContactParams()
    friction = DEFAULT_FRICTION
    if category == "ball":
        # Rolling friction (condim 6) stops a ball rolling off (see the spec module docstring).
        contact = replace(contact, condim=6)
        # Rolling resistance of a ball on a table: coefficient ~0.02-0.03 times the radius
        # (assumption, tennis-ball figures), i.e. ~1 mm, MuJoCo's rolling friction unit.
        friction = (DEFAULT_FRICTION[0], DEFAULT_FRICTION[1], 0.001)
    spheres: tuple[NDArray[np.float64], ...] = ()
    if category == "ball":
        spheres = (np.array([0.0, 0.0, params["radius"], params["radius"]]),)
    return ObjectAssets(
        spheres=spheres,
        name=name or category,
        category=category,
        visual=visual,
        hulls=tuple(hulls),
        mass=float(mass),
        friction=friction,
        contact=contact,
        source={"generator": category, "params": params},
    )
