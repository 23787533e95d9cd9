"""Tests of the grasp synthesis (trajectories.grasps) on hand-made shapes: frames, clearances,
the base's reach, candidates, the two-segment path and its rejection."""

from __future__ import annotations

import itertools
import math
import re

import numpy as np
import pytest
import trimesh

from prosthesis_grasp.errors import ConfigError, UnknownNameError
from prosthesis_grasp.trajectories import (
    InfeasibleTrajectoryError,
    Trajectory,
    TrajectoryConfig,
    plan_trajectory,
)
from prosthesis_grasp.trajectories.grasps import (
    SWEEP_NEVER,
    ClosingSweep,
    GraspConfig,
    GraspSet,
    HandGeometry,
    ObjectGeometry,
    grasp_rotation,
    path_clearance,
    sample_grasp_trajectory,
    synthesize_grasps,
)
from prosthesis_grasp.transforms import Pose, matrix_to_quat


def box_object(size=(0.06, 0.06, 0.12), friction=0.4) -> ObjectGeometry:
    """A box standing on the table, bottom face centre at the origin, one hull piece."""
    mesh = trimesh.creation.box(extents=size)
    mesh.apply_translation([0.0, 0.0, size[2] / 2])
    return ObjectGeometry.from_pieces(
        mesh, [np.asarray(mesh.vertices)], [], friction=friction, com=(0.0, 0.0, size[2] / 2)
    )


def small_hand() -> HandGeometry:
    """A flat 'palm' of points 4 cm square behind the grasp frame's origin and two 'digits'
    ahead of it (thumb at +y, finger at -y), 9 cm apart."""
    grid = np.linspace(-0.02, 0.02, 5)
    palm = np.array([(x, y, -0.01) for x in grid for y in grid])
    thumb, finger = np.array([0.0, 0.045, 0.03]), np.array([0.0, -0.045, 0.03])
    return HandGeometry(
        points=np.vstack([palm, thumb, finger]), thumb_tip=thumb, finger_tip=finger, aperture=0.1
    )


def test_grasp_rotation_is_a_right_handed_frame_whose_x_points_down_at_roll_zero() -> None:
    for azimuth in (0.0, 1.0, -2.5):
        for elevation in (0.0, 0.6, math.pi / 2):
            for roll in (0.0, math.pi / 2, math.pi):
                r = grasp_rotation(azimuth, elevation, roll)
                np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-12)
                assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-12)
                # The approach axis points from the bearing's side into the object, elevation
                # below the horizontal.
                expected_z = -np.array(
                    [
                        math.cos(elevation) * math.cos(azimuth),
                        math.cos(elevation) * math.sin(azimuth),
                        math.sin(elevation),
                    ]
                )
                np.testing.assert_allclose(r[:, 2], expected_z, atol=1e-12)
    side = grasp_rotation(0.3, 0.0, 0.0)
    np.testing.assert_allclose(side[:, 0], [0.0, 0.0, -1.0], atol=1e-12)  # x down: thumb up
    flipped = grasp_rotation(0.3, 0.0, math.pi)
    np.testing.assert_allclose(flipped[:, 0], [0.0, 0.0, 1.0], atol=1e-12)  # thumb down
    top = grasp_rotation(0.0, math.pi / 2, 0.0)
    np.testing.assert_allclose(top[:, 0], [1.0, 0.0, 0.0], atol=1e-12)  # horizontal on top


def test_clearance_is_the_signed_distance_to_a_box_face_and_to_a_sphere() -> None:
    obj = box_object()
    points = np.array(
        [
            [0.05, 0.0, 0.06],  # 2 cm in front of the +x face
            [0.0, 0.0, 0.06],  # the centre: 3 cm deep
            [0.0, 0.0, 0.125],  # 5 mm above the top
            [0.5, 0.0, 0.06],  # far: capped
        ]
    )
    np.testing.assert_allclose(obj.clearance(points, cap=0.05), [0.02, -0.03, 0.005, 0.05])
    mesh = trimesh.creation.icosphere(radius=0.04)
    ball = ObjectGeometry.from_pieces(
        mesh, [], [np.array([0.0, 0.0, 0.04, 0.04])], friction=0.4, com=(0, 0, 0.04)
    )
    np.testing.assert_allclose(ball.clearance(np.array([[0.0, 0.1, 0.04]]), cap=0.1), [0.06])


def test_base_radius_is_the_footprint_reach_from_the_centre_of_mass() -> None:
    obj = box_object(size=(0.06, 0.10, 0.12))
    assert obj.base_radius(np.array([1.0, 0.0, 0.0])) == pytest.approx(0.03)
    assert obj.base_radius(np.array([0.0, 1.0, 0.0])) == pytest.approx(0.05)


