"""Test-wide set-up: headless rendering before anything imports MuJoCo."""

from __future__ import annotations

import os

# mujoco reads MUJOCO_GL when it is imported; EGL renders without a display.
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])
