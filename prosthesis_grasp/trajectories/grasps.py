"""Grasp synthesis from an object's geometry: candidate goal poses, scored without physics.

A candidate is a goal pose of the palm's grasp frame (+z the approach axis) in the object frame,
one per approach direction (azimuth and elevation), roll about the approach axis, aim height,
standoff and lateral shift. The goal lies where a ray along the approach axis through the aim
point meets the object's convex hull (so the opening of a mug or a cup cannot swallow it),
``surface_offset`` plus the standoff before it, moved the lateral shift across the axis away
from the thumb (the object then sits where the closing thumb and fingers meet). Each candidate
is scored by cheap geometry of the open hand (a point set in the grasp frame) against the
object's collision pieces and the table:

- clearance: the open hand must not penetrate the object or come near the table anywhere on
  the straight final segment (pre-grasp to goal);
- tipping: a push at height h on an object of base radius r (towards the push) and friction
  mu against the table tips it before it slides when ``h mu / r > 1``; the horizontal part of
  the approach pushes, so ``h mu / r`` times that part is penalised;
- width: the object's extent across the hand's closing direction (thumb tip to index tip)
  against the hand's aperture;
- thumb side: an open thumb tip above the object's top closes over its rim and tips it;
- closing sweep: the hand's digits in eight postures on the way to closed
  (:class:`ClosingSweep`) tell at which closure the thumb and the other digits first enter the
  object; fingers that meet it well before the thumb push it away from the thumb (the
  commonest close-at-goal failure on low and small objects), a thumb that never meets it
  leaves it unopposed.

:func:`sample_grasp_trajectory` then plays a user's reach: a start on the dome (seed 004
5.1.3, Eq. 5.2), the candidate that suits that start (score minus a cost on the angle between
the start's bearing and the candidate's approach, plus Gumbel noise for variety), a Bezier path
to the pre-grasp pose with the slerp finished there and a straight minimum-jerk segment in
(``TrajectoryConfig.pregrasp_distance``); the whole open-hand path is checked against the object
and the table and a path that comes too close is resampled. Everything is numpy, scipy and
trimesh: the caller supplies the hand as points (:class:`HandGeometry`).
"""

from __future__ import annotations

import copy
import dataclasses
import logging
import math
import weakref
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import trimesh
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import ConvexHull

from prosthesis_grasp._checks import as_array, check_choice, check_range
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.trajectories.config import TrajectoryConfig
from prosthesis_grasp.trajectories.generate import _try_plan, as_generator
from prosthesis_grasp.trajectories.poses import (
    InfeasibleTrajectoryError,
    _look_at_one,
    first_hit,
    sample_start_positions,
)
from prosthesis_grasp.trajectories.trajectory import Trajectory
from prosthesis_grasp.transforms import (
    Pose,
    matrix_to_quat,
    quat_to_matrix,
    unit_matrix_to_quat,
    unit_quat_to_matrix,
)

#: Surface points per object for the width measure: about one per 0.3 cm^2 of a 10 cm can.
_SURFACE_SAMPLES = 2000
#: Table clearances above this (m) count as this in the score (a top grasp of a tall bottle is
#: not better for standing 10 cm above the table).
_TABLE_CLEARANCE_CAP = 0.05
#: The score's weights fitted by ``python -m prosthesis_grasp.envs.grasp_tuning
#: --episodes-per-object 8 --workers 2`` (log-odds of success per unit of each feature, within
#: an object): 648 close-at-goal episodes on the 81 seen objects with candidates chosen
#: without the score (38.3% success); held-out log loss 0.390 against
#: 0.592 for the objects' own rates.
FITTED_WEIGHTS: tuple[tuple[str, float], ...] = (
    ("elevation_sin", -2.863),
    ("roll_cos", 1.048),
    ("roll_sin_abs", -0.6028),
    ("elevation_x_roll_sin", 0.346),
    ("elevation_x_roll_cos", -0.1473),
    ("feasible", 2.289),
    ("tipping_ratio", -0.2873),
    ("width_fraction", 0.198),
    ("aim_fraction", -3.034),
    ("standoff", -120.9),
    ("table_clearance", 31.38),
    ("finger_clearance", 37.38),
    ("thumb_over_top", -53.94),
)
#: The weights of :meth:`GraspConfig.with_closing_sweep`'s score, fitted by ``python -m
#: prosthesis_grasp.envs.grasp_tuning --sweep --episodes-per-object 8 --workers 2`` (log-odds of
#: success per unit of each feature, within an object): 648 close-at-goal episodes on the 81
#: seen objects with candidates chosen without the score (18.1% success); held-out log loss
#: 0.297 against 0.471 for the objects' own rates.
SWEEP_WEIGHTS: tuple[tuple[str, float], ...] = (
    ("elevation_sin", -1.104),
    ("roll_cos", 0.8135),
    ("roll_sin_abs", 1.455),
    ("elevation_x_roll_sin", -0.7615),
    ("elevation_x_roll_cos", -0.2316),
    ("feasible", 0.0),
    ("tipping_ratio", -0.13),
    ("width_fraction", -1.803),
    ("aim_fraction", -2.103),
    ("standoff", -116.7),
    ("table_clearance", -0.7324),
    ("finger_clearance", 32.39),
    ("thumb_over_top", -49.48),
    ("thumb_reach", -2.253),
    ("finger_reach", 0.6216),
    ("unopposed_closure", 0.1966),
    ("lateral_shift", 32.08),
)
#: Edge (m) of the voxels of :meth:`ObjectGeometry.occupied` (a fingertip's travel between two
#: postures of the closing sweep is about 8 mm).
_VOXEL = 0.0015
#: Bearings (rad) at which the base's least reach is looked for.
_BASE_BEARINGS = tuple(k * math.pi / 8 for k in range(16))

logger = logging.getLogger(__name__)

#: The candidate features the score weighs (:func:`_features`; names as in ``features``).
SCORE_FEATURES = (
    "elevation_sin",
    "roll_cos",
    "roll_sin_abs",
    "elevation_x_roll_sin",
    "elevation_x_roll_cos",
    "feasible",
    "tipping_ratio",
    "width_fraction",
    "aim_fraction",
    "standoff",
    "table_clearance",
    "finger_clearance",
    "thumb_over_top",
    "thumb_reach",
    "finger_reach",
    "unopposed_closure",
    "lateral_shift",
)

__all__ = [
    "FITTED_WEIGHTS",
    "SCORE_FEATURES",
    "SWEEP_NEVER",
    "SWEEP_WEIGHTS",
    "ClosingSweep",
    "GraspCandidate",
    "GraspConfig",
    "GraspSet",
    "GraspTrajectory",
    "HandGeometry",
    "HandPoints",
    "ObjectGeometry",
    "footprint_axes",
    "grasp_rotation",
    "path_clearance",
    "rank_candidates",
    "rescored",
    "sample_grasp_trajectory",
    "synthesize_grasps",
    "synthesize_precision_grasps",
]


def _even_subsample(points: NDArray[np.float64], n: int) -> NDArray[np.float64]:
    """At most ``n`` of ``points``, evenly spread over the array (deterministic)."""
    if len(points) <= n:
        return points
    return points[np.linspace(0, len(points) - 1, n).round().astype(int)]


