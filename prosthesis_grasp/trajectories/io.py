"""Trajectory sets on disk: one ``.npz`` file per set with a versioned schema."""

from __future__ import annotations

import json
import os
import tempfile
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._paths import atomic_write
from prosthesis_grasp.errors import ConfigError, DataFormatError
from prosthesis_grasp.trajectories.trajectory import Trajectory
from prosthesis_grasp.transforms import Pose

__all__ = [
    "SCHEMA",
    "SCHEMA_VERSION",
    "TrajectorySet",
    "check_output_file",
    "load_trajectories",
    "npz_path",
    "save_trajectories",
]

#: Value of the file's ``schema`` entry.
SCHEMA = "prosthesis_grasp.trajectories"
#: Version of the layout written by :func:`save_trajectories` (see trajectories/README.md).
SCHEMA_VERSION = 1

_ARRAYS = {
    "times": 1,
    "positions": 3,
    "quaternions": 4,
    "velocities": 3,
    "angular_velocities": 3,
}
_REQUIRED = (
    "schema",
    "schema_version",
    "offsets",
    *_ARRAYS,
    "tool_frames",
    "event_names",
    "events",
    "metadata",
    "set_metadata",
)


@dataclass(frozen=True, eq=False)
class TrajectorySet:
    """Trajectories read from one file, with the set's metadata (config, seed, object)."""

    trajectories: tuple[Trajectory, ...]
    metadata: Mapping[str, Any] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.trajectories)

    def __getitem__(self, index: int) -> Trajectory:
        return self.trajectories[index]


def check_output_file(
    path: str | Path, what: str = "output file", example: str = "out.png"
) -> Path:
    """Check, before any work is done, that ``path`` can be written; return it.

    The file may exist (it is replaced) but must not be a folder. Its folder must exist and be
    writable, or be creatable: the nearest existing ancestor must be a writable folder (a probe
    file is created and removed there, which also catches read-only and virtual file systems
    such as ``/proc``).

    Args:
        path: the file to be written.
        what: what the file is, for the message.
        example: a file name suggested inside ``path`` when ``path`` is a folder.

    Raises:
        ConfigError: ``path`` is a folder, a parent is a file, or the folder is not writable;
            the message says which folder and why.
    """
    out = Path(path)
    if out.is_dir():
        raise ConfigError(
            f"{what} {str(out)!r} is a folder; give a file name, e.g. {str(out / example)!r}"
        )
    parent = out.parent
    ancestor = parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise ConfigError(f"cannot write {what} {str(out)!r}: {str(ancestor)!r} is not a folder")
    try:
        with tempfile.NamedTemporaryFile(dir=ancestor, prefix=".write-probe-"):
            pass
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        if ancestor == parent:
            raise ConfigError(
                f"cannot write {what} {str(out)!r}: the folder {str(parent)!r} is not "
                f"writable ({reason})"
            ) from exc
        raise ConfigError(
            f"cannot write {what} {str(out)!r}: the folder {str(parent)!r} does not exist and "
            f"cannot be created in {str(ancestor)!r} ({reason})"
        ) from exc
    if out.exists() and not os.access(out, os.W_OK):
        raise ConfigError(f"cannot write {what} {str(out)!r}: the file is read-only")
    return out


def npz_path(path: str | Path) -> Path:
    """Return the file :func:`save_trajectories` writes for ``path`` (``.npz`` appended if
    missing), after :func:`check_output_file`.

    A folder is refused rather than written into: a trajectory set has no natural file name,
    and writing ``folder.npz`` beside the folder would surprise.

    Raises:
        ConfigError: the file cannot be written (see :func:`check_output_file`).
    """
    given = Path(path)
    if given.is_dir():
        check_output_file(given, "trajectory file", "trajectories.npz")
    out = given if given.suffix == ".npz" else given.with_name(given.name + ".npz")
    return check_output_file(out, "trajectory file", "trajectories.npz")


