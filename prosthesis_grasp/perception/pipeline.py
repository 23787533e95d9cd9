"""The perception pipeline an environment owns: wrist depth -> fused observed + imagined cloud.

One observation (seed 004, 5.2): render the wrist camera's depth (from the perturbed mount if the
noise settings ask for it), add sensor noise and clip to the sensor's range, back-project with the
precomputed rays (Eqs. 5.5-5.6) using the nominal mount, remove the table, crop to the workspace,
add remembered points of earlier frames, downsample and pad to ``n_observed``, move the imagined
hand points (Eqs. 5.7-5.9) and fuse both with labels (layout in
:mod:`prosthesis_grasp.perception.fusion`).

Frames: ``"hand"`` is the frame of ``hand_body`` (default: the body carrying the camera), ``x, y,
z`` in metres; ``"world"`` is MuJoCo's world frame.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import as_array, check_choice, check_positive, check_range
from prosthesis_grasp.errors import ConfigError, ProsthesisGraspError, UnknownNameError
from prosthesis_grasp.perception.camera import (
    CAMERA_PRESETS,
    CameraSpec,
    camera_id,
    intrinsics_from_model,
)
from prosthesis_grasp.perception.cloud import image_to_world
from prosthesis_grasp.perception.depth import (
    DEFAULT_GEOM_GROUPS,
    DEPTH_BACKENDS,
    DepthBackend,
    make_depth_backend,
)
from prosthesis_grasp.perception.fusion import (
    LABEL_MODES,
    PointMemory,
    fuse,
    fuse_into,
    label_channels,
)
from prosthesis_grasp.perception.imagined import ImaginedHandCloud
from prosthesis_grasp.perception.noise import NoiseConfig, apply_depth_noise, sample_mount_offset
from prosthesis_grasp.perception.processing import (
    DOWNSAMPLE_METHODS,
    PAD_MODES,
    crop_box,
    downsample,
    pad_into,
    random_subset,
    remove_below_height,
    within_radius,
)

__all__ = ["FRAMES", "PerceptionConfig", "PerceptionPipeline", "PerceptionStateError"]

#: Output frames of a cloud.
FRAMES = ("hand", "world")


class PerceptionStateError(ProsthesisGraspError, RuntimeError):
    """The pipeline was used out of order (observe before reset, or with another model)."""


def _count(name: str, value: int, low: int) -> int:
    if isinstance(value, bool) or int(value) != value or value < low:
        raise ConfigError(f"{name} must be an integer >= {low}; got {value!r}")
    return int(value)


@dataclass(frozen=True)
class PerceptionConfig:
    """Settings of :class:`PerceptionPipeline`.

    Attributes:
        camera: the sensor (range, noise figures, render size); its intrinsics at the render
            size are read from the model's camera, which :func:`add_camera` built from it.
        backend: ``"raycast"`` (``mj_multiRay``, the default: faster than the GL render at the
            default size in ``bench/perception.py``) or ``"gl"`` (``mujoco.Renderer``).
        geom_groups: geom groups the camera sees (default 0-2: scene and visual geoms).
        see_hand: whether the camera sees the hand's own geoms (the real camera does).
        frame: output frame, ``"hand"`` or ``"world"``.
        noise: sensor noise and mount perturbation.
        workspace_radius: keep observed points within this distance (m) of the hand frame's
            origin; ``None`` keeps all.
        workspace_low: low corner (m, output frame) of a crop box, with ``workspace_high``.
        workspace_high: high corner (m, output frame) of a crop box.
        table_height: world ``z`` (m) of the table top; points at or below it are removed.
            ``None`` keeps them.
        table_margin: points up to this height (m) above the table count as table.
        n_observed: observed rows of the output (DexPoint used 512; docs/MIA_HAND.md).
        n_imagined: imagined rows of the output (DexPoint used 96; docs/MIA_HAND.md).
        downsample: ``"random"``, ``"voxel"`` or ``"fps"``.
        voxel_size: voxel edge (m) for ``"voxel"``.
        padding: ``"repeat"`` or ``"zeros"`` when fewer than ``n_observed`` points remain.
        label_mode: ``"onehot"`` or ``"scalar"``.
        memory_frames: earlier frames whose world points are kept and re-observed (0: none).
        imagined_groups: geom groups of the hand sampled for the imagined cloud (2: visual).
        imagined_seed: seed of the one-off imagined sampling (fixed across episodes).
    """

    camera: CameraSpec = field(default_factory=lambda: CAMERA_PRESETS["realsense_d415"])
    backend: str = "raycast"
    geom_groups: tuple[int, ...] = DEFAULT_GEOM_GROUPS
    see_hand: bool = True
    frame: str = "hand"
    noise: NoiseConfig = field(default_factory=NoiseConfig)
    workspace_radius: float | None = 1.0
    workspace_low: tuple[float, float, float] | None = None
    workspace_high: tuple[float, float, float] | None = None
    table_height: float | None = None
    table_margin: float = 0.005
    n_observed: int = 512
    n_imagined: int = 96
    downsample: str = "random"
    voxel_size: float = 0.005
    padding: str = "repeat"
    label_mode: str = "onehot"
    memory_frames: int = 0
    imagined_groups: tuple[int, ...] = (2,)
    imagined_seed: int = 0

    def __post_init__(self) -> None:
        if not isinstance(self.camera, CameraSpec):
            raise ConfigError(f"camera must be a CameraSpec; got {type(self.camera)!r}")
        if not isinstance(self.noise, NoiseConfig):
            raise ConfigError(f"noise must be a NoiseConfig; got {type(self.noise)!r}")
        check_choice("depth backend", self.backend, DEPTH_BACKENDS)
        check_choice("frame", self.frame, FRAMES)
        check_choice("downsampling method", self.downsample, DOWNSAMPLE_METHODS)
        check_choice("padding mode", self.padding, PAD_MODES)
        check_choice("label mode", self.label_mode, LABEL_MODES)
        object.__setattr__(self, "geom_groups", tuple(int(g) for g in self.geom_groups))
        object.__setattr__(self, "imagined_groups", tuple(int(g) for g in self.imagined_groups))
        if self.workspace_radius is not None:
            check_positive("workspace radius", self.workspace_radius, unit="m")
        low, high = self.workspace_low, self.workspace_high
        if low is not None and high is not None:
            crop_box(np.zeros((0, 3)), low, high)
        elif low is not None or high is not None:
            raise ConfigError(
                f"workspace box needs both corners or neither; got low={low!r}, high={high!r}"
            )
        if self.table_height is not None:
            check_range("table height", self.table_height, -100.0, 100.0, unit="m")
        check_range("table margin", self.table_margin, 0.0, 0.1, unit="m")
        _count("observed point count", self.n_observed, 1)
        _count("imagined point count", self.n_imagined, 0)
        _count("memory frames", self.memory_frames, 0)
        check_positive("voxel size", self.voxel_size, unit="m")

    @property
    def obs_shape(self) -> tuple[int, int]:
        """Shape of a fused cloud: ``(n_observed + n_imagined, 3 + label channels)``."""
        return (self.n_observed + self.n_imagined, 3 + label_channels(self.label_mode))


def _offsets(points: NDArray[np.float64], origin: NDArray[np.float64]) -> NDArray[np.float64]:
    """``points - origin`` for ``(n, 3)`` points, for many points one column at a time: the same
    differences, while numpy's broadcast over rows of three runs its inner loop once per row.
    Measured: 12 -> 6 us for 2,000 points (bench/env.py's scene)."""
    if len(points) < 1000:
        return points - origin  # one call is cheaper for a few hundred points
    out = np.empty(points.shape)
    for j in range(3):
        np.subtract(points[:, j], origin[j], out=out[:, j])
    return out


def _body_id(model: mujoco.MjModel, name: str) -> int:
    bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    if bid < 0:
        names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, i) for i in range(model.nbody)]
        raise UnknownNameError(f"no body {name!r}; bodies are: {', '.join(map(str, names))}")
    return int(bid)


