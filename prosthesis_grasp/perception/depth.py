"""Depth images of a MuJoCo camera: OpenGL rendering and ray casting behind one interface.

Both backends return planar depth ``Z`` (m) along the optical axis (the image frame's ``Z``) in
an ``(height, width)`` float64 array, row 0 at the top, ``0.0`` where no surface was hit within
``max_depth`` (the convention of real depth sensors). One difference: a camera inside a geom sees
that geom's inside with ray casting, while OpenGL culls its back faces; mount cameras outside.
They read the camera's pose from ``data.cam_xpos`` / ``data.cam_xmat`` (so kinematics must be
current: call ``mujoco.mj_forward`` after a reset) unless a pose is passed, which is how a
perturbed mount is rendered.

Which geoms are seen: those whose ``geom_group`` is in ``geom_groups`` (default 0, 1, 2: the
scene's default groups and the visual meshes, not the group-3 collision hulls, as a real camera
sees), minus ``hidden_geoms`` (e.g. the hand's own geoms when the camera should not see the
fingers). Hidden geoms are moved to an invisible group for the duration of one call and restored.
"""

from __future__ import annotations

import contextlib
from abc import ABC, abstractmethod
from collections.abc import Iterator, Sequence
from typing import Any

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import check_choice, check_positive
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.perception.camera import IMAGE_FROM_MUJOCO_CAMERA, camera_id
from prosthesis_grasp.perception.intrinsics import Intrinsics

__all__ = [
    "DEFAULT_GEOM_GROUPS",
    "DEPTH_BACKENDS",
    "DepthBackend",
    "GLDepthBackend",
    "RayCastDepthBackend",
    "camera_world_pose",
    "checked_geom_groups",
    "checked_hidden_geoms",
    "group_mask",
    "make_depth_backend",
]

#: Geom groups seen by default: MuJoCo's default visible groups (0-2); the visual meshes are in
#: group 2 and the collision hulls (group 3) stay unseen.
DEFAULT_GEOM_GROUPS: tuple[int, ...] = (0, 1, 2)
_NUM_GROUPS = 6  # mjNGROUP


def checked_geom_groups(geom_groups: Sequence[int]) -> tuple[tuple[int, ...], list[int]]:
    """The sorted geom groups a camera sees, and MuJoCo's other groups, highest first (where
    geoms are moved to hide them).

    Raises:
        ConfigError: not a non-empty set of groups in ``[0, mjNGROUP - 1]``.
    """
    groups = sorted({int(g) for g in geom_groups})
    if not groups or groups[0] < 0 or groups[-1] >= _NUM_GROUPS:
        raise ConfigError(
            f"geom groups must be a non-empty set of integers in [0, {_NUM_GROUPS - 1}]; "
            f"got {list(geom_groups)}"
        )
    free = [g for g in range(_NUM_GROUPS - 1, -1, -1) if g not in groups]
    return tuple(groups), free


def group_mask(groups: Sequence[int]) -> NDArray[np.uint8]:
    """``mj_multiRay``'s geom-group mask: 1 for each group in ``groups``."""
    mask = np.zeros(_NUM_GROUPS, dtype=np.uint8)
    mask[list(groups)] = 1
    return mask


def checked_hidden_geoms(model: mujoco.MjModel, hidden_geoms: ArrayLike) -> NDArray[np.int32]:
    """The sorted unique geom ids to hide.

    Raises:
        ConfigError: an id outside ``[0, ngeom - 1]``.
    """
    hidden = np.unique(np.asarray(hidden_geoms, dtype=np.int64).ravel())
    if hidden.size and (hidden[0] < 0 or hidden[-1] >= model.ngeom):
        raise ConfigError(
            f"hidden geom ids must lie in [0, {model.ngeom - 1}]; got {hidden.tolist()}"
        )
    return hidden.astype(np.int32)


