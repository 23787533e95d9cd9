"""Provenance of a run: the git commit of the code, library versions, the command line."""

from __future__ import annotations

import platform
import subprocess
import sys
from importlib import metadata
from pathlib import Path
from typing import Any

__all__ = ["PACKAGE_DIR", "REPO_ROOT", "checkout_root", "git_info", "library_versions"]

#: The folder of the imported ``prosthesis_grasp`` package.
PACKAGE_DIR = Path(__file__).resolve().parents[1]


def checkout_root(package_dir: Path = PACKAGE_DIR) -> Path | None:
    """Return the source checkout the package runs from, or ``None`` when installed.

    A checkout is the package folder's parent holding the project's ``pyproject.toml`` and a
    ``.git``; an installed package (a wheel in ``site-packages``) has neither beside it, and a
    git repository further up (a virtual environment inside some other project) is not the
    package's, so it is never consulted.
    """
    root = package_dir.parent
    pyproject = root / "pyproject.toml"
    if not (root / ".git").exists() or not pyproject.is_file():
        return None
    try:
        text = pyproject.read_text()
    except OSError:
        return None
    return root if 'name = "prosthesis_grasp"' in text else None


#: The checkout the package runs from, or ``None`` when it is installed (no git information).
REPO_ROOT = checkout_root()

_LIBRARIES = ("prosthesis_grasp", "stable_baselines3", "torch", "gymnasium", "mujoco", "numpy")


def _git(root: Path, *args: str) -> str | None:
    try:
        done = subprocess.run(
            ["git", "-C", str(root), *args],
            capture_output=True,
            text=True,
            timeout=10,
            check=False,
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def git_info(root: Path | None = REPO_ROOT) -> dict[str, Any]:
    """Return ``commit`` (HEAD's hash, or ``None`` when unknown) and ``dirty``.

    ``dirty`` is true when tracked files differ from the commit (``None`` if unknown); when the
    commit is unknown, ``reason`` says why (an installed package is not a git checkout).

    Args:
        root: the checkout (default :data:`REPO_ROOT`; ``None`` for an installed package).
    """
    if root is None:
        return {
            "commit": None,
            "dirty": None,
            "reason": f"not a git checkout: prosthesis_grasp is installed at {PACKAGE_DIR}",
        }
    commit = _git(root, "rev-parse", "HEAD")
    top = _git(root, "rev-parse", "--show-toplevel")
    if commit is None or top is None or Path(top).resolve() != root.resolve():
        return {"commit": None, "dirty": None, "reason": f"{root} is not a git checkout"}
    status = _git(root, "status", "--porcelain", "--untracked-files=no")
    return {"commit": commit, "dirty": None if status is None else bool(status)}


def library_versions() -> dict[str, str]:
    """Return the versions of Python, the platform and the libraries a run depends on."""
    versions = {"python": sys.version.split()[0], "platform": platform.platform()}
    for name in _LIBRARIES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions
