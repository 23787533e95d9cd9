"""Start poses on a dome (seed 004 5.1.3, Eq. 5.2) and goal poses from a mesh (5.1.4, Eq. 5.4)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import trimesh
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array
from prosthesis_grasp.errors import ConfigError, MeshError
from prosthesis_grasp.trajectories.config import TrajectoryConfig
from prosthesis_grasp.transforms import Pose, matrix_to_quat

__all__ = [
    "V_AUX",
    "GoalPose",
    "InfeasibleTrajectoryError",
    "check_object_mesh",
    "first_hit",
    "goal_from_mesh",
    "goal_rotation",
    "look_at_rotation",
    "object_center",
    "project_onto_plane",
    "sample_start_positions",
]

#: Auxiliary vector of Eq. 5.2 (seed 004 5.1.3): world +z, so the tool x axis points down.
V_AUX = np.array([0.0, 0.0, 1.0])
#: Replacement auxiliary vector when the approach is (anti)parallel to V_AUX (start straight
#: above the object): world +x, which makes the tool y axis world +y and x world -x.
V_AUX_DEGENERATE = np.array([1.0, 0.0, 0.0])
#: |v_aux x z| below this counts as parallel (dimensionless; sin of about 0.06 mrad).
_PARALLEL_TOL = 1e-6
#: Rejection-sampling batch of start directions (fixed, so draws are reproducible).
_START_BATCH = 64


class InfeasibleTrajectoryError(ConfigError):
    """No start, goal or path meets the configured constraints (height, speed, view)."""


def _unit(v: NDArray[np.float64], axis: int = -1) -> NDArray[np.float64]:
    return v / np.linalg.norm(v, axis=axis, keepdims=True)


def check_object_mesh(
    mesh: trimesh.Trimesh, name: str = "object mesh", *, check_size: bool = True
) -> None:
    """Check that ``mesh`` is an object the hand can be sent to: finite, and sized in m.

    The size bounds are the object library's (:data:`~prosthesis_grasp.objects.spec.
    MIN_OBJECT_EXTENT` to :data:`~prosthesis_grasp.objects.spec.MAX_OBJECT_EXTENT` for the
    largest bounding-box extent), so a mesh that ``objects import`` refuses is refused here too.

    Args:
        mesh: the object (m).
        name: what the mesh is, for the message (the object spec or the file).
        check_size: also check the size (off where a caller scales checked objects, as the
            env's domain randomisation does by up to 2).

    Raises:
        MeshError: not a non-empty triangle mesh, a vertex is NaN or infinite, or the largest
            extent is out of range (the message gives the extent, the bound and its reason).
    """
    from prosthesis_grasp.objects.spec import check_finite_vertices, check_object_extent

    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise MeshError(f"{name} must be a non-empty trimesh.Trimesh; got {mesh!r}")
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    check_finite_vertices(vertices, name, remedy="every coordinate must be a finite number of m")
    if not check_size:
        return
    check_object_extent(
        float(np.ptp(vertices, axis=0).max()),
        name,
        too_large="a mesh in mm or cm must be scaled to m",
        too_small="a mesh in another unit must be scaled to m",
    )


def object_center(mesh: trimesh.Trimesh) -> NDArray[np.float64]:
    """Return the centre (m, world) the dome and the connecting line use: the AABB centre.

    The bounding-box centre is defined for open meshes (a mug) where a volume centroid is not.
    """
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise MeshError(f"object mesh must be a non-empty trimesh.Trimesh; got {mesh!r}")
    return np.asarray(mesh.bounds, dtype=float).mean(axis=0)


def look_at_rotation(position: ArrayLike, target: ArrayLike) -> NDArray[np.float64]:
    """Return rotation matrices whose columns are the x, y, z axes of Eq. 5.2.

    ``z = -(p_start - p_obj)`` normalised (towards the target), ``y = v_aux x z`` and
    ``x = y x z``, each normalised, with ``v_aux = [0, 0, 1]``: x then points as far down as
    possible. When z is (anti)parallel to ``v_aux`` (start straight above the target) the cross
    product vanishes and ``v_aux = [1, 0, 0]`` is used instead.

    Args:
        position: start position(s) (m, world), shape ``(..., 3)``.
        target: the point to look at (m, world), shape ``(3,)`` or ``(..., 3)``.

    Returns:
        ``(..., 3, 3)`` rotation matrices (frame axes in world coordinates as columns).
    """
    p = as_array("start position", position)
    c = as_array("target position", target)
    direction = c - p
    norm = np.linalg.norm(direction, axis=-1, keepdims=True)
    if np.any(norm < 1e-9):
        raise ConfigError("start position must differ from the target; got a zero-length line")
    z = direction / norm
    y = np.cross(V_AUX, z)
    parallel = np.linalg.norm(y, axis=-1, keepdims=True) < _PARALLEL_TOL
    y = np.where(parallel, np.cross(V_AUX_DEGENERATE, z), y)
    y = _unit(y)
    x = _unit(np.cross(y, z))
    return np.stack([x, y, z], axis=-1)


def _look_at_one(position: NDArray[np.float64], target: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`look_at_rotation` of one checked start and target ``(3,)``, ``(3, 3)``, in plain
    floats (the same formulas to rounding, < 1e-15): numpy's cross and norm cost several us a
    call on 3-vectors, and the function makes 3 and 3 (measured 67 us a call against 2 us)."""
    dx, dy, dz = (float(v) for v in np.subtract(target, position))
    n = math.sqrt(dx * dx + dy * dy + dz * dz)
    if n < 1e-9:
        raise ConfigError("start position must differ from the target; got a zero-length line")
    zx, zy, zz = dx / n, dy / n, dz / n
    # y = V_AUX x z = (-z_y, z_x, 0); V_AUX_DEGENERATE x z = (0, -z_z, z_y) when parallel.
    yx, yy, yz = -zy, zx, 0.0
    if math.sqrt(yx * yx + yy * yy) < _PARALLEL_TOL:
        yx, yy, yz = 0.0, -zz, zy
    m = math.sqrt(yx * yx + yy * yy + yz * yz)
    yx, yy, yz = yx / m, yy / m, yz / m
    xx, xy, xz = yy * zz - yz * zy, yz * zx - yx * zz, yx * zy - yy * zx
    m = math.sqrt(xx * xx + xy * xy + xz * xz)
    xx, xy, xz = xx / m, xy / m, xz / m
    return np.array([[xx, yx, zx], [xy, yy, zy], [xz, yz, zz]])


def project_onto_plane(v: ArrayLike, n: ArrayLike) -> NDArray[np.float64]:
    """Eq. 5.4: ``v_pj = v - (v . n) / (n . n) n``, the projection of v onto the plane normal to n.

    Shapes broadcast over leading axes; the last axis has length 3.
    """
    vv, nn = as_array("vector", v), as_array("plane normal", n)
    return (
        vv
        - (np.sum(vv * nn, axis=-1, keepdims=True) / np.sum(nn * nn, axis=-1, keepdims=True)) * nn
    )


def goal_rotation(start_rotation: ArrayLike, goal_z: ArrayLike) -> NDArray[np.float64]:
    """Return the goal rotation of seed 004 5.1.4: z given, x or y from the start by Eq. 5.4.

    The start x and y axes are projected onto the plane normal to ``goal_z``; the projection
    with the larger norm is kept (it resembles the start best), normalised, and the third axis
    follows by the right-hand rule. One projection always has norm >= 1/sqrt(2).

    Args:
        start_rotation: ``(3, 3)`` start rotation (axes as columns, world).
        goal_z: goal approach axis (world), normalised here.
    """
    r0 = as_array("start rotation", start_rotation, (3, 3))
    z = as_array("goal z axis", goal_z, (3,))
    z = z / np.linalg.norm(z)
    px = project_onto_plane(r0[:, 0], z)
    py = project_onto_plane(r0[:, 1], z)
    if np.linalg.norm(px) >= np.linalg.norm(py):
        x = px / np.linalg.norm(px)
        y = np.cross(z, x)
    else:
        y = py / np.linalg.norm(py)
        x = np.cross(y, z)
    return np.stack([x, y, z], axis=-1)


def sample_start_positions(
    center: ArrayLike,
    config: TrajectoryConfig,
    rng: np.random.Generator,
    *,
    table_height: float = 0.0,
    n: int = 1,
) -> NDArray[np.float64]:
    """Draw ``n`` start positions of the palm (tool) frame on the dome (seed 004 5.1.3).

    A direction is a normalised 3-D normal draw with ``|z|`` taken (upper half dome); the radius
    is uniform in ``config.dome_radius``. Draws below ``table_height +
    config.min_start_height`` or farther than ``config.max_start_polar`` from the vertical are
    redrawn (in fixed batches, so the same generator state gives the same starts).

    Args:
        center: the dome centre (m, world), normally :func:`object_center`.
        config: the radius range, minimum height and polar limit.
        rng: the generator every draw comes from.
        table_height: the table top's z (m, world).
        n: number of starts.

    Returns:
        ``(n, 3)`` positions (m, world).

    Raises:
        InfeasibleTrajectoryError: no point of the dome lies high enough, or the draws kept
            failing for ``config.max_attempts`` batches.
    """
    c = as_array("dome centre", center, (3,))
    floor = float(table_height) + config.min_start_height
    if c[2] + config.dome_radius[1] < floor:
        raise InfeasibleTrajectoryError(
            f"the dome (centre z {c[2]:g} m, radius up to {config.dome_radius[1]:g} m) lies below "
            f"the minimum start height {floor:g} m; raise dome_radius or lower min_start_height"
        )
    cos_polar = float(np.cos(config.max_start_polar))
    accepted: list[NDArray[np.float64]] = []
    count = 0
    for _ in range(config.max_attempts * max(1, -(-n // _START_BATCH))):
        direction = rng.normal(size=(_START_BATCH, 3))
        direction = direction / np.linalg.norm(direction, axis=1, keepdims=True)
        direction[:, 2] = np.abs(direction[:, 2])
        radius = rng.uniform(config.dome_radius[0], config.dome_radius[1], size=_START_BATCH)
        points = c + radius[:, None] * direction
        ok = (points[:, 2] >= floor) & (direction[:, 2] >= cos_polar - 1e-12)
        accepted.append(points[ok])
        count += int(ok.sum())
        if count >= n:
            return np.concatenate(accepted, axis=0)[:n]
    raise InfeasibleTrajectoryError(
        f"found {count} of {n} start positions above {floor:g} m within "
        f"{config.max_attempts} batches; the dome is almost entirely too low"
    )


@dataclass(frozen=True)
class GoalPose:
    """A goal of the palm (tool) frame found on the mesh (seed 004 5.1.4).

    Attributes:
        pose: the goal tool pose in the world frame; its +z points at the surface (``-normal``).
        surface_point: the surface point (m, world) the goal is offset from.
        normal: unit normal (world) at ``surface_point`` on the side facing the start.
        hit: True if the start-to-centre segment hit the mesh; False for the fallback (closest
            surface point to the start, normal along the line back to the start).
    """

    pose: Pose
    surface_point: NDArray[np.float64]
    normal: NDArray[np.float64]
    hit: bool


def first_hit(
    mesh: trimesh.Trimesh,
    origin: NDArray[np.float64],
    direction: NDArray[np.float64],
    max_distance: float = np.inf,
) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """The first point (m) where the ray ``origin + t direction`` (unit direction, ``0 <= t <=
    max_distance``) meets the mesh, and the face normal there turned against the ray (towards
    the ray's origin, whatever the winding: the palm approaches from that side); ``None`` if
    it misses. All triangles at once (trimesh ray queries)."""
    locations, _, triangles = mesh.ray.intersects_location(
        origin[None], direction[None], multiple_hits=True
    )
    distances = (np.asarray(locations) - origin) @ direction if len(locations) else np.empty(0)
    within = distances <= max_distance + 1e-9
    if not np.any(within):
        return None
    k = int(np.flatnonzero(within)[np.argmin(distances[within])])
    surface = np.asarray(locations[k], dtype=float)
    normal = np.asarray(mesh.face_normals[triangles[k]], dtype=float)
    return surface, (-normal if normal @ direction > 0.0 else normal)


def goal_from_mesh(
    mesh: trimesh.Trimesh,
    start_position: ArrayLike,
    start_rotation: ArrayLike,
    *,
    offset: float,
    center: ArrayLike | None = None,
) -> GoalPose:
    """Return the goal pose for a start, from the mesh (seed 004 5.1.4).

    The segment from the start to the object centre is intersected with the mesh by trimesh's
    ray queries (all triangles at once); the hit closest to the start is kept, with its face
    normal turned to face the start. If the segment misses (e.g. through a mug's opening) the
    surface point closest to the start is used and the normal is the unit vector from the
    centre line back towards the start. The goal position is ``surface_point + offset *
    normal``; the goal z axis is ``-normal`` and x or y follow from :func:`goal_rotation`.

    Args:
        mesh: the object, world frame (m).
        start_position: the start of the tool frame (m, world).
        start_rotation: ``(3, 3)`` start rotation of the tool frame (world).
        offset: distance (m) of the goal from the surface along the normal.
        center: the line's end; default :func:`object_center`.
    """
    p0 = as_array("start position", start_position, (3,))
    r0 = as_array("start rotation", start_rotation, (3, 3))
    c = object_center(mesh) if center is None else as_array("object centre", center, (3,))
    line = c - p0
    length = float(np.linalg.norm(line))
    if length < 1e-9:
        raise ConfigError(f"start position must differ from the object centre; got {p0.tolist()}")
    direction = line / length
    first = first_hit(mesh, p0, direction, max_distance=length)
    if first is not None:
        surface, normal = first
        hit = True
    else:
        closest, _, _ = trimesh.proximity.closest_point(mesh, p0[None])
        surface = np.asarray(closest[0], dtype=float)
        normal = -direction
        hit = False
    rotation = goal_rotation(r0, -normal)
    pose = Pose(surface + float(offset) * normal, matrix_to_quat(rotation))
    return GoalPose(pose=pose, surface_point=surface, normal=normal, hit=hit)
