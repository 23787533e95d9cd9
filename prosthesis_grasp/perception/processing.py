"""Point cloud post-processing (seed 004, 5.2.3): crop, table removal, downsampling, padding.

Every function takes and returns ``(n, 3)`` float64 points (m) in one frame, and every random
choice comes from the ``numpy.random.Generator`` passed in, so a seed fixes the result.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array, check_choice, check_positive
from prosthesis_grasp.errors import ConfigError

__all__ = [
    "DOWNSAMPLE_METHODS",
    "PAD_MODES",
    "crop_box",
    "crop_sphere",
    "downsample",
    "farthest_point_sample",
    "pad_points",
    "remove_below_height",
    "remove_plane_ransac",
    "voxel_downsample",
]

#: Downsampling methods: uniform random subset, voxel-grid centroids, farthest point sampling.
DOWNSAMPLE_METHODS = ("random", "voxel", "fps")
#: Padding modes: repeat random kept points (a max-pooling network ignores duplicates) or zeros.
PAD_MODES = ("repeat", "zeros")


def crop_box(points: NDArray[np.float64], low: ArrayLike, high: ArrayLike) -> NDArray[np.bool_]:
    """Mask of the points inside the axis-aligned box ``low <= p <= high`` (m, same frame).

    Raises:
        ConfigError: a corner is not 3 finite numbers or ``low > high`` on some axis.
    """
    lo = as_array("crop box low corner", low, (3,))
    hi = as_array("crop box high corner", high, (3,))
    if np.any(lo > hi):
        raise ConfigError(
            f"crop box low corner must not exceed the high corner; got low={lo.tolist()}, "
            f"high={hi.tolist()} m"
        )
    return np.all((points >= lo) & (points <= hi), axis=1)


def crop_sphere(points: NDArray[np.float64], center: ArrayLike, radius: float) -> NDArray[np.bool_]:
    """Mask of the points within ``radius`` (m) of ``center`` (m)."""
    c = as_array("crop sphere centre", center, (3,))
    r = check_positive("crop radius", radius, unit="m")
    return within_radius(points - c, r)


def within_radius(offsets: NDArray[np.float64], radius: float) -> NDArray[np.bool_]:
    """Mask of the offsets (m) no longer than ``radius`` (m): :func:`crop_sphere` on offsets
    from its centre, without the argument checks (for callers that hold checked values)."""
    return np.einsum("ij,ij->i", offsets, offsets) <= radius * radius


def remove_below_height(
    points_z: NDArray[np.float64], table_height: float, margin: float = 0.005
) -> NDArray[np.bool_]:
    """Mask of the points above a table of known height (simulation).

    Args:
        points_z: the points' world ``z`` (m).
        table_height: world ``z`` (m) of the table top.
        margin: points up to this far (m) above the top count as table (depth noise).
    """
    return points_z > table_height + margin


def remove_plane_ransac(
    points: NDArray[np.float64],
    *,
    distance_threshold: float = 0.01,
    num_iterations: int = 200,
    seed: int = 0,
) -> tuple[NDArray[np.bool_], NDArray[np.float64] | None]:
    """Find the dominant plane with open3d's RANSAC; return the mask of points off it.

    For real data, where the table height is not known. open3d draws from its own global
    generator; ``seed`` reseeds it first.

    Args:
        points: ``(n, 3)`` points (m).
        distance_threshold: largest distance (m) of a plane inlier.
        num_iterations: RANSAC iterations.
        seed: seed of open3d's generator.

    Returns:
        ``(keep, plane)``: the mask of points not on the plane, and the plane ``(a, b, c, d)``
        with ``a x + b y + c z + d = 0`` and a unit normal; with fewer than 3 points every point
        is kept and the plane is ``None``.
    """
    import open3d as o3d

    check_positive("RANSAC distance threshold", distance_threshold, unit="m")
    keep = np.ones(len(points), dtype=bool)
    if len(points) < 3:
        return keep, None
    o3d.utility.random.seed(int(seed))
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.asarray(points, np.float64)))
    plane, inliers = cloud.segment_plane(float(distance_threshold), 3, int(num_iterations))
    keep[np.asarray(inliers, dtype=np.int64)] = False
    return keep, np.asarray(plane, dtype=np.float64)


def voxel_downsample(points: NDArray[np.float64], voxel_size: float) -> NDArray[np.float64]:
    """Centroids of the points in each occupied voxel of edge ``voxel_size`` (m).

    The centroids come in the order of their voxels' keys (deterministic).
    """
    size = check_positive("voxel size", voxel_size, unit="m")
    if len(points) == 0:
        return np.empty((0, 3))
    cells = np.floor(points / size).astype(np.int64)
    cells -= cells.min(axis=0)
    dims = cells.max(axis=0) + 1
    keys = (cells[:, 0] * dims[1] + cells[:, 1]) * dims[2] + cells[:, 2]
    _, inverse, counts = np.unique(keys, return_inverse=True, return_counts=True)
    sums = np.stack([np.bincount(inverse, weights=points[:, k]) for k in range(3)], axis=1)
    return sums / counts[:, None]


def farthest_point_sample(
    points: NDArray[np.float64], n: int, rng: np.random.Generator
) -> NDArray[np.int64]:
    """Indices of ``n`` points chosen by farthest point sampling from a random first point.

    Costs ``n`` vectorised passes over the points (slower than random sampling; see
    ``bench/perception.py``).
    """
    m = len(points)
    if n >= m:
        return np.arange(m)
    chosen = np.empty(n, dtype=np.int64)
    chosen[0] = rng.integers(m)
    dist = np.full(m, np.inf)
    for k in range(1, n):
        d = points - points[chosen[k - 1]]
        np.minimum(dist, np.einsum("ij,ij->i", d, d), out=dist)
        chosen[k] = int(np.argmax(dist))
    return chosen


def downsample(
    points: NDArray[np.float64],
    n: int,
    rng: np.random.Generator,
    *,
    method: str = "random",
    voxel_size: float = 0.01,
) -> NDArray[np.float64]:
    """Return at most ``n`` points: all of them if there are no more, else a subset.

    Args:
        points: ``(m, 3)`` points (m).
        n: the number wanted.
        rng: source of the random choices.
        method: ``"random"`` (uniform, without replacement), ``"voxel"`` (voxel centroids, then a
            random subset if still more than ``n``) or ``"fps"`` (farthest point sampling).
        voxel_size: voxel edge (m) for ``"voxel"``.

    Raises:
        UnknownNameError: unknown method.
    """
    check_choice("downsampling method", method, DOWNSAMPLE_METHODS)
    if method == "voxel":
        points = voxel_downsample(points, voxel_size)
    m = len(points)
    if m <= n:
        return points
    if method == "fps":
        return points[farthest_point_sample(points, n, rng)]
    return random_subset(points, n, rng)


def random_subset(points: NDArray[np.float64], n: int, rng: np.random.Generator) -> NDArray:
    """:func:`downsample` with ``method="random"`` without the method check: all the points if
    there are at most ``n``, else ``n`` of them drawn uniformly without replacement."""
    m = len(points)
    if m <= n:
        return points
    # take: the rows of fancy indexing, faster on (m, 3) arrays.
    return points.take(rng.choice(m, size=n, replace=False), axis=0)


def pad_points(
    points: NDArray[np.float64],
    n: int,
    rng: np.random.Generator,
    *,
    mode: str = "repeat",
    out: NDArray[np.float64] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Return exactly ``n`` rows: the points, then padding; and the mask of rows holding a point.

    ``"repeat"`` fills with copies of randomly chosen points (their rows count as holding a
    point); ``"zeros"`` fills with zero rows. With no point at all, both modes give zero rows
    and an all-false mask. Extra points beyond ``n`` are an error (downsample first).

    Raises:
        UnknownNameError: unknown mode.
        ConfigError: more than ``n`` points.
    """
    check_choice("padding mode", mode, PAD_MODES)
    return pad_into(points, n, rng, mode, np.empty((n, 3)) if out is None else out)


def pad_into(
    points: NDArray[np.float64],
    n: int,
    rng: np.random.Generator,
    mode: str,
    result: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """:func:`pad_points` into ``result`` (``(n, 3)``) for a mode already checked.

    Raises:
        ConfigError: more than ``n`` points.
    """
    m = len(points)
    if m > n:
        raise ConfigError(f"cannot pad {m} points to {n}; downsample to at most {n} first")
    filled = np.zeros(n, dtype=bool)
    result[:m] = points
    filled[:m] = True
    if m < n:
        if mode == "repeat" and m > 0:
            result[m:] = points.take(rng.integers(0, m, size=n - m), axis=0)
            filled[m:] = True
        else:
            result[m:] = 0.0
    return result, filled
