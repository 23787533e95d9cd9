"""Where the library reads its shipped files and writes the user's: package data, data, cache.

Shipped files (the object catalog, the shipped policy, training configs, the CAN database) are
package data, found through :mod:`importlib.resources` so that they work from a wheel as from a
checkout; :func:`resource_dir` gives a real folder for readers that need file paths (MuJoCo
meshes, ``glob``). Nothing is ever written there: an installed package may be read-only.

The user's files go to per-user folders (:mod:`platformdirs`, application ``prosthesis_grasp``):

- :func:`user_data_dir`: imported objects (the user catalog). ``$PROSTHESIS_GRASP_DATA_DIR``
  overrides it (e.g. ``~/.local/share/prosthesis_grasp`` on Linux by default).
- :func:`user_cache_dir`: recomputable results (the CoACD decomposition cache).
  ``$PROSTHESIS_GRASP_CACHE_DIR`` overrides it (``~/.cache/prosthesis_grasp`` on Linux).
"""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from functools import cache
from importlib import resources
from importlib.abc import Traversable
from pathlib import Path
from typing import IO

import platformdirs

__all__ = [
    "APP_NAME",
    "CACHE_DIR_ENV",
    "DATA_DIR_ENV",
    "atomic_write",
    "resource_dir",
    "user_cache_dir",
    "user_data_dir",
]

#: Application name of the per-user folders.
APP_NAME = "prosthesis_grasp"
#: Environment variable that replaces :func:`user_data_dir`.
DATA_DIR_ENV = "PROSTHESIS_GRASP_DATA_DIR"
#: Environment variable that replaces :func:`user_cache_dir`.
CACHE_DIR_ENV = "PROSTHESIS_GRASP_CACHE_DIR"


def _from_env(name: str) -> Path | None:
    value = os.environ.get(name, "").strip()
    return Path(value).expanduser() if value else None


def user_data_dir() -> Path:
    """Return the per-user data folder (``$PROSTHESIS_GRASP_DATA_DIR`` when set); not created."""
    return _from_env(DATA_DIR_ENV) or Path(platformdirs.user_data_dir(APP_NAME, appauthor=False))


def user_cache_dir() -> Path:
    """Return the per-user cache folder (``$PROSTHESIS_GRASP_CACHE_DIR`` when set); not created."""
    return _from_env(CACHE_DIR_ENV) or Path(platformdirs.user_cache_dir(APP_NAME, appauthor=False))


def _copy_tree(source: Traversable, target: Path) -> None:
    target.mkdir(parents=True, exist_ok=True)
    for child in source.iterdir():
        if child.is_dir():
            _copy_tree(child, target / child.name)
        else:
            (target / child.name).write_bytes(child.read_bytes())


@cache
def resource_dir(package: str, name: str) -> Path:
    """Return a file-system folder holding the package data folder ``name`` of ``package``.

    A package installed as files (a wheel, an editable install, a checkout) gives the folder in
    place. A package imported from an archive (a zip on ``sys.path``) has no folder: the tree is
    then copied once into a temporary folder, removed when the interpreter exits.

    Args:
        package: dotted package name, e.g. ``"prosthesis_grasp.objects"``.
        name: folder inside the package, e.g. ``"shipped"``.
    """
    folder = resources.files(package).joinpath(name)
    if isinstance(folder, Path):
        return folder
    copy = Path(tempfile.mkdtemp(prefix=f"{APP_NAME}-{name}-"))
    atexit.register(shutil.rmtree, copy, ignore_errors=True)
    _copy_tree(folder, copy)
    return copy


@contextmanager
def atomic_write(path: Path) -> Iterator[IO[bytes]]:
    """Open a temporary file beside ``path`` for writing (binary) and, when the block ends
    without an error, rename it to ``path`` (``os.replace``): a reader sees the old file or the
    whole new one, never part of it. On any error the temporary file is removed and ``path``
    is left as it was. ``path``'s folder must exist.
    """
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            yield handle
        os.replace(tmp, path)
    finally:
        Path(tmp).unlink(missing_ok=True)
