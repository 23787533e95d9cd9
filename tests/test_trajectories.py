"""Tests of prosthesis_grasp.trajectories: config, Bezier, timing, start/goal poses, sampler."""

from __future__ import annotations

import re

import numpy as np
import pytest
import trimesh
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from prosthesis_grasp.errors import ConfigError, MeshError, UnknownNameError
from prosthesis_grasp.trajectories import (
    CameraView,
    InfeasibleTrajectoryError,
    Trajectory,
    TrajectoryConfig,
    bezier,
    bezier_derivative,
    goal_from_mesh,
    in_field_of_view,
    look_at_rotation,
    plan_trajectory,
    sample_start_positions,
    sample_trajectories,
    sample_trajectory,
)
from prosthesis_grasp.trajectories.bezier import arc_length_table, random_control_points
from prosthesis_grasp.trajectories.poses import object_center, project_onto_plane
from prosthesis_grasp.trajectories.timing import peak_speed, phase, phase_rate
from prosthesis_grasp.transforms import Pose, quat_from_rpy, quat_to_matrix

FAST = settings(max_examples=30, deadline=None)


def cylinder() -> trimesh.Trimesh:
    mesh = trimesh.creation.cylinder(radius=0.033, height=0.12, sections=48)
    mesh.apply_translation([0.0, 0.0, 0.06])
    return mesh


def sphere(radius: float = 0.05) -> trimesh.Trimesh:
    mesh = trimesh.creation.icosphere(subdivisions=4, radius=radius)
    mesh.apply_translation([0.0, 0.0, radius])
    return mesh


# --- config ----------------------------------------------------------------------------------


def test_config_defaults_and_dict_round_trip():
    config = TrajectoryConfig()
    again = TrajectoryConfig.from_dict(config.to_dict())
    assert again == config
    assert config.to_dict()["dome_radius"] == [0.35, 0.55]


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"dome_radius": (0.5, 0.3)}, ConfigError, r"dome_radius must have min <= max"),
        ({"dome_radius": 0.4}, ConfigError, r"dome_radius must be a pair \(min, max\) in m"),
        ({"profile": "linear"}, UnknownNameError, "no profile 'linear'; profiles are: constant"),
        ({"fov_policy": "ignore"}, UnknownNameError, "no fov policy 'ignore'"),
        ({"n_control_range": (2, 1)}, ConfigError, "n_control_range must be integers"),
        ({"n_control_range": (0, 25)}, ConfigError, "gives Bezier order up to 27; max_order"),
        ({"lift_duration": 0.0}, ConfigError, "lift_duration must be finite and positive"),
        ({"control_rate": 0.5}, ConfigError, r"control_rate must lie in \[1, 10000\] Hz"),
        ({"max_attempts": 0}, ConfigError, "max_attempts must be a positive integer"),
        ({"peak_speed_range": (0.0, 1.0)}, ConfigError, "peak_speed_range minimum must lie"),
        ({"side_grasp_height": -0.1}, ConfigError, r"side_grasp_height must lie in \[0, 10\] m"),
        ({"low_grasp_tilt": -0.1}, ConfigError, r"low_grasp_tilt must lie in \[0, 1.5708\] rad"),
        ({"low_grasp_facing": 0}, ConfigError, "low_grasp_facing must be -1 or 1; got 0"),
        ({"low_grasp_height": -0.01}, ConfigError, r"low_grasp_height must lie in \[0, 1\] m"),
    ],
)
def test_config_rejects_bad_values(kwargs, error, message):
    with pytest.raises(error, match=message):
        TrajectoryConfig(**kwargs)


def test_config_from_dict_rejects_unknown_field():
    with pytest.raises(UnknownNameError, match="no trajectory config field 'radius'; fields are"):
        TrajectoryConfig.from_dict({"radius": 0.3})


# --- Bezier (Eq. 5.1) ------------------------------------------------------------------------


