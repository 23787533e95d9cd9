"""The imagined hand cloud (seed 004, 5.2.2, Eqs. 5.7-5.9, after DexPoint).

Points are sampled once on the surface of each geom of the chosen bodies, in the geom's own
frame: ``n_i = N A_i / A`` points on geom ``i`` of area ``A_i`` (Eq. 5.8, rounded by largest
remainder so that they sum to ``N``); on meshes a triangle is drawn with probability proportional
to its area and a point placed in it with barycentric coordinates (Eq. 5.7); primitives (sphere,
capsule, cylinder, box) are sampled uniformly on their surface directly (ellipsoids
approximately, by scaling a sphere's samples). Every step the points are moved by the geoms'
current world poses ``data.geom_xpos`` / ``data.geom_xmat``: MuJoCo's forward kinematics
generalise Eq. 5.9's rotation about each joint's ``z`` axis.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp.errors import ConfigError, MeshError, UnknownNameError

__all__ = ["ImaginedHandCloud", "allocate_counts", "geom_surface_area", "sample_geom_surface"]

_G = mujoco.mjtGeom
_SUPPORTED = {
    int(_G.mjGEOM_SPHERE): "sphere",
    int(_G.mjGEOM_CAPSULE): "capsule",
    int(_G.mjGEOM_ELLIPSOID): "ellipsoid",
    int(_G.mjGEOM_CYLINDER): "cylinder",
    int(_G.mjGEOM_BOX): "box",
    int(_G.mjGEOM_MESH): "mesh",
}


def _mesh_arrays(model: mujoco.MjModel, geom: int) -> tuple[NDArray, NDArray]:
    mesh = model.geom_dataid[geom]
    v0, nv = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
    f0, nf = model.mesh_faceadr[mesh], model.mesh_facenum[mesh]
    return model.mesh_vert[v0 : v0 + nv].astype(np.float64), model.mesh_face[f0 : f0 + nf]


def _triangle_areas(verts: NDArray, faces: NDArray) -> NDArray[np.float64]:
    p1, p2, p3 = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    return 0.5 * np.linalg.norm(np.cross(p2 - p1, p3 - p1), axis=1)


def geom_surface_area(model: mujoco.MjModel, geom: int) -> float:
    """Surface area (m^2) of geom ``geom`` (sphere, capsule, ellipsoid, cylinder, box, mesh).

    Raises:
        MeshError: another geom type (plane, height field, SDF), or a mesh of zero area.
    """
    kind = _geom_kind(model, geom)
    s = model.geom_size[geom]
    if kind == "sphere":
        return float(4.0 * np.pi * s[0] ** 2)
    if kind == "capsule":
        return float(4.0 * np.pi * s[0] * s[1] + 4.0 * np.pi * s[0] ** 2)
    if kind == "cylinder":
        return float(4.0 * np.pi * s[0] * s[1] + 2.0 * np.pi * s[0] ** 2)
    if kind == "box":
        return float(8.0 * (s[0] * s[1] + s[1] * s[2] + s[0] * s[2]))
    if kind == "ellipsoid":
        # Knud Thomsen's approximation (relative error < 1.1 %).
        p = 1.6075
        a, b, c = s[0] ** p, s[1] ** p, s[2] ** p
        return float(4.0 * np.pi * ((a * b + a * c + b * c) / 3.0) ** (1.0 / p))
    verts, faces = _mesh_arrays(model, geom)
    area = float(_triangle_areas(verts, faces).sum())
    if area <= 0.0:
        raise MeshError(f"mesh of geom {geom} has zero surface area; cannot sample points on it")
    return area


def _geom_kind(model: mujoco.MjModel, geom: int) -> str:
    gtype = int(model.geom_type[geom])
    if gtype not in _SUPPORTED:
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, geom) or f"#{geom}"
        raise MeshError(
            f"geom {name!r} has type {mujoco.mjtGeom(gtype).name}, which has no sampled surface; "
            f"supported types are: {', '.join(sorted(_SUPPORTED.values()))}"
        )
    return _SUPPORTED[gtype]


def _unit_sphere(n: int, rng: np.random.Generator) -> NDArray[np.float64]:
    v = rng.standard_normal((n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def _disk_side(n: int, radius: float, half: float, rng: np.random.Generator) -> NDArray:
    """Points uniform on a cylinder's side (axis z, half-length ``half``)."""
    phi = rng.uniform(0.0, 2.0 * np.pi, n)
    z = rng.uniform(-half, half, n)
    return np.column_stack([radius * np.cos(phi), radius * np.sin(phi), z])