def test_candidates_keep_the_hand_clear_and_lie_outside_the_hull() -> None:
    obj = box_object()
    hand = small_hand()
    candidates = synthesize_grasps(obj, hand, GraspConfig(azimuths=4), table_height=0.0)
    assert candidates
    assert all(a.score >= b.score for a, b in itertools.pairwise(candidates))
    for c in candidates:
        assert c.features["feasible"] == 1.0
        assert c.features["object_clearance"] >= 0.001
        # The goal stands surface_offset (5 mm) and its standoff before the hull along the
        # approach axis (on its own line, or the central line's depth when that is nearer).
        on_line = c.pose.pos + (0.005 + c.features["standoff"]) * c.approach
        assert obj.clearance(on_line[None])[0] > -1e-9
        if c.features["lateral_shift"] == 0.0:
            assert abs(obj.clearance(on_line[None])[0]) < 1e-9
        assert obj.clearance(c.pose.pos[None])[0] > 0.0


def test_contains_and_the_voxel_lookup_agree_with_the_clearance_sign() -> None:
    obj = box_object(size=(0.05, 0.08, 0.04))
    rng = np.random.default_rng(3)
    points = rng.uniform([-0.05, -0.06, -0.01], [0.05, 0.06, 0.05], size=(4000, 3))
    clearance = obj.clearance(points, cap=0.05)
    inside = obj.contains(points)
    np.testing.assert_array_equal(inside, clearance < 0.0)
    # The voxel lookup is exact away from the surface (more than a voxel's diagonal).
    far = np.abs(clearance) > 0.0015 * math.sqrt(3)
    np.testing.assert_array_equal(obj.occupied(points)[far], inside[far])
    assert inside.sum() > 100 and (~inside).sum() > 100
    # Points outside the grid are outside the object; the shape of the input is kept.
    assert not obj.occupied(np.array([[1.0, 0.0, 0.0]]))[0]
    assert obj.occupied(points.reshape(40, 100, 3)).shape == (40, 100)


def _pinching_sweep() -> ClosingSweep:
    """A thumb at +y and a finger at -y, 2 cm ahead of the grasp site, each closing from 5 cm
    out to 1 cm out in 8 postures; the finger moves 1 cm further than the thumb by the end."""
    fractions = np.arange(1, 9) / 8
    thumb = np.array([[[0.0, 0.05 - 0.04 * f, 0.02]] for f in fractions])
    finger = np.array([[[0.0, -0.05 + 0.05 * f, 0.02]] for f in fractions])
    return ClosingSweep(fractions, thumb, finger)


def test_the_closing_sweep_finds_the_digit_that_meets_the_object_first() -> None:
    sweep = _pinching_sweep()
    obj = box_object(size=(0.02, 0.02, 0.04))  # y in [-0.01, 0.01], z in [0, 0.04]
    identity = np.eye(3)
    # Centred: the finger (at -0.05 + 0.05 f) enters at f = 0.875 (y = -0.00625), the thumb
    # (0.05 - 0.04 f) only when fully closed (y = 0.01 is the face: it stays outside).
    thumb, finger = sweep.first_contacts(obj, identity, np.zeros(3))
    assert (thumb, finger) == (SWEEP_NEVER, pytest.approx(0.875))
    # The hand moved 3 cm to -y (the object 3 cm towards the thumb): the thumb (now at
    # y = 0.02 - 0.04 f) enters past the face y = 0.01 at f = 0.375 (y = 0.005), the finger
    # never does.
    thumb, finger = sweep.first_contacts(obj, identity, np.array([0.0, -0.03, 0.0]))
    assert thumb == pytest.approx(0.375) and finger == SWEEP_NEVER
    with pytest.raises(ConfigError, match=re.escape("sweep fractions must be increasing")):
        ClosingSweep(np.array([0.5, 0.25]), np.zeros((2, 1, 3)), np.zeros((2, 1, 3)))
    with pytest.raises(ConfigError, match=re.escape("sweep fractions must lie in (0, 1]")):
        ClosingSweep(np.array([0.0, 1.0]), np.zeros((2, 1, 3)), np.zeros((2, 1, 3)))