@FAST
@given(order=st.integers(1, 12), seed=st.integers(0, 2**32 - 1))
def test_bezier_endpoints_are_exact(order, seed):
    points = np.random.default_rng(seed).normal(size=(order + 1, 3))
    ends = bezier(points, np.array([0.0, 1.0]))
    assert np.array_equal(ends[0], points[0])
    assert np.array_equal(ends[1], points[-1])


def test_bezier_matches_closed_forms():
    rng = np.random.default_rng(1)
    u = np.linspace(0.0, 1.0, 11)[:, None]
    c = rng.normal(size=(3, 3))
    quadratic = (1 - u) ** 2 * c[0] + 2 * u * (1 - u) * c[1] + u**2 * c[2]
    np.testing.assert_allclose(bezier(c, u[:, 0]), quadratic, atol=1e-14)
    np.testing.assert_allclose(bezier(c[[0, 2]], u[:, 0]), (1 - u) * c[0] + u * c[2], atol=1e-15)


def test_bezier_derivative_matches_finite_differences():
    c = np.random.default_rng(2).normal(size=(7, 3))
    u = np.linspace(0.05, 0.95, 19)
    h = 1e-6
    numeric = (bezier(c, u + h) - bezier(c, u - h)) / (2 * h)
    np.testing.assert_allclose(bezier_derivative(c, u), numeric, atol=1e-6)


def test_arc_length_of_a_straight_curve_is_the_distance():
    c = np.linspace([0.0, 0.0, 0.0], [0.3, 0.4, 0.0], 5)  # evenly spaced: constant speed
    u, s = arc_length_table(c, 101)
    assert s[-1] == pytest.approx(0.5, abs=1e-12)
    np.testing.assert_allclose(s, 0.5 * u, atol=1e-12)


def test_bezier_rejects_bad_parameters():
    with pytest.raises(ConfigError, match=r"curve parameter must lie in \[0, 1\]; got values in"):
        bezier(np.zeros((3, 3)), [0.5, 1.5])
    with pytest.raises(ConfigError, match="a Bezier curve needs at least 2 control points; got 1"):
        bezier(np.zeros((1, 3)), 0.5)


def test_random_control_points_structure_and_determinism():
    start, goal, axis = np.zeros(3), np.array([0.4, 0.0, 0.0]), np.array([1.0, 0.0, 0.0])
    a = random_control_points(
        start, goal, 3, 0.2, np.random.default_rng(5), approach_axis=axis, approach_length=0.05
    )
    b = random_control_points(
        start, goal, 3, 0.2, np.random.default_rng(5), approach_axis=axis, approach_length=0.05
    )
    assert a.shape == (6, 3)
    assert np.array_equal(a, b)
    assert np.array_equal(a[0], start) and np.array_equal(a[-1], goal)
    np.testing.assert_allclose(a[-2], [0.35, 0.0, 0.0], atol=1e-15)
    # The end tangent n (C_n - C_{n-1}) is along the approach axis.
    tangent = bezier_derivative(a, 1.0)
    np.testing.assert_allclose(tangent / np.linalg.norm(tangent), axis, atol=1e-12)


# --- timing ----------------------------------------------------------------------------------


def test_minimum_jerk_profile():
    tau = np.linspace(0.0, 1.0, 2001)
    s, rate = phase("minimum_jerk", tau), phase_rate("minimum_jerk", tau)
    assert s[0] == 0.0 and s[-1] == 1.0
    assert rate[0] == 0.0 and rate[-1] == 0.0
    assert rate.max() == pytest.approx(1.875, abs=1e-12)
    assert tau[np.argmax(rate)] == pytest.approx(0.5)
    np.testing.assert_allclose(rate, rate[::-1], atol=1e-12)  # bell shape, symmetric
    assert np.all(np.diff(s) >= 0.0)
    np.testing.assert_allclose(np.gradient(s, tau)[1:-1], rate[1:-1], atol=5e-6)
    assert peak_speed("minimum_jerk", 0.3, 1.0) == pytest.approx(0.5625)


