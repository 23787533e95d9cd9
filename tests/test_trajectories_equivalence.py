"""The reset speed-up computes what the code computed before it (issue 16: cached v2 reset
under 5 ms, same trajectories): golden values written by the earlier code
(``tests/data/make_sampler_golden.py``) and the fast rotation helpers against the checked,
scipy-based ones they stand in for."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from _sampler_golden import golden

from prosthesis_grasp.trajectories import plan_trajectory
from prosthesis_grasp.trajectories.generate import _try_plan
from prosthesis_grasp.trajectories.grasps import HandPoints, sample_grasp_trajectory
from prosthesis_grasp.trajectories.poses import _look_at_one, look_at_rotation
from prosthesis_grasp.transforms import (
    Pose,
    matrix_to_quat,
    quat_multiply,
    quat_normalize,
    quat_to_matrix,
    quat_to_scipy,
    unit_matrix_to_quat,
    unit_quat_multiply,
    unit_quat_slerp,
    unit_quat_to_matrix,
)

DATA = Path(__file__).parent / "data"
#: Largest difference allowed from the earlier code's values (m, rad, s, and per unit).
TOL = 1e-12


@pytest.fixture(scope="module")
def reference() -> dict[str, np.ndarray]:
    with np.load(DATA / "sampler_golden.npz") as data:
        return {k: data[k] for k in data.files}


def _assert_close(trajectory, reference: dict[str, np.ndarray], prefix: str) -> None:
    for name in golden.ARRAYS:
        got, want = np.asarray(getattr(trajectory, name)), reference[f"{prefix}_{name}"]
        assert got.shape == want.shape, f"{prefix} {name}: {got.shape} vs {want.shape}"
        np.testing.assert_allclose(got, want, rtol=0.0, atol=TOL, err_msg=f"{prefix} {name}")


@pytest.mark.parametrize("seed", golden.V2_SEEDS)
def test_v2_reach_is_the_earlier_codes_reach(seed: int, reference) -> None:
    obj, points, grasps, config, frame, grasp = golden.inputs()
    result = sample_grasp_trajectory(
        grasps, obj, points, config, seed, grasp=grasp, tool_frame=frame, table_height=-0.0005
    )
    _assert_close(result.trajectory, reference, f"v2_{seed}")
    choice, resamples, object_clearance, table_clearance = reference[f"v2_{seed}_facts"]
    assert grasps.candidates.index(result.candidate) == int(choice)
    assert result.resamples == int(resamples)
    assert result.object_clearance == pytest.approx(object_clearance, abs=TOL)
    assert result.table_clearance == pytest.approx(table_clearance, abs=TOL)
    # A prepared HandPoints gives the same reach as the raw points, bit for bit.
    prepared = HandPoints.of(points, 160)
    again = sample_grasp_trajectory(
        grasps, obj, prepared, config, seed, grasp=grasp, tool_frame=frame, table_height=-0.0005
    )
    assert again.trajectory.equals(result.trajectory)


def test_the_golden_file_exercises_the_resampling() -> None:
    with np.load(DATA / "sampler_golden.npz") as data:
        resamples = [int(data[f"v2_{s}_facts"][1]) for s in golden.V2_SEEDS]
    assert max(resamples) > 0 and min(resamples) == 0


@pytest.mark.parametrize("seed", golden.PLAN_SEEDS)
def test_planned_trajectory_is_the_earlier_codes(seed: int, reference) -> None:
    _, _, _, config, frame, _ = golden.inputs()
    start = Pose((0.3, -0.1, 0.35), matrix_to_quat(golden.grasp_rotation(-0.3, 0.9, 0.4)))
    goal = Pose((0.02, 0.0, 0.06), matrix_to_quat(golden.grasp_rotation(1.1, 0.2, -1.3)))
    cfg = config if seed % 2 else dataclasses.replace(config, pregrasp_distance=None)
    t = plan_trajectory(start, goal, cfg, seed, tool_frame=frame, table_height=-0.0005)
    _assert_close(t, reference, f"plan_{seed}")


def test_fast_rotations_plan_the_same_trajectory_to_rounding() -> None:
    """_try_plan's scipy-free rotations (the v2 sampler's) against its scipy path (seed 004's),
    over random starts, goals and tool frames: the same draws, the same rejections."""
    _, _, _, config, _, _ = golden.inputs()
    rng = np.random.default_rng(20261218)
    planned = 0
    for _ in range(150):
        start = Pose(
            rng.uniform(-0.3, 0.3, 3) + np.array([0.0, 0.0, 0.4]),
            quat_normalize(rng.normal(size=4)),
        )
        goal = Pose(
            rng.uniform(-0.05, 0.05, 3) + np.array([0.0, 0.0, 0.08]),
            quat_normalize(rng.normal(size=4)),
        )
        frame = Pose(rng.normal(0.0, 0.05, 3), quat_normalize(rng.normal(size=4)))
        seed = int(rng.integers(1 << 30))
        slow = _try_plan(start, goal, config, np.random.default_rng(seed), frame, None, 0.0)
        fast = _try_plan(
            start, goal, config, np.random.default_rng(seed), frame, None, 0.0,
            fast_rotations=True,
        )  # fmt: skip
        assert type(slow) is type(fast)
        if isinstance(slow, str):
            assert slow == fast
            continue
        planned += 1
        for name in golden.ARRAYS:
            np.testing.assert_allclose(
                getattr(fast, name), getattr(slow, name), rtol=0.0, atol=TOL, err_msg=name
            )
        assert fast.events == slow.events
    assert planned > 100


def test_unit_helpers_match_the_checked_transforms() -> None:
    rng = np.random.default_rng(7)
    quats = quat_normalize(rng.normal(size=(500, 4)))
    np.testing.assert_allclose(unit_quat_to_matrix(quats), quat_to_matrix(quats), atol=1e-15)
    for q in quats[:50]:
        np.testing.assert_array_equal(unit_quat_to_matrix(q), unit_quat_to_matrix(q[None])[0])
        m = quat_to_matrix(q)
        np.testing.assert_allclose(unit_matrix_to_quat(m), matrix_to_quat(m), atol=1e-15)
    # The product is quat_multiply's, bit for bit (the env relies on it for seed 004).
    np.testing.assert_array_equal(
        unit_quat_multiply(quats, quats[::-1]), quat_multiply(quats, quats[::-1])
    )
    np.testing.assert_allclose(
        unit_quat_multiply(quats[0], quats[1]), quat_multiply(quats[0], quats[1]), atol=1e-15
    )
    # Near the branch of matrix_to_quat on the diagonal, at half turns and at no turn.
    for rotation in (np.eye(3), np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0])):
        np.testing.assert_allclose(unit_matrix_to_quat(rotation), matrix_to_quat(rotation))


def test_unit_slerp_matches_scipys() -> None:
    from scipy.spatial.transform import Slerp

    rng = np.random.default_rng(8)
    fractions = np.concatenate([[0.0, 1.0], rng.uniform(size=40)])
    for k in range(200):
        q0 = quat_normalize(rng.normal(size=4))
        # Large turns, small ones (1e-7 rad) and none at all.
        q1 = (
            quat_normalize(rng.normal(size=4))
            if k % 3
            else quat_multiply(q0, quat_normalize([1.0, 1e-7 * (k % 2), 0.0, 0.0]))
        )
        keys = quat_to_scipy(np.stack([q0, q1]))
        want = quat_normalize(Slerp([0.0, 1.0], keys)(fractions).as_quat()[:, [3, 0, 1, 2]])
        got, rotvec = unit_quat_slerp(q0, q1, fractions)
        np.testing.assert_allclose(got, want, atol=1e-14)
        np.testing.assert_allclose(rotvec, (keys[1] * keys[0].inv()).as_rotvec(), atol=1e-14)


def test_look_at_in_floats_is_look_at_rotation() -> None:
    rng = np.random.default_rng(9)
    target = np.array([0.01, -0.02, 0.06])
    starts = [target + rng.normal(size=3) for _ in range(200)]
    above = np.array([0.0, 0.0, 0.4])
    starts += [target + above, target + above + np.array([1e-8, 0.0, 0.0])]  # straight above
    for p in starts:
        np.testing.assert_allclose(_look_at_one(p, target), look_at_rotation(p, target), atol=1e-15)
    assert math.isclose(np.linalg.det(_look_at_one(starts[0], target)), 1.0, abs_tol=1e-12)