def camera_world_pose(
    data: mujoco.MjData, camera_id: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """A camera's world position (m) and rotation (MuJoCo camera frame to world)."""
    return data.cam_xpos[camera_id].copy(), data.cam_xmat[camera_id].reshape(3, 3).copy()


class DepthBackend(ABC):
    """Renders the depth image of one camera of one model.

    Args:
        model: the compiled model.
        camera: the camera's name or id.
        intrinsics: the intrinsics rendered (usually
            :func:`~prosthesis_grasp.perception.camera.intrinsics_from_model` at the render size).
        geom_groups: geom groups the camera sees.
        hidden_geoms: geom ids the camera does not see.
        max_depth: farthest depth (m) reported (the sensor's far range); farther is ``0.0``.

    Raises:
        UnknownNameError: no such camera.
        ConfigError: a bad geom group or geom id, or a non-positive ``max_depth``.
    """

    kind: str = ""

    def __init__(
        self,
        model: mujoco.MjModel,
        camera: str | int,
        intrinsics: Intrinsics,
        *,
        geom_groups: Sequence[int] = DEFAULT_GEOM_GROUPS,
        hidden_geoms: ArrayLike = (),
        max_depth: float = 10.0,
    ) -> None:
        self.model = model
        self.camera_id = camera_id(model, camera)
        self.intrinsics = intrinsics
        self.max_depth = check_positive("maximum depth", max_depth, unit="m")
        groups, free = checked_geom_groups(geom_groups)
        self.geom_groups = groups
        self.group_mask = group_mask(groups)
        hidden = checked_hidden_geoms(model, hidden_geoms)
        self.hidden_geoms = hidden
        if hidden.size and not free:
            raise ConfigError(
                "hiding geoms needs a geom group the camera does not see; got geom groups "
                f"{list(groups)} (all {_NUM_GROUPS})"
            )
        self._hidden_group = free[0] if free else -1
        self._saved_groups = np.empty(hidden.size, dtype=model.geom_group.dtype)
        self._out = np.zeros(intrinsics.shape)

    @contextlib.contextmanager
    def _hide(self) -> Iterator[None]:
        """Move the hidden geoms to an unseen group while the body of the ``with`` runs."""
        if not self.hidden_geoms.size:
            yield
            return
        self._saved_groups[:] = self.model.geom_group[self.hidden_geoms]
        self.model.geom_group[self.hidden_geoms] = self._hidden_group
        try:
            yield
        finally:
            self.model.geom_group[self.hidden_geoms] = self._saved_groups

    def camera_pose(self, data: mujoco.MjData) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The camera's world position (m) and rotation (MuJoCo camera frame to world)."""
        return camera_world_pose(data, self.camera_id)

    def render(
        self,
        data: mujoco.MjData,
        pose: tuple[ArrayLike, ArrayLike] | None = None,
        out: NDArray[np.float64] | None = None,
    ) -> NDArray[np.float64]:
        """Return the depth image (m, ``0.0`` where nothing was hit).

        Args:
            data: the simulation state (kinematics current).
            pose: optional world position (m) and 3 x 3 rotation of the MuJoCo camera frame to
                render from instead of the model's camera pose.
            out: optional ``(height, width)`` float64 array to write into; by default an internal
                buffer is reused (copy it to keep it).
        """
        if pose is None:
            pos, rot = self.camera_pose(data)
        else:
            pos = np.asarray(pose[0], dtype=np.float64).reshape(3)
            rot = np.asarray(pose[1], dtype=np.float64).reshape(3, 3)
        buffer = self._out if out is None else out
        if buffer.shape != self.intrinsics.shape:
            raise ConfigError(
                f"depth output must have shape {self.intrinsics.shape}; got {buffer.shape}"
            )
        with self._hide():
            self._render(data, pos, rot, buffer)
        return buffer

    @abstractmethod
    def _render(
        self,
        data: mujoco.MjData,
        pos: NDArray[np.float64],
        rot: NDArray[np.float64],
        out: NDArray[np.float64],
    ) -> None:
        """Write planar depth (m, 0 for no hit) into ``out``."""

    def close(self) -> None:  # noqa: B027 (optional hook: most backends hold nothing)
        """Release resources (an OpenGL context); the backend can render again afterwards."""


class RayCastDepthBackend(DepthBackend):
    """Depth by casting one ray per pixel with ``mujoco.mj_multiRay`` (no OpenGL needed).

    The rays are built once in the MuJoCo camera frame with unit length along the optical axis,
    so the distance ``mj_multiRay`` returns is the planar depth ``Z`` itself.
    """

    kind = "raycast"

    def __init__(self, model: mujoco.MjModel, camera: str | int, intrinsics: Intrinsics, **kwargs):
        super().__init__(model, camera, intrinsics, **kwargs)
        # Image-frame rays (Z = 1) expressed in the MuJoCo camera frame: (X, -Y, -1).
        self._rays_cam = intrinsics.rays() @ IMAGE_FROM_MUJOCO_CAMERA
        self._vec = np.empty(self._rays_cam.shape)
        n = self._rays_cam.shape[0]
        self._geomid = np.empty(n, dtype=np.int32)
        self._dist = np.empty(n)
        # mj_multiRay culls geoms by distance from the origin; the longest ray reaching max_depth.
        self._cutoff = self.max_depth * float(np.max(np.linalg.norm(self._rays_cam, axis=1)))

    def _render(self, data, pos, rot, out) -> None:
        np.matmul(self._rays_cam, rot.T, out=self._vec)
        mujoco.mj_multiRay(
            self.model,
            data,
            pos,
            self._vec.reshape(-1),
            self.group_mask,
            1,  # static (world body) geoms are seen too
            -1,  # no body excluded
            self._geomid,
            self._dist,
            None,
            self._dist.size,
            self._cutoff,
        )
        flat = out.reshape(-1)
        np.copyto(flat, self._dist)
        flat[(self._geomid < 0) | (flat > self.max_depth)] = 0.0


#: One OpenGL context per process and image size, shared by every depth renderer: measured with
#: llvmpipe, each context costs about 80 MB, and an environment caches one scene (so one
#: renderer) per object and scale - 8.5 GB per training worker when each had its own context.
_SHARED_CONTEXTS: dict[tuple[int, int], Any] = {}


class _DepthRenderer:
    """MuJoCo's offscreen depth rendering (as ``mujoco.Renderer`` does it) on a shared context.

    Each model gets its own ``MjrContext`` (its meshes and textures, 2 MB at 64 x 48), all in
    the process's one OpenGL context of that size. The offscreen buffer is sized to the image
    and not multisampled (multisampling would average depths across edges).
    """

    def __init__(self, model: mujoco.MjModel, height: int, width: int) -> None:
        key = (width, height)
        if key not in _SHARED_CONTEXTS:
            _SHARED_CONTEXTS[key] = mujoco.GLContext(width, height)
        self._gl = _SHARED_CONTEXTS[key]
        self._gl.make_current()
        visual = model.vis
        quality = visual.quality
        saved = (
            visual.global_.offwidth,
            visual.global_.offheight,
            quality.offsamples,
            quality.shadowsize,
        )
        visual.global_.offwidth, visual.global_.offheight = width, height
        # No multisampling, and no shadow map: a depth image needs neither, and the default
        # 4096 x 4096 shadow map alone is 64 MB once touched.
        quality.offsamples = 0
        quality.shadowsize = 0
        try:
            # The smallest font atlas: a depth image draws no text.
            self._context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_50.value)
        finally:
            (
                visual.global_.offwidth,
                visual.global_.offheight,
                quality.offsamples,
                quality.shadowsize,
            ) = saved
        self._context.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self._model = model
        self.scene = mujoco.MjvScene(model=model, maxgeom=10_000)
        for flag in ("mjRND_SHADOW", "mjRND_REFLECTION", "mjRND_SKYBOX", "mjRND_FOG", "mjRND_HAZE"):
            self.scene.flags[getattr(mujoco.mjtRndFlag, flag)] = False
        # Segment colours make the depth more accurate far away (as mujoco.Renderer does).
        self.scene.flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = True
        self.scene.flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = True
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._perturb = mujoco.MjvPerturb()
        extent = model.stat.extent
        zfar = np.float32(model.vis.map.zfar * extent)
        znear = np.float32(model.vis.map.znear * extent)
        c_coef = -(zfar + znear) / (zfar - znear)
        d_coef = -(np.float32(2) * zfar * znear) / (zfar - znear)
        # Reversed-Z perspective (mjDEPTH_ZEROFAR), as in mujoco.Renderer.
        self._c = np.float64(np.float32(-0.5) * c_coef - np.float32(0.5))
        self._d = np.float64(np.float32(-0.5) * d_coef)

    def update_scene(self, data: mujoco.MjData, camera_id: int, option: mujoco.MjvOption) -> None:
        self._camera.fixedcamid = camera_id
        mujoco.mjv_updateScene(
            self._model,
            data,
            option,
            self._perturb,
            self._camera,
            mujoco.mjtCatBit.mjCAT_ALL.value,
            self.scene,
        )

    def render_depth(self, out: NDArray[np.float32]) -> None:
        """Render into ``out`` (float32, metric depth along the optical axis, m)."""
        self._gl.make_current()
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._context)
        mujoco.mjr_render(self._rect, self.scene, self._context)
        mujoco.mjr_readPixels(None, out, self._rect, self._context)
        # OpenGL's rows run bottom-up; images run top-down.
        out[:] = (self._d / (out[::-1].astype(np.float64) + self._c)).astype(np.float32)

    def close(self) -> None:
        if self._context is not None:
            self._gl.make_current()
            self._context.free()
            self._context = None