def test_constant_profile_and_outside_values():
    assert np.array_equal(phase("constant", [0.0, 0.25, 1.0, 2.0]), [0.0, 0.25, 1.0, 1.0])
    assert np.array_equal(phase_rate("constant", [-0.1, 0.5, 1.2]), [0.0, 1.0, 0.0])
    with pytest.raises(UnknownNameError, match="no profile 'bang'; profiles are"):
        phase("bang", 0.5)


# --- start poses (5.1.3, Eq. 5.2) ------------------------------------------------------------


@FAST
@given(
    seed=st.integers(0, 2**32 - 1),
    r_lo=st.floats(0.1, 0.6),
    r_span=st.floats(0.0, 0.3),
    min_height=st.floats(0.0, 0.3),
    table=st.floats(-0.5, 0.5),
)
def test_starts_lie_on_the_dome_above_the_minimum_height(seed, r_lo, r_span, min_height, table):
    assume(0.06 + r_lo + r_span >= min_height + 0.05)  # part of the dome is high enough
    config = TrajectoryConfig(dome_radius=(r_lo, r_lo + r_span), min_start_height=min_height)
    center = np.array([0.1, -0.2, table + 0.06])
    starts = sample_start_positions(
        center, config, np.random.default_rng(seed), table_height=table, n=20
    )
    radii = np.linalg.norm(starts - center, axis=1)
    assert np.all(radii >= r_lo - 1e-12) and np.all(radii <= r_lo + r_span + 1e-12)
    assert np.all(starts[:, 2] >= center[2] - 1e-12)  # upper half dome
    assert np.all(starts[:, 2] >= table + min_height)
    again = sample_start_positions(
        center, config, np.random.default_rng(seed), table_height=table, n=20
    )
    assert np.array_equal(starts, again)


def test_start_polar_limit():
    config = TrajectoryConfig(max_start_polar=0.5)
    starts = sample_start_positions(np.zeros(3), config, np.random.default_rng(0), n=200)
    polar = np.arccos(starts[:, 2] / np.linalg.norm(starts, axis=1))
    assert polar.max() <= 0.5 + 1e-9


def test_dome_below_minimum_height_is_infeasible():
    config = TrajectoryConfig(dome_radius=(0.2, 0.3), min_start_height=0.5)
    with pytest.raises(InfeasibleTrajectoryError, match="lies below the minimum start height"):
        sample_start_positions(np.zeros(3), config, np.random.default_rng(0))


@FAST
@given(seed=st.integers(0, 2**32 - 1))
def test_start_orientation_follows_eq_5_2(seed):
    rng = np.random.default_rng(seed)
    center = np.array([0.0, 0.0, 0.06])
    starts = sample_start_positions(center, TrajectoryConfig(), rng, n=10)
    r = look_at_rotation(starts, center)
    x, y, z = r[..., 0], r[..., 1], r[..., 2]
    toward = (center - starts) / np.linalg.norm(center - starts, axis=1, keepdims=True)
    np.testing.assert_allclose(z, toward, atol=1e-12)  # z at the object
    np.testing.assert_allclose(np.linalg.det(r), 1.0, atol=1e-12)  # right-handed
    np.testing.assert_allclose(
        np.einsum("nij,nik->njk", r, r), np.broadcast_to(np.eye(3), r.shape), atol=1e-12
    )
    # x is the steepest downward direction orthogonal to z (y is horizontal).
    assert np.all(np.abs(y[:, 2]) < 1e-12)
    down = np.array([0.0, 0.0, -1.0]) - (-z[:, 2:3]) * z
    down /= np.linalg.norm(down, axis=1, keepdims=True)
    np.testing.assert_allclose(x, down, atol=1e-9)


def test_start_straight_above_is_handled():
    r = look_at_rotation([0.0, 0.0, 0.5], [0.0, 0.0, 0.0])
    np.testing.assert_allclose(r[:, 2], [0.0, 0.0, -1.0], atol=1e-15)
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(r[:, 1], [0.0, 1.0, 0.0], atol=1e-15)
    with pytest.raises(ConfigError, match="start position must differ from the target"):
        look_at_rotation([0.1, 0.0, 0.0], [0.1, 0.0, 0.0])


