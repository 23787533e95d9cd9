"""Provenance of a run: the git commit of the code, library versions, the command line."""

from __future__ import annotations

import platform
import subprocess
import sys
from importlib import metadata
from pathlib import Path
from typing import Any

__all__ = ["REPO_ROOT", "git_info", "library_versions"]

#: The checkout the package runs from (its parent folder).
REPO_ROOT = Path(__file__).resolve().parents[2]

_LIBRARIES = ("prosthesis_grasp", "stable_baselines3", "torch", "gymnasium", "mujoco", "numpy")


def _git(*args: str) -> str | None:
    try:
        done = subprocess.run(
            ["git", "-C", str(REPO_ROOT), *args],
            capture_output=True,
            text=True,
            timeout=10,
            check=False,
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def git_info() -> dict[str, Any]:
    """Return ``commit`` (HEAD's hash, or ``None`` outside a git checkout) and ``dirty``.

    ``dirty`` is true when tracked files differ from the commit (``None`` if unknown); with
    ``reason`` saying why the commit is unknown.
    """
    commit = _git("rev-parse", "HEAD")
    if commit is None:
        return {"commit": None, "dirty": None, "reason": f"{REPO_ROOT} is not a git checkout"}
    status = _git("status", "--porcelain", "--untracked-files=no")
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
