"""Wrist depth camera specification, presets, MJCF mounting and intrinsics read from a model.

Frames: a MuJoCo camera frame has ``+x`` right, ``+y`` up and looks along ``-z``. The image frame
of Eqs. 5.5-5.6 (see :mod:`prosthesis_grasp.perception.intrinsics`) has ``X`` right, ``Y`` down,
``Z`` forward, so ``p_image = (x, -y, -z)`` of the same point in the MuJoCo camera frame
(:data:`IMAGE_FROM_MUJOCO_CAMERA`). A mount :class:`~prosthesis_grasp.transforms.Pose` places the
MuJoCo camera frame in its parent body's frame.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array, check_choice
from prosthesis_grasp.errors import ConfigError, UnknownNameError
from prosthesis_grasp.perception.intrinsics import Intrinsics
from prosthesis_grasp.transforms import Pose, matrix_to_quat

__all__ = [
    "CAMERA_PRESETS",
    "IMAGE_FROM_MUJOCO_CAMERA",
    "NOMINAL_PIXEL_PITCH",
    "CameraSpec",
    "add_camera",
    "camera_id",
    "camera_mount_pose",
    "camera_preset",
    "intrinsics_from_model",
]

#: Rotation taking MuJoCo camera-frame coordinates (x right, y up, looking along -z) to the image
#: frame (X right, Y down, Z forward); it is its own inverse.
IMAGE_FROM_MUJOCO_CAMERA: NDArray[np.float64] = np.diag([1.0, -1.0, -1.0])
IMAGE_FROM_MUJOCO_CAMERA.flags.writeable = False

#: Pixel pitch (m) written into the MJCF ``sensorsize``. MuJoCo only uses the ratio of focal length
#: to sensor size, so this nominal 3 um (of the order of depth-sensor pixels) changes nothing seen.
NOMINAL_PIXEL_PITCH = 3e-6

#: Render resolution (px) given to the policy by default: DexPoint rendered 64 x 64
#: (docs/MIA_HAND.md, anchor results); 64 x 48 keeps about that pixel count.
DEFAULT_RENDER_SIZE = (64, 48)


@dataclass(frozen=True)
class CameraSpec:
    """A depth sensor: its intrinsics, range, noise figures, and the size rendered for the policy.

    Attributes:
        name: a label (the preset name, or any text for a custom camera).
        sensor: the sensor's own intrinsics at its native resolution.
        near: minimum range (m); nearer surfaces give no depth.
        far: maximum range (m).
        depth_accuracy: depth error, as a fraction of the distance, at 1 m (0.01 for "< 1 %").
        noise_exponent: how the depth error grows with distance ``Z``: ``sigma(Z) =
            depth_accuracy * 1 m * (Z / 1 m) ** noise_exponent``; 2 for stereo (Eq. 5.5 gives
            ``dZ = Z^2 / (f b) dd``), 1 for time of flight.
        render_width: width (px) of the depth image rendered in simulation.
        render_height: height (px) of the depth image rendered in simulation.
    """

    name: str
    sensor: Intrinsics
    near: float
    far: float
    depth_accuracy: float = 0.01
    noise_exponent: float = 2.0
    render_width: int = DEFAULT_RENDER_SIZE[0]
    render_height: int = DEFAULT_RENDER_SIZE[1]

    def __post_init__(self) -> None:
        if not isinstance(self.sensor, Intrinsics):
            raise ConfigError(f"camera sensor must be an Intrinsics; got {type(self.sensor)!r}")
        near, far = float(self.near), float(self.far)
        if not (np.isfinite(near) and np.isfinite(far) and 0.0 < near < far):
            raise ConfigError(
                f"camera range must satisfy 0 < near < far (m), both finite; got near={near!r} m, "
                f"far={far!r} m"
            )
        object.__setattr__(self, "near", near)
        object.__setattr__(self, "far", far)
        accuracy = float(self.depth_accuracy)
        if not np.isfinite(accuracy) or not 0.0 <= accuracy <= 1.0:
            raise ConfigError(
                f"depth accuracy must lie in [0, 1] (fraction at 1 m); got {accuracy!r}"
            )
        object.__setattr__(self, "depth_accuracy", accuracy)
        exponent = float(self.noise_exponent)
        if not np.isfinite(exponent) or not 0.0 <= exponent <= 3.0:
            raise ConfigError(f"noise exponent must lie in [0, 3]; got {exponent!r}")
        object.__setattr__(self, "noise_exponent", exponent)
        # Intrinsics validates the render size (integers in range) with the library's message.
        self.render_intrinsics  # noqa: B018

    @property
    def render_intrinsics(self) -> Intrinsics:
        """The sensor's intrinsics scaled to the render size (same field of view)."""
        return self.sensor.scaled(self.render_width, self.render_height)

    def with_render_size(self, width: int, height: int) -> CameraSpec:
        """Return a copy rendered at ``width`` x ``height`` px."""
        return replace(self, render_width=width, render_height=height)

    def depth_sigma(self, depth: ArrayLike) -> NDArray[np.float64]:
        """Standard deviation (m) of the depth error at depth(s) ``depth`` (m)."""
        z = np.asarray(depth, dtype=np.float64)
        if self.noise_exponent == 1.0:
            # z ** 1 is z exactly (IEEE pow): skip the pass (time of flight, the env's camera).
            return self.depth_accuracy * z
        return self.depth_accuracy * np.power(z, self.noise_exponent)