# --- goal poses (5.1.4, Eq. 5.4) -------------------------------------------------------------


def test_projection_eq_5_4():
    n = np.array([0.0, 0.0, 2.0])
    np.testing.assert_allclose(project_onto_plane([1.0, 2.0, 3.0], n), [1.0, 2.0, 0.0])


@FAST
@given(seed=st.integers(0, 2**32 - 1), offset=st.floats(0.0, 0.08))
def test_goals_lie_at_the_offset_along_the_normal(seed, offset):
    mesh = sphere(0.05)
    center = object_center(mesh)
    rng = np.random.default_rng(seed)
    p0 = sample_start_positions(center, TrajectoryConfig(), rng)[0]
    r0 = look_at_rotation(p0, center)
    goal = goal_from_mesh(mesh, p0, r0, offset=offset)
    assert goal.hit
    np.testing.assert_allclose(goal.pose.pos - goal.surface_point, offset * goal.normal, atol=1e-12)
    assert np.linalg.norm(goal.normal) == pytest.approx(1.0)
    # The surface point is on the mesh and the goal is `offset` from the surface.
    _, distance, _ = trimesh.proximity.closest_point(mesh, goal.surface_point[None])
    assert distance[0] < 1e-9
    _, distance, _ = trimesh.proximity.closest_point(mesh, goal.pose.pos[None])
    assert distance[0] == pytest.approx(offset, abs=2e-3)  # facets vs the local face plane
    # The hit is on the start-centre line, on the near side (normal faces the start).
    line = (center - p0) / np.linalg.norm(center - p0)
    rel = goal.surface_point - p0
    np.testing.assert_allclose(rel - (rel @ line) * line, 0.0, atol=1e-9)
    assert goal.normal @ line < 0.0
    # Goal z = -normal; x or y is the normalised projection of the start axis (Eq. 5.4).
    r = goal.pose.rotation
    np.testing.assert_allclose(r[:, 2], -goal.normal, atol=1e-9)
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-9)
    px = project_onto_plane(r0[:, 0], r[:, 2])
    py = project_onto_plane(r0[:, 1], r[:, 2])
    kept, column = (px, 0) if np.linalg.norm(px) >= np.linalg.norm(py) else (py, 1)
    np.testing.assert_allclose(r[:, column], kept / np.linalg.norm(kept), atol=1e-9)


