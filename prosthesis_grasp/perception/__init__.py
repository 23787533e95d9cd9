"""Wrist depth camera, depth to points, noise, crop/downsample, imagined hand cloud, fusion.

The environment owns a :class:`PerceptionPipeline` built on its compiled scene; everything here
works on any ``mujoco.MjModel`` with a named camera and any list of hand bodies. Frames and the
image convention are described in :mod:`~prosthesis_grasp.perception.intrinsics` and
:mod:`~prosthesis_grasp.perception.camera`.
"""

from __future__ import annotations

from prosthesis_grasp.perception.camera import (
    CAMERA_PRESETS,
    CameraSpec,
    add_camera,
    camera_mount_pose,
    camera_preset,
    intrinsics_from_model,
)
from prosthesis_grasp.perception.cloud import depth_to_points, disparity_to_depth
from prosthesis_grasp.perception.depth import (
    DepthBackend,
    GLDepthBackend,
    RayCastDepthBackend,
    make_depth_backend,
)
from prosthesis_grasp.perception.fusion import fuse
from prosthesis_grasp.perception.imagined import ImaginedHandCloud
from prosthesis_grasp.perception.intrinsics import Intrinsics
from prosthesis_grasp.perception.noise import NO_NOISE, NoiseConfig
from prosthesis_grasp.perception.pipeline import (
    PerceptionConfig,
    PerceptionPipeline,
    PerceptionStateError,
)
from prosthesis_grasp.perception.ply import read_ply, write_ply
from prosthesis_grasp.perception.real import MissingExtraError, RealSenseCamera, process_depth_image

__all__ = [
    "CAMERA_PRESETS",
    "NO_NOISE",
    "CameraSpec",
    "DepthBackend",
    "GLDepthBackend",
    "ImaginedHandCloud",
    "Intrinsics",
    "MissingExtraError",
    "NoiseConfig",
    "PerceptionConfig",
    "PerceptionPipeline",
    "PerceptionStateError",
    "RayCastDepthBackend",
    "RealSenseCamera",
    "add_camera",
    "camera_mount_pose",
    "camera_preset",
    "depth_to_points",
    "disparity_to_depth",
    "fuse",
    "intrinsics_from_model",
    "make_depth_backend",
    "process_depth_image",
    "read_ply",
    "write_ply",
]
