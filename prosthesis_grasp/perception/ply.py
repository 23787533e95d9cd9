"""Point clouds read from and written to PLY files through open3d."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array
from prosthesis_grasp.errors import ConfigError, DataFormatError

__all__ = ["read_ply", "write_ply"]


def write_ply(
    path: str | Path, points: ArrayLike, colors: ArrayLike | None = None, *, binary: bool = True
) -> Path:
    """Write points ``(n, 3)`` (m) and optional colours ``(n, 3)`` in ``[0, 1]`` to a PLY file.

    Points are stored as float64. Colours are stored as 8-bit channels (steps of 1/255), enough
    for 0/1 labels.

    Returns:
        The path written.

    Raises:
        ConfigError: wrong shapes, non-finite values or colours outside ``[0, 1]``.
        DataFormatError: open3d could not write the file.
    """
    import open3d as o3d

    p = as_array("PLY points", points, (None, 3))
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(p))
    if colors is not None:
        c = as_array("PLY colours", colors, (len(p), 3))
        if np.any((c < 0.0) | (c > 1.0)):
            raise ConfigError(
                f"PLY colours must lie in [0, 1]; got values in [{c.min():g}, {c.max():g}]"
            )
        cloud.colors = o3d.utility.Vector3dVector(c)
    out = Path(path)
    if out.suffix.lower() != ".ply":
        raise ConfigError(f"point cloud file must end in .ply; got {str(out)!r}")
    # open3d's stubs name only os.PathLike, while its binding also takes str (and open3d 0.18,
    # the lowest version supported, takes only str).
    if not o3d.io.write_point_cloud(str(out), cloud, write_ascii=not binary):  # type: ignore[arg-type]
        raise DataFormatError(f"open3d could not write the point cloud file {str(out)!r}")
    return out


def read_ply(path: str | Path) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """Read a PLY point cloud: ``(points (n, 3) in m, colours (n, 3) in [0, 1] or None)``.

    Raises:
        DataFormatError: the file is missing, not a PLY file, or holds no points.
    """
    import open3d as o3d

    src = Path(path)
    if not src.is_file():
        raise DataFormatError(f"point cloud file {str(src)!r} does not exist")
    if src.suffix.lower() != ".ply":
        raise DataFormatError(f"point cloud file must end in .ply; got {str(src)!r}")
    # str, as in write_ply: open3d 0.18 takes no os.PathLike, and newer stubs name only that.
    cloud = o3d.io.read_point_cloud(str(src), format="ply")  # type: ignore[arg-type]
    points = np.asarray(cloud.points, dtype=np.float64)
    if points.shape[0] == 0:
        raise DataFormatError(f"point cloud file {str(src)!r} holds no points (or is not a PLY)")
    colors = np.asarray(cloud.colors, dtype=np.float64) if cloud.has_colors() else None
    return points.copy(), None if colors is None else colors.copy()