def _disk_caps(n: int, radius: float, half: float, rng: np.random.Generator) -> NDArray:
    """Points uniform on a cylinder's two end caps."""
    r = radius * np.sqrt(rng.random(n))
    phi = rng.uniform(0.0, 2.0 * np.pi, n)
    z = np.where(rng.random(n) < 0.5, -half, half)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def _split(n: int, weights: Sequence[float], rng: np.random.Generator) -> NDArray[np.int64]:
    w = np.asarray(weights, dtype=np.float64)
    return rng.choice(len(w), size=n, p=w / w.sum())


def sample_geom_surface(
    model: mujoco.MjModel, geom: int, n: int, rng: np.random.Generator
) -> NDArray[np.float64]:
    """Sample ``n`` points (m) on the surface of geom ``geom``, in the geom's frame.

    Raises:
        MeshError: an unsupported geom type (see :func:`geom_surface_area`).
    """
    kind = _geom_kind(model, geom)
    s = model.geom_size[geom].astype(np.float64)
    if n == 0:
        return np.empty((0, 3))
    if kind == "sphere":
        return _unit_sphere(n, rng) * s[0]
    if kind == "ellipsoid":
        return _unit_sphere(n, rng) * s[:3]
    if kind == "capsule":
        r, h = s[0], s[1]
        part = _split(n, [4.0 * np.pi * r * h, 4.0 * np.pi * r * r], rng)
        out = _disk_side(n, r, h, rng)
        cap = part == 1
        ball = _unit_sphere(int(cap.sum()), rng) * r
        ball[:, 2] += np.where(ball[:, 2] >= 0.0, h, -h)
        out[cap] = ball
        return out
    if kind == "cylinder":
        r, h = s[0], s[1]
        part = _split(n, [4.0 * np.pi * r * h, 2.0 * np.pi * r * r], rng)
        out = _disk_side(n, r, h, rng)
        cap = part == 1
        out[cap] = _disk_caps(int(cap.sum()), r, h, rng)
        return out
    if kind == "box":
        # Faces +x, -x, +y, -y, +z, -z by area.
        face = _split(n, [s[1] * s[2]] * 2 + [s[0] * s[2]] * 2 + [s[0] * s[1]] * 2, rng)
        axis, sign = face // 2, np.where(face % 2 == 0, 1.0, -1.0)
        out = rng.uniform(-1.0, 1.0, (n, 3)) * s[:3]
        out[np.arange(n), axis] = sign * s[axis]
        return out
    verts, faces = _mesh_arrays(model, geom)
    areas = _triangle_areas(verts, faces)
    tri = faces[rng.choice(len(faces), size=n, p=areas / areas.sum())]
    r1, r2 = rng.random(n), rng.random(n)
    sq = np.sqrt(r1)
    a, b, c = 1.0 - sq, sq * (1.0 - r2), sq * r2  # Eq. 5.7
    return (
        a[:, None] * verts[tri[:, 0]]
        + b[:, None] * verts[tri[:, 1]]
        + c[:, None] * verts[tri[:, 2]]
    )