def test_candidates_score_the_closure_the_fingers_push_alone() -> None:
    """With a sweep, every candidate reports where the thumb and the finger first meet the
    object, and the unopposed closure is the finger's lead over the thumb (0 when the thumb
    is first); shifting the hand away from the thumb brings the thumb's first contact
    forward on a small object."""
    base = small_hand()
    hand = HandGeometry(
        points=base.points,
        thumb_tip=base.thumb_tip,
        finger_tip=base.finger_tip,
        aperture=base.aperture,
        sweep=_pinching_sweep(),
    )
    obj = box_object(size=(0.02, 0.02, 0.1))
    cfg = GraspConfig(azimuths=4, elevations=(0.0,), rolls=(0.0,), lateral_shifts=(0.0, 0.03))
    candidates = synthesize_grasps(obj, hand, cfg)
    for c in candidates:
        f = c.features
        assert f["unopposed_closure"] == pytest.approx(max(f["thumb_reach"] - f["finger_reach"], 0))
    by_shift = {}
    for c in candidates:
        by_shift.setdefault(c.features["lateral_shift"], []).append(c.features["thumb_reach"])
    assert min(by_shift[0.03]) < min(by_shift[0.0])
    with pytest.raises(
        ConfigError, match=re.escape("lateral shift must lie in [0, 0.1] m; got -0.01 m")
    ):
        GraspConfig(lateral_shifts=(-0.01,))
    with pytest.raises(ConfigError, match=re.escape("lateral_shifts must hold at least one")):
        GraspConfig(lateral_shifts=())


def test_fallback_keeps_the_nearest_clear_standoff_and_all_keeps_every_one() -> None:
    obj, hand = box_object(), small_hand()
    base = dict(azimuths=4, elevations=(0.0,), rolls=(0.0,), aim_fractions=(0.5,))
    fallback = synthesize_grasps(obj, hand, GraspConfig(**base))
    every = synthesize_grasps(obj, hand, GraspConfig(**base, standoff_mode="all"))
    # A box 6 cm wide clears the small hand at the nearest standoff from every side.
    assert sorted(c.features["standoff"] for c in fallback) == [0.0] * 4
    assert sorted({c.features["standoff"] for c in every}) == [0.0, 0.015, 0.03]
    assert len(every) == 12
    with pytest.raises(
        UnknownNameError,
        match=re.escape("no standoff_mode 'some'; standoff_modes are: all, fallback"),
    ):
        GraspConfig(standoff_mode="some")


def test_the_sweep_candidate_set_is_the_v2_sweep_approach() -> None:
    from prosthesis_grasp.envs.approach import make_approach
    from prosthesis_grasp.trajectories.grasps import FITTED_WEIGHTS, SWEEP_WEIGHTS

    v2, sweep = make_approach("v2", None, 20.0), make_approach("v2_sweep", None, 20.0)
    assert (v2.name, sweep.name) == ("v2", "v2_sweep")
    assert v2.grasp.weights == FITTED_WEIGHTS and v2.grasp.lateral_shifts == (0.0,)
    assert sweep.grasp.weights == SWEEP_WEIGHTS and sweep.grasp.standoff_mode == "all"
    assert sweep.grasp.lateral_shifts == (0.0, 0.02, 0.04)
    assert v2.grasp.synthesis_key() != sweep.grasp.synthesis_key()


def test_a_tall_thin_box_scores_a_higher_tipping_ratio_at_its_top_than_low() -> None:
    obj = box_object(size=(0.03, 0.03, 0.2))
    cfg = GraspConfig(azimuths=4, elevations=(0.0,), rolls=(0.0,), aim_fractions=(0.4, 0.75))
    by_aim = {c.aim_fraction: c for c in synthesize_grasps(obj, small_hand(), cfg)}
    assert by_aim[0.75].features["tipping_ratio"] > by_aim[0.4].features["tipping_ratio"]
    # The lever is the surface point's height: 0.4 * 0.2 m with mu 0.4 on a 1.5 cm reach.
    assert by_aim[0.4].features["tipping_ratio"] == pytest.approx(0.08 * 0.4 / 0.015, rel=0.3)


def test_a_path_through_the_object_has_negative_clearance() -> None:
    obj = box_object()
    points = small_hand().points
    # The hand root moves straight through the box along x at mid-height.
    times = np.linspace(0.0, 1.0, 21)
    positions = np.stack([np.linspace(-0.3, 0.3, 21), np.zeros(21), np.full(21, 0.06)], axis=1)
    quats = np.tile(matrix_to_quat(np.eye(3)), (21, 1))
    through = Trajectory(
        times=times,
        positions=positions,
        quaternions=quats,
        velocities=np.zeros((21, 3)),
        angular_velocities=np.zeros((21, 3)),
        tool_frame=Pose(),
        events={"goal": 1.0, "end": 1.0},
        metadata={},
    )
    clearance, lowest = path_clearance(through, points, obj, until=1.0)
    assert clearance < -0.02
    assert lowest == pytest.approx(0.05, abs=1e-9)
    passing = Trajectory(
        times=times,
        positions=positions + np.array([0.0, 0.2, 0.0]),
        quaternions=quats,
        velocities=np.zeros((21, 3)),
        angular_velocities=np.zeros((21, 3)),
        tool_frame=Pose(),
        events={"goal": 1.0, "end": 1.0},
        metadata={},
    )
    assert path_clearance(passing, points, obj, until=1.0)[0] > 0.04