def save_trajectories(
    path: str | Path,
    trajectories: Sequence[Trajectory],
    metadata: Mapping[str, Any] | None = None,
) -> Path:
    """Write trajectories to a compressed ``.npz`` (schema version :data:`SCHEMA_VERSION`).

    Samples of all trajectories are concatenated; ``offsets[i]:offsets[i + 1]`` selects
    trajectory ``i``. Metadata must be JSON-compatible. Floats are stored as float64 (and JSON
    floats in shortest round-trip form), so loading gives back identical values.

    The file is written next to its final name and then renamed into place, so an interrupted
    write leaves any earlier file intact.

    Args:
        path: the file to write; parent folders are created. ``.npz`` is appended if missing.
        trajectories: one or more trajectories.
        metadata: facts about the whole set (config, seed, object spec).

    Returns:
        The path written.

    Raises:
        ConfigError: no trajectories, metadata that is not JSON, or a path that cannot be
            written (a folder, or in a folder that is not writable; see :func:`npz_path`).
    """
    items = list(trajectories)
    if not items or not all(isinstance(t, Trajectory) for t in items):
        kinds = sorted({type(t).__name__ for t in items})
        raise ConfigError(
            f"trajectories must be a non-empty sequence of Trajectory; got {len(items)} items "
            f"of types {kinds}"
        )
    out = npz_path(path)
    names = sorted({name for t in items for name in t.events})
    events = np.array([[t.events.get(name, np.nan) for name in names] for t in items], dtype=float)
    try:
        meta = [json.dumps(dict(t.metadata), sort_keys=True, allow_nan=False) for t in items]
        set_meta = json.dumps(dict(metadata or {}), sort_keys=True, allow_nan=False)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"trajectory metadata must be JSON-compatible: {exc}") from exc
    arrays: dict[str, NDArray[Any]] = {
        "schema": np.array(SCHEMA),
        "schema_version": np.array(SCHEMA_VERSION, dtype=np.int64),
        "offsets": np.concatenate([[0], np.cumsum([len(t) for t in items])]).astype(np.int64),
        "tool_frames": np.array([[*t.tool_frame.pos, *t.tool_frame.quat] for t in items]),
        "event_names": np.array(names, dtype=str),
        "events": events,
        "metadata": np.array(meta, dtype=str),
        "set_metadata": np.array(set_meta),
    }
    for name in _ARRAYS:
        arrays[name] = np.concatenate([getattr(t, name) for t in items], axis=0)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        with atomic_write(out) as handle:
            # The stub's ``allow_pickle: bool`` keyword makes mypy reject a ``**dict`` of arrays.
            np.savez_compressed(handle, **arrays)  # type: ignore[arg-type]
    except OSError as exc:
        raise ConfigError(f"cannot write trajectory file {str(out)!r}: {exc}") from exc
    return out


def _restore_pose(row: NDArray[np.float64]) -> Pose:
    pose = Pose(row[:3], row[3:])
    # The stored quaternion was normalised by Pose when saved; renormalising can change its
    # last bit, so keep the stored bits for an exact round trip.
    quat = np.array(row[3:], dtype=float)
    quat.flags.writeable = False
    object.__setattr__(pose, "quat", quat)
    return pose


def load_trajectories(path: str | Path) -> TrajectorySet:
    """Read a file written by :func:`save_trajectories`.

    Raises:
        DataFormatError: the file is missing or unreadable, not a trajectory file, of another
            schema version, or its arrays are inconsistent; the message names the file and fault.
    """
    source = Path(path)
    try:
        with np.load(source, allow_pickle=False) as npz:
            data = {name: npz[name] for name in npz.files}
    except FileNotFoundError as exc:
        raise DataFormatError(f"{source}: no such trajectory file") from exc
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        raise DataFormatError(f"{source}: not a readable .npz file ({exc})") from exc
    missing = [name for name in _REQUIRED if name not in data]
    if missing:
        raise DataFormatError(
            f"{source}: not a trajectory file; missing entries {', '.join(missing)}"
        )
    if str(data["schema"]) != SCHEMA:
        raise DataFormatError(f"{source}: schema is {str(data['schema'])!r}; expected {SCHEMA!r}")
    version = int(data["schema_version"])
    if version != SCHEMA_VERSION:
        raise DataFormatError(
            f"{source}: schema version {version} is not supported; this library reads "
            f"version {SCHEMA_VERSION}"
        )
    offsets = data["offsets"]
    n = offsets.shape[0] - 1
    total = int(offsets[-1]) if n >= 0 else -1
    ok = (
        n >= 1
        and offsets[0] == 0
        and np.all(np.diff(offsets) >= 2)
        and all(data[k].shape[0] == total for k in _ARRAYS)
        and all(data[k].shape[1:] == (() if w == 1 else (w,)) for k, w in _ARRAYS.items())
        and data["tool_frames"].shape == (n, 7)
        and data["events"].shape == (n, data["event_names"].shape[0])
        and data["metadata"].shape == (n,)
    )
    if not ok:
        raise DataFormatError(
            f"{source}: inconsistent array shapes (offsets {offsets.tolist()[:5]}..., "
            f"times {data['times'].shape}, positions {data['positions'].shape})"
        )
    names = [str(s) for s in data["event_names"]]
    try:
        set_meta = json.loads(str(data["set_metadata"]))
        metas = [json.loads(str(s)) for s in data["metadata"]]
    except json.JSONDecodeError as exc:
        raise DataFormatError(f"{source}: metadata is not valid JSON ({exc})") from exc
    trajectories = []
    for i in range(n):
        lo, hi = int(offsets[i]), int(offsets[i + 1])
        row_events = data["events"][i]
        events = {name: float(v) for name, v in zip(names, row_events, strict=True) if v == v}
        try:
            trajectories.append(
                Trajectory(
                    **{k: data[k][lo:hi] for k in _ARRAYS},
                    tool_frame=_restore_pose(data["tool_frames"][i]),
                    events=events,
                    metadata=metas[i],
                )
            )
        except ConfigError as exc:
            raise DataFormatError(f"{source}: trajectory {i} is invalid: {exc}") from exc
    return TrajectorySet(trajectories=tuple(trajectories), metadata=set_meta)
