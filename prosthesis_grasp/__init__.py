"""Semi-autonomous grasping with a prosthetic hand.

A free-floating Prensilia Mia hand with a wrist depth camera follows human-like approach
trajectories; a PPO policy on a fused point cloud drives the finger motors; an EMG trigger gates
the grasp. See the README for the two commands and the Python API.
"""

from __future__ import annotations

from prosthesis_grasp.errors import ProsthesisGraspError

__all__ = ["ProsthesisGraspError", "__version__"]

__version__ = "0.1.0"