def test_sampled_reach_finishes_its_rotation_at_the_pregrasp_and_moves_straight_in() -> None:
    obj = box_object()
    hand = small_hand()
    grasps = GraspSet.of(synthesize_grasps(obj, hand, GraspConfig(azimuths=8)))
    config = TrajectoryConfig(pregrasp_distance=(0.06, 0.08), max_start_polar=1.2)
    first = sample_grasp_trajectory(grasps, obj, hand.points, config, 3)
    again = sample_grasp_trajectory(grasps, obj, hand.points, config, 3)
    np.testing.assert_array_equal(first.trajectory.positions, again.trajectory.positions)
    t = first.trajectory
    assert set(t.events) >= {"pregrasp", "goal"}
    inside = (t.times >= t.events["pregrasp"] - 1e-9) & (t.times <= t.events["goal"] + 1e-9)
    quats = t.quaternions[inside]
    np.testing.assert_allclose(np.abs(quats @ quats[-1]), 1.0, atol=1e-12)  # no rotation
    path = t.positions[inside] - t.positions[inside][-1]
    axis = first.candidate.approach
    lateral = path - (path @ axis)[:, None] * axis
    assert np.abs(lateral).max() < 1e-9  # straight along the approach axis
    distance = float(np.linalg.norm(path[0]))
    assert 0.06 - 1e-9 <= distance <= 0.08 + 1e-9
    assert distance == pytest.approx(t.metadata["pregrasp_distance"])
    assert first.object_clearance >= GraspConfig().path_margin


def test_a_path_closer_than_the_margin_is_resampled_until_the_tries_run_out() -> None:
    obj = box_object()
    hand = small_hand()
    grasps = synthesize_grasps(obj, hand, GraspConfig(azimuths=4))
    config = TrajectoryConfig(pregrasp_distance=(0.06, 0.08), max_start_polar=1.2)
    # A margin of 5 cm: every path ends nearer than that (the pre-grasp pose is 6-8 cm out
    # with the digits 3 cm ahead, then 3.5-5.5 cm from the box, and the margin is checked
    # against the hand's points a further 5 cm ahead), so each of the 3 tries is rejected.
    long_reach = HandGeometry(
        points=np.vstack([hand.points, [0.0, 0.0, 0.08]]),
        thumb_tip=hand.thumb_tip,
        finger_tip=hand.finger_tip,
        aperture=hand.aperture,
    )
    strict = GraspConfig(path_margin=0.05, max_resamples=3)
    with pytest.raises(
        InfeasibleTrajectoryError,
        match=r"no grasp approach passed within 3 paths; last: the open hand came -?[\d.]+ mm "
        r"from the object before pre-grasp",
    ):
        sample_grasp_trajectory(grasps, obj, long_reach.points, config, 0, grasp=strict)


def test_bad_grasp_inputs_say_what_is_accepted() -> None:
    with pytest.raises(ConfigError, match=re.escape("azimuths must be an integer count; got 2.5")):
        GraspConfig(azimuths=2.5)  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=re.escape("rolls must hold at least one value")):
        GraspConfig(rolls=())
    with pytest.raises(ConfigError, match="elevation"):
        GraspConfig(elevations=(2.0,))
    with pytest.raises(ConfigError, match=re.escape("a grasp set needs at least one grasp")):
        GraspSet.of([])
    obj, hand = box_object(), small_hand()
    grasps = synthesize_grasps(obj, hand, GraspConfig(azimuths=4))
    with pytest.raises(ConfigError, match=re.escape("needs TrajectoryConfig.pregrasp_distance")):
        sample_grasp_trajectory(grasps, obj, hand.points, TrajectoryConfig(), 0)
    with pytest.raises(ConfigError, match=re.escape("pregrasp_distance minimum")):
        TrajectoryConfig(pregrasp_distance=(-0.1, 0.05))


def test_plan_trajectory_without_a_pregrasp_is_one_segment_as_before() -> None:
    side = matrix_to_quat(grasp_rotation(0.0, 0.0, 0.0))  # approach along -x
    start, goal = Pose((0.3, 0.0, 0.3)), Pose((0.0, 0.0, 0.05), side)
    one = plan_trajectory(start, goal, TrajectoryConfig(), 4)
    assert "pregrasp" not in one.events
    assert "pregrasp_distance" not in one.metadata
    two = plan_trajectory(start, goal, TrajectoryConfig(pregrasp_distance=(0.07, 0.07)), 4)
    assert two.events["goal"] - two.events["pregrasp"] == pytest.approx(0.5)
    np.testing.assert_allclose(
        two.positions[two.times <= two.events["goal"] + 1e-9][-1],
        one.positions[one.times <= one.events["goal"] + 1e-9][-1],
        atol=1e-12,
    )