def _preset_table() -> dict[str, CameraSpec]:
    # Figures from docs/MIA_HAND.md, "Wrist depth cameras" (seed 004, Table 4.2). The table's FOV
    # column reads horizontal x vertical: 65 x 40 deg matches the D415's 16:9 depth sensor.
    d415 = CameraSpec(
        name="realsense_d415",
        sensor=Intrinsics.from_fov(1280, 720, np.deg2rad(65.0), np.deg2rad(40.0)),  # Table 4.2
        near=0.45,  # m, Table 4.2 depth range 0.45-3.0 m
        far=3.0,
        depth_accuracy=0.01,  # < 1 % at 1 m, Table 4.2
        noise_exponent=2.0,  # stereo: Eq. 5.5, error ~ Z^2
    )
    pico = CameraSpec(
        name="picoflexx",
        sensor=Intrinsics.from_fov(224, 171, np.deg2rad(62.0), np.deg2rad(45.0)),  # Table 4.2
        near=0.1,  # m, Table 4.2 depth range 0.1-4.0 m
        far=4.0,
        depth_accuracy=0.02,  # < 2 % at 1 m, Table 4.2
        noise_exponent=1.0,  # time of flight: error taken as proportional to distance
    )
    return {spec.name: spec for spec in (d415, pico)}


#: The named presets (``realsense_d415``, ``picoflexx``), rendered at the default 64 x 48 px.
CAMERA_PRESETS: dict[str, CameraSpec] = _preset_table()


def camera_preset(name: str, **overrides: Any) -> CameraSpec:
    """Return the preset ``name`` with fields replaced by ``overrides`` (validated again).

    Raises:
        UnknownNameError: no such preset (the message lists them).
        ConfigError: an override is out of range.
    """
    check_choice("camera preset", name, CAMERA_PRESETS)
    spec = CAMERA_PRESETS[name]
    return replace(spec, **overrides) if overrides else spec


def camera_mount_pose(position: ArrayLike, forward: ArrayLike, up: ArrayLike) -> Pose:
    """Return the mount pose of a camera at ``position`` looking along ``forward``.

    All arguments are in the parent body's frame: ``position`` (m) of the optical centre,
    ``forward`` the viewing direction (the MuJoCo camera's ``-z``), ``up`` a direction that
    becomes the image's up (``+y``) after removing its component along ``forward``.

    Raises:
        ConfigError: a zero vector, or ``up`` parallel to ``forward``.
    """
    f = as_array("camera forward direction", forward, (3,))
    u = as_array("camera up direction", up, (3,))
    f_norm = np.linalg.norm(f)
    if f_norm < 1e-9:
        raise ConfigError(f"camera forward direction must be non-zero; got {f.tolist()}")
    z = -f / f_norm
    y = u - (u @ z) * z
    y_norm = np.linalg.norm(y)
    if y_norm < 1e-9:
        raise ConfigError(
            f"camera up direction must not be parallel to forward; got up={u.tolist()}, "
            f"forward={f.tolist()}"
        )
    y /= y_norm
    x = np.cross(y, z)
    return Pose(position, matrix_to_quat(np.column_stack([x, y, z])))


