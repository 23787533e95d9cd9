"""Tests of the dense path check (``GraspConfig.dense_path``): every hand point swept along the
straight final segment when candidates are made, and every hand point at poses between the
samples of a reach's last part before the pre-grasp pose, where the even subsample's check
lets a thin digit through (issue 16: v2_sweep's thumb met the mugs before the goal)."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest
import trimesh
from _sampler_golden import golden

from prosthesis_grasp.trajectories import Trajectory
from prosthesis_grasp.trajectories.grasps import (
    GraspConfig,
    HandGeometry,
    HandPoints,
    ObjectGeometry,
    _BoundingSphere,
    _dense_path_hits,
    _path_clearance,
    grasp_rotation,
    sample_grasp_trajectory,
    synthesize_grasps,
)
from prosthesis_grasp.transforms import Pose, matrix_to_quat, quat_to_matrix


def _box_mesh(size, centre) -> trimesh.Trimesh:
    mesh = trimesh.creation.box(extents=size)
    mesh.apply_translation(centre)
    return mesh


def _with_pieces(extra: list[np.ndarray], spheres=()) -> ObjectGeometry:
    """A 6 x 6 x 12 cm box standing on the table (its visual mesh: the rays meet its hull) with
    further collision pieces (a handle) that are not part of the visual mesh."""
    box = _box_mesh((0.06, 0.06, 0.12), (0.0, 0.0, 0.06))
    return ObjectGeometry.from_pieces(
        box,
        [np.asarray(box.vertices), *extra],
        list(spheres),
        friction=0.4,
        com=(0.0, 0.0, 0.06),
    )


def test_swept_hits_is_a_fine_sampling_of_each_points_travel() -> None:
    ball = trimesh.creation.icosphere(subdivisions=1, radius=0.03)
    ball.apply_translation([0.05, 0.0, 0.08])
    obj = _with_pieces([np.asarray(ball.vertices)], spheres=[np.array([-0.04, 0.0, 0.03, 0.015])])
    rng = np.random.default_rng(0)
    starts = rng.uniform(-0.12, 0.15, (600, 3))
    direction = rng.normal(size=3)
    direction /= np.linalg.norm(direction)
    length, margin = 0.08, 0.002
    hits = obj.swept_hits(starts, direction, length, margin)
    travel = np.linspace(0.0, length, 1601)
    sampled = starts[:, None] + travel[None, :, None] * direction
    expected = (obj.clearance(sampled, cap=0.05) < margin).any(axis=1)
    np.testing.assert_array_equal(hits, expected)
    assert 20 < hits.sum() < len(hits) - 20
    # An axis-parallel travel (planes parallel to it) and a zero-length one.
    along_x = np.array([1.0, 0.0, 0.0])
    inside_line = np.array([[-0.2, 0.0, 0.06], [-0.2, 0.05, 0.06]])
    np.testing.assert_array_equal(obj.swept_hits(inside_line, along_x, 0.4, 0.0), [True, False])
    np.testing.assert_array_equal(obj.swept_hits(inside_line, along_x, 0.0, 0.0), [False, False])


def test_near_holds_the_points_within_the_margin_to_a_voxel() -> None:
    obj = _with_pieces([])
    rng = np.random.default_rng(1)
    points = rng.uniform([-0.05, -0.05, -0.02], [0.05, 0.05, 0.14], size=(20000, 3))
    clearance = obj.clearance(points, cap=0.05)
    margin, slack = 0.002, 0.0015 * math.sqrt(3)  # a voxel's diagonal either way
    near = obj.near(points, margin)
    assert near[clearance < margin - slack].all()
    assert not near[clearance > margin + slack].any()
    assert near.sum() > 1000 and (~near).sum() > 1000
    # Far outside the grid: clipped onto its clear border. The input's shape is kept.
    assert not obj.near(np.array([[1.0, -1.0, 5.0], [-1.0, 0.0, 0.06]]), margin).any()
    assert obj.near(points.reshape(100, 200, 3), margin).shape == (100, 200)


def _thumb_pad_case(
    handle_out: float = 0.04,
) -> tuple[ObjectGeometry, HandGeometry, GraspConfig, np.ndarray]:
    """One candidate: a side grasp of the box from +x at half its height. The hand: a palm
    grid behind the grasp site, the thumb and index tips ahead of it, and one 'thumb pad'
    point 1 cm beside the thumb tip's line that the 8-point subsample leaves out. A thin
    handle (3 mm thick) stands across the pad's line ``handle_out`` (m) before the goal (4 cm:
    between the synthesis' poses at 2.7 and 5.3 cm out), 6 mm or more from every other
    point's line."""
    grid = np.linspace(-0.02, 0.02, 3)
    palm = np.array([(x, y, -0.01) for x in grid for y in grid])
    thumb, finger = np.array([0.0, 0.045, 0.03]), np.array([0.0, -0.045, 0.03])
    pad = np.array([0.01, 0.045, 0.0])
    back = palm - np.array([0.0, 0.0, 0.02])
    points = np.vstack([palm, [thumb, pad, finger], back])
    hand = HandGeometry(points=points, thumb_tip=thumb, finger_tip=finger, aperture=0.1)
    cfg = GraspConfig(
        azimuths=1,
        elevations=(0.0,),
        rolls=(0.0,),
        aim_fractions=(0.5,),
        standoffs=(0.0,),
        path_points=8,
    )
    rotation = grasp_rotation(0.0, 0.0, 0.0)
    goal = np.array([0.03 + 0.005, 0.0, 0.06])  # the +x face, 5 mm off
    pad_line = goal + rotation @ pad - handle_out * rotation[:, 2]
    handle = _box_mesh((0.003, 0.008, 0.008), pad_line)
    obj = _with_pieces([np.asarray(handle.vertices)])
    return obj, hand, cfg, pad


