"""Real-camera perception for the bridge: one depth frame and the hand's measured motor angles to
the fused one-hot cloud the simulated pipeline gives the policy.

Output: ``(n_observed + n_imagined, 5)`` float32 in the hand frame (the palm body's frame,
docs/DESIGN.md "Frames"), columns ``x, y, z`` (m) then the one-hot label (``[1, 0]`` observed,
``[0, 1]`` imagined, ``[0, 0]`` an empty row; :mod:`prosthesis_grasp.perception.fusion`).

- Decimation: a frame larger than the camera preset's render size (what the policy was
  trained on: 64 x 48 px) keeps every ``step``-th pixel of every ``step``-th row, the largest
  integer step that keeps at least that size, with the intrinsics of the kept grid (exact, no
  resampling). The cloud's density then matches the simulation's, and the cost does not grow
  with the sensor's resolution (a 640 x 480 RealSense stream gives 64 x 48 px).
- Observed part: :func:`~prosthesis_grasp.perception.real.process_depth_image` on the frame:
  range clipping to the camera preset's ``[near, far]``, back-projection (Eqs. 5.5-5.6) in the
  image frame (``X`` right, ``Y`` down, ``Z`` forward), the move into the hand frame, a workspace
  crop (a sphere about the hand frame's origin), table removal by RANSAC (the real hand does not
  know the table's height, which the simulation removes by), downsampling and padding.
- The camera-to-hand extrinsic comes from the hand spec's ``wrist_camera`` mount: a MuJoCo
  camera frame (looks along its ``-z``, ``+y`` up) on a link; the image frame is that frame
  turned by :data:`~prosthesis_grasp.perception.camera.IMAGE_FROM_MUJOCO_CAMERA`
  (``p_image = (x, -y, -z)``). The link's pose in the palm frame is read from forward kinematics
  of a model of the hand alone, so a mount on any link works. A calibrated extrinsic
  (image frame to hand frame) replaces it when given.
- Imagined part: the hand's visual geoms sampled once
  (:class:`~prosthesis_grasp.perception.imagined.ImaginedHandCloud`, the env's seed and groups,
  so the same local points as the env's), moved by forward kinematics of the hand model at the
  joint angles the couplings give for the measured motor angles.

Every random draw (RANSAC seed, downsampling, padding) comes from the generator given.

Where it differs from the env's pipeline: the table goes by RANSAC, not by its known height;
no noise is added (the sensor has its own); and there is no memory of earlier frames (the env
keeps them in the world frame, which the real hand does not know its pose in). One instance
serves one thread (it owns the hand model's state).
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array, check_choice, check_positive
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hands.spec import HandSpec, Mount
from prosthesis_grasp.hardware.cameras import DepthFrame
from prosthesis_grasp.perception.camera import CameraSpec, add_camera, camera_preset
from prosthesis_grasp.perception.cloud import image_to_frame
from prosthesis_grasp.perception.fusion import fuse
from prosthesis_grasp.perception.imagined import ImaginedHandCloud
from prosthesis_grasp.perception.intrinsics import Intrinsics
from prosthesis_grasp.perception.processing import DOWNSAMPLE_METHODS, PAD_MODES
from prosthesis_grasp.perception.real import process_depth_image
from prosthesis_grasp.transforms import Pose, matrix_to_quat

logger = logging.getLogger(__name__)

__all__ = [
    "DEFAULT_PLANE_THRESHOLD",
    "DEFAULT_WORKSPACE_RADIUS",
    "RealPerception",
    "decimate",
    "decimation_step",
    "perception_for_camera",
]

#: Workspace crop radius (m) about the hand frame's origin: the env's (envs/observation.py).
DEFAULT_WORKSPACE_RADIUS = 0.6
#: RANSAC inlier distance (m) of the table plane: the env's table margin, 15 mm, which its
#: known-height removal counts as table (depth noise lifts table points above a smaller one).
DEFAULT_PLANE_THRESHOLD = 0.015
#: Name of the camera in the hand-alone model.
_CAMERA = "wrist_camera"


def decimation_step(intrinsics: Intrinsics, width: int, height: int) -> int:
    """The largest integer pixel step that keeps at least ``width`` x ``height`` px (>= 1)."""
    return max(1, min(intrinsics.width // width, intrinsics.height // height))


def decimate(frame: DepthFrame, step: int) -> DepthFrame:
    """Keep every ``step``-th pixel of every ``step``-th row of ``frame``, starting at the pixel
    nearest each block's centre, with the intrinsics of the kept grid.

    A kept pixel ``(u, v)`` of the result is pixel ``(o + step u, o + step v)`` of the frame
    (``o = (step - 1) // 2``), so ``fx' = fx / step`` and ``cx' = (cx - o) / step``: each kept
    pixel back-projects to the same point as in the full frame.

    Raises:
        ConfigError: ``step`` < 1.
    """
    if isinstance(step, bool) or int(step) != step or step < 1:
        raise ConfigError(f"decimation step must be an integer >= 1; got {step!r}")
    step = int(step)
    if step == 1:
        return frame
    k = frame.intrinsics
    o = (step - 1) // 2
    depth = frame.depth[o::step, o::step]
    height, width = depth.shape
    kept = Intrinsics(width, height, k.fx / step, k.fy / step, (k.cx - o) / step, (k.cy - o) / step)
    return DepthFrame(depth, kept, frame.timestamp)


class RealPerception:
    """Fused clouds from real depth frames and measured motor angles (module docstring).

    Args:
        hand: the hand (its couplings, geoms and ``wrist_camera`` mount).
        camera: the camera preset (name or spec) whose ``near`` / ``far`` clip the depth.
        n_observed: observed rows of the cloud (the policy's observation contract).
        n_imagined: imagined rows (0: none).
        rng: source of every draw.
        decimate: decimate frames larger than the camera's render size (module docstring).
        mount: the camera mount, if not the spec's ``wrist_camera`` (a recording's, say).
        extrinsic: a calibrated pose of the image frame in the hand frame; replaces the mount.
        remove_table: remove the dominant plane by RANSAC.
        plane_threshold: RANSAC inlier distance (m).
        workspace_radius: keep observed points within this distance (m) of the hand frame's
            origin; ``None`` keeps all.
        downsample: ``"random"``, ``"voxel"`` or ``"fps"``.
        padding: ``"repeat"`` or ``"zeros"``.
        imagined_seed: seed of the one-off imagined sampling (the env's: 0).
        imagined_groups: geom groups sampled for the imagined cloud (the env's: 2, visual).

    Raises:
        ConfigError: bad counts or settings, or ``hand`` without a ``wrist_camera`` mount when
            neither ``mount`` nor ``extrinsic`` is given.
        UnknownNameError: an unknown camera preset or mount link.
    """

    def __init__(
        self,
        hand: HandSpec,
        camera: CameraSpec | str,
        *,
        n_observed: int,
        n_imagined: int,
        rng: np.random.Generator,
        decimate: bool = True,
        mount: Mount | None = None,
        extrinsic: Pose | None = None,
        remove_table: bool = True,
        plane_threshold: float = DEFAULT_PLANE_THRESHOLD,
        workspace_radius: float | None = DEFAULT_WORKSPACE_RADIUS,
        downsample: str = "random",
        padding: str = "repeat",
        imagined_seed: int = 0,
        imagined_groups: Sequence[int] = (2,),
    ) -> None:
        from prosthesis_grasp.hands import hand_scene

        if not isinstance(hand, HandSpec):
            raise ConfigError(f"hand must be a HandSpec; got {type(hand)!r}")
        if not isinstance(rng, np.random.Generator):
            raise ConfigError(f"rng must be a numpy Generator; got {type(rng)!r}")
        self.hand = hand
        self.camera = camera_preset(camera) if isinstance(camera, str) else camera
        if not isinstance(self.camera, CameraSpec):
            raise ConfigError(f"camera must be a preset name or a CameraSpec; got {camera!r}")
        self.n_observed = _count("observed point count", n_observed, 1)
        self.n_imagined = _count("imagined point count", n_imagined, 0)
        self.rng = rng
        self.decimate = bool(decimate)
        self.remove_table = bool(remove_table)
        if self.remove_table:
            # open3d (RANSAC) takes about 2 s to import: here, not in the first frame's budget.
            import open3d  # noqa: F401
        self.plane_threshold = check_positive(
            "RANSAC distance threshold", plane_threshold, unit="m"
        )
        self.workspace_radius = (
            None
            if workspace_radius is None
            else check_positive("workspace radius", workspace_radius, unit="m")
        )
        self.downsample = check_choice("downsampling method", downsample, DOWNSAMPLE_METHODS)
        self.padding = check_choice("padding mode", padding, PAD_MODES)
        if extrinsic is not None and not isinstance(extrinsic, Pose):
            raise ConfigError(f"camera extrinsic must be a Pose; got {type(extrinsic)!r}")
        if mount is None and extrinsic is None:
            if "wrist_camera" not in hand.mounts:
                raise ConfigError(
                    f"hand {hand.name!r} has no 'wrist_camera' mount (mounts: "
                    f"{', '.join(hand.mounts) or 'none'}); give mount= or extrinsic="
                )
            mount = hand.mounts["wrist_camera"]
        if mount is not None and not isinstance(mount, Mount):
            raise ConfigError(f"camera mount must be a Mount; got {type(mount)!r}")
        self.mount = mount

        scene = hand_scene(hand, pose=Pose(), free_floating=False, floor=False, name="perception")
        if mount is not None:
            hand.link(mount.link)  # UnknownNameError listing the links
            body = scene.hand.find("body", mount.link)
            add_camera(body, self.camera, mount.pose, name=_CAMERA)
        self.model = scene.compile()
        self.data = mujoco.MjData(self.model)
        prefix = scene.prefix
        #: Model names of the hand's links, palm first.
        self.hand_bodies = tuple(prefix + link.name for link in hand.links)
        self._palm = int(self.model.body(self.hand_bodies[0]).id)
        self._camera = int(self.model.camera(prefix + _CAMERA).id) if mount is not None else -1
        self._joint_qpos = {
            j.name: int(self.model.joint(prefix + j.name).qposadr[0]) for j in hand.joints
        }
        self._joint_range = {j.name: j.range for j in hand.joints}
        self._motor_low = np.array([m.range[0] for m in hand.motors])
        self._motor_high = np.array([m.range[1] for m in hand.motors])
        self._fixed_extrinsic = extrinsic
        self.imagined: ImaginedHandCloud | None = None
        if self.n_imagined > 0:
            self.imagined = ImaginedHandCloud(
                self.model,
                list(self.hand_bodies),
                self.n_imagined,
                np.random.default_rng(imagined_seed),
                geom_groups=imagined_groups,
            )
        self._rays: tuple[Intrinsics, NDArray[np.float64]] | None = None
        self.set_motor_angles(
            np.clip(np.zeros(len(hand.motors)), self._motor_low, self._motor_high)
        )
        if extrinsic is None and mount is not None and mount.link == hand.links[0].name:
            # A camera on the palm does not move in the palm frame: one extrinsic for every
            # frame (the pose's quaternion costs about 1 ms to build).
            self._fixed_extrinsic = self._camera_in_hand()

    @property
    def obs_shape(self) -> tuple[int, int]:
        """Shape of :meth:`observe`'s result."""
        return (self.n_observed + self.n_imagined, 5)

    # ------------------------------------------------------------------ kinematics

    def joint_angles(self, motor_angles: ArrayLike) -> dict[str, float]:
        """Joint angles (rad) the couplings give for motor angles (rad, the spec's motor order:
        thumb, mrl, index on the Mia), each within its joint's range.

        Measured angles a little outside a motor's range (encoder noise) are clipped to it.

        Raises:
            ConfigError: not one finite angle per motor.
        """
        q = as_array("measured motor angles", motor_angles, (len(self.hand.motors),))
        q = np.clip(q, self._motor_low, self._motor_high)
        names = self.hand.motor_names
        out: dict[str, float] = {}
        for c in self.hand.couplings:
            if c.mechanism == "servo":
                out[c.joint] = float(c.joint_target(q[names.index(c.motor)]))
        for c in self.hand.couplings:
            if c.mechanism == "mimic" and c.mimic_of is not None:
                out[c.joint] = c.gain * out[c.mimic_of] + c.offset
        for name, value in out.items():
            low, high = self._joint_range[name]
            out[name] = min(max(value, low), high)
        return out

    def set_joint_angles(self, angles: dict[str, float]) -> None:
        """Put the hand model at joint angles (rad, by joint name) and run forward kinematics.

        Raises:
            ConfigError: an unknown joint name.
        """
        for name, value in angles.items():
            if name not in self._joint_qpos:
                raise ConfigError(
                    f"no joint {name!r} in hand {self.hand.name!r}; joints are: "
                    f"{', '.join(self._joint_qpos)}"
                )
            self.data.qpos[self._joint_qpos[name]] = value
        # Body and geom poses, then the camera's (mj_camlight): no dynamics needed.
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_camlight(self.model, self.data)

    def set_motor_angles(self, motor_angles: ArrayLike) -> None:
        """Put the hand model at the joint angles of measured motor angles (rad)."""
        self.set_joint_angles(self.joint_angles(motor_angles))

    def image_to_hand(self) -> Pose:
        """The image frame's pose in the hand frame at the model's current joint angles (the
        calibrated extrinsic if one was given)."""
        if self._fixed_extrinsic is not None:
            return self._fixed_extrinsic
        return self._camera_in_hand()

    def _camera_in_hand(self) -> Pose:
        """The image frame's pose in the hand frame from the model's forward kinematics."""
        d, cam = self.data, self._camera
        a, b = image_to_frame(
            d.cam_xpos[cam], d.cam_xmat[cam], d.xpos[self._palm], d.xmat[self._palm]
        )
        # image_to_frame acts on row vectors (p @ a + b): the rotation is a's transpose.
        return Pose(b, matrix_to_quat(a.T))

    # ------------------------------------------------------------------ clouds

    def _rays_for(self, intrinsics: Intrinsics) -> NDArray[np.float64]:
        if self._rays is None or self._rays[0] != intrinsics:
            self._rays = (intrinsics, intrinsics.rays())
        return self._rays[1]

    def observed_points(self, frame: DepthFrame) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
        """The observed part of ``frame`` (decimated first, if set) in the hand frame at the
        model's current joint angles.

        Returns:
            ``(points, filled)``: ``(n_observed, 3)`` points (m) and the mask of rows holding a
            point.
        """
        if not isinstance(frame, DepthFrame):
            raise ConfigError(f"frame must be a DepthFrame; got {type(frame)!r}")
        cam = self.camera
        if self.decimate:
            frame = decimate(
                frame, decimation_step(frame.intrinsics, cam.render_width, cam.render_height)
            )
        return process_depth_image(
            frame.depth,
            frame.intrinsics,
            self.rng,
            near=cam.near,
            far=cam.far,
            extrinsic=self.image_to_hand(),
            rays=self._rays_for(frame.intrinsics),
            remove_table=self.remove_table,
            plane_threshold=self.plane_threshold,
            workspace_radius=self.workspace_radius,
            n_points=self.n_observed,
            method=self.downsample,
            padding=self.padding,
        )

    def imagined_points(self) -> NDArray[np.float64]:
        """The imagined hand points ``(n_imagined, 3)`` (m, hand frame) at the model's current
        joint angles."""
        if self.imagined is None:
            return np.empty((0, 3))
        return self.imagined.points(
            self.data, self.data.xpos[self._palm], self.data.xmat[self._palm]
        )

    def observe(self, frame: DepthFrame, motor_angles: ArrayLike) -> NDArray[np.float32]:
        """The fused one-hot cloud ``obs_shape`` (float32, hand frame) of one frame and the
        hand's measured motor angles (rad, thumb / mrl / index on the Mia).

        Raises:
            ConfigError: a frame that is not a DepthFrame, or bad motor angles.
        """
        self.set_motor_angles(motor_angles)
        observed, filled = self.observed_points(frame)
        return fuse(observed, filled, self.imagined_points(), mode="onehot")


def _count(name: str, value: int, low: int) -> int:
    if isinstance(value, bool) or int(value) != value or value < low:
        raise ConfigError(f"{name} must be an integer >= {low}; got {value!r}")
    return int(value)


def perception_for_camera(
    camera: object,
    hand: HandSpec,
    *,
    n_observed: int,
    n_imagined: int,
    rng: np.random.Generator,
    **options: Any,
) -> RealPerception:
    """A :class:`RealPerception` for a camera source: its ``camera_name`` preset, and the mount
    a recording carries (``ReplayCamera.mount``) instead of the hand spec's, if it has one.

    Args:
        camera: a :class:`~prosthesis_grasp.hardware.cameras.DepthCamera`.
        hand: the hand.
        n_observed: observed rows.
        n_imagined: imagined rows.
        rng: source of every draw.
        options: further :class:`RealPerception` keywords.
    """
    name = getattr(camera, "camera_name", None)
    if not isinstance(name, str):
        raise ConfigError(f"camera source must have a camera_name (a preset); got {camera!r}")
    mount = getattr(camera, "mount", None)
    if mount is not None and "mount" not in options and "extrinsic" not in options:
        options["mount"] = mount
    return RealPerception(
        hand, name, n_observed=n_observed, n_imagined=n_imagined, rng=rng, **options
    )
