"""Semi-autonomous grasping with a prosthetic hand.

A free-floating Prensilia Mia hand with a wrist depth camera follows human-like approach
trajectories; a PPO policy on a fused point cloud drives the finger motors; an EMG trigger gates
the grasp. See the README for the two commands and the Python API.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

# Headless by default: EGL renders without a display (Mesa's llvmpipe on CPU-only machines).
# A user's own MUJOCO_GL (glfw for the interactive viewer, osmesa) wins.
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])

from prosthesis_grasp.errors import ProsthesisGraspError

if TYPE_CHECKING:
    import gymnasium as gym

__all__ = ["ProsthesisGraspError", "__version__", "make_env"]

__version__ = "0.1.0"


def make_env(name: str = "mia_grasp", **kwargs: Any) -> gym.Env:
    """Make an environment: ``make_env("mia_grasp")`` (see :mod:`prosthesis_grasp.envs`); the
    environment module (MuJoCo, gymnasium) is imported on the first call."""
    from prosthesis_grasp.envs import make_env as _make_env

    return _make_env(name, **kwargs)


from prosthesis_grasp._registration import register_envs  # noqa: E402

register_envs()