def test_a_thumb_point_between_the_subsample_points_rejects_the_candidate() -> None:
    obj, hand, cfg, pad = _thumb_pad_case()
    # The pad is not in the subsample: the sampled check cannot see it.
    assert not any(np.allclose(p, pad) for p in hand.subsampled(cfg.path_points))
    (sparse,) = synthesize_grasps(obj, hand, cfg)
    assert sparse.features["feasible"] == 1.0
    np.testing.assert_allclose(sparse.pose.pos, [0.035, 0.0, 0.06], atol=1e-9)
    # Dense: the pad sweeps through the handle; the only candidate is kept as the least-bad,
    # marked infeasible.
    (dense,) = synthesize_grasps(obj, hand, dataclasses.replace(cfg, dense_path=True))
    assert dense.features["feasible"] == 0.0
    # Every point at the synthesis' 4 poses would still miss it: the sweep is continuous.
    every = dataclasses.replace(cfg, path_points=len(hand.points))
    assert synthesize_grasps(obj, hand, every)[0].features["feasible"] == 1.0
    # Without the handle the dense check passes the same candidate.
    clear = _with_pieces([])
    (kept,) = synthesize_grasps(clear, hand, dataclasses.replace(cfg, dense_path=True))
    assert kept.features["feasible"] == 1.0
    assert dataclasses.replace(cfg, dense_path=True).synthesis_key() != cfg.synthesis_key()


def _straight(positions: np.ndarray, rotation: np.ndarray, pregrasp: float) -> Trajectory:
    n = len(positions)
    return Trajectory(
        times=np.arange(n) * 0.05,
        positions=positions,
        quaternions=np.tile(matrix_to_quat(rotation), (n, 1)),
        velocities=np.zeros((n, 3)),
        angular_velocities=np.zeros((n, 3)),
        tool_frame=Pose(),
        events={"pregrasp": pregrasp, "goal": (n - 1) * 0.05, "end": (n - 1) * 0.05},
        metadata={},
    )