def _slab_limits(
    g: NDArray[np.float64], rate: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per half-space ``g + t rate < 0`` (``g`` ``(..., F)``, ``rate`` ``(F,)``), the travel
    ``t`` from which and up to which it holds: ``(lower, upper)``, each ``(..., F)`` (``-inf``
    / ``+inf`` where unbounded; an empty ``[+inf, -inf]`` where a plane parallel to the travel
    never holds)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        root = -g / rate
    parallel = rate == 0.0
    never = parallel & (g >= 0.0)
    lower = np.where(rate < 0.0, root, -np.inf)
    upper = np.where(rate > 0.0, root, np.inf)
    lower = np.where(never, np.inf, lower)
    upper = np.where(never, -np.inf, upper)
    return lower, upper


#: The closure fraction recorded for a digit that never reaches the object in the sweep.
SWEEP_NEVER = 1.25


@dataclass(frozen=True, eq=False)
class ClosingSweep:
    """The hand closing in the air, as postures: where its digits go on the way to closed.

    Placed at a candidate's goal, the sweep tells which digit meets the object first and how
    far the hand has closed by then. Fingers that touch well before the thumb push the object
    away from it (the object slides off before the thumb arrives): the commonest failure of a
    close-at-goal grasp on low or small objects.

    Attributes:
        fractions: ``(K,)`` closure fractions of the postures (increasing, in (0, 1]).
        thumb: ``(K, Nt, 3)`` points on the thumb in each posture (grasp frame, m).
        fingers: ``(K, Nf, 3)`` points on the other digits in each posture.
    """

    fractions: NDArray[np.float64]
    thumb: NDArray[np.float64]
    fingers: NDArray[np.float64]

    def __post_init__(self) -> None:
        fractions = as_array("sweep fractions", self.fractions, (None,))
        if len(fractions) == 0 or np.any(np.diff(fractions) <= 0):
            raise ConfigError(
                f"sweep fractions must be increasing and at least one; got {fractions.tolist()}"
            )
        if fractions[0] <= 0.0 or fractions[-1] > 1.0:
            raise ConfigError(f"sweep fractions must lie in (0, 1]; got {fractions.tolist()}")
        k = len(fractions)
        object.__setattr__(self, "fractions", fractions)
        object.__setattr__(self, "thumb", as_array("sweep thumb points", self.thumb, (k, None, 3)))
        object.__setattr__(
            self, "fingers", as_array("sweep finger points", self.fingers, (k, None, 3))
        )

    def first_contacts(
        self, obj: ObjectGeometry, rotation: NDArray[np.float64], goal: NDArray[np.float64]
    ) -> tuple[float, float]:
        """The closure fractions at which the thumb and the other digits first enter ``obj``
        with the grasp frame at (``rotation``, ``goal``) in the object frame;
        :data:`SWEEP_NEVER` for one that does not reach it closed."""

        def first(points: NDArray[np.float64]) -> float:
            hits = np.flatnonzero(obj.occupied(points @ rotation.T + goal).any(axis=1))
            return float(self.fractions[hits[0]]) if hits.size else SWEEP_NEVER

        return first(self.thumb), first(self.fingers)


@dataclass(frozen=True, eq=False)
class HandGeometry:
    """The open hand as the grasp synthesis sees it, in the grasp (tool) frame (m).

    Attributes:
        points: ``(N, 3)`` points on the open hand's surface (its shells' vertices).
        thumb_tip: the open thumb's tip.
        finger_tip: the tip of the finger the thumb opposes (the index on the Mia).
        aperture: the largest object width the open hand spans (m).
        closing_points: ``(M, 3)`` points on the hand in postures on the way to closed (the
            fingers' and the thumb's sweep): at the goal they must stay above the table too (a
            thumb that flexes down from a low side grasp strikes it). Empty: not checked.
        palm_depth: points with ``z`` below this (m, grasp frame) belong to the palm and the
            back of the hand; points above it (the open fingers and thumb ahead of the palm)
            are the ones whose clearance from the object the score rewards.
        sweep: the digits' closing postures (``None``: the features that need them, the
            first contacts, read :data:`SWEEP_NEVER` for every candidate).
    """

    points: NDArray[np.float64]
    thumb_tip: NDArray[np.float64]
    finger_tip: NDArray[np.float64]
    aperture: float
    closing_points: NDArray[np.float64] = field(default_factory=lambda: np.empty((0, 3)))
    palm_depth: float = 0.005
    sweep: ClosingSweep | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "points", as_array("hand points", self.points, (None, 3)))
        object.__setattr__(self, "thumb_tip", as_array("thumb tip", self.thumb_tip, (3,)))
        object.__setattr__(self, "finger_tip", as_array("finger tip", self.finger_tip, (3,)))
        object.__setattr__(
            self, "closing_points", as_array("closing points", self.closing_points, (None, 3))
        )
        check_range("hand aperture", self.aperture, 0.01, 0.5, unit="m")

    @property
    def thumb_side(self) -> NDArray[np.float64]:
        """Unit vector across the approach axis towards the thumb (grasp frame): the part of
        the fingertip-to-thumb-tip direction square to +z."""
        v = self.thumb_tip - self.finger_tip
        v = v - v[2] * np.array([0.0, 0.0, 1.0])
        return v / np.linalg.norm(v)

    @property
    def closing_axis(self) -> NDArray[np.float64]:
        """Unit vector from the thumb tip to the opposed fingertip (grasp frame)."""
        v = self.finger_tip - self.thumb_tip
        return v / np.linalg.norm(v)

    def subsampled(self, n: int) -> NDArray[np.float64]:
        """At most ``n`` of the points, evenly spread over the array (deterministic)."""
        return _even_subsample(self.points, n)