def add_camera(body: Any, spec: CameraSpec, pose: Pose, name: str = "wrist_camera") -> Any:
    """Add ``spec`` as a camera to a ``dm_control.mjcf`` body at ``pose`` (in that body's frame).

    The camera carries the sensor's intrinsics (``resolution``, ``sensorsize``, ``focalpixel``,
    ``principalpixel``), so MuJoCo's renderer and :func:`intrinsics_from_model` see the spec's
    field of view at any render size.

    Args:
        body: an ``mjcf`` ``<body>`` (or ``<worldbody>``) element.
        spec: the camera.
        pose: the MuJoCo camera frame in the body's frame (looks along its ``-z``).
        name: the camera's name in the MJCF (gains the model's prefix once attached).

    Returns:
        The new ``<camera>`` element.

    Raises:
        ConfigError: ``pose`` is not a Pose or ``name`` is empty.
    """
    if not isinstance(pose, Pose):
        raise ConfigError(f"camera mount pose must be a Pose; got {type(pose)!r}")
    if not name:
        raise ConfigError("camera name must be a non-empty string; got ''")
    s = spec.sensor
    # MuJoCo's principal offset, measured here against its renderer: ((W-1)/2 - cx, (H-1)/2 - cy).
    return body.add(
        "camera",
        name=name,
        pos=pose.pos.tolist(),
        quat=pose.quat.tolist(),
        resolution=[s.width, s.height],
        sensorsize=[s.width * NOMINAL_PIXEL_PITCH, s.height * NOMINAL_PIXEL_PITCH],
        focalpixel=[s.fx, s.fy],
        principalpixel=[(s.width - 1) / 2.0 - s.cx, (s.height - 1) / 2.0 - s.cy],
    )


def camera_id(model: mujoco.MjModel, camera: str | int) -> int:
    """Return the id of a camera given by name or id.

    Raises:
        UnknownNameError: no such camera (the message lists the model's cameras).
    """
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, i) for i in range(model.ncam)]
    if isinstance(camera, int | np.integer) and not isinstance(camera, bool):
        if 0 <= camera < model.ncam:
            return int(camera)
    else:
        cid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, str(camera))
        if cid >= 0:
            return int(cid)
    shown = ", ".join(str(n) for n in names) if names else "(none)"
    raise UnknownNameError(f"no camera {camera!r}; cameras are: {shown}")


def intrinsics_from_model(
    model: mujoco.MjModel, camera: str | int, width: int, height: int
) -> Intrinsics:
    """Return the intrinsics MuJoCo renders camera ``camera`` with at ``width`` x ``height`` px.

    A camera with a ``sensorsize`` uses its focal length and principal point; one with only
    ``fovy`` has square pixels, the vertical field of view ``fovy`` and a centred principal point.

    Raises:
        UnknownNameError: no such camera.
    """
    cid = camera_id(model, camera)
    sensor = model.cam_sensorsize[cid]
    if sensor[0] > 0.0 and sensor[1] > 0.0:
        focal_x, focal_y, principal_x, principal_y = model.cam_intrinsic[cid]
        return Intrinsics(
            width=width,
            height=height,
            fx=focal_x / sensor[0] * width,
            fy=focal_y / sensor[1] * height,
            cx=(width - 1) / 2.0 - principal_x / sensor[0] * width,
            cy=(height - 1) / 2.0 - principal_y / sensor[1] * height,
        )
    fy = (height / 2.0) / np.tan(np.deg2rad(model.cam_fovy[cid]) / 2.0)
    return Intrinsics(width, height, fy, fy, (width - 1) / 2.0, (height - 1) / 2.0)