class GLDepthBackend(DepthBackend):
    """Depth from MuJoCo's OpenGL renderer (``mujoco.Renderer``; ``MUJOCO_GL=egl`` headless).

    The renderer is created on the first render (in the process and thread that renders), with
    shadows, reflections, skybox, fog and haze off and no sites, joints or tendons drawn.
    Background pixels (at the far clipping plane) become ``0.0``.
    """

    kind = "gl"

    def __init__(self, model: mujoco.MjModel, camera: str | int, intrinsics: Intrinsics, **kwargs):
        super().__init__(model, camera, intrinsics, **kwargs)
        self._renderer: mujoco.Renderer | None = None
        self._option = mujoco.MjvOption()
        self._option.geomgroup[:] = self.group_mask
        for name in ("sitegroup", "jointgroup", "tendongroup", "actuatorgroup", "flexgroup"):
            getattr(self._option, name)[:] = 0
        self._option.frame = mujoco.mjtFrame.mjFRAME_NONE
        self._option.label = mujoco.mjtLabel.mjLABEL_NONE
        self._depth32 = np.empty(intrinsics.shape, dtype=np.float32)
        far_plane = model.vis.map.zfar * model.stat.extent
        # Depth read back at the far plane (float32 rounding) means "nothing there".
        self._background = np.float32(far_plane * (1.0 - 1e-4))

    def _make_renderer(self) -> _DepthRenderer:
        return _DepthRenderer(self.model, self.intrinsics.height, self.intrinsics.width)

    def _render(self, data, pos, rot, out) -> None:
        if self._renderer is None:
            self._renderer = self._make_renderer()
        renderer = self._renderer
        renderer.update_scene(data, self.camera_id, self._option)
        forward, up = -rot[:, 2], rot[:, 1]
        for gl_camera in renderer.scene.camera:
            gl_camera.pos[:] = pos
            gl_camera.forward[:] = forward
            gl_camera.up[:] = up
        renderer.render_depth(self._depth32)
        np.copyto(out, self._depth32)
        out[(self._depth32 >= self._background) | (out > self.max_depth)] = 0.0

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def __del__(self) -> None:
        with contextlib.suppress(Exception):
            self.close()


#: The depth backends by name.
DEPTH_BACKENDS: dict[str, type[DepthBackend]] = {
    RayCastDepthBackend.kind: RayCastDepthBackend,
    GLDepthBackend.kind: GLDepthBackend,
}


def make_depth_backend(
    kind: str, model: mujoco.MjModel, camera: str | int, intrinsics: Intrinsics, **kwargs
) -> DepthBackend:
    """Return a depth backend by name (``"raycast"`` or ``"gl"``); kwargs as :class:`DepthBackend`.

    Raises:
        UnknownNameError: no such backend (the message lists them).
    """
    check_choice("depth backend", kind, DEPTH_BACKENDS)
    return DEPTH_BACKENDS[kind](model, camera, intrinsics, **kwargs)