@dataclass(frozen=True, eq=False)
class ObjectGeometry:
    """An object's shape for grasp synthesis, in its own frame (bottom face centre, z up; m).

    Attributes:
        hull: the convex hull of the visual mesh (the rays meet it).
        planes: one ``(F, 4)`` array per convex collision piece, rows ``(n, d)`` with
            ``n . p + d <= 0`` inside (unit outward normals n).
        spheres: ``(S, 4)`` sphere pieces (centre, radius).
        friction: the object-table sliding friction coefficient.
        com: the centre of mass (m).
        piece_boxes: per hull piece its bounding box, ``(2, 3)`` lower and upper corners (m).
        surface_points: ``(M, 3)`` points spread over the visual mesh's surface (area-weighted):
            what the width between the thumb and the fingers is measured on.
    """

    hull: trimesh.Trimesh
    planes: tuple[NDArray[np.float64], ...]
    spheres: NDArray[np.float64]
    friction: float
    com: NDArray[np.float64]
    piece_boxes: tuple[NDArray[np.float64], ...]
    surface_points: NDArray[np.float64]
    footprint: NDArray[np.float64] = field(init=False)
    #: The base's least reach from the centre of mass over 16 bearings (m, at least 1 mm).
    least_base_radius: float = field(init=False)
    _normals: NDArray[np.float64] = field(init=False, repr=False)
    _offsets: NDArray[np.float64] = field(init=False, repr=False)
    _piece_starts: NDArray[np.int64] = field(init=False, repr=False)
    _boxes: NDArray[np.float64] = field(init=False, repr=False)
    _pieces_box: tuple[NDArray[np.float64], NDArray[np.float64]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not self.planes and len(self.spheres) == 0:
            raise ConfigError("an object geometry needs at least one collision piece; got none")
        check_range("object-table friction", self.friction, 0.0, 5.0)
        vertices = np.asarray(self.hull.vertices, dtype=np.float64)
        bottom = float(vertices[:, 2].min())
        # The support polygon: hull vertices within 3 mm of the bottom (a ball's single point
        # gives a base radius near zero, so it rolls rather than tips, as a ball does).
        object.__setattr__(self, "footprint", vertices[vertices[:, 2] <= bottom + 0.003, :2])
        if len(self.piece_boxes) != len(self.planes):
            raise ConfigError(
                f"one bounding box per hull piece is needed; got {len(self.piece_boxes)} boxes "
                f"for {len(self.planes)} pieces"
            )
        set_ = object.__setattr__
        if self.planes:
            stacked = np.vstack(self.planes)
            set_(self, "_normals", stacked[:, :3])
            set_(self, "_offsets", stacked[:, 3])
            set_(self, "_piece_starts", np.cumsum([0] + [len(eq) for eq in self.planes[:-1]]))
            boxes = np.stack(self.piece_boxes)
            set_(self, "_boxes", boxes)
            set_(self, "_pieces_box", (boxes[:, 0].min(axis=0), boxes[:, 1].max(axis=0)))
        radii = [
            self.base_radius(np.array([math.cos(a), math.sin(a), 0.0])) for a in _BASE_BEARINGS
        ]
        set_(self, "least_base_radius", max(min(radii), 1e-3))

    @classmethod
    def from_pieces(
        cls,
        mesh: trimesh.Trimesh,
        hulls: Sequence[NDArray[np.float64]],
        spheres: Sequence[NDArray[np.float64]],
        *,
        friction: float,
        com: ArrayLike,
    ) -> ObjectGeometry:
        """Build from the visual mesh and the collision pieces (object frame, m).

        Raises:
            ConfigError: no collision piece, or a hull piece that spans no volume.
        """
        planes, boxes = [], []
        for k, piece in enumerate(hulls):
            vertices = np.asarray(piece, dtype=np.float64)
            try:
                equations = ConvexHull(vertices).equations
            except Exception as exc:  # scipy's QhullError is not exported in every version
                raise ConfigError(f"collision hull {k} spans no volume ({exc})") from exc
            planes.append(np.asarray(equations, dtype=np.float64))
            boxes.append(np.stack([vertices.min(axis=0), vertices.max(axis=0)]))
        sphere_array = np.asarray(spheres, dtype=np.float64).reshape(-1, 4)
        # A fixed seed: the same mesh always gives the same points (trimesh draws them).
        surface, _ = trimesh.sample.sample_surface(mesh, _SURFACE_SAMPLES, seed=0)
        return cls(
            hull=mesh.convex_hull,
            planes=tuple(planes),
            spheres=sphere_array,
            piece_boxes=tuple(boxes),
            surface_points=np.asarray(surface, dtype=np.float64),
            friction=float(friction),
            com=as_array("centre of mass", com, (3,)),
        )

    @property
    def bounds(self) -> NDArray[np.float64]:
        """``(2, 3)`` lower and upper corners of the bounding box (m)."""
        return np.asarray(self.hull.bounds, dtype=np.float64)

    def clearance(self, points: NDArray[np.float64], cap: float = 0.05) -> NDArray[np.float64]:
        """Signed distance (m) of points ``(..., 3)`` from the object, negative inside a piece,
        clipped above at ``cap``.

        Per hull piece the largest plane distance: exact inside and in front of a face, a lower
        bound near edges and corners (so a clearance is never overstated); spheres exactly.
        Points outside a piece's bounding box grown by ``cap`` are at least ``cap`` from it and
        skip its planes: most of the hand is far from most pieces.
        """
        p = np.asarray(points, dtype=np.float64)
        flat = p.reshape(-1, 3)
        best = np.full(len(flat), float(cap))
        if self.planes:
            lo, hi = self._pieces_box
            near = np.flatnonzero(((flat >= lo - cap) & (flat <= hi + cap)).all(axis=1))
            if near.size:
                # Every plane of every piece at once, then each piece's largest distance.
                q = flat[near]
                d = q @ self._normals.T + self._offsets
                per_piece = np.maximum.reduceat(d, self._piece_starts, axis=1)
                # A point outside a piece's box grown by cap is more than cap from it (the
                # planes' bound is looser there, near the piece's edges and corners).
                boxes = self._boxes
                inside = (
                    (q[:, None, :] >= boxes[None, :, 0] - cap)
                    & (q[:, None, :] <= boxes[None, :, 1] + cap)
                ).all(axis=2)
                per_piece = np.where(inside, per_piece, cap)
                best[near] = np.minimum(best[near], per_piece.min(axis=1))
        for sphere in self.spheres:
            best = np.minimum(best, np.linalg.norm(flat - sphere[:3], axis=1) - sphere[3])
        return best.reshape(p.shape[:-1])

    def contains(self, points: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Whether each of the points ``(..., 3)`` lies inside a collision piece (exact).

        Cheaper than :meth:`clearance` where only the sign matters: each hull piece tests
        only the points inside its bounding box (the hand's points near an object fall in
        the boxes of a few of its pieces).
        """
        p = np.asarray(points, dtype=np.float64)
        flat = p.reshape(-1, 3)
        inside = np.zeros(len(flat), dtype=bool)
        for planes, box in zip(self.planes, self.piece_boxes, strict=True):
            candidates = np.flatnonzero(~inside & ((flat >= box[0]) & (flat <= box[1])).all(axis=1))
            if candidates.size:
                distances = flat[candidates] @ planes[:, :3].T + planes[:, 3]
                inside[candidates[(distances < 0.0).all(axis=1)]] = True
        for sphere in self.spheres:
            offsets = flat - sphere[:3]
            inside |= np.einsum("ij,ij->i", offsets, offsets) < sphere[3] ** 2
        return inside.reshape(p.shape[:-1])

    def swept_hits(
        self,
        starts: NDArray[np.float64],
        direction: NDArray[np.float64],
        length: float,
        margin: float,
    ) -> NDArray[np.bool_]:
        """Whether each point moving in a straight line from ``starts`` (``(N, 3)``) ``length``
        m along the unit ``direction`` comes closer than ``margin`` (m) to the object anywhere
        on the way, by the same measure as :meth:`clearance` (a hull piece's largest plane
        distance inside its bounding box grown by ``margin``; spheres exactly).

        Continuous, not sampled: per point and hull piece, the part of the line inside every
        plane grown by ``margin`` and inside the grown box is an interval of the travel
        (clipping the line against each half-space), and the point hits when that interval
        meets ``[0, length]``. The straight final segment of a reach is checked this way with
        every point of the hand, so that a thin thumb passing between sampled poses or between
        subsampled points is still seen.
        """
        a = np.asarray(starts, dtype=np.float64).reshape(-1, 3)
        d = np.asarray(direction, dtype=np.float64)
        hit = np.zeros(len(a), dtype=bool)
        if self.planes:
            # Points whose whole travel stays outside the pieces' common box grown by margin
            # cannot hit a hull piece.
            lo, hi = self._pieces_box
            end = a + length * d
            near = np.flatnonzero(
                (np.minimum(a, end) <= hi + margin).all(axis=1)
                & (np.maximum(a, end) >= lo - margin).all(axis=1)
            )
            if near.size:
                q = a[near]
                # Plane k holds n.x + d_k < margin along x = q + t d where
                # (n.q + d_k - margin) + t (n.d) < 0.
                g = q @ self._normals.T + (self._offsets - margin)  # (n, F)
                rate = self._normals @ d  # (F,)
                t_lo, t_hi = _slab_limits(g, rate)
                enter = np.maximum.reduceat(t_lo, self._piece_starts, axis=1)
                leave = np.minimum.reduceat(t_hi, self._piece_starts, axis=1)
                # The piece's bounding box grown by margin, one slab per axis.
                boxes = self._boxes  # (P, 2, 3)
                for axis in range(3):
                    below = q[:, None, axis] - (boxes[None, :, 0, axis] - margin)  # >= 0 inside
                    above = (boxes[None, :, 1, axis] + margin) - q[:, None, axis]
                    box_lo, box_hi = _slab_limits(
                        np.stack([-below, -above], axis=-1),
                        np.array([-d[axis], d[axis]]),
                    )
                    enter = np.maximum(enter, box_lo.max(axis=-1))
                    leave = np.minimum(leave, box_hi.min(axis=-1))
                enter = np.maximum(enter, 0.0)
                leave = np.minimum(leave, float(length))
                hit[near] = (enter < leave).any(axis=1)
        for sphere in self.spheres:
            # The travel's nearest point to the centre.
            offset = sphere[:3] - a
            t = np.clip(offset @ d, 0.0, float(length))
            gap = np.linalg.norm(offset - t[:, None] * d, axis=1) - sphere[3]
            hit |= gap < margin
        return hit

    def occupied(self, points: NDArray[np.float64]) -> NDArray[np.bool_]:
        """:meth:`contains` to within :data:`_VOXEL` (m): a lookup in a voxel grid of the
        pieces built on the first call (the closing sweep tests about a thousand points per
        candidate; a lookup costs about 1/50 of the exact test)."""
        grid = self.__dict__.get("_grid")
        if grid is None:
            grid = self._voxel_grid()
            object.__setattr__(self, "_grid", grid)
        lo, occupancy = grid
        p = np.asarray(points, dtype=np.float64)
        index = np.floor((p.reshape(-1, 3) - lo) / _VOXEL).astype(np.int64)
        inside = ((index >= 0) & (index < occupancy.shape)).all(axis=1)
        out = np.zeros(len(index), dtype=bool)
        i = index[inside]
        out[inside] = occupancy[i[:, 0], i[:, 1], i[:, 2]]
        return out.reshape(p.shape[:-1])

    def near(self, points: NDArray[np.float64], margin: float) -> NDArray[np.bool_]:
        """Whether each of the points ``(..., 3)`` lies within about ``margin`` (m) of the
        object: its voxel (:data:`_VOXEL`) lies within ``margin`` of an occupied voxel
        (:meth:`occupied`'s grid grown by ``margin``, built once per margin; a voxel lookup,
        so right to within a voxel's half-diagonal, 1.3 mm)."""
        grids = self.__dict__.setdefault("_near_grids", {})
        grid = grids.get(margin)
        if grid is None:
            grid = self._grown_grid(margin)
            grids[margin] = grid
        lo, flat, strides, last = grid
        p = np.asarray(points, dtype=np.float64)
        # The grid has a clear border: a point outside it is clipped onto the border, and
        # truncation towards zero (instead of floor) only matters in (-1, 0) voxels, on the
        # border too. 4 passes over the points instead of 9 (it runs on every reach).
        index = ((p.reshape(-1, 3) - lo) * (1.0 / _VOXEL)).astype(np.int64)
        np.clip(index, 0, last, out=index)
        return flat[index @ strides].reshape(p.shape[:-1])

    def _grown_grid(
        self, margin: float
    ) -> tuple[NDArray[np.float64], NDArray[np.bool_], NDArray[np.int64], NDArray[np.int64]]:
        """:meth:`occupied`'s grid padded and dilated by a ball of ``margin`` (m): a voxel is
        set when an occupied voxel's centre lies within ``margin`` of its centre; with a
        border of clear voxels. Its lower corner, the flat occupancy, the strides of the flat
        index and the largest index per axis."""
        from scipy.ndimage import distance_transform_edt

        # Over the visual mesh's box (the occupied() grid) unless a collision piece reaches
        # beyond it.
        box = self.bounds
        extent = np.stack([box[0], box[1]])
        if self.planes:
            extent = np.stack(
                [
                    np.minimum(extent[0], self._pieces_box[0]),
                    np.maximum(extent[1], self._pieces_box[1]),
                ]
            )
        for sphere in self.spheres:
            extent = np.stack(
                [
                    np.minimum(extent[0], sphere[:3] - sphere[3]),
                    np.maximum(extent[1], sphere[:3] + sphere[3]),
                ]
            )
        if np.array_equal(extent, box):
            self.occupied(np.zeros((0, 3)))  # builds the grid
            lo, occupancy = self.__dict__["_grid"]
        else:
            lo, occupancy = self._voxel_grid(extent)
        reach = max(math.ceil(margin / _VOXEL), 0)
        padded = np.pad(occupancy, reach)
        if reach and padded.any():
            # Distance (in voxels) from each voxel's centre to the nearest occupied one's.
            gaps = distance_transform_edt(~padded)
            padded = gaps * _VOXEL <= margin + 1e-12
        padded = np.pad(padded, 1)
        shape = np.array(padded.shape, dtype=np.int64)
        strides = np.array([shape[1] * shape[2], shape[2], 1], dtype=np.int64)
        return lo - (reach + 1) * _VOXEL, padded.ravel(), strides, shape - 1

    def _voxel_grid(
        self, bounds: NDArray[np.float64] | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
        """The lower corner and the occupancy of the voxels over ``bounds`` (``(2, 3)``; the
        visual mesh's bounding box by default): a voxel is occupied when its centre lies
        inside a piece. Each piece tests only the block of voxel centres inside its own
        bounding box."""
        lo, hi = self.bounds if bounds is None else bounds
        shape = np.maximum(np.ceil((hi - lo) / _VOXEL).astype(int), 1)
        axes = [lo[i] + (np.arange(shape[i]) + 0.5) * _VOXEL for i in range(3)]
        occupancy = np.zeros(tuple(shape), dtype=bool)
        for planes, box in zip(self.planes, self.piece_boxes, strict=True):
            first = np.clip(np.ceil((box[0] - lo) / _VOXEL - 0.5).astype(int), 0, shape)
            last = np.clip(np.floor((box[1] - lo) / _VOXEL - 0.5).astype(int) + 1, 0, shape)
            if np.any(last <= first):
                continue
            block = np.stack(
                np.meshgrid(*(axes[i][first[i] : last[i]] for i in range(3)), indexing="ij"),
                axis=-1,
            )
            distances = block @ planes[:, :3].T + planes[:, 3]
            view = occupancy[first[0] : last[0], first[1] : last[1], first[2] : last[2]]
            view |= (distances < 0.0).all(axis=-1)
        if len(self.spheres):
            centres = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
            occupancy |= self.contains(centres)
        return lo, occupancy

    def base_radius(self, direction: NDArray[np.float64]) -> float:
        """Distance (m) from the centre of mass to the support polygon's edge along a horizontal
        unit ``direction``: the lever arm that resists tipping by a push that way."""
        if len(self.footprint) == 0:
            return 0.0
        reach = (self.footprint - self.com[:2]) @ direction[:2]
        return max(float(reach.max()), 0.0)


@dataclass(frozen=True)
class GraspConfig:
    """The candidate set and the score's weights (every figure an engineering choice, tuned on
    the catalog's seen objects and applied unchanged to the unseen ones).

    Attributes:
        azimuths: approach bearings, evenly spaced over the full circle.
        elevations: approach axes' angles below the horizontal (rad): 0 a side grasp, pi / 2 a
            top grasp.
        rolls: rotations (rad) about the approach axis from the reference orientation (the
            grasp frame's +x, the little finger's side, pointing as far down as it can: the
            thumb up, as Eq. 5.2 orients the start).
        aim_fractions: aim heights as fractions of the object's height.
        surface_offset: the goal lies this far (m) before the hull along the approach axis.
        standoffs: further distances (m) from the object along the approach axis: standing
            off lifts the closing hand off the table (a low object) and moves the object out
            from the palm towards where the thumb meets the fingers.
        standoff_mode: ``fallback``: a pose stands off farther only when its hand comes too
            close to the object or the table at a nearer standoff (the first is kept);
            ``all``: every standoff is a candidate.
        lateral_shifts: distances (m) the hand is moved across the approach axis away from
            the thumb's side, each a candidate: the object then sits nearer the thumb, where
            the closing thumb and fingers meet (the Mia's meet about 4 cm to the thumb's side
            of its grasp site), instead of in front of the palm's centre, where the fingers
            reach a small object alone and push it away.
        min_object_clearance: least clearance (m) of the open hand from the object on the
            straight final segment; closer candidates are dropped.
        min_table_clearance: least height (m) of the open hand above the table there, and of
            the closing hand (``HandGeometry.closing_points``) at the goal.
        finger_clearance_cap: clearance of the open fingers beyond this (m) counts as this.
        weights: the score, ``sum(weight * feature)`` over (feature name, weight) pairs of
            :data:`SCORE_FEATURES`: the log-odds of success per unit of each feature, fitted
            on physics episodes of the seen objects (:data:`FITTED_WEIGHTS`,
            ``python -m prosthesis_grasp.envs.grasp_tuning``).
        bearing_cost: score (log-odds) lost per rad between a start's bearing and a
            candidate's approach.
        choice_temperature: scale of the Gumbel noise added to the scores when a start picks
            its candidate (0: always the best).
        path_margin: least clearance (m) of the open hand from the object along the Bezier
            part of a sampled path; a closer path is resampled.
        path_points: hand points used for the path check (an even subsample).
        dense_path: also check every hand point (all of the open hand's shell vertices, 634
            on the Mia, against ``path_points``' 160, of which 24 on the thumb 1-2 cm apart):
            the straight final segment continuously (:meth:`ObjectGeometry.swept_hits`) when
            the candidates are made, and the sampled path's last :data:`_DENSE_WINDOW` s
            before the pre-grasp pose at poses :data:`_DENSE_STEP` apart (the env moves the
            hand linearly between samples) in a voxel grid of the object when a reach is
            sampled, each only where the subsample's check has passed. ``False``: the
            subsample alone (approach v2 as released).
        max_resamples: paths tried per trajectory before giving up.
    """

    azimuths: int = 12
    elevations: tuple[float, ...] = (0.0, 0.6, 1.0, math.pi / 2)
    rolls: tuple[float, ...] = (0.0, math.pi / 2, -math.pi / 2, math.pi)
    aim_fractions: tuple[float, ...] = (0.4, 0.55, 0.75)
    surface_offset: float = 0.005
    standoffs: tuple[float, ...] = (0.0, 0.015, 0.03)
    standoff_mode: str = "fallback"
    lateral_shifts: tuple[float, ...] = (0.0,)
    min_object_clearance: float = 0.001
    min_table_clearance: float = 0.005
    finger_clearance_cap: float = 0.02
    weights: tuple[tuple[str, float], ...] = FITTED_WEIGHTS
    bearing_cost: float = 1.0
    choice_temperature: float = 0.3
    path_margin: float = 0.002
    path_points: int = 160
    dense_path: bool = False
    max_resamples: int = 30

    @classmethod
    def with_closing_sweep(cls) -> GraspConfig:
        """The candidate set of ``approach="v2_sweep"``: every standoff (0-4.5 cm) and three
        lateral shifts (0-4 cm) for every roll, scored with :data:`SWEEP_WEIGHTS` (the
        closing sweep's features among them), paths checked with every hand point
        (``dense_path``: a lateral shift brings the thumb near a mug's handle and body, which
        the subsample's gaps let through)."""
        return cls(
            standoffs=(0.0, 0.015, 0.03, 0.045),
            standoff_mode="all",
            lateral_shifts=(0.0, 0.02, 0.04),
            weights=SWEEP_WEIGHTS,
            dense_path=True,
        )

    def synthesis_key(self) -> tuple[Any, ...]:
        """The fields the candidates' poses and features depend on (not the score's weights,
        nor how a reach is sampled): what a cache of candidates is keyed by. ``dense_path``
        enters only when set, so that the keys of the candidate sets made without it (and
        their cached files) stay what they were."""
        key: tuple[Any, ...] = (
            self.azimuths, self.elevations, self.rolls, self.aim_fractions,
            self.surface_offset, self.standoffs, self.standoff_mode, self.lateral_shifts,
            self.min_object_clearance,
            self.min_table_clearance, self.finger_clearance_cap, self.path_points,
        )  # fmt: skip
        return (*key, ("dense_path", True)) if self.dense_path else key

    def __post_init__(self) -> None:
        unknown = sorted({name for name, _ in self.weights} - set(SCORE_FEATURES))
        if unknown:
            raise ConfigError(
                f"no score feature {unknown[0]!r}; features are: {', '.join(SCORE_FEATURES)}"
            )
        if isinstance(self.azimuths, bool) or not isinstance(self.azimuths, int):
            raise ConfigError(f"azimuths must be an integer count; got {self.azimuths!r}")
        check_range("azimuths", self.azimuths, 1, 360)
        for name in ("elevations", "rolls", "aim_fractions"):
            values = tuple(float(v) for v in getattr(self, name))
            if not values:
                raise ConfigError(f"{name} must hold at least one value; got none")
            object.__setattr__(self, name, values)
        for e in self.elevations:
            check_range("elevation", e, 0.0, math.pi / 2, unit="rad")
        for r in self.rolls:
            check_range("roll", r, -math.pi, math.pi, unit="rad")
        for a in self.aim_fractions:
            check_range("aim fraction", a, 0.0, 1.0)
        object.__setattr__(self, "standoffs", tuple(float(v) for v in self.standoffs))
        if not self.standoffs:
            raise ConfigError("standoffs must hold at least one value; got none")
        for v in self.standoffs:
            check_range("standoff", v, 0.0, 0.1, unit="m")
        check_choice("standoff_mode", self.standoff_mode, ("fallback", "all"))
        object.__setattr__(self, "lateral_shifts", tuple(float(v) for v in self.lateral_shifts))
        if not self.lateral_shifts:
            raise ConfigError("lateral_shifts must hold at least one value; got none")
        for v in self.lateral_shifts:
            check_range("lateral shift", v, 0.0, 0.1, unit="m")
        check_range("surface_offset", self.surface_offset, 0.0, 0.1, unit="m")
        check_range("path_margin", self.path_margin, -0.01, 0.05, unit="m")
        check_range("choice_temperature", self.choice_temperature, 0.0, 10.0)
        check_range("path_points", self.path_points, 8, 100_000)
        check_range("max_resamples", self.max_resamples, 1, 10_000)


@dataclass(frozen=True, eq=False)
class GraspCandidate:
    """One scored goal pose of the grasp frame (object frame).

    Attributes:
        pose: the goal; its +z is the approach axis.
        azimuth, elevation, roll, aim_fraction: the parameters it was built from (rad, rad,
            rad, fraction of the height).
        features: the geometric figures the score used (m or dimensionless, by name).
        score: higher is better.
    """

    pose: Pose
    azimuth: float
    elevation: float
    roll: float
    aim_fraction: float
    features: dict[str, float]
    score: float

    @property
    def approach(self) -> NDArray[np.float64]:
        """The approach axis (unit, object frame): from the hand into the object."""
        return self.pose.rotation[:, 2]

    def describe(self) -> dict[str, Any]:
        """Plain values for ``info`` and logs."""
        return {
            "azimuth": self.azimuth,
            "elevation": self.elevation,
            "roll": self.roll,
            "aim_fraction": self.aim_fraction,
            "score": self.score,
            **self.features,
        }


@dataclass(frozen=True, eq=False)
class GraspSet:
    """Candidates with their approach directions and scores as arrays, for fast choosing.

    Attributes:
        candidates: best first.
        bearings: ``(C, 3)`` unit vectors from the object to the hand (minus the approach axes).
        scores: ``(C,)`` the candidates' scores.
    """

    candidates: tuple[GraspCandidate, ...]
    bearings: NDArray[np.float64]
    scores: NDArray[np.float64]

    @classmethod
    def of(cls, candidates: Sequence[GraspCandidate]) -> GraspSet:
        """Gather ``candidates``' directions and scores.

        Raises:
            ConfigError: no candidate.
        """
        if not candidates:
            raise ConfigError("a grasp set needs at least one grasp candidate; got none")
        return cls(
            candidates=tuple(candidates),
            bearings=np.stack([-c.approach for c in candidates]),
            scores=np.array([c.score for c in candidates]),
        )


def grasp_rotation(azimuth: float, elevation: float, roll: float) -> NDArray[np.float64]:
    """The grasp frame's rotation (axes as columns) for an approach from ``azimuth`` (the
    bearing of the hand as seen from the object, rad), ``elevation`` (rad above the horizontal,
    so the approach axis points that far down) and ``roll`` about the approach axis (rad).

    At roll 0, +x points as far down as it can (Eq. 5.2's choice): ``(sin e cos a, sin e sin a,
    -cos e)``, which is also defined for a top grasp (then it is horizontal, along the bearing).
    """
    ca, sa, ce, se = math.cos(azimuth), math.sin(azimuth), math.cos(elevation), math.sin(elevation)
    z = -np.array([ce * ca, ce * sa, se])
    x0 = np.array([se * ca, se * sa, -ce])
    y0 = np.cross(z, x0)
    cr, sr = math.cos(roll), math.sin(roll)
    x = cr * x0 + sr * y0
    y = np.cross(z, x)
    return np.stack([x, y, z], axis=-1)


def _segment_points(
    hand: NDArray[np.float64], rotation: NDArray[np.float64], goal: NDArray[np.float64], back: float
) -> NDArray[np.float64]:
    """Hand points (object frame) at 4 poses from ``back`` m out along the approach axis to the
    goal, 2.7 cm apart at most over 8 cm (less than a finger's thickness): ``(4, N, 3)``."""
    offsets = np.linspace(back, 0.0, 4)
    world = hand @ rotation.T + goal
    return world[None] - offsets[:, None, None] * rotation[:, 2]


def synthesize_grasps(
    obj: ObjectGeometry,
    hand: HandGeometry,
    config: GraspConfig | None = None,
    *,
    table_height: float = 0.0,
    pregrasp_distance: float = 0.08,
) -> list[GraspCandidate]:
    """Every feasible candidate, best first.

    Args:
        obj: the object (its frame).
        hand: the open hand (grasp frame).
        config: the candidate set and the score; default :class:`GraspConfig()`.
        table_height: table top z (m, object frame).
        pregrasp_distance: how far out (m) the straight final segment starts: the clearance
            is checked from there to the goal.

    Raises:
        InfeasibleTrajectoryError: no candidate ray meets the object. When no candidate keeps
            every clearance, the least-bad ones are returned with ``features["feasible"] = 0``
            and a warning is logged.
    """
    cfg = GraspConfig() if config is None else config
    low, high = obj.bounds[:, 2]
    height = float(high - low)
    centre_xy = obj.bounds[:, :2].mean(axis=0)
    points = hand.subsampled(cfg.path_points)
    dense = hand.points if cfg.dense_path else None
    fingers = points[:, 2] > hand.palm_depth
    closing = hand.closing_axis
    thumb_side = hand.thumb_side
    out: list[GraspCandidate] = []
    rejected: list[GraspCandidate] = []
    for azimuth in np.arange(cfg.azimuths) * (2.0 * math.pi / cfg.azimuths):
        for elevation in cfg.elevations:
            for aim in cfg.aim_fractions:
                if elevation >= math.pi / 2 - 1e-9 and aim != cfg.aim_fractions[0]:
                    continue  # a top grasp meets the top whatever the aim height
                target = np.array([centre_xy[0], centre_xy[1], low + aim * height])
                rotation0 = grasp_rotation(float(azimuth), elevation, 0.0)
                z = rotation0[:, 2]
                hit = first_hit(obj.hull, target - 1.0 * z, z)
                if hit is None:
                    continue
                # Every standoff and lateral shift is a candidate: standing off lifts the
                # closing hand off the table (a low object) and moves the object out from the
                # palm, a shift moves it towards where the thumb meets the fingers (a small
                # one). A shifted hand's line meets the hull where it does, or, if that is
                # farther or it misses, at the central hit's depth: the goal stays outside the
                # hull. A roll with no feasible candidate keeps its farthest unshifted one as a
                # rejected one.
                depth = float((hit[0] - target) @ z)
                feasible_rolls: set[float] = set()
                for roll in cfg.rolls:
                    rotation = grasp_rotation(float(azimuth), elevation, roll)
                    side = rotation @ thumb_side
                    for shift in cfg.lateral_shifts:
                        line = target - shift * side
                        t = depth
                        if shift > 0.0:
                            shifted = first_hit(obj.hull, line - 1.0 * z, z)
                            if shifted is not None:
                                t = min(t, float((shifted[0] - line) @ z))
                        surface = line + t * z
                        for standoff in cfg.standoffs:
                            # Only a roll's farthest unshifted pose can stand for it among the
                            # rejected ones; the others are dropped at their first failed check.
                            keep = standoff == cfg.standoffs[-1] and shift == cfg.lateral_shifts[0]
                            goal = surface - (cfg.surface_offset + standoff) * z
                            c = _candidate(
                                obj, hand, cfg, points, dense, fingers, closing, table_height,
                                pregrasp_distance, float(azimuth), elevation, aim, roll,
                                rotation, goal, surface, standoff, shift, keep,
                            )  # fmt: skip
                            if c is None:
                                continue
                            if c.features["feasible"]:
                                out.append(c)
                                feasible_rolls.add(roll)
                                if cfg.standoff_mode == "fallback":
                                    break
                            elif keep and roll not in feasible_rolls:
                                rejected.append(c)
    if not out and not rejected:
        raise InfeasibleTrajectoryError(
            "no ray along any candidate approach axis meets the object's convex hull; is the "
            "object in its own frame (bottom face centre at the origin)?"
        )
    if not out:
        # No candidate keeps every clearance (a low object under the open Mia, whose thumb
        # stands 82 mm ahead of the grasp site): the least-bad ones, within 2 mm of the best
        # worst clearance, marked ``feasible = 0`` so that an episode reports it.
        def worst(c: GraspCandidate) -> float:
            f = c.features
            return min(
                f["object_clearance"] - cfg.min_object_clearance,
                f["table_clearance"] - cfg.min_table_clearance,
            )

        best = max(worst(c) for c in rejected)
        out = [c for c in rejected if worst(c) >= best - 0.002]
        logger.warning(
            "no grasp candidate keeps the open hand %.1f mm from the object and %.1f mm above "
            "the table; using the %d least-bad (worst margin %.1f mm)",
            cfg.min_object_clearance * 1e3, cfg.min_table_clearance * 1e3, len(out), best * 1e3,
        )  # fmt: skip
    return rank_candidates(out)


#: The precision grip's rotations searched: approach elevations (rad above the horizontal) ...
PRECISION_ELEVATIONS = tuple(float(e) for e in np.linspace(0.3, math.pi / 2, 14))
#: ... and bearings and rolls, each this many evenly over the full circle (10 degrees apart).
PRECISION_TURNS = 36
#: Largest vertical component of the unit line from the thumb tip to the index tip: the two
#: tips close at one height, low on the object (at most about 9 degrees off level).
PRECISION_LEVEL = 0.15
#: Least alignment (|cos|) of that line with the footprint's narrow horizontal axis: the tips
#: close across the object's narrow side.
PRECISION_ACROSS = 0.85


def footprint_axes(obj: ObjectGeometry) -> tuple[NDArray[np.float64], float]:
    """The footprint's narrow horizontal axis (unit, object frame) and the object's width
    along it (m, the extent of its visual surface points), from the principal axes of the
    support polygon's points (a round footprint gives either axis)."""
    footprint = obj.footprint
    if len(footprint) < 3:
        footprint = obj.surface_points[:, :2]
    _, vectors = np.linalg.eigh(np.cov((footprint - footprint.mean(axis=0)).T))
    narrow = np.array([vectors[0, 0], vectors[1, 0], 0.0])
    along = obj.surface_points @ narrow
    return narrow, float(along.max() - along.min())


def synthesize_precision_grasps(
    obj: ObjectGeometry,
    hand: HandGeometry,
    config: GraspConfig | None = None,
    *,
    aims: Sequence[float] = (0.5,),
    table_height: float = 0.0,
    pregrasp_distance: float = 0.08,
) -> list[GraspCandidate]:
    """Every feasible candidate of a precision grip on a low or small object, best first.

    ``hand`` is the hand pre-shaped for the grip (its thumb and index tips part-way to the
    pinch, its sweep the pinch's closing from there). Each candidate puts the midpoint between
    the two tips on the object's vertical axis at one of ``aims`` of its height, with the line
    between the tips level (:data:`PRECISION_LEVEL`) and across the footprint's narrow axis
    (:data:`PRECISION_ACROSS`), over :data:`PRECISION_ELEVATIONS` and :data:`PRECISION_TURNS`
    bearings and rolls: the tips then close on the object's sides near its middle, where a
    power grasp's fingers (the Mia's thumb stands 82 mm ahead of its grasp site when open) pass
    over an object less than about 4 cm tall. The clearances of the straight final segment,
    the dense swept check and the width against the pre-shaped tips' gap are
    :func:`synthesize_grasps`' (``config``'s thresholds); a candidate both of whose digits do
    not reach the object in the sweep is dropped. Scored with ``config``'s weights (all
    ``0.0`` with ``weights=()``: the start's bearing and the choice noise pick among them).

    Returns:
        The candidates (empty when no pose keeps the hand clear: the object is too wide for
        the pre-shaped tips, or too low for them above the table).
    """
    cfg = GraspConfig() if config is None else config
    for aim in aims:
        check_range("precision aim", aim, 0.0, 1.0)
    low, high = obj.bounds[:, 2]
    centre = obj.bounds[:, :2].mean(axis=0)
    narrow, _ = footprint_axes(obj)
    midpoint = 0.5 * (hand.thumb_tip + hand.finger_tip)
    line = hand.closing_axis
    points = hand.subsampled(cfg.path_points)
    dense = hand.points if cfg.dense_path else None
    fingers = points[:, 2] > hand.palm_depth
    turns = np.arange(PRECISION_TURNS) * (2.0 * math.pi / PRECISION_TURNS)
    out: list[GraspCandidate] = []
    rotations = []
    for elevation in PRECISION_ELEVATIONS:
        for azimuth in turns:
            for roll in turns - math.pi:
                rotation = grasp_rotation(float(azimuth), elevation, float(roll))
                across = rotation @ line
                if abs(across[2]) <= PRECISION_LEVEL and abs(across @ narrow) >= PRECISION_ACROSS:
                    rotations.append((float(azimuth), elevation, float(roll), rotation))
    for aim in aims:
        target = np.array([centre[0], centre[1], low + aim * (high - low)])
        for azimuth, elevation, roll, rotation in rotations:
            goal = target - rotation @ midpoint
            # Cheapest first: the pre-shaped hand at the goal above the table.
            if float((points @ rotation.T)[:, 2].min() + goal[2]) - table_height < (
                cfg.min_table_clearance
            ):
                continue
            c = _candidate(
                obj, hand, cfg, points, dense, fingers, line, table_height,
                pregrasp_distance, float(azimuth), elevation, aim, float(roll), rotation,
                goal, target, 0.0, 0.0, False,
            )  # fmt: skip
            if c is None or not c.features["feasible"]:
                continue
            if max(c.features["thumb_reach"], c.features["finger_reach"]) >= SWEEP_NEVER:
                continue
            c.features["precision"] = 1.0
            out.append(c)
    return rank_candidates(out)


def rank_candidates(candidates: Sequence[GraspCandidate]) -> list[GraspCandidate]:
    """``candidates`` best first: by score, ties by their parameters (the same order whatever
    order they come in, e.g. read back from a cache)."""
    return sorted(
        candidates,
        key=lambda c: (
            -c.score, c.azimuth, c.elevation, c.aim_fraction, c.features.get("standoff", 0.0),
            c.roll, c.features.get("lateral_shift", 0.0),
        ),
    )  # fmt: skip


def rescored(candidates: Sequence[GraspCandidate], config: GraspConfig) -> list[GraspCandidate]:
    """``candidates`` scored with ``config``'s weights and ranked (:func:`rank_candidates`):
    their features do not depend on the weights, so a cache of them serves every score."""
    return rank_candidates(
        [dataclasses.replace(c, score=_score(c.features, config)) for c in candidates]
    )


def _candidate(
    obj: ObjectGeometry,
    hand: HandGeometry,
    cfg: GraspConfig,
    points: NDArray[np.float64],
    dense: NDArray[np.float64] | None,
    fingers: NDArray[np.bool_],
    closing: NDArray[np.float64],
    table_height: float,
    pregrasp_distance: float,
    azimuth: float,
    elevation: float,
    aim: float,
    roll: float,
    rotation: NDArray[np.float64],
    goal: NDArray[np.float64],
    surface: NDArray[np.float64],
    standoff: float,
    shift: float,
    keep: bool,
) -> GraspCandidate | None:
    """One candidate, its clearances checked along the straight final segment and scored;
    ``None`` for one that fails a clearance, unless ``keep`` (then it is scored and marked
    infeasible). ``dense`` (every hand point, grasp frame; ``None`` without
    ``GraspConfig.dense_path``) is swept continuously along the segment once the subsample's
    sampled check has passed. The checks run cheapest first: about 19 of 20 candidates fail
    one, and the features (the width, the closing sweep) cost more than the checks."""
    segment = _segment_points(points, rotation, goal, pregrasp_distance)
    min_table = float(segment[..., 2].min()) - table_height
    if len(hand.closing_points):
        closing_low = float((hand.closing_points @ rotation.T)[:, 2].min()) + goal[2]
        min_table = min(min_table, closing_low - table_height)
    if not keep and min_table < cfg.min_table_clearance:
        return None
    object_clear = obj.clearance(segment, cap=cfg.finger_clearance_cap)
    min_object = float(object_clear.min())
    if not keep and min_object < cfg.min_object_clearance:
        return None
    swept_clear = True
    if dense is not None:
        # Every point of the open hand, moved continuously from the pre-grasp pose to the goal
        # (the subsample's 4 poses leave 1-2 cm between the thumb's points and 2.7 cm of travel
        # between poses: a mug's handle fits in the gaps).
        z = rotation[:, 2]
        at_goal = dense @ rotation.T + goal
        start = at_goal - pregrasp_distance * z
        lowest = min(float(at_goal[:, 2].min()), float(start[:, 2].min())) - table_height
        min_table = min(min_table, lowest)
        if not keep and min_table < cfg.min_table_clearance:
            return None
        swept_clear = not bool(
            obj.swept_hits(start, z, pregrasp_distance, cfg.min_object_clearance).any()
        )
        if not keep and not swept_clear:
            return None
    features = _features(
        obj, hand, rotation, goal, surface, object_clear[-1], fingers, closing,
        obj.surface_points, table_height,
    )  # fmt: skip
    feasible = (
        min_object >= cfg.min_object_clearance
        and min_table >= cfg.min_table_clearance
        and features["width_fraction"] <= 1.0
        and swept_clear
    )
    features.update(
        roll_cos=math.cos(roll),
        roll_sin_abs=abs(math.sin(roll)),
        elevation_x_roll_sin=math.sin(elevation) * abs(math.sin(roll)),
        elevation_x_roll_cos=math.sin(elevation) * math.cos(roll),
        object_clearance=min_object,
        table_clearance=min(min_table, _TABLE_CLEARANCE_CAP),
        aim_fraction=float(aim),
        standoff=float(standoff),
        lateral_shift=float(shift),
        feasible=float(feasible),
    )
    return GraspCandidate(
        pose=Pose(goal, matrix_to_quat(rotation)),
        azimuth=azimuth,
        elevation=float(elevation),
        roll=float(roll),
        aim_fraction=float(aim),
        features=features,
        score=_score(features, cfg),
    )


def _features(
    obj: ObjectGeometry,
    hand: HandGeometry,
    rotation: NDArray[np.float64],
    goal: NDArray[np.float64],
    surface: NDArray[np.float64],
    goal_clearance: NDArray[np.float64],
    fingers: NDArray[np.bool_],
    closing: NDArray[np.float64],
    surface_points: NDArray[np.float64],
    table_height: float,
) -> dict[str, float]:
    z = rotation[:, 2]
    bottom, top = (float(v) for v in obj.bounds[:, 2])
    thumb = rotation @ hand.thumb_tip + goal
    finger = rotation @ hand.finger_tip + goal
    # Two horizontal pushes can tip the object: the palm's, at the surface point, with the
    # approach's horizontal part; and the closing thumb's and fingers', at the height between
    # their tips (a top grasp closes near the top). Each tips the object before it slides when
    # h mu / r > 1, r the base's reach from the centre of mass in that direction (the least
    # over the base for the closing, whose net direction depends on which digit touches first).
    horizontal = np.array([z[0], z[1], 0.0])
    push = float(np.linalg.norm(horizontal))
    lever_push = float(surface[2]) - table_height
    lever_close = float(np.clip(0.5 * (thumb[2] + finger[2]), bottom, top)) - table_height
    tipping = lever_close / obj.least_base_radius
    if push > 1e-6:
        along = max(obj.base_radius(horizontal / push), 1e-3)
        tipping = max(tipping, push * lever_push / along)
    tipping *= obj.friction
    # Width across the closing direction: the extent along it of the object's surface within
    # 3 cm of the line from the thumb tip to the fingertip: what they close on (a bowl's rim
    # wall, not its diameter).
    local = (surface_points - goal) @ rotation
    along_line = (local - hand.thumb_tip) @ closing
    span = float(np.linalg.norm(hand.finger_tip - hand.thumb_tip))
    off_line = np.linalg.norm(
        local - hand.thumb_tip - along_line[:, None] * closing[None, :], axis=1
    )
    between = (along_line >= -0.01) & (along_line <= span + 0.01) & (off_line <= 0.03)
    spread = along_line[between] if np.any(between) else np.zeros(1)
    width = float(spread.max() - spread.min())
    finger_clear = goal_clearance[fingers]
    closing_world = rotation @ closing
    if hand.sweep is None:
        thumb_reach = finger_reach = SWEEP_NEVER
    else:
        thumb_reach, finger_reach = hand.sweep.first_contacts(obj, rotation, goal)
    return {
        "elevation_sin": float(-z[2]),
        "closing_vertical": abs(float(closing_world[2])),
        "thumb_below": float(goal[2] - thumb[2]),
        "tipping_ratio": tipping,
        "width": width,
        "width_fraction": width / hand.aperture,
        "thumb_over_top": max(float(thumb[2]) - top, 0.0),
        "finger_clearance": float(finger_clear.min()) if finger_clear.size else 0.0,
        "thumb_reach": thumb_reach,
        "finger_reach": finger_reach,
        # The closure over which the fingers press on the object before the thumb meets it:
        # they push it away from the thumb for that long (a top grasp of a pebble, a bowl's
        # rim met by the index alone).
        "unopposed_closure": max(thumb_reach - finger_reach, 0.0),
    }


def _score(features: dict[str, float], cfg: GraspConfig) -> float:
    return float(sum(weight * features[name] for name, weight in cfg.weights))


def path_clearance(
    trajectory: Trajectory,
    hand_points: NDArray[np.float64],
    obj: ObjectGeometry,
    *,
    until: float,
    cap: float = 0.05,
) -> tuple[float, float]:
    """The least clearance (m) of the hand points from the object, and their lowest height, over
    the trajectory's samples up to time ``until`` (s).

    Args:
        trajectory: the hand-root trajectory (object frame).
        hand_points: points on the open hand in the hand-root frame (m).
        obj: the object.
        until: last time (s) checked, e.g. the goal event.
        cap: clearances above this (m) are reported as ``cap`` (:meth:`ObjectGeometry.clearance`).

    Returns:
        ``(object clearance, lowest point z)`` in m.
    """
    points = as_array("hand points", hand_points, (None, 3))
    hand = HandPoints.of(points, max(len(points), 1))
    # Any trajectory's quaternions may be 1e-9 off unit (Trajectory's tolerance): normalised.
    rotations = quat_to_matrix(trajectory.quaternions)
    return _path_clearance(trajectory, hand, obj, _BoundingSphere.of(obj), until, cap, rotations)


@dataclass(frozen=True, eq=False)
class HandPoints:
    """The open hand's points (hand-root frame, m) prepared for the path checks of
    :func:`sample_grasp_trajectory`: the even subsample of at most ``limit`` of them and its
    bounding sphere. Made once per hand (``HandPoints.of(points, GraspConfig().path_points)``)
    instead of on every sampled reach: 19 us a reach (measured, 3000 points).

    Attributes:
        points: the subsample, ``(n, 3)``.
        centre: its bounding sphere's centre (the points' mean).
        radius: its bounding sphere's radius (m).
        source: every point, ``(N, 3)`` (to subsample again for another ``limit``, and the
            dense check of ``GraspConfig.dense_path``).
        limit: the most points kept.
        source_centre: the bounding sphere of every point: its centre (their mean) ...
        source_radius: ... and its radius (m).
        source_reach: the largest distance (m) of a point from the root.
    """

    points: NDArray[np.float64]
    centre: NDArray[np.float64]
    radius: float
    source: NDArray[np.float64]
    limit: int
    source_centre: NDArray[np.float64]
    source_radius: float
    source_reach: float

    @classmethod
    def of(cls, points: ArrayLike, limit: int) -> HandPoints:
        """Subsample ``points`` (``(N, 3)``) to at most ``limit`` and bound them.

        Raises:
            ConfigError: not an ``(N, 3)`` array of finite values, or ``limit < 1``.
        """
        source = as_array("hand points", points, (None, 3))
        check_range("hand point limit", limit, 1, 10_000_000)
        source.flags.writeable = False
        subsample = _even_subsample(source, int(limit))
        centre = subsample.mean(axis=0)
        radius = float(np.linalg.norm(subsample - centre, axis=1).max())
        source_centre = source.mean(axis=0)
        source_radius = float(np.linalg.norm(source - source_centre, axis=1).max())
        reach = float(np.linalg.norm(source, axis=1).max())
        return cls(
            subsample, centre, radius, source, int(limit), source_centre, source_radius, reach
        )


@dataclass(frozen=True, eq=False)
class _BoundingSphere:
    """The sphere around an object's bounding box: its centre and half its diagonal (m)."""

    middle: NDArray[np.float64]
    half: float

    @classmethod
    def of(cls, obj: ObjectGeometry) -> _BoundingSphere:
        """The object's sphere, computed once per object (trimesh checks its cache of the
        hull's bounds on every access: 7 us a reach with the sphere's arithmetic)."""
        cached = _SPHERES.get(obj)
        if cached is None:
            box = obj.bounds
            cached = cls(box.mean(axis=0), 0.5 * float(np.linalg.norm(box[1] - box[0])))
            _SPHERES[obj] = cached
        return cached


#: Bounding spheres per object geometry (frozen, compared by identity), dropped with it.
_SPHERES: weakref.WeakKeyDictionary[ObjectGeometry, _BoundingSphere] = weakref.WeakKeyDictionary()


def _path_clearance(
    trajectory: Trajectory,
    hand: HandPoints,
    obj: ObjectGeometry,
    sphere: _BoundingSphere,
    until: float,
    cap: float,
    rotations: NDArray[np.float64] | None = None,
) -> tuple[float, float]:
    """:func:`path_clearance` with the hand's and the object's bounding spheres precomputed
    (once per sampled reach instead of once per path) and, unless ``rotations`` (one per
    sample) are given, the rotations converted without scipy (:func:`~prosthesis_grasp.
    transforms.unit_quat_to_matrix`, for the sampler's own quaternions, unit to rounding)."""
    times = trajectory.times
    keep = times <= until + 1e-9
    if rotations is None:
        rotations = unit_quat_to_matrix(trajectory.quaternions[keep])
    else:
        rotations = rotations[keep]
    positions = trajectory.positions[keep]
    world = rotations @ hand.points.T + positions[:, :, None]  # (n, 3, points)
    lowest = float(world[:, 2, :].min())
    # Only poses whose hand's bounding sphere comes within ``cap`` of the object's can come
    # closer than ``cap``: most of a reach is far from the object.
    distance = np.linalg.norm(rotations @ hand.centre + positions - sphere.middle, axis=1)
    near = distance <= hand.radius + sphere.half + cap
    if not np.any(near):
        return float(cap), lowest
    points = world[near].transpose(0, 2, 1)
    return float(obj.clearance(points, cap=cap).min()), lowest


#: Most travel (m) of any hand point between two poses of the dense check of a sampled path:
#: less than the Mia thumb's thickness (about 15 mm) and a mug handle's (8-10 mm). Between two
#: samples the hand is placed as many times as that needs, linearly in position and
#: normalised-linearly in orientation as the env's mocap moves between them (in the last
#: 0.25 s before the pre-grasp pose a hand point travels 8 mm per 50 ms sample in the median,
#: up to 39 mm: 40 reaches to mug_00, v2_sweep).
_DENSE_STEP = 0.005
#: How long (s) before the pre-grasp pose the dense check of a sampled path begins: the thumb
#: contacts the subsample missed (v2_sweep, close-at-goal on the seen mugs) began 0.2-0.65 s
#: before the goal, the last 0.5 s being the straight segment (checked with the candidates), so
#: up to 0.15 s before the pre-grasp; 0.25 s keeps a margin. Earlier, the hand is far from the
#: object (its bounding sphere test of the subsample's check passes nearly always there).
_DENSE_WINDOW = 0.25


def _dense_path_hits(
    trajectory: Trajectory,
    hand: HandPoints,
    obj: ObjectGeometry,
    sphere: _BoundingSphere,
    until: float,
    margin: float,
) -> bool:
    """Whether any of the hand's points (``hand.source``) comes within ``margin`` (m) of the
    object over the last :data:`_DENSE_WINDOW` s of the trajectory before ``until`` (s, the
    pre-grasp pose, whose straight segment the candidates' check covers), at the samples and
    between them every :data:`_DENSE_STEP` of travel, looked up in the object's voxel grid
    grown by ``margin`` (:meth:`ObjectGeometry.near`: the planes' test of :meth:`~
    ObjectGeometry.clearance` took 10-20 ms a reach on a mug's 25 pieces). Only poses whose
    hand's bounding sphere comes within ``margin`` of the object's are placed."""
    times = trajectory.times
    keep = np.flatnonzero((times <= until + 1e-9) & (times >= until - _DENSE_WINDOW - 1e-9))
    if len(keep) < 2:
        return False
    positions = trajectory.positions[keep]
    quats = trajectory.quaternions[keep]
    q0, p0 = quats[:-1], positions[:-1]
    dot = np.einsum("ij,ij->i", q0, quats[1:])
    q1 = np.where((dot < 0.0)[:, None], -quats[1:], quats[1:])
    dq, dp = q1 - q0, positions[1:] - p0
    # A point r from the root travels at most |dp| + angle * r between two samples.
    angle = 2.0 * np.arccos(np.clip(np.abs(dot), 0.0, 1.0))
    travel = np.linalg.norm(dp, axis=1) + angle * hand.source_reach
    steps = np.maximum(np.ceil(travel / _DENSE_STEP).astype(np.int64), 1)
    # Each interval from its first sample (included) to its last (excluded): the pre-grasp
    # pose itself starts the straight segment.
    interval = np.repeat(np.arange(len(steps)), steps)
    fraction = (np.arange(len(interval)) - np.repeat(np.cumsum(steps) - steps, steps)) / np.repeat(
        steps, steps
    )
    blend = q0[interval] + fraction[:, None] * dq[interval]
    blend /= np.linalg.norm(blend, axis=1, keepdims=True)
    moved = p0[interval] + fraction[:, None] * dp[interval]
    rotations = unit_quat_to_matrix(blend)
    distance = np.linalg.norm(rotations @ hand.source_centre + moved - sphere.middle, axis=1)
    near = distance <= hand.source_radius + sphere.half + margin
    if not np.any(near):
        return False
    # (poses, points, 3), contiguous for the lookup.
    world = np.matmul(hand.source[None], rotations[near].transpose(0, 2, 1)) + moved[near][:, None]
    return bool(obj.near(world, margin).any())


@dataclass(frozen=True, eq=False)
class GraspTrajectory:
    """A sampled grasp approach and what it took.

    Attributes:
        trajectory: the hand-root trajectory (object frame).
        candidate: the grasp it ends in.
        resamples: paths rejected before this one (they came closer to the object than
            ``GraspConfig.path_margin`` or did not meet the trajectory's constraints).
        object_clearance: least clearance (m) of the open hand from the object up to the goal.
        table_clearance: least height (m) of the open hand above the table up to the goal.
    """

    trajectory: Trajectory
    candidate: GraspCandidate
    resamples: int
    object_clearance: float
    table_clearance: float


def sample_grasp_trajectory(
    candidates: GraspSet | Sequence[GraspCandidate],
    obj: ObjectGeometry,
    hand_root_points: HandPoints | NDArray[np.float64],
    config: TrajectoryConfig,
    rng: np.random.Generator | int,
    *,
    grasp: GraspConfig | None = None,
    tool_frame: Pose | None = None,
    table_height: float = 0.0,
) -> GraspTrajectory:
    """Sample a user's reach to one of ``candidates`` (object frame; a :class:`GraspSet` saves
    gathering their arrays on every call, a :class:`HandPoints` subsampling the hand's).

    The start is drawn on the dome around the bounding box's centre (seed 004 5.1.3) and
    oriented by Eq. 5.2; the candidate is the one with the highest ``score - bearing_cost *
    angle + temperature * Gumbel`` (the angle between the start's bearing and the candidate's
    approach, both seen from the object); the path is :func:`~prosthesis_grasp.trajectories.
    plan_trajectory`'s with ``config.pregrasp_distance`` (which must be set). Paths whose open
    hand (``hand_root_points``, hand-root frame; an even subsample of ``grasp.path_points``
    of them) comes closer to the object than ``grasp.path_margin`` before the pre-grasp pose,
    or nearer the table than ``grasp.min_table_clearance``, are resampled with a new start;
    with ``grasp.dense_path`` so are those in which any of the hand's points, at poses between
    the samples too, comes closer to the object than ``grasp.path_margin`` (the straight final
    segment's check is the candidates', made with every point).

    Raises:
        ConfigError: no candidates, or ``config.pregrasp_distance`` is None.
        InfeasibleTrajectoryError: no path passed within ``grasp.max_resamples`` tries.
    """
    cfg = GraspConfig() if grasp is None else grasp
    grasps = candidates if isinstance(candidates, GraspSet) else GraspSet.of(candidates)
    if config.pregrasp_distance is None:
        raise ConfigError(
            "a grasp approach needs TrajectoryConfig.pregrasp_distance (a range in m); got None"
        )
    gen = as_generator(rng)
    frame = Pose() if tool_frame is None else tool_frame
    hand = hand_root_points
    if not isinstance(hand, HandPoints):
        hand = HandPoints.of(hand, cfg.path_points)
    elif hand.limit != cfg.path_points:
        hand = HandPoints.of(hand.source, cfg.path_points)
    sphere = _BoundingSphere.of(obj)
    centre = sphere.middle
    reason = ""
    for attempt in range(cfg.max_resamples):
        p0 = sample_start_positions(centre, config, gen, table_height=table_height, n=1)[0]
        # Eq. 5.2's start orientation in plain floats (67 us -> 2 us, _look_at_one) and its
        # quaternion without scipy (94 us -> 1 us); Pose still checks the result.
        start = Pose(p0, unit_matrix_to_quat(_look_at_one(p0, centre)))
        bearing = (p0 - centre) / np.linalg.norm(p0 - centre)
        angles = np.arccos(np.clip(grasps.bearings @ bearing, -1.0, 1.0))
        noise = gen.gumbel(size=len(grasps.scores)) * cfg.choice_temperature
        utility = grasps.scores - cfg.bearing_cost * angles + noise
        choice = grasps.candidates[int(np.argmax(utility))]
        result = _try_plan(
            start, choice.pose, config, gen, frame, None, table_height, fast_rotations=True
        )
        if isinstance(result, str):
            reason = result
            continue
        pre = float(result.events.get("pregrasp", result.events["goal"]))
        before, lowest_before = _path_clearance(result, hand, obj, sphere, pre, cfg.path_margin)
        if before < cfg.path_margin:
            reason = f"the open hand came {before * 1e3:.1f} mm from the object before pre-grasp"
            continue
        if lowest_before - table_height < cfg.min_table_clearance:
            gap = (lowest_before - table_height) * 1e3
            reason = f"the open hand came {gap:.1f} mm from the table before pre-grasp"
            continue
        if cfg.dense_path and _dense_path_hits(result, hand, obj, sphere, pre, cfg.path_margin):
            reason = (
                f"one of the open hand's points came within {cfg.path_margin * 1e3:.1f} mm of "
                "the object before pre-grasp"
            )
            continue
        # The straight final segment's clearances were checked with the candidate.
        whole = min(before, choice.features["object_clearance"])
        lowest = min(lowest_before, table_height + choice.features["table_clearance"])
        metadata = dict(result.metadata)
        metadata.update(grasp=choice.describe(), table_height=table_height, attempts=attempt + 1)
        trajectory = _with_metadata(result, metadata)
        return GraspTrajectory(
            trajectory=trajectory,
            candidate=choice,
            resamples=attempt,
            object_clearance=whole,
            table_clearance=lowest - table_height,
        )
    raise InfeasibleTrajectoryError(
        f"no grasp approach passed within {cfg.max_resamples} paths; last: {reason}"
    )


def _with_metadata(trajectory: Trajectory, metadata: dict[str, Any]) -> Trajectory:
    """``dataclasses.replace(trajectory, metadata=metadata)`` without checking the arrays
    again (they are the checked, read-only arrays of ``trajectory``: 38 us -> 1 us)."""
    out = copy.copy(trajectory)
    object.__setattr__(out, "metadata", dict(metadata))
    return out