def test_a_thumb_point_between_samples_before_the_pregrasp_is_caught() -> None:
    """A reach whose pad point crosses a thin handle between two 50 ms samples (2 cm apart)
    just before the pre-grasp pose: the subsample's sampled check passes it, the dense one
    does not; the same crossing more than the dense window before the pre-grasp is not
    looked at (the hand waits there, as no reach does: the window alone differs)."""
    obj, hand, _, pad = _thumb_pad_case(handle_out=0.07)
    points = HandPoints.of(hand.points, 8)
    assert not any(np.allclose(p, pad) for p in points.points)
    # The hand (root = grasp frame) moves along -x, 2 cm per sample; the pad (at the root's
    # x) stands 6 mm before the handle's face at sample 6 and 11 mm past it at sample 7.
    rotation = grasp_rotation(0.0, 0.0, 0.0)
    handle_x = 0.035 + 0.07
    xs = handle_x + 0.0015 + 0.006 + 0.02 * (6.0 - np.arange(8))
    positions = np.stack([xs, np.zeros(8), np.full(8, 0.06)], axis=1)
    trajectory = _straight(positions, rotation, pregrasp=7 * 0.05)
    sphere = _BoundingSphere.of(obj)
    coarse, _ = _path_clearance(trajectory, points, obj, sphere, 7 * 0.05, 0.002)
    assert coarse >= 0.002
    assert _dense_path_hits(trajectory, points, obj, sphere, 7 * 0.05, 0.002)
    waiting = _straight(np.vstack([positions, np.tile(positions[-1], (8, 1))]), rotation, 0.75)
    assert not _dense_path_hits(waiting, points, obj, sphere, 0.75, 0.002)


def _closest_in_window(result, points: np.ndarray, obj: ObjectGeometry, window: float) -> float:
    """The least clearance of every point over the reach's last ``window`` s before the
    pre-grasp pose, at 20 poses per sample interval."""
    t = result.trajectory
    pre = float(t.events["pregrasp"])
    keep = np.flatnonzero((t.times <= pre + 1e-9) & (t.times >= pre - window - 1e-9))
    best = np.inf
    for i, j in itertools.pairwise(keep):
        for f in np.linspace(0.0, 1.0, 20, endpoint=False):
            q = (1 - f) * t.quaternions[i] + f * np.sign(t.quaternions[i] @ t.quaternions[j]) * (
                t.quaternions[j]
            )
            p = (1 - f) * t.positions[i] + f * t.positions[j]
            world = points @ quat_to_matrix(q / np.linalg.norm(q)).T + p
            best = min(best, float(obj.clearance(world, cap=0.05).min()))
    return best


@pytest.mark.parametrize("seed", [1, 6, 10])
def test_sampled_reaches_with_the_dense_check_keep_every_point_clear(seed: int) -> None:
    """The sampler's golden inputs with a coarse 40-point subsample of the 196 hand points and
    a 2 cm margin: on these seeds the subsample's reach brings a left-out point within the
    margin in the last 0.25 s before the pre-grasp; the dense check resamples it, and its
    reach keeps every point clear (to within a voxel's diagonal)."""
    obj, points, grasps, config, frame, grasp = golden.inputs()
    sparse_cfg = dataclasses.replace(grasp, path_points=40)
    dense_cfg = dataclasses.replace(sparse_cfg, dense_path=True)
    kwargs = dict(tool_frame=frame, table_height=-0.0005)
    sparse = sample_grasp_trajectory(grasps, obj, points, config, seed, grasp=sparse_cfg, **kwargs)
    dense = sample_grasp_trajectory(grasps, obj, points, config, seed, grasp=dense_cfg, **kwargs)
    margin, slack = grasp.path_margin, 0.0015 * math.sqrt(3)
    assert _closest_in_window(sparse, points, obj, 0.25) < margin
    assert dense.resamples > sparse.resamples
    assert _closest_in_window(dense, points, obj, 0.25) >= margin - slack