def test_goal_on_a_box_face_and_closest_hit():
    mesh = trimesh.creation.box(extents=(0.1, 0.2, 0.3))
    p0 = np.array([0.5, 0.0, 0.0])
    goal = goal_from_mesh(mesh, p0, look_at_rotation(p0, np.zeros(3)), offset=0.02)
    np.testing.assert_allclose(goal.surface_point, [0.05, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(goal.normal, [1.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(goal.pose.pos, [0.07, 0.0, 0.0], atol=1e-12)
    # Start x pointed down, so the goal x (larger projection) still points down.
    np.testing.assert_allclose(goal.pose.rotation[:, 0], [0.0, 0.0, -1.0], atol=1e-12)


def test_goal_falls_back_when_the_line_passes_through_an_opening():
    # An open tube (a mug without handle or bottom): from straight above the line to its
    # centre passes through the opening and hits nothing.
    mesh = trimesh.creation.annulus(r_min=0.03, r_max=0.035, height=0.1)
    p0 = np.array([0.0, 0.0, 0.4])
    goal = goal_from_mesh(mesh, p0, look_at_rotation(p0, np.zeros(3)), offset=0.02)
    assert not goal.hit
    closest, _, _ = trimesh.proximity.closest_point(mesh, p0[None])
    np.testing.assert_allclose(goal.surface_point, closest[0])
    assert goal.surface_point[2] == pytest.approx(0.05)  # on the rim
    np.testing.assert_allclose(goal.normal, [0.0, 0.0, 1.0], atol=1e-12)  # back along the line
    np.testing.assert_allclose(goal.pose.pos, goal.surface_point + np.array([0.0, 0.0, 0.02]))


def test_goal_rejects_bad_mesh():
    with pytest.raises(MeshError, match=r"object mesh must be a non-empty trimesh\.Trimesh"):
        object_center("cylinder")


# --- the sampler -----------------------------------------------------------------------------


def tilted_tool_frame() -> Pose:
    return Pose([0.01, -0.02, 0.08], quat_from_rpy([0.2, -0.1, 0.3]))


def test_sampling_is_deterministic():
    a = sample_trajectories(cylinder(), 5, rng=11, tool_frame=tilted_tool_frame())
    b = sample_trajectories(
        cylinder(), 5, rng=np.random.default_rng(11), tool_frame=tilted_tool_frame()
    )
    assert all(x.equals(y) for x, y in zip(a, b, strict=True))
    c = sample_trajectory(cylinder(), rng=12)
    assert not np.array_equal(a[0].positions[0], c.positions[0])


def test_side_grasps_meet_a_tall_object_at_the_aim_height():
    """From high starts the line to a can's centre meets its top or upper rim; a side grasp
    meets its side, horizontally, at the aim height; objects below the side-grasp height keep
    the line of seed 004 5.1.4."""
    can = cylinder()  # 12 cm tall
    top = TrajectoryConfig(max_start_polar=0.4)  # starts within 23 deg of the vertical
    side = TrajectoryConfig(max_start_polar=0.4, side_grasp_height=0.10, aim_height=0.75)
    tops = [sample_trajectory(can, top, rng=s).metadata for s in range(8)]
    assert all(m["surface_normal"][2] > 0.99 for m in tops)  # the lid, every time
    for seed in range(8):
        meta = sample_trajectory(can, side, rng=seed).metadata
        assert abs(meta["surface_normal"][2]) < 1e-6
        assert meta["surface_point"][2] == pytest.approx(0.75 * 0.12, abs=1e-9)
        assert np.hypot(*meta["surface_point"][:2]) == pytest.approx(0.033, abs=1e-3)
    short = TrajectoryConfig(max_start_polar=0.4, side_grasp_height=0.13)
    assert sample_trajectory(can, short, rng=0).metadata["surface_normal"][2] > 0.99


def test_rng_is_required():
    with pytest.raises(
        ConfigError, match=r"rng must be a numpy\.random\.Generator or an integer seed"
    ):
        sample_trajectory(cylinder())


@FAST
@given(seed=st.integers(0, 2**32 - 1), profile=st.sampled_from(["minimum_jerk", "constant"]))
def test_sampled_trajectory_properties(seed, profile):
    config = TrajectoryConfig(profile=profile)
    frame = tilted_tool_frame()
    traj = sample_trajectory(cylinder(), config, seed, tool_frame=frame)
    meta = traj.metadata
    start, goal = np.array(meta["start_tool_pose"]), np.array(meta["goal_tool_pose"])
    k_goal = int(np.flatnonzero(traj.times == traj.events["goal"])[0])
    tool_p, tool_q = traj.tool_positions, traj.tool_quaternions
    # Endpoints of the Bezier curve and the slerp are the start and goal.
    np.testing.assert_allclose(tool_p[0], start[:3], atol=1e-12)
    np.testing.assert_allclose(tool_p[k_goal], goal[:3], atol=1e-12)
    np.testing.assert_allclose(np.abs(tool_q[0] @ start[3:]), 1.0, atol=1e-12)
    np.testing.assert_allclose(np.abs(tool_q[k_goal] @ goal[3:]), 1.0, atol=1e-12)
    # Start on the dome, above the minimum height, z axis at the object centre.
    center = np.array(meta["object_center"])
    r_start = np.linalg.norm(tool_p[0] - center)
    assert config.dome_radius[0] - 1e-12 <= r_start <= config.dome_radius[1] + 1e-12
    assert tool_p[0, 2] >= config.min_start_height
    z0 = quat_to_matrix(tool_q[0])[:, 2]
    np.testing.assert_allclose(z0, (center - tool_p[0]) / r_start, atol=1e-9)
    # Goal at the offset along the surface normal.
    normal, surface = np.array(meta["surface_normal"]), np.array(meta["surface_point"])
    np.testing.assert_allclose(tool_p[k_goal], surface + config.surface_offset * normal, atol=1e-12)
    # Unit quaternions everywhere.
    np.testing.assert_allclose(np.linalg.norm(traj.quaternions, axis=1), 1.0, atol=1e-12)
    # Timing: duration and peak speed within range; minimum-jerk speed is 0 at both ends.
    duration = traj.events["goal"]
    assert config.duration_range[0] - 1e-9 <= duration <= config.duration_range[1] + 1e-9
    lo, hi = config.peak_speed_range
    assert lo - 1e-9 <= meta["peak_speed"] <= hi + 1e-9
    if profile == "minimum_jerk":
        assert np.linalg.norm(traj.velocities[0]) == 0.0
        assert np.linalg.norm(traj.velocities[k_goal]) == 0.0
        assert np.linalg.norm(traj.angular_velocities[k_goal]) == 0.0
    # The palm stays above the table clearance along the approach.
    floor = min(config.path_clearance, goal[2])
    assert tool_p[: k_goal + 1, 2].min() >= floor - 1e-9
    # Lift: the palm ends lift_height above the goal, same orientation.
    np.testing.assert_allclose(
        tool_p[-1], goal[:3] + np.array([0.0, 0.0, config.lift_height]), atol=1e-12
    )
    np.testing.assert_allclose(np.abs(tool_q[-1] @ goal[3:]), 1.0, atol=1e-12)


def test_velocities_match_finite_differences():
    config = TrajectoryConfig(control_rate=2000.0, retreat_distance=0.1)
    traj = sample_trajectory(cylinder(), config, 3, tool_frame=tilted_tool_frame())
    dt = 1.0 / config.control_rate
    numeric = np.gradient(traj.positions, dt, axis=0)
    inner = slice(2, -2)
    np.testing.assert_allclose(traj.velocities[inner], numeric[inner], atol=2e-3)
    # Angular velocity from consecutive orientations: R_{k+1} R_k^T = exp(omega dt).
    r = Rotation.from_quat(traj.quaternions[:, [1, 2, 3, 0]])
    step = (r[1:] * r[:-1].inv()).as_rotvec() / dt
    mid = 0.5 * (traj.angular_velocities[1:] + traj.angular_velocities[:-1])
    np.testing.assert_allclose(step, mid, atol=1e-3)
    # Retreat: the palm moves back horizontally by the retreat distance after the lift.
    k = int(np.flatnonzero(traj.times == traj.events["lift_end"])[0])
    moved = traj.tool_positions[-1] - traj.tool_positions[k]
    assert moved[2] == pytest.approx(0.0, abs=1e-12)
    assert np.linalg.norm(moved) == pytest.approx(0.1, abs=1e-12)


def test_tool_frame_sets_where_the_palm_goes():
    plain = sample_trajectory(cylinder(), rng=4)
    offset = sample_trajectory(cylinder(), rng=4, tool_frame=tilted_tool_frame())
    np.testing.assert_allclose(offset.tool_positions, plain.tool_positions, atol=1e-12)
    assert np.abs(offset.positions - plain.positions).max() > 0.05
    # Root = tool @ frame^-1, checked at the goal with Pose algebra.
    k = int(np.flatnonzero(offset.times == offset.events["goal"])[0])
    root = offset.pose(k) @ tilted_tool_frame()
    np.testing.assert_allclose(root.pos, plain.positions[k], atol=1e-12)


def test_plan_trajectory_with_fixed_duration():
    start = Pose([0.4, 0.0, 0.3], [1.0, 0.0, 0.0, 0.0])
    goal = Pose([0.05, 0.0, 0.06], quat_from_rpy([0.0, 1.0, 0.0]))
    config = TrajectoryConfig(n_control_range=(0, 0), approach_length=0.0, lift_height=0.0)
    traj = plan_trajectory(start, goal, config, 0, duration=1.0)
    assert traj.events["goal"] == 1.0 and traj.events["end"] == 1.5  # + 0.5 s dwell
    # Order-1 curve, minimum jerk: the midpoint in time is the midpoint in space.
    np.testing.assert_allclose(traj.positions[10], (start.pos + goal.pos) / 2, atol=1e-12)
    length = np.linalg.norm(goal.pos - start.pos)
    assert traj.speeds.max() == pytest.approx(1.875 * length, rel=1e-9)
    with pytest.raises(ConfigError, match="start and goal positions must differ"):
        plan_trajectory(start, start, config, 0, duration=1.0)


def test_infeasible_speed_limits_raise():
    config = TrajectoryConfig(peak_speed_range=(5.0, 6.0), max_attempts=3)
    with pytest.raises(InfeasibleTrajectoryError, match="within 3 attempts; last: a path of"):
        sample_trajectory(cylinder(), config, 0)


def test_trajectory_sample_interpolates():
    traj = sample_trajectory(cylinder(), rng=8)
    exact = traj.sample(traj.times)
    np.testing.assert_allclose(exact.position, traj.positions, atol=1e-12)
    np.testing.assert_allclose(np.abs(np.sum(exact.quaternion * traj.quaternions, axis=1)), 1.0)
    np.testing.assert_allclose(exact.velocity, traj.velocities, atol=1e-12)
    mid = traj.sample(np.array([[0.025, 0.525]]))
    assert mid.position.shape == (1, 2, 3) and mid.quaternion.shape == (1, 2, 4)
    np.testing.assert_allclose(np.linalg.norm(mid.quaternion, axis=-1), 1.0)
    held = traj.sample([-1.0, traj.duration + 1.0], hold=True)
    np.testing.assert_allclose(held.position, traj.positions[[0, -1]], atol=1e-12)
    assert np.all(held.velocity == 0.0)
    with pytest.raises(
        ConfigError,
        match=re.escape(
            f"query time must lie in [0, {traj.duration:g}] s (or pass hold=True); got -1.0 s"
        ),
    ):
        traj.sample(-1.0)


def test_trajectory_validates_its_arrays():
    t = np.array([0.0, 0.1, 0.1])
    good = {"positions": np.zeros((3, 3)), "velocities": np.zeros((3, 3))}
    q = np.tile([1.0, 0.0, 0.0, 0.0], (3, 1))
    with pytest.raises(
        ConfigError, match=r"trajectory times must increase strictly; got 0\.1 then"
    ):
        Trajectory(t, quaternions=q, angular_velocities=np.zeros((3, 3)), **good)
    q_bad = q.copy()
    q_bad[1] = [1.0, 0.1, 0.0, 0.0]
    with pytest.raises(
        ConfigError, match=r"trajectory quaternions must be unit .* sample 1 has norm"
    ):
        Trajectory([0.0, 0.1, 0.2], quaternions=q_bad, angular_velocities=np.zeros((3, 3)), **good)


# --- field of view ---------------------------------------------------------------------------


def forward_camera(hfov: float = 65.0, vfov: float = 40.0) -> CameraView:
    # Looks along the tool (= root) +z: the camera's -z is the root's +z (180 deg about x).
    return CameraView(Pose([0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]), hfov, vfov)


def test_in_field_of_view_geometry():
    camera = forward_camera(60.0, 40.0)
    identity = np.array([[1.0, 0.0, 0.0, 0.0]])
    origin = np.zeros((1, 3))
    # Camera x = root x, camera y = -root y; depth along root +z.
    inside_h = [np.tan(np.radians(29.0)), 0.0, 1.0]
    outside_h = [np.tan(np.radians(31.0)), 0.0, 1.0]
    inside_v = [0.0, np.tan(np.radians(19.0)), 1.0]
    outside_v = [0.0, -np.tan(np.radians(21.0)), 1.0]
    behind = [0.0, 0.0, -1.0]
    got = [
        bool(in_field_of_view(camera, origin, identity, p)[0])
        for p in (inside_h, outside_h, inside_v, outside_v, behind)
    ]
    assert got == [True, False, True, False, False]
    assert not in_field_of_view(camera, origin, identity, inside_h, margin_deg=2.0)[0]
    with pytest.raises(ConfigError, match=r"hfov_deg must lie in \[1, 179\]; got 200.0"):
        CameraView(Pose(), 200.0, 40.0)


def test_field_of_view_policies():
    ahead = forward_camera()
    traj = sample_trajectory(cylinder(), rng=5, camera=ahead)
    assert traj.metadata["fov_checked"] and traj.metadata["fov_violations"] == 0
    approach = traj.times <= traj.events["goal"]
    center = np.array(traj.metadata["object_center"])
    assert np.all(
        in_field_of_view(ahead, traj.positions[approach], traj.quaternions[approach], center)
    )
    backwards = CameraView(Pose(), 65.0, 40.0)  # looks along root -z, away from the object
    reported = sample_trajectory(
        cylinder(), TrajectoryConfig(fov_policy="report"), 5, camera=backwards
    )
    assert reported.metadata["fov_violations"] == int(np.count_nonzero(approach))
    with pytest.raises(InfeasibleTrajectoryError, match="leaves the camera's field of view at"):
        sample_trajectory(cylinder(), TrajectoryConfig(fov_policy="raise"), 5, camera=backwards)
    with pytest.raises(InfeasibleTrajectoryError, match="last: the object left the camera view"):
        sample_trajectory(cylinder(), TrajectoryConfig(max_attempts=2), 5, camera=backwards)


def low_box() -> trimesh.Trimesh:
    """A 12 x 8 x 5 cm box on the table (z = 0)."""
    box = trimesh.creation.box(extents=(0.12, 0.08, 0.05))
    box.apply_translation((0.0, 0.0, 0.025))
    return box


@pytest.mark.parametrize("tilt", [0.0, 0.7, 1.2])
def test_low_objects_get_the_tilted_grasp(tilt):
    """Below the side-grasp height the palm is tilted ``low_grasp_tilt`` from facing down, the
    thumb's side up, its axis through the aim point, the site at least ``low_grasp_height``
    above the table and shifted along the start's bearing."""
    config = TrajectoryConfig(
        side_grasp_height=0.10,
        aim_height=0.75,
        low_grasp_tilt=tilt,
        low_grasp_height=0.04,
        low_grasp_shift=0.02,
    )
    for seed in range(6):
        meta = sample_trajectory(low_box(), config, rng=seed).metadata
        goal = np.array(meta["goal_tool_pose"])
        start = np.array(meta["start_tool_pose"])[:3]
        rot = quat_to_matrix(goal[3:])
        np.testing.assert_allclose(rot.T @ rot, np.eye(3), atol=1e-12)
        x, y, z = rot.T
        assert np.arccos(np.clip(-z[2], -1, 1)) == pytest.approx(tilt, abs=1e-9)
        assert y[2] == pytest.approx(np.sin(tilt), abs=1e-9)  # the thumb's side up
        assert abs(x[2]) < 1e-9
        center = np.array(meta["object_center"])
        bearing = center[:2] - start[:2]
        bearing /= np.linalg.norm(bearing)
        if tilt > 0:  # facing -1: the palm faces back towards the start
            assert z[:2] @ bearing == pytest.approx(-np.sin(tilt), abs=1e-9)
        assert goal[2] >= 0.04 - 1e-9
        # Without the shift, the site lies on the approach line through the aim point.
        unshifted = goal[:3] - 0.02 * np.append(bearing, 0.0)
        off_line = (unshifted - center) - ((unshifted - center) @ z) * z
        assert np.linalg.norm(off_line) < 1e-9
    # Tall objects keep their side grasp, bit for bit.
    can = cylinder()
    side_only = TrajectoryConfig(side_grasp_height=0.10, aim_height=0.75)
    for seed in range(3):
        a = sample_trajectory(can, side_only, rng=seed)
        b = sample_trajectory(can, config, rng=seed)
        assert np.array_equal(a.positions, b.positions)
        assert np.array_equal(a.quaternions, b.quaternions)
