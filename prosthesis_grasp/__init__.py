"""Semi-autonomous grasping with a prosthetic hand.

A free-floating Prensilia Mia hand with a wrist depth camera follows human-like approach
trajectories; a PPO policy on a fused point cloud drives the finger motors; an EMG trigger gates
the grasp. See the README for the two commands and the Python API.
"""

from __future__ import annotations

import os

# Headless by default: EGL renders without a display (Mesa's llvmpipe on CPU-only machines).
# A user's own MUJOCO_GL (glfw for the interactive viewer, osmesa) wins.
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])

from prosthesis_grasp.errors import ProsthesisGraspError

__all__ = ["ProsthesisGraspError", "__version__"]

__version__ = "0.1.0"