class PerceptionPipeline:
    """Turns a model's wrist camera into fused point clouds, reusing rays and buffers.

    Args:
        model: the compiled scene; the pipeline is bound to it (build one per compiled scene).
        camera: name (or id) of the depth camera in ``model``.
        config: the settings.
        hand_bodies: the hand's links: sampled for the imagined cloud, and hidden from the
            camera when ``config.see_hand`` is false. Needed when ``n_imagined > 0``.
        hand_body: the body whose frame is the ``"hand"`` output frame; default the camera's
            parent body.

    Raises:
        UnknownNameError: an unknown camera or body.
        ConfigError: imagined points requested without hand bodies, or bad settings.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        camera: str | int,
        config: PerceptionConfig | None = None,
        *,
        hand_bodies: Sequence[str] = (),
        hand_body: str | None = None,
    ) -> None:
        self.config = PerceptionConfig() if config is None else config
        cfg = self.config
        self.model = model
        self.camera_id = camera_id(model, camera)
        if hand_body is None:
            self.hand_body_id = int(model.cam_bodyid[self.camera_id])
        else:
            self.hand_body_id = _body_id(model, hand_body)
        hand_ids = [_body_id(model, name) for name in hand_bodies]
        if cfg.n_imagined > 0 and not hand_ids:
            raise ConfigError(
                f"{cfg.n_imagined} imagined points need the hand's body names (hand_bodies); "
                "got none (set n_imagined=0 for no imagined cloud)"
            )
        self.intrinsics = intrinsics_from_model(
            model, self.camera_id, cfg.camera.render_width, cfg.camera.render_height
        )
        hidden = (
            np.flatnonzero(np.isin(model.geom_bodyid, hand_ids))
            if not cfg.see_hand
            else np.empty(0, dtype=np.int64)
        )
        self.backend: DepthBackend = make_depth_backend(
            cfg.backend,
            model,
            self.camera_id,
            self.intrinsics,
            geom_groups=cfg.geom_groups,
            hidden_geoms=hidden,
            max_depth=cfg.camera.far,
        )
        self.rays = self.intrinsics.rays()
        self.imagined: ImaginedHandCloud | None = None
        if cfg.n_imagined > 0:
            self.imagined = ImaginedHandCloud(
                model,
                list(hand_bodies),
                cfg.n_imagined,
                np.random.default_rng(cfg.imagined_seed),
                geom_groups=cfg.imagined_groups,
            )
        self.memory = PointMemory(cfg.memory_frames) if cfg.memory_frames > 0 else None
        self._rng: np.random.Generator | None = None
        self._mount_t = np.zeros(3)
        self._mount_r = np.eye(3)
        self._depth = np.zeros(self.intrinsics.shape)
        self._observed = np.zeros((cfg.n_observed, 3))
        self._obs_shape = cfg.obs_shape
        self._box: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
        if cfg.workspace_low is not None and cfg.workspace_high is not None:
            self._box = (
                as_array("crop box low corner", cfg.workspace_low, (3,)),
                as_array("crop box high corner", cfg.workspace_high, (3,)),
            )

    @property
    def obs_shape(self) -> tuple[int, int]:
        """Shape of :meth:`observe`'s result."""
        return self.config.obs_shape

    @property
    def mount_offset(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """This episode's mount offset: translation (m) and rotation, in the camera frame."""
        return self._mount_t.copy(), self._mount_r.copy()

    def reset(self, rng: np.random.Generator | int) -> None:
        """Start an episode: keep ``rng`` for every draw, draw the mount offset, clear memory.

        Args:
            rng: a generator (used from now on, so the episode's draws follow the env's), or a
                seed for a new one.
        """
        self._rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
        self._mount_t, self._mount_r = sample_mount_offset(self.config.noise, self._rng)
        if self.memory is not None:
            self.memory.clear()

    def _check(self, model: mujoco.MjModel) -> np.random.Generator:
        if model is not self.model:
            raise PerceptionStateError(
                "observe got another model than the pipeline was built for; build one pipeline "
                "per compiled scene"
            )
        if self._rng is None:
            raise PerceptionStateError("call reset(rng) before observe")
        return self._rng

    def hand_pose(self, data: mujoco.MjData) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """World position (m) and rotation (hand frame to world) of the hand frame."""
        b = self.hand_body_id
        return data.xpos[b], data.xmat[b].reshape(3, 3)

    def camera_pose(self, data: mujoco.MjData) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The world position (m) and rotation (MuJoCo camera frame to world) of this episode's
        true mount, which :meth:`render_depth` renders from: the model's camera pose moved by
        the episode's mount offset when mount noise is on."""
        pos = data.cam_xpos[self.camera_id].copy()
        rot = data.cam_xmat[self.camera_id].reshape(3, 3).copy()
        if self.config.noise.mount_perturbed:
            return pos + rot @ self._mount_t, rot @ self._mount_r
        return pos, rot

    def render_depth(self, data: mujoco.MjData) -> NDArray[np.float64]:
        """The noiseless depth image (m, 0 for no hit) seen from this episode's true mount.

        The returned array is an internal buffer, overwritten by the next call.
        """
        pos = data.cam_xpos[self.camera_id]
        rot = data.cam_xmat[self.camera_id].reshape(3, 3)
        if self.config.noise.mount_perturbed:
            pose = (pos + rot @ self._mount_t, rot @ self._mount_r)
            return self.backend.render(data, pose, out=self._depth)
        return self.backend.render(data, out=self._depth)

    def observed_points(
        self, data: mujoco.MjData, depth: NDArray[np.float64], rng: np.random.Generator
    ) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
        """Noise, back-projection, table removal, crop, memory, downsampling and padding.

        Args:
            data: the simulation state (for the nominal camera and hand poses).
            depth: a depth image from :meth:`render_depth`, modified in place by the noise.
            rng: source of the noise and sampling draws.

        Returns:
            ``(points, filled)``: ``(n_observed, 3)`` points (m) in the output frame (an internal
            buffer) and the mask of rows holding a point.
        """
        cfg = self.config
        apply_depth_noise(depth, cfg.camera, cfg.noise, rng)
        flat = depth.reshape(-1)
        valid = flat > 0.0
        cid = self.camera_id
        a_w, b_w = image_to_world(data.cam_xpos[cid], data.cam_xmat[cid])
        # Row selections by ndarray.compress, which picks the same rows as a boolean index and
        # runs several times faster on (n, 3) arrays (16 -> 4 us for the rays of a frame).
        world = (self.rays.compress(valid, axis=0) * flat.compress(valid)[:, None]) @ a_w
        world += b_w
        hand_pos, hand_rot = self.hand_pose(data)
        if self._box is not None:
            return self._observed_in_box(world, hand_pos, hand_rot, rng)
        # One pass over this frame's points and the remembered ones together: the offsets from
        # the hand frame's origin (for the sphere crop and the move into the hand frame, which
        # computed them twice), the sphere test, the table test of this frame's rows, and one
        # selection of the kept rows, in the order the separate passes kept them. Measured
        # with the rest of this method's rewrite: 245 -> 110 us per frame of a typical
        # approach, of which 35 us draw the depth noise and 22 us the random subset.
        n_now = len(world)
        if self.memory is not None and len(self.memory):
            world = np.concatenate([world, *self.memory.stored()])
        offsets = _offsets(world, hand_pos)
        keep = (
            within_radius(offsets, float(cfg.workspace_radius))
            if cfg.workspace_radius is not None
            else None
        )
        if cfg.table_height is not None:
            above = remove_below_height(world[:n_now, 2], cfg.table_height, cfg.table_margin)
            if keep is None:
                keep = np.ones(len(world), dtype=bool)
            keep[:n_now] &= above
        if keep is not None:
            n_now = int(np.count_nonzero(keep[:n_now]))
            world = world.compress(keep, axis=0)
            offsets = offsets.compress(keep, axis=0)
        if self.memory is not None:
            self.memory.add(random_subset(world[:n_now], cfg.n_observed, rng))
        return self._sample(world if cfg.frame == "world" else offsets @ hand_rot, rng)

    def _observed_in_box(
        self,
        world: NDArray[np.float64],
        hand_pos: NDArray,
        hand_rot: NDArray,
        rng: np.random.Generator,
    ) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
        """:meth:`observed_points` after the back-projection with a crop box: table removal,
        then the crops of this frame's and the remembered points one after the other."""
        cfg = self.config
        if cfg.table_height is not None:
            above = remove_below_height(world[:, 2], cfg.table_height, cfg.table_margin)
            world = world.compress(above, axis=0)
        world, offsets = self._crop(world, hand_pos, hand_rot)
        if self.memory is not None:
            past, past_offsets = self._crop(self.memory.points(), hand_pos, hand_rot)
            self.memory.add(random_subset(world, cfg.n_observed, rng))
            world = np.concatenate([world, past])
            offsets = np.concatenate([offsets, past_offsets])
        return self._sample(world if cfg.frame == "world" else offsets @ hand_rot, rng)

    def _sample(
        self, points: NDArray[np.float64], rng: np.random.Generator
    ) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
        """Downsample the output-frame points to ``n_observed`` and pad them into the buffer."""
        cfg = self.config
        if cfg.downsample == "random":
            chosen = random_subset(points, cfg.n_observed, rng)
        else:
            chosen = downsample(
                points, cfg.n_observed, rng, method=cfg.downsample, voxel_size=cfg.voxel_size
            )
        return pad_into(chosen, cfg.n_observed, rng, cfg.padding, self._observed)

    def _crop(
        self, world: NDArray[np.float64], hand_pos: NDArray, hand_rot: NDArray
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The world points (m) inside the workspace crops, and their offsets from the hand
        frame's origin (world axes, m)."""
        cfg = self.config
        offsets = _offsets(world, hand_pos)
        keep: NDArray[np.bool_] | None = None
        if cfg.workspace_radius is not None:
            keep = within_radius(offsets, float(cfg.workspace_radius))
        if self._box is not None:
            local = world if cfg.frame == "world" else offsets @ hand_rot
            in_box = crop_box(local, *self._box)
            keep = in_box if keep is None else keep & in_box
        if keep is None:
            return world, offsets
        return world.compress(keep, axis=0), offsets.compress(keep, axis=0)

    def imagined_points(self, data: mujoco.MjData) -> NDArray[np.float64]:
        """The imagined hand points ``(n_imagined, 3)`` (m) in the output frame."""
        if self.imagined is None:
            return np.empty((0, 3))
        if self.config.frame == "world":
            return self.imagined.points(data)
        return self.imagined.points(data, *self.hand_pose(data))

    def observe(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        out: NDArray[np.float32] | None = None,
    ) -> NDArray[np.float32]:
        """Return the fused cloud ``obs_shape`` (float32) of the current state.

        Args:
            model: the model the pipeline was built for.
            data: its state, kinematics current (``mj_forward`` after a reset).
            out: optional float32 array of ``obs_shape`` to write into; else a new array.

        Raises:
            PerceptionStateError: before :meth:`reset`, or with another model.
        """
        rng = self._check(model)
        depth = self.render_depth(data)
        observed, filled = self.observed_points(data, depth, rng)
        imagined = self.imagined_points(data)
        if out is not None:
            return fuse(observed, filled, imagined, mode=self.config.label_mode, out=out)
        # A new cloud: zeroed by the allocator, so only the points and the set labels are
        # written, and the shapes are the pipeline's own. Measured: 16 -> 6 us per frame.
        fused = np.zeros(self._obs_shape, dtype=np.float32)
        return fuse_into(observed, filled, imagined, self.config.label_mode == "onehot", fused)

    def close(self) -> None:
        """Release the renderer (if any)."""
        self.backend.close()
