"""How much of the object the wrist camera sees: the visible fraction of its projected area.

The visible fraction of one camera image is

    (object pixels visible in the image) / (object pixels with nothing else in the scene),

both counted inside the image's bounds. A pixel is sampled at its centre by one ray (the
depth camera's own rays, :meth:`~prosthesis_grasp.perception.intrinsics.Intrinsics.rays`) cast
with ``mujoco.mj_multiRay`` twice: once with every geom but the object's moved to a geom group
the rays skip, where a pixel is in the object's projection when its ray hits the object at all;
then, for those pixels only, against every geom the camera sees (its geom groups, minus the
geoms it hides), where a pixel is visible when the nearest geom its ray hits is the object's.
The hand's fingers, the table and anything else in front of the object therefore occlude it;
the object's own far side does not (it is part of its projection, not an occluder). Hits
beyond the sensor's far range count in neither image; the sensor's near range, noise and
dropout are not applied: the fraction is line-of-sight occlusion, not which pixels return
depth. The first cast is limited to the pixels inside the bounding box of the object's
projected points (its visual meshes' vertices, a primitive geom's bounding-box corners), which
contains the projection of their convex hull and so every pixel of the object.

Ray casting rather than a segmentation render with OpenGL: it samples exactly the pixel centres
(as the GL rasteriser does, without an implementation's tie rules at edges, so a GPU and
llvmpipe give the same counts), needs no GL context, and leaves the depth renderer's path alone.

An object entirely outside the image (or beyond the far range) has no projected pixel: its
fraction is NaN, not 0, because 0 would claim "in view and fully occluded", a different
situation that the buckets must not mix with "not in view".

Which frames: a wrist camera loses the object shortly before the hand reaches it. Measured in
the grasp env (PicoFlexx mount, 64 x 48 px, close_at_goal on 8 episodes): the object leaves
the image 0.1-0.5 s before the goal pose and is out of view at every step at which the fingers
start to close. :class:`LastView` therefore keeps the latest control steps at which the object
may be in the image (the bounding box of its projected points overlaps the image: tens of
microseconds per step, and never a miss of an object in view) and, when measured, pools
the latest :data:`VIEW_FRAMES` of them in which the object's projection is not empty: the
visible pixels of those frames over their projected pixels, the policy's last looks at the
object before the grasp. Pooling weights each frame by its projected area, so a last sliver at
the image's edge (a few pixels) does not decide alone.

:data:`VISIBILITY_BUCKETS` are the evaluation's bins of the fraction.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from typing import NamedTuple

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import check_positive
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.perception.camera import IMAGE_FROM_MUJOCO_CAMERA, camera_id
from prosthesis_grasp.perception.depth import (
    DEFAULT_GEOM_GROUPS,
    camera_world_pose,
    checked_geom_groups,
    checked_hidden_geoms,
    group_mask,
)
from prosthesis_grasp.perception.intrinsics import Intrinsics

__all__ = [
    "VIEW_FRAMES",
    "VISIBILITY_BUCKETS",
    "LastView",
    "VisibilityCounts",
    "VisibilityProbe",
    "visibility_bucket",
]

#: Bins of the visible fraction: (label, low, high). A fraction ``f`` falls in the bin with
#: ``low <= f < high``, except 1.0, which falls in the last (``[0.75, 1.0]``, closed).
VISIBILITY_BUCKETS: tuple[tuple[str, float, float], ...] = (
    ("0-25 %", 0.0, 0.25),
    ("25-50 %", 0.25, 0.5),
    ("50-75 %", 0.5, 0.75),
    ("75-100 %", 0.75, 1.0),
)
#: Control steps (frames) with the object in view that :class:`LastView` pools: 0.2 s at the
#: env's default 20 Hz, about the time the object takes to cross the image's edge as the hand
#: closes in (measured: the projection falls from its approach size to nothing in 3-6 steps).
VIEW_FRAMES = 4
#: mjNGROUP: geom groups 0-5.
_NUM_GROUPS = 6
#: Depth (m) from the camera's image plane below which an object's points are clipped before
#: their projected bounding box is taken (a point at depth 0 projects to infinity).
_MIN_BOX_DEPTH = 1e-3


def visibility_bucket(fraction: float) -> str | None:
    """The label of the :data:`VISIBILITY_BUCKETS` bin of ``fraction`` (``None`` for NaN: the
    object was not in view, or the fraction was not measured).

    Raises:
        ConfigError: a fraction outside [0, 1] or infinite.
    """
    value = float(fraction)
    if math.isnan(value):
        return None
    if not 0.0 <= value <= 1.0:
        raise ConfigError(f"a visible fraction must lie in [0, 1] or be NaN; got {fraction!r}")
    for label, _, high in VISIBILITY_BUCKETS[:-1]:
        if value < high:
            return label
    return VISIBILITY_BUCKETS[-1][0]


class VisibilityCounts(NamedTuple):
    """Pixel counts of one image (or pooled over several).

    Attributes:
        visible: pixels whose nearest hit is the object's.
        projected: pixels that hit the object with nothing else in the scene.
    """

    visible: int
    projected: int

    @property
    def fraction(self) -> float:
        """``visible / projected``; NaN with no projected pixel (the object is not in view)."""
        if self.projected == 0:
            return float("nan")
        return self.visible / self.projected


def _subtree_bodies(model: mujoco.MjModel, root: int) -> NDArray[np.int64]:
    """Ids of ``root`` and every body below it."""
    parents = model.body_parentid
    inside = np.zeros(model.nbody, dtype=bool)
    inside[root] = True
    # Bodies are stored parent before child, so one pass in id order marks the subtree.
    for body in range(root + 1, model.nbody):
        inside[body] = inside[parents[body]]
    return np.flatnonzero(inside)


Pose = tuple[NDArray[np.float64], NDArray[np.float64]]


class VisibilityProbe:
    """The visible fraction of one object in one camera of one model (see the module).

    Arguments:
        model: the compiled model (the probe is bound to it).
        camera: the camera's name or id (its pose is read from ``data`` unless one is given).
        intrinsics: the image's intrinsics (the policy's render size).
        object_body: body id of the object; its geoms and its descendants' are the object's.
        geom_groups: geom groups the camera sees (the depth camera's).
        hidden_geoms: geom ids the camera does not see (the depth camera's hidden geoms).
        max_depth: the sensor's far range (m, planar depth): farther hits count in neither
            image.

    Raises:
        UnknownNameError: no such camera.
        ConfigError: a bad body id, geom group or geom id, a non-positive ``max_depth``, no geom
            group free to move the other geoms into, or an object without a geom the camera
            sees.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        camera: str | int,
        intrinsics: Intrinsics,
        object_body: int,
        *,
        geom_groups: Sequence[int] = DEFAULT_GEOM_GROUPS,
        hidden_geoms: ArrayLike = (),
        max_depth: float = 10.0,
    ) -> None:
        self.model = model
        self.camera_id = camera_id(model, camera)
        self.intrinsics = intrinsics
        self.max_depth = check_positive("maximum depth", max_depth, unit="m")
        if (
            isinstance(object_body, bool)
            or int(object_body) != object_body
            or not 0 < int(object_body) < model.nbody
        ):
            raise ConfigError(
                f"object body must be a body id in [1, {model.nbody - 1}] (0 is the world); "
                f"got {object_body!r}"
            )
        groups, free = checked_geom_groups(geom_groups)
        if not free:
            raise ConfigError(
                "the object-only image needs a geom group the camera does not see; got geom "
                f"groups {list(groups)} (all {_NUM_GROUPS})"
            )
        hidden = checked_hidden_geoms(model, hidden_geoms)
        #: The group the rays skip: hidden and (for the object-only image) other geoms go there.
        self._unseen_group = free[0]
        self.group_mask = group_mask(groups)
        seen = np.isin(model.geom_group, groups)
        seen[hidden] = False
        on_object = np.isin(model.geom_bodyid, _subtree_bodies(model, int(object_body)))
        #: The object's geoms the camera sees.
        self.object_geoms = np.flatnonzero(seen & on_object).astype(np.int32)
        if not self.object_geoms.size:
            raise ConfigError(
                f"body {int(object_body)} has no geom in the camera's geom groups {list(groups)}: "
                "nothing of it can be seen"
            )
        self._is_object = np.zeros(model.ngeom + 1, dtype=bool)  # last entry: geom id -1
        self._is_object[self.object_geoms] = True
        self._hidden = hidden.astype(np.int32)
        #: Geoms moved out of view for the object-only image: every other geom.
        self._others = np.setdiff1d(np.arange(model.ngeom), self.object_geoms).astype(np.int32)
        # Image-frame rays (Z = 1) in the MuJoCo camera frame, (X, -Y, -1): the distance
        # mj_multiRay returns along them is the planar depth.
        self._rays_cam = intrinsics.rays() @ IMAGE_FROM_MUJOCO_CAMERA
        n = self._rays_cam.shape[0]
        self._geomid = np.empty(n, dtype=np.int32)
        self._dist = np.empty(n)
        # mj_multiRay culls geoms by distance from the origin: that of the longest ray at
        # max_depth.
        self._cutoff = self.max_depth * float(np.max(np.linalg.norm(self._rays_cam, axis=1)))
        # The object's points, per geom: a mesh geom's vertices (MuJoCo stores them in the
        # geom's frame), a primitive's bounding-box corners (geom frame).
        corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
        self._points: list[tuple[int, NDArray[np.float64]]] = []
        #: Each object geom's bounding-box corners (geom frame, m), for _clipped_corners.
        self._corners: list[tuple[int, NDArray[np.float64]]] = []
        for g in self.object_geoms.tolist():
            aabb = np.asarray(model.geom_aabb[g], dtype=np.float64)
            self._corners.append((g, aabb[:3] + corners * aabb[3:]))
            mesh = int(model.geom_dataid[g])
            if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH and mesh >= 0:
                start, count = int(model.mesh_vertadr[mesh]), int(model.mesh_vertnum[mesh])
                points = np.asarray(model.mesh_vert[start : start + count], dtype=np.float64)
            else:
                points = self._corners[-1][1]
            self._points.append((g, points))

    def camera_pose(self, data: mujoco.MjData) -> Pose:
        """The camera's world position (m) and rotation (MuJoCo camera frame to world)."""
        return camera_world_pose(data, self.camera_id)

    def checked_pose(self, data: mujoco.MjData, pose: tuple[ArrayLike, ArrayLike] | None) -> Pose:
        """``pose`` (world position, m, and MuJoCo camera frame to world rotation) as float
        arrays, or the model's camera pose for ``None``.

        Raises:
            ConfigError: a pose of the wrong shape or not finite.
        """
        if pose is None:
            pos, rot = self.camera_pose(data)
        else:
            try:
                pos = np.asarray(pose[0], dtype=np.float64).reshape(3)
                rot = np.asarray(pose[1], dtype=np.float64).reshape(3, 3)
            except (TypeError, ValueError) as exc:
                raise ConfigError(
                    f"a camera pose is (position (3,), rotation (3, 3)); got {pose!r}"
                ) from exc
        # One finiteness test of the sum: NaN and infinities propagate into it.
        if not math.isfinite(float(pos.sum() + rot.sum())):
            raise ConfigError(
                f"the camera pose must be finite; got position {pos.tolist()} and rotation "
                f"{rot.tolist()}"
            )
        return pos, rot

    def _camera_points(self, data: mujoco.MjData, pose: Pose) -> NDArray[np.float64]:
        """The object's points (see the module) in the MuJoCo camera frame (m)."""
        pos, rot = pose
        cam = []
        for g, points in self._points:
            r = data.geom_xmat[g].reshape(3, 3)
            # World = R p + x; camera frame = (world - pos) R_cam.
            cam.append(points @ (r.T @ rot) + (data.geom_xpos[g] - pos) @ rot)
        return cam[0] if len(cam) == 1 else np.concatenate(cam)

    def in_view(self, data: mujoco.MjData, pose: tuple[ArrayLike, ArrayLike] | None = None) -> bool:
        """Whether the object may be in the image: the bounding box of its projected points
        (see the module) overlaps the image (arguments as :meth:`counts`).

        Conservative: never false for an object with a pixel in the image, but true for some
        that have none (a box reaches beyond its object, near a corner of the image, say);
        :meth:`counts` decides.
        """
        return self._box(data, self.checked_pose(data, pose)) is not None

    def _clipped_corners(self, data: mujoco.MjData, pose: Pose) -> NDArray[np.float64]:
        """The corners of the object's geoms' bounding boxes (camera frame, m) clipped to depths
        of at least :data:`_MIN_BOX_DEPTH`: per geom, the corners at or beyond it and the points
        at that depth on the segments from those to the nearer ones, whose convex hull is the
        part of the geom's box beyond that depth (empty: none of the object is)."""
        pos, rot = pose
        kept = []
        for g, corners in self._corners:
            r = data.geom_xmat[g].reshape(3, 3)
            cam = corners @ (r.T @ rot) + (data.geom_xpos[g] - pos) @ rot
            depth = -cam[:, 2]
            front = depth >= _MIN_BOX_DEPTH
            if not front.any():
                continue
            near, far = cam[~front], cam[front]
            kept.append(far)
            if len(near):
                d_near, d_far = -near[:, 2], -far[:, 2]
                # s along far -> near where the depth is _MIN_BOX_DEPTH, for every pair.
                s = (d_far[:, None] - _MIN_BOX_DEPTH) / (d_far[:, None] - d_near[None, :])
                cut = far[:, None, :] + s[..., None] * (near[None, :, :] - far[:, None, :])
                kept.append(cut.reshape(-1, 3))
        return np.concatenate(kept) if kept else np.empty((0, 3))

    def _box(self, data: mujoco.MjData, pose: Pose) -> tuple[int, int, int, int] | None:
        """The pixel rows and columns ``(r0, r1, c0, c1)`` (inclusive) whose centres lie in the
        bounding box of the object's projected points, clipped to the image; ``None`` when the
        box misses the image, or every point lies beyond the camera's far range.

        With a point nearer than :data:`_MIN_BOX_DEPTH` (the object beside or behind the
        camera) the projected points are those of :meth:`_clipped_corners` instead: a part of
        the object nearer than 1 mm to the camera's image plane is not counted.
        """
        k = self.intrinsics
        points = self._camera_points(data, pose)
        depth = -points[:, 2]  # the MuJoCo camera looks along its -z
        near = float(depth.min())
        if near > self.max_depth:
            return None  # all of it beyond the far range
        if near < _MIN_BOX_DEPTH:
            points = self._clipped_corners(data, pose)
            if not len(points):
                return None
            depth = -points[:, 2]
        u = points[:, 0] / depth  # image X / Z
        v = points[:, 1] / depth  # -(image Y / Z)
        # Pixel centres c with u_lo <= c <= u_hi: columns ceil(u_lo) .. floor(u_hi); rows
        # alike, v = cy - fy * (-Y / Z) reversing the order.
        u_lo, u_hi = k.fx * float(u.min()) + k.cx, k.fx * float(u.max()) + k.cx
        v_lo, v_hi = k.cy - k.fy * float(v.max()), k.cy - k.fy * float(v.min())
        c0, c1 = max(0, math.ceil(u_lo)), min(k.width - 1, math.floor(u_hi))
        r0, r1 = max(0, math.ceil(v_lo)), min(k.height - 1, math.floor(v_hi))
        if c0 > c1 or r0 > r1:
            return None
        return r0, r1, c0, c1

    def _box_rays(self, data: mujoco.MjData, pose: Pose) -> NDArray[np.int64]:
        """Indices (row-major) of the pixels of :meth:`_box` (none when it misses the image)."""
        box = self._box(data, pose)
        if box is None:
            return np.empty(0, dtype=np.int64)
        r0, r1, c0, c1 = box
        rows, cols = np.arange(r0, r1 + 1), np.arange(c0, c1 + 1)
        return (rows[:, None] * self.intrinsics.width + cols[None, :]).ravel()

    def _cast(self, data: mujoco.MjData, pose: Pose, rays: NDArray[np.int64]) -> NDArray[np.int32]:
        """The geom the ray of each pixel in ``rays`` hits first within the far range (-1 for
        none), against the geoms in the seen groups now."""
        pos, rot = pose
        n = len(rays)
        vec = self._rays_cam[rays] @ rot.T
        geomid, dist = self._geomid[:n], self._dist[:n]
        mujoco.mj_multiRay(
            self.model,
            data,
            pos,
            vec.reshape(-1),
            self.group_mask,
            1,  # static (world body) geoms are seen too
            -1,  # no body excluded
            geomid,
            dist,
            None,
            n,
            self._cutoff,
        )
        geomid[dist > self.max_depth] = -1
        return geomid

    def counts(
        self, data: mujoco.MjData, pose: tuple[ArrayLike, ArrayLike] | None = None
    ) -> VisibilityCounts:
        """The object's visible and projected pixel counts in ``data``.

        Args:
            data: the simulation state, geom poses current (after ``mj_forward`` or a step).
            pose: optional world position (m) and 3 x 3 rotation of the MuJoCo camera frame to
                use instead of the model's camera pose (a perturbed mount).

        The model's geom groups are changed during the call and restored before it returns.

        Raises:
            ConfigError: a pose of the wrong shape or not finite.
        """
        checked = self.checked_pose(data, pose)
        rays = self._box_rays(data, checked)
        if not rays.size:
            return VisibilityCounts(0, 0)
        model = self.model
        saved = model.geom_group.copy()
        try:
            model.geom_group[self._others] = self._unseen_group
            on_object = rays[self._cast(data, checked, rays) >= 0]
            model.geom_group[:] = saved
            model.geom_group[self._hidden] = self._unseen_group
            visible = 0
            if on_object.size:
                hits = self._cast(data, checked, on_object)
                visible = int(np.count_nonzero(self._is_object[hits]))
        finally:
            model.geom_group[:] = saved
        return VisibilityCounts(visible, int(on_object.size))

    def fraction(
        self, data: mujoco.MjData, pose: tuple[ArrayLike, ArrayLike] | None = None
    ) -> float:
        """The visible fraction in [0, 1], NaN when the object is not in view (arguments as
        :meth:`counts`)."""
        return self.counts(data, pose).fraction


#: The ``MjData`` poses ``mujoco.mj_multiRay`` reads (MuJoCo's engine_ray.c: each body's
#: bounding sphere about ``xipos``, each geom at ``geom_xpos`` / ``geom_xmat``), which a kept
#: step copies: the same image as the step's, without replaying its state.
_RAY_POSES = ("xipos", "geom_xpos", "geom_xmat")


class _Frame(NamedTuple):
    """A kept control step: the poses ray casting reads, the camera pose and the episode time
    (s)."""

    poses: tuple[NDArray[np.float64], ...]
    pose: Pose
    time: float


class LastView:
    """The latest control steps with the object in the camera's image, and the visible fraction
    of the latest ``frames`` of them (see the module).

    :meth:`update` after each step keeps the step's camera pose and the poses ray casting reads
    (:data:`_RAY_POSES`: a few hundred floats) when the object may be in view
    (:meth:`VisibilityProbe.in_view`); up to ``keep`` steps are kept, so that steps the
    conservative test let through (no pixel of the object) do not crowd out the last real
    views. :meth:`counts` writes each kept step's poses into the episode's ``MjData`` (no second
    ``MjData``: one per cached scene would hold a 14 MB arena each), casts the rays, newest
    step first, until ``frames`` steps with a projection are pooled, and restores the data's
    own poses. A kept step's counts are those :meth:`VisibilityProbe.counts` gave at that step.

    Arguments:
        probe: the object's probe in the camera.
        frames: steps with a projection pooled.
        keep: steps kept (default twice ``frames``).

    Raises:
        ConfigError: ``frames`` not a positive integer, or ``keep`` below it.
    """

    def __init__(
        self, probe: VisibilityProbe, frames: int = VIEW_FRAMES, keep: int | None = None
    ) -> None:
        if isinstance(frames, bool) or not isinstance(frames, int) or frames < 1:
            raise ConfigError(f"frames must be a positive integer; got {frames!r}")
        kept = 2 * frames if keep is None else keep
        if isinstance(kept, bool) or not isinstance(kept, int) or kept < frames:
            raise ConfigError(f"keep must be an integer >= frames ({frames}); got {keep!r}")
        self.probe = probe
        self.frames = frames
        self._frames: deque[_Frame] = deque(maxlen=kept)
        #: Episode time (s) of the latest step pooled by the last :meth:`counts` (NaN: none).
        self.time = float("nan")

    def reset(self) -> None:
        """Forget the kept steps (an episode starts)."""
        self._frames.clear()
        self.time = float("nan")

    def update(self, data: mujoco.MjData, pose: tuple[ArrayLike, ArrayLike], time: float) -> None:
        """Keep this step of ``data`` (of the probe's model, poses current; at episode ``time``,
        s; camera ``pose`` as :meth:`VisibilityProbe.counts` takes it) if the object may be in
        view."""
        checked = self.probe.checked_pose(data, pose)
        if self.probe.in_view(data, checked):
            pos, rot = checked
            poses = tuple(getattr(data, name).copy() for name in _RAY_POSES)
            self._frames.append(_Frame(poses, (pos.copy(), rot.copy()), float(time)))

    def counts(self, data: mujoco.MjData) -> VisibilityCounts:
        """The pixel counts summed over the latest ``frames`` kept steps with a projection;
        :attr:`time` becomes the latest one's (NaN when none has one).

        ``data`` (the episode's, of the probe's model) lends its pose arrays to the casts and
        gets its own back before this returns, unchanged (even a diverged state's NaN poses).
        """
        self.time = float("nan")
        if not self._frames:
            return VisibilityCounts(0, 0)
        arrays = [getattr(data, name) for name in _RAY_POSES]
        own = [array.copy() for array in arrays]
        visible = projected = pooled = 0
        try:
            for frame in reversed(self._frames):
                for array, kept in zip(arrays, frame.poses, strict=True):
                    array[:] = kept
                counts = self.probe.counts(data, frame.pose)
                if counts.projected == 0:
                    continue
                if pooled == 0:
                    self.time = frame.time
                visible += counts.visible
                projected += counts.projected
                pooled += 1
                if pooled == self.frames:
                    break
        finally:
            for array, saved in zip(arrays, own, strict=True):
                array[:] = saved
        return VisibilityCounts(visible, projected)

    def measure(self, data: mujoco.MjData) -> float:
        """The pooled visible fraction of the kept steps (NaN if the object was never in view,
        or every ray missed it); ``data`` as :meth:`counts` uses it."""
        return self.counts(data).fraction
