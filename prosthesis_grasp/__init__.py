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

__all__ = ["ProsthesisGraspError", "__version__", "make_env"]

__version__ = "0.1.0"


def make_env(name: str = "mia_grasp", **kwargs):  # type: ignore[no-untyped-def]
    """Make an environment: ``make_env("mia_grasp")`` (see :mod:`prosthesis_grasp.envs`)."""
    from prosthesis_grasp.envs import make_env as _make_env

    return _make_env(name, **kwargs)


def _register() -> None:
    # Register the gymnasium ids on import, so gymnasium.make("prosthesis_grasp/MiaGrasp-v0")
    # works after `import prosthesis_grasp`; the env module itself is imported lazily.
    import gymnasium as gym

    if "prosthesis_grasp/MiaGrasp-v0" not in gym.registry:
        gym.register(
            id="prosthesis_grasp/MiaGrasp-v0",
            entry_point="prosthesis_grasp.envs.mia_grasp:MiaGraspEnv",
            max_episode_steps=400,
        )


_register()
