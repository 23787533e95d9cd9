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
    inherit the variables). SB3's logger, given no folder (a model learning without a
    ``tensorboard_log``), makes one under ``SB3_LOGDIR``, by default a new ``/tmp/SB3-*`` per
    call: the session's temporary folder instead."""
    monkeypatch.setenv("SB3_LOGDIR", str(tmp_path_factory.getbasetemp() / "sb3_logs"))
    monkeypatch.setenv(DATA_DIR_ENV, str(tmp_path_factory.mktemp("user_data")))
    monkeypatch.setenv(CACHE_DIR_ENV, str(tmp_path_factory.getbasetemp() / "user_cache"))


@pytest.fixture
def counting_virtual_bus(monkeypatch: pytest.MonkeyPatch) -> list[object]:
    """Count python-can virtual bus handles: each construction appends its channel to the
    returned list (a real ``VirtualBus`` subclass; only the count is added)."""
    import can
    from can.interfaces.virtual import VirtualBus

    built: list[object] = []

    class CountingVirtualBus(VirtualBus):
        def __init__(self, *args: object, **kwargs: object) -> None:
            built.append(kwargs.get("channel", args[0] if args else None))
            super().__init__(*args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(can.interfaces.virtual, "VirtualBus", CountingVirtualBus)
    return built


@pytest.fixture
def fake_realsense(monkeypatch: pytest.MonkeyPatch):  # type: ignore[no-untyped-def]
    """Install a minimal stand-in of the pyrealsense2 API (the package is not installed here)
    that streams a given uint16 depth image at 64 x 48 px (fx 60, fy 61, centre 31, 24; depth
    scale 0.25 mm); ``install(depth)`` returns the stand-in. Waits shorter than 10 ms time
    out as the SDK's do."""
    import sys
    import types

    import numpy as np

    def install(depth: np.ndarray) -> types.SimpleNamespace:
        class Profile:
            def get_stream(self, _: object) -> Profile:
                return self

            def as_video_stream_profile(self) -> Profile:
                return self

            def get_intrinsics(self) -> types.SimpleNamespace:
                return types.SimpleNamespace(
                    width=64, height=48, fx=60.0, fy=61.0, ppx=31.0, ppy=24.0
                )

            def get_device(self) -> Profile:
                return self

            def first_depth_sensor(self) -> Profile:
                return self

            def get_depth_scale(self) -> float:
                return 0.00025

        class Pipeline:
            def start(self, config: object) -> Profile:
                self.config = config
                return Profile()

            def wait_for_frames(self, timeout_ms: int) -> types.SimpleNamespace:
                if timeout_ms < 10:
                    raise RuntimeError("Frame didn't arrive within 5")
                frame = types.SimpleNamespace(get_data=lambda: depth)
                return types.SimpleNamespace(get_depth_frame=lambda: frame)

            def stop(self) -> None:
                pass

        class Config:
            def enable_stream(self, *args: object) -> None:
                self.args = args

        fake = types.SimpleNamespace(
            config=Config,
            pipeline=Pipeline,
            stream=types.SimpleNamespace(depth="depth"),
            format=types.SimpleNamespace(z16="z16"),
        )
        monkeypatch.setitem(sys.modules, "pyrealsense2", fake)
        return fake

    return install
