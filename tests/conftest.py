"""Test-wide set-up: headless rendering before anything imports MuJoCo; per-user folders in
temporary folders."""

from __future__ import annotations

import os

import pytest

# mujoco reads MUJOCO_GL when it is imported; EGL renders without a display.
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])

#: prosthesis_grasp._paths.DATA_DIR_ENV and CACHE_DIR_ENV (spelt out: importing the package here
#: would import it before the variables above are set in a fresh interpreter).
DATA_DIR_ENV = "PROSTHESIS_GRASP_DATA_DIR"
CACHE_DIR_ENV = "PROSTHESIS_GRASP_CACHE_DIR"


@pytest.fixture(autouse=True)
def _user_folders(
    tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Point the per-user data folder at a fresh folder per test and the cache at one per
    session, so that no test reads or writes the real user's imports or CoACD cache (subprocesses
    inherit the variables)."""
    monkeypatch.setenv(DATA_DIR_ENV, str(tmp_path_factory.mktemp("user_data")))
    monkeypatch.setenv(CACHE_DIR_ENV, str(tmp_path_factory.getbasetemp() / "user_cache"))
