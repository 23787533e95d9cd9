"""Pinhole intrinsics of a depth image and the per-pixel rays of Eq. 5.6 (seed 004, 5.2.1).

Image frame (the frame of Eqs. 5.5-5.6, OpenCV's convention): ``X`` right, ``Y`` down, ``Z``
forward along the optical axis, origin at the optical centre, metres. Pixel ``(u, v)`` is column
``u`` and row ``v`` counted from the top-left pixel, whose centre is at ``(0, 0)``; the image spans
``[-0.5, width - 0.5] x [-0.5, height - 0.5]`` and a centred principal point is
``((width - 1) / 2, (height - 1) / 2)``. This is the convention of RealSense intrinsics too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp.errors import ConfigError

__all__ = ["MAX_IMAGE_SIDE", "Intrinsics"]

#: Largest accepted image side (px); far above any depth sensor here, it catches unit mix-ups.
MAX_IMAGE_SIDE = 16384


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics in pixels (image frame described in the module docstring).

    Attributes:
        width: image width (px).
        height: image height (px).
        fx: focal length along ``X`` (px).
        fy: focal length along ``Y`` (px).
        cx: principal point column (px), within ``[-0.5, width - 0.5]``.
        cy: principal point row (px), within ``[-0.5, height - 0.5]``.
    """

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    def __post_init__(self) -> None:
        for name in ("width", "height"):
            value = getattr(self, name)
            if isinstance(value, bool) or int(value) != value or not 1 <= value <= MAX_IMAGE_SIDE:
                raise ConfigError(
                    f"image {name} must be an integer in [1, {MAX_IMAGE_SIDE}] px; got {value!r}"
                )
            object.__setattr__(self, name, int(value))
        for name in ("fx", "fy"):
            value = float(getattr(self, name))
            if not np.isfinite(value) or value <= 0.0:
                raise ConfigError(
                    f"focal length {name} must be finite and positive px; got {value!r}"
                )
            object.__setattr__(self, name, value)
        for name, side in (("cx", self.width), ("cy", self.height)):
            value = float(getattr(self, name))
            if not np.isfinite(value) or not -0.5 <= value <= side - 0.5:
                raise ConfigError(
                    f"principal point {name} must lie in [-0.5, {side - 0.5:g}] px for an image "
                    f"of {self.width} x {self.height} px; got {value!r}"
                )
            object.__setattr__(self, name, value)

    @classmethod
    def from_fov(
        cls,
        width: int,
        height: int,
        fov_x: float,
        fov_y: float,
        cx: float | None = None,
        cy: float | None = None,
    ) -> Intrinsics:
        """Build intrinsics from the full fields of view (rad) and a principal point.

        Args:
            width: image width (px).
            height: image height (px).
            fov_x: full horizontal field of view (rad), in (0, pi).
            fov_y: full vertical field of view (rad), in (0, pi).
            cx: principal point column (px); centred when ``None``.
            cy: principal point row (px); centred when ``None``.

        Raises:
            ConfigError: a field of view outside (0, pi) or bad sizes (see the class).
        """
        for name, fov in (("fov_x", fov_x), ("fov_y", fov_y)):
            if not np.isfinite(fov) or not 0.0 < fov < np.pi:
                raise ConfigError(f"field of view {name} must lie in (0, pi) rad; got {fov!r} rad")
        return cls(
            width=width,
            height=height,
            fx=(width / 2.0) / np.tan(fov_x / 2.0),
            fy=(height / 2.0) / np.tan(fov_y / 2.0),
            cx=(width - 1) / 2.0 if cx is None else cx,
            cy=(height - 1) / 2.0 if cy is None else cy,
        )

    @property
    def fov_x(self) -> float:
        """Full horizontal field of view (rad) of a centred principal point."""
        return float(2.0 * np.arctan((self.width / 2.0) / self.fx))

    @property
    def fov_y(self) -> float:
        """Full vertical field of view (rad) of a centred principal point."""
        return float(2.0 * np.arctan((self.height / 2.0) / self.fy))

    @property
    def shape(self) -> tuple[int, int]:
        """The image shape ``(height, width)`` as numpy orders it."""
        return (self.height, self.width)

    def scaled(self, width: int, height: int) -> Intrinsics:
        """Return the intrinsics of the same field of view imaged at ``width`` x ``height`` px.

        Each axis scales on its own (pixel edges, not centres, scale), so a 16:9 sensor rendered
        at 4:3 keeps its field of view with non-square pixels.
        """
        sx, sy = width / self.width, height / self.height
        return Intrinsics(
            width=width,
            height=height,
            fx=self.fx * sx,
            fy=self.fy * sy,
            cx=(self.cx + 0.5) * sx - 0.5,
            cy=(self.cy + 0.5) * sy - 0.5,
        )

    def rays(self) -> NDArray[np.float64]:
        """Per-pixel rays ``((u - cx) / fx, (v - cy) / fy, 1)`` in the image frame, row-major.

        Returns:
            Array of shape ``(height * width, 3)``; a pixel's point is ``Z * ray`` (Eq. 5.6).
        """
        u = (np.arange(self.width, dtype=np.float64) - self.cx) / self.fx
        v = (np.arange(self.height, dtype=np.float64) - self.cy) / self.fy
        rays = np.empty((self.height, self.width, 3))
        rays[..., 0] = u[None, :]
        rays[..., 1] = v[:, None]
        rays[..., 2] = 1.0
        return rays.reshape(-1, 3)
