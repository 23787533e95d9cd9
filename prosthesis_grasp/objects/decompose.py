"""Convex decomposition with CoACD, cached on disk by mesh hash, CoACD version and parameters.

The cache folder is the ``cache_dir`` argument, else ``coacd`` in the per-user cache folder
(:func:`prosthesis_grasp._paths.user_cache_dir`: ``$PROSTHESIS_GRASP_CACHE_DIR`` when set, else
the platform's, ``~/.cache/prosthesis_grasp`` on Linux). Each entry is ``<sha256>.npz`` holding
the hulls' vertices and faces, where the hash covers the mesh's vertices (float64), faces
(int64), the installed CoACD's version (another version may cut differently) and the parameters.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass
from importlib import metadata
from pathlib import Path

import numpy as np
import trimesh
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_range
from prosthesis_grasp._paths import atomic_write, user_cache_dir
from prosthesis_grasp.errors import ConfigError, MeshError

__all__ = [
    "CoacdParams",
    "Decomposition",
    "cache_key",
    "coacd_version",
    "decompose",
    "default_cache_dir",
]


@dataclass(frozen=True)
class CoacdParams:
    """CoACD settings (see ``coacd.run_coacd``); modest defaults keep a decomposition to seconds.

    Attributes:
        threshold: concavity threshold (CoACD's default 0.05; 0.08 gives fewer, coarser hulls).
        max_convex_hull: cap on the number of hulls (MuJoCo collision cost grows with it).
        preprocess_resolution: voxel resolution of the manifold pre-processing.
        resolution: surface samples for the concavity metric (CoACD's default 2000).
        mcts_nodes: MCTS child nodes (default 20).
        mcts_iterations: MCTS iterations (default 150).
        mcts_max_depth: MCTS depth (default 3).
        seed: CoACD's random seed (fixed, so the result is deterministic).
    """

    threshold: float = 0.08
    max_convex_hull: int = 16
    preprocess_resolution: int = 30
    resolution: int = 1000
    mcts_nodes: int = 10
    mcts_iterations: int = 60
    mcts_max_depth: int = 2
    seed: int = 0

    def __post_init__(self) -> None:
        check_range("CoACD threshold", self.threshold, 0.01, 1.0)
        for name in ("max_convex_hull", "preprocess_resolution", "resolution", "mcts_nodes"):
            value = getattr(self, name)
            if not isinstance(value, int) or value < 1:
                raise ConfigError(f"CoACD {name} must be a positive integer; got {value!r}")
        for name in ("mcts_iterations", "mcts_max_depth"):
            value = getattr(self, name)
            if not isinstance(value, int) or value < 1:
                raise ConfigError(f"CoACD {name} must be a positive integer; got {value!r}")


@dataclass(frozen=True)
class Decomposition:
    """Result of :func:`decompose`.

    Attributes:
        hulls: convex pieces (object frame, m).
        cache_hit: True when the hulls came from the cache.
        path: the cache file.
    """

    hulls: tuple[trimesh.Trimesh, ...]
    cache_hit: bool
    path: Path


def default_cache_dir() -> Path:
    """Return the CoACD cache folder: ``coacd`` in the per-user cache folder (not created)."""
    return user_cache_dir() / "coacd"


def coacd_version() -> str:
    """Return the installed CoACD's version (``"unknown"`` when its metadata is missing)."""
    try:
        return metadata.version("coacd")
    except metadata.PackageNotFoundError:
        return "unknown"


def cache_key(
    vertices: NDArray[np.float64],
    faces: NDArray[np.int64],
    params: CoacdParams,
    version: str | None = None,
) -> str:
    """Return the sha256 hex digest of a mesh, the CoACD version and the CoACD parameters.

    Args:
        vertices: mesh vertices (N, 3), m.
        faces: triangle indices (M, 3).
        params: CoACD settings.
        version: CoACD version (default: the installed one, :func:`coacd_version`).
    """
    digest = hashlib.sha256()
    digest.update(np.ascontiguousarray(vertices, dtype=np.float64).tobytes())
    digest.update(np.ascontiguousarray(faces, dtype=np.int64).tobytes())
    digest.update(f"coacd {version or coacd_version()}".encode())
    digest.update(json.dumps(asdict(params), sort_keys=True).encode())
    return digest.hexdigest()


def _read(path: Path) -> tuple[trimesh.Trimesh, ...]:
    with np.load(path) as data:
        count = int(data["count"])
        return tuple(
            trimesh.Trimesh(data[f"v{i}"], data[f"f{i}"], process=False) for i in range(count)
        )


def decompose(
    mesh: trimesh.Trimesh,
    params: CoacdParams | None = None,
    *,
    cache_dir: Path | None = None,
) -> Decomposition:
    """Return the convex decomposition of ``mesh`` (m), from the cache when present.

    Args:
        mesh: the mesh to decompose (object frame, m).
        params: CoACD settings (default :class:`CoacdParams`).
        cache_dir: cache folder (default :func:`default_cache_dir`).

    Raises:
        MeshError: CoACD returns no hull.
    """
    import coacd

    params = params or CoacdParams()
    folder = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    faces = np.asarray(mesh.faces, dtype=np.int64)
    path = folder / f"{cache_key(vertices, faces, params)}.npz"
    if path.is_file():
        try:
            return Decomposition(_read(path), cache_hit=True, path=path)
        except (OSError, ValueError, KeyError):
            path.unlink(missing_ok=True)  # a corrupt entry is recomputed
    coacd.set_log_level("error")
    parts = coacd.run_coacd(
        coacd.Mesh(vertices, faces),
        threshold=params.threshold,
        max_convex_hull=params.max_convex_hull,
        preprocess_resolution=params.preprocess_resolution,
        resolution=params.resolution,
        mcts_nodes=params.mcts_nodes,
        mcts_iterations=params.mcts_iterations,
        mcts_max_depth=params.mcts_max_depth,
        seed=params.seed,
    )
    hulls = tuple(
        trimesh.Trimesh(np.asarray(v, dtype=np.float64), np.asarray(f, dtype=np.int64))
        for v, f in parts
    )
    hulls = tuple(h for h in hulls if len(h.vertices) >= 4)
    if not hulls:
        raise MeshError("CoACD returned no convex hull with at least 4 vertices")
    folder.mkdir(parents=True, exist_ok=True)
    arrays: dict[str, NDArray[np.generic]] = {"count": np.array(len(hulls))}
    for i, hull in enumerate(hulls):
        arrays[f"v{i}"] = np.asarray(hull.vertices)
        arrays[f"f{i}"] = np.asarray(hull.faces)
    # Written to a temporary file and renamed: a reader never sees a half-written entry.
    with atomic_write(path) as handle:
        np.savez(handle, **arrays)  # type: ignore[arg-type]
    return Decomposition(hulls, cache_hit=False, path=path)