def allocate_counts(areas: ArrayLike, n: int) -> NDArray[np.int64]:
    """Eq. 5.8, ``n_i = N A_i / A``, rounded by largest remainder so the counts sum to ``n``."""
    a = np.asarray(areas, dtype=np.float64)
    exact = n * a / a.sum()
    counts = np.floor(exact).astype(np.int64)
    remainder = n - int(counts.sum())
    if remainder:
        # Stable order: the largest fractional parts first, ties to the lower index.
        order = np.argsort(-(exact - counts), kind="stable")
        counts[order[:remainder]] += 1
    return counts


class ImaginedHandCloud:
    """Points sampled once on the geoms of some bodies, moved with them every step.

    Args:
        model: the compiled model.
        bodies: names of the bodies whose geoms are sampled (the hand's links).
        n_points: total number of points (DexPoint used 96; docs/MIA_HAND.md).
        rng: source of the one-off sampling.
        geom_groups: only geoms in these groups are sampled (2: the visual meshes).

    Raises:
        UnknownNameError: a body does not exist (the message lists the model's bodies).
        ConfigError: ``n_points`` < 1, or no geom of the bodies is in ``geom_groups``.
        MeshError: a selected geom has an unsupported type.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        bodies: Sequence[str],
        n_points: int,
        rng: np.random.Generator,
        *,
        geom_groups: Sequence[int] = (2,),
    ) -> None:
        if isinstance(n_points, bool) or int(n_points) != n_points or n_points < 1:
            raise ConfigError(f"imagined point count must be an integer >= 1; got {n_points!r}")
        if not bodies:
            raise ConfigError("imagined cloud needs at least one body name; got none")
        body_ids = []
        for name in bodies:
            bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
            if bid < 0:
                names = [
                    mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, i)
                    for i in range(model.nbody)
                ]
                raise UnknownNameError(f"no body {name!r}; bodies are: {', '.join(names)}")
            body_ids.append(bid)
        groups = sorted({int(g) for g in geom_groups})
        on_bodies = np.isin(model.geom_bodyid, body_ids)
        selected = np.flatnonzero(on_bodies & np.isin(model.geom_group, groups))
        if selected.size == 0:
            found = sorted({int(g) for g in model.geom_group[on_bodies]})
            raise ConfigError(
                f"no geom of bodies {list(bodies)} is in geom groups {groups}; their geoms are "
                f"in groups {found}"
            )
        areas = np.array([geom_surface_area(model, int(g)) for g in selected])
        counts = allocate_counts(areas, int(n_points))
        keep = counts > 0
        self.geom_ids: NDArray[np.int64] = selected[keep]
        self.counts: NDArray[np.int64] = counts[keep]
        self.areas: NDArray[np.float64] = areas[keep]
        self.n_points = int(n_points)
        #: Points (m) in their geom's frame, ``(n_points, 3)``, grouped by geom.
        self.local_points = np.concatenate(
            [
                sample_geom_surface(model, int(g), int(c), rng)
                for g, c in zip(self.geom_ids, self.counts, strict=True)
            ]
        )
        #: The geom id of each point.
        self.point_geoms = np.repeat(self.geom_ids, self.counts)
        self._world = np.empty((self.n_points, 3))

    def points(
        self,
        data: mujoco.MjData,
        frame_pos: ArrayLike | None = None,
        frame_rot: ArrayLike | None = None,
    ) -> NDArray[np.float64]:
        """The points (m) at the geoms' current poses, in world or in a given frame.

        Args:
            data: the simulation state (kinematics current).
            frame_pos: world position (m) of the output frame (e.g. the hand body's ``xpos``).
            frame_rot: 3 x 3 rotation, output frame to world (``xmat``); world if ``None``.

        Returns:
            A new ``(n_points, 3)`` array.
        """
        rot = data.geom_xmat[self.point_geoms].reshape(-1, 3, 3)
        world = np.einsum("nij,nj->ni", rot, self.local_points, out=self._world)
        world += data.geom_xpos[self.point_geoms]
        if frame_pos is None or frame_rot is None:
            return world.copy()
        r = np.asarray(frame_rot, dtype=np.float64).reshape(3, 3)
        return (world - np.asarray(frame_pos, dtype=np.float64)) @ r
