"""The same processing on real depth images, and a RealSense adaptor (optional extra).

:func:`process_depth_image` takes a depth array and its intrinsics (any sensor) and runs range
clipping, back-projection (Eqs. 5.5-5.6), the move into the output frame, the workspace crop,
optional RANSAC table removal, downsampling and padding, as the simulated pipeline does (which
removes the table by its known height instead). :class:`RealSenseCamera` reads depth frames and
intrinsics from an Intel RealSense through ``pyrealsense2``, imported only when used (install the
``realsense`` extra: ``pip install 'prosthesis_grasp[realsense]'``).
"""

from __future__ import annotations

import importlib
from types import ModuleType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import check_positive
from prosthesis_grasp.errors import HardwareError, MissingExtraError
from prosthesis_grasp.perception.cloud import depth_to_points
from prosthesis_grasp.perception.intrinsics import Intrinsics
from prosthesis_grasp.perception.processing import (
    crop_sphere,
    downsample,
    pad_points,
    remove_plane_ransac,
)
from prosthesis_grasp.transforms import Pose

__all__ = ["MissingExtraError", "RealSenseCamera", "process_depth_image"]


def _import_realsense() -> ModuleType:
    try:
        return importlib.import_module("pyrealsense2")
    except ImportError as exc:
        raise MissingExtraError(
            "the RealSense adaptor needs pyrealsense2, which is not installed; install the "
            "optional extra 'realsense': pip install 'prosthesis_grasp[realsense]'"
        ) from exc


def process_depth_image(
    depth: ArrayLike,
    intrinsics: Intrinsics,
    rng: np.random.Generator,
    *,
    depth_scale: float = 1.0,
    near: float = 0.0,
    far: float = np.inf,
    extrinsic: Pose | None = None,
    rays: NDArray[np.float64] | None = None,
    remove_table: bool = False,
    plane_threshold: float = 0.01,
    workspace_radius: float | None = None,
    n_points: int = 512,
    method: str = "random",
    voxel_size: float = 0.005,
    padding: str = "repeat",
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Turn one real depth image into ``n_points`` points (the simulated pipeline's steps).

    The workspace crop runs before the table removal: RANSAC then looks for the dominant plane
    among the points near the hand, where it is the table, not a wall or floor farther away.

    Args:
        depth: depth image ``(height, width)`` in sensor units (e.g. RealSense ``uint16``); 0
            means no data.
        intrinsics: the image's intrinsics (image frame in
            :mod:`prosthesis_grasp.perception.intrinsics`).
        rng: source of the RANSAC seed and the sampling draws.
        depth_scale: metres per depth unit (RealSense: the sensor's depth scale, often 0.001).
        near: smallest depth kept (m).
        far: largest depth kept (m).
        extrinsic: maps image-frame points into the output frame (a calibrated camera-to-hand
            pose); image frame if ``None``.
        rays: ``intrinsics.rays()``, passed to avoid recomputing them every frame.
        remove_table: remove the dominant plane (open3d RANSAC).
        plane_threshold: RANSAC inlier distance (m).
        workspace_radius: keep points within this distance (m) of the output frame's origin.
        n_points: rows of the result.
        method: downsampling method (``"random"``, ``"voxel"``, ``"fps"``).
        voxel_size: voxel edge (m) for ``"voxel"``.
        padding: ``"repeat"`` or ``"zeros"``.

    Returns:
        ``(points, filled)``: ``(n_points, 3)`` points (m) and the mask of rows holding a point.

    Raises:
        ConfigError: a depth shape that does not match the intrinsics, or bad settings.
    """
    scale = check_positive("depth scale", depth_scale, unit="m per unit")
    z = np.asarray(depth, dtype=np.float64) * scale
    points = depth_to_points(z, intrinsics, near=near, far=far, rays=rays)
    if extrinsic is not None:
        points = extrinsic.apply(points)
    if workspace_radius is not None:
        points = points[crop_sphere(points, np.zeros(3), workspace_radius)]
    if remove_table:
        keep, _ = remove_plane_ransac(
            points, distance_threshold=plane_threshold, seed=int(rng.integers(2**31 - 1))
        )
        points = points[keep]
    chosen = downsample(points, n_points, rng, method=method, voxel_size=voxel_size)
    return pad_points(chosen, n_points, rng, mode=padding)


class RealSenseCamera:
    """Depth frames and intrinsics from an Intel RealSense (``pyrealsense2``, optional extra).

    Args:
        width: depth stream width (px).
        height: depth stream height (px).
        fps: frame rate (Hz).
        serial: the device's serial number; the first device if ``None``.

    Raises:
        MissingExtraError: ``pyrealsense2`` is not installed.
    """

    def __init__(
        self, width: int = 640, height: int = 480, fps: int = 30, serial: str | None = None
    ) -> None:
        self._rs = _import_realsense()
        self.width, self.height, self.fps, self.serial = int(width), int(height), int(fps), serial
        self._pipeline: Any = None
        self.intrinsics: Intrinsics | None = None
        self.depth_scale: float | None = None

    def start(self) -> RealSenseCamera:
        """Start streaming; reads the intrinsics and the depth scale (m per unit).

        Raises:
            HardwareError: no device, or the stream could not start.
        """
        rs = self._rs
        config = rs.config()
        if self.serial is not None:
            config.enable_device(self.serial)
        config.enable_stream(rs.stream.depth, self.width, self.height, rs.format.z16, self.fps)
        pipeline = rs.pipeline()
        try:
            profile = pipeline.start(config)
        except RuntimeError as exc:
            raise HardwareError(
                f"could not start a RealSense depth stream of {self.width} x {self.height} px at "
                f"{self.fps} fps (serial {self.serial!r}): {exc}"
            ) from exc
        self._pipeline = pipeline
        stream = profile.get_stream(rs.stream.depth).as_video_stream_profile()
        k = stream.get_intrinsics()
        self.intrinsics = Intrinsics(k.width, k.height, k.fx, k.fy, k.ppx, k.ppy)
        self.depth_scale = float(profile.get_device().first_depth_sensor().get_depth_scale())
        return self

    def read(self, timeout_ms: int = 1000) -> tuple[NDArray[np.float64], Intrinsics]:
        """Wait for the next frame; return its depth (m, 0 for no data) and the intrinsics.

        Raises:
            HardwareError: not started, or no frame within ``timeout_ms``.
        """
        raw = self.read_raw(timeout_ms)
        assert self.intrinsics is not None and self.depth_scale is not None  # read_raw checked
        return raw.astype(np.float64) * self.depth_scale, self.intrinsics

    def read_raw(self, timeout_ms: int = 1000) -> NDArray[np.uint16]:
        """Wait for the next frame; return its raw depth in sensor units (``depth_scale`` m
        each, 0 for no data), a copy that outlives the device's frame buffer.

        Raises:
            HardwareError: not started, or no frame within ``timeout_ms``.
        """
        if self._pipeline is None or self.intrinsics is None or self.depth_scale is None:
            raise HardwareError("RealSense camera is not streaming; call start() first")
        try:
            frames = self._pipeline.wait_for_frames(int(timeout_ms))
        except RuntimeError as exc:
            raise HardwareError(f"no RealSense frame within {timeout_ms} ms: {exc}") from exc
        return np.array(frames.get_depth_frame().get_data(), dtype=np.uint16, copy=True)

    def stop(self) -> None:
        """Stop streaming (safe to call twice)."""
        if self._pipeline is not None:
            self._pipeline.stop()
            self._pipeline = None

    def __enter__(self) -> RealSenseCamera:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()
