"""The top-level sampler: dome start, mesh goal, Bezier path, slerp, timing, lift, retreat."""

from __future__ import annotations

import logging
from typing import Any

import numpy as np
import trimesh
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation, Slerp

from prosthesis_grasp._checks import as_array, check_range
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.trajectories.bezier import (
    _arc_length_table,
    _basis,
    _grid_basis,
    _random_control_points,
)
from prosthesis_grasp.trajectories.config import TrajectoryConfig
from prosthesis_grasp.trajectories.fov import CameraView, in_field_of_view
from prosthesis_grasp.trajectories.poses import (
    GoalPose,
    InfeasibleTrajectoryError,
    check_object_mesh,
    first_hit,
    goal_from_mesh,
    look_at_rotation,
    object_center,
    sample_start_positions,
)
from prosthesis_grasp.trajectories.timing import PEAK_SPEED_FACTOR, _phase_and_rate
from prosthesis_grasp.trajectories.trajectory import (
    WORKSPACE_LIMIT,
    Trajectory,
    _root_from_tool,
    root_from_tool,
)
from prosthesis_grasp.transforms import (
    Pose,
    matrix_to_quat,
    quat_from_scipy,
    quat_to_scipy,
    unit_quat_slerp,
    unit_quat_to_matrix,
)

__all__ = ["as_generator", "plan_trajectory", "sample_trajectories", "sample_trajectory"]

logger = logging.getLogger(__name__)

#: Samples of the arc-length table used to reparameterise the Bezier curve by distance.
_ARC_SAMPLES = 513


def as_generator(rng: np.random.Generator | int | None) -> np.random.Generator:
    """Return ``rng`` itself, or a new PCG64 generator seeded with the given integer.

    Raises:
        ConfigError: ``rng`` is None, a negative integer or of another type (every draw needs
            an explicit seed; numpy's seeds are non-negative).
    """
    if isinstance(rng, np.random.Generator):
        return rng
    if isinstance(rng, int | np.integer) and not isinstance(rng, bool):
        if rng < 0:
            raise ConfigError(f"the seed must be a non-negative integer; got {int(rng)}")
        return np.random.default_rng(int(rng))
    raise ConfigError(f"rng must be a numpy.random.Generator or an integer seed; got {rng!r}")


def _segment_steps(duration: float, rate: float) -> int:
    # Segment durations are rounded to whole control periods (at least one).
    return max(1, round(duration * rate))


def _approach(
    controls: NDArray[np.float64],
    arc_table: tuple[NDArray[np.float64], NDArray[np.float64]],
    q0: NDArray[np.float64],
    q1: NDArray[np.float64],
    profile: str,
    duration: float,
    t: NDArray[np.float64],
    fast_rotations: bool = False,
) -> tuple[NDArray[np.float64], ...]:
    """Tool positions, quaternions, velocities and angular velocities along the approach.

    ``arc_table`` is the controls' :func:`~prosthesis_grasp.trajectories.bezier.
    arc_length_table` (the caller has it already). Inputs are checked by the caller: the
    curve and the timing are evaluated without the public functions' checks (the same
    operations, so the same numbers), the slerp with scipy's Slerp or, with
    ``fast_rotations``, :func:`~prosthesis_grasp.transforms.unit_quat_slerp` (:func:`_try_plan`).
    """
    u_table, s_table = arc_table
    length = float(s_table[-1])
    tau = t / duration
    s, rate = _phase_and_rate(profile, tau)
    s_dot = rate / duration  # 1/s
    u = np.interp(s * length, s_table, u_table)
    order = controls.shape[0] - 1
    positions = _basis(order, u) @ controls
    tangent = _basis(order - 1, u) @ (order * np.diff(controls, axis=0))
    norm = np.linalg.norm(tangent, axis=1, keepdims=True)
    direction = np.divide(tangent, norm, out=np.zeros_like(tangent), where=norm > 1e-12)
    velocities = direction * (length * s_dot)[:, None]
    if fast_rotations:
        quats, rotvec = unit_quat_slerp(q0, q1, s)  # rotvec: world axis * angle
    else:
        key_rotations = quat_to_scipy(np.stack([q0, q1]))
        rotations: Rotation = Slerp([0.0, 1.0], key_rotations)(s)
        quats = quat_from_scipy(rotations).reshape(-1, 4)
        rotvec = (key_rotations[1] * key_rotations[0].inv()).as_rotvec()  # world axis * angle
    # Exact keys at the ends (slerp reproduces them to rounding only).
    quats[s == 0.0] = q0
    quats[s == 1.0] = q1
    omegas = s_dot[:, None] * rotvec[None, :]
    return positions, quats, velocities, omegas


def _cross_rows(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """``np.cross(a, b)`` of ``(N, 3)`` arrays, the same products and differences without
    np.cross's axis handling (11 us -> 4 us on a 60-sample trajectory)."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _straight(
    p0: NDArray[np.float64], delta: NDArray[np.float64], duration: float, t: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Minimum-jerk straight segment from ``p0`` by ``delta`` (m): positions and velocities."""
    tau = t / duration
    s, rate = _phase_and_rate("minimum_jerk", tau)
    s_dot = rate / duration
    return p0 + s[:, None] * delta, s_dot[:, None] * delta


def _retreat_direction(
    start: NDArray[np.float64], goal: Pose, rotation: NDArray[np.float64] | None = None
) -> NDArray[np.float64]:
    """Horizontal unit vector from the goal back towards the start (world); ``rotation`` is
    the goal's rotation matrix when the caller has it."""
    r = goal.rotation if rotation is None else rotation
    candidates = [start - goal.pos, -r[:, 2], r[:, 0]]
    for v in candidates:
        h = np.array([v[0], v[1], 0.0])
        n = float(np.linalg.norm(h))
        if n > 1e-9:
            return h / n
    return np.array([1.0, 0.0, 0.0])


def plan_trajectory(
    start: Pose,
    goal: Pose,
    config: TrajectoryConfig,
    rng: np.random.Generator | int,
    *,
    tool_frame: Pose | None = None,
    duration: float | None = None,
    table_height: float = 0.0,
) -> Trajectory:
    """Build a trajectory between given tool (palm) poses: Bezier path, slerp, timing, lift.

    The random control points (count and spread from ``config``) and, unless given, the duration
    come from ``rng``. The duration is drawn uniformly from ``config.duration_range`` limited so
    that the peak palm speed lies in ``config.peak_speed_range``; segment durations are rounded
    to whole control periods. Positions follow the Bezier curve reparameterised by arc length
    with the timing profile; orientations slerp from start to goal with the same path fraction.

    Args:
        start: tool pose (world) at ``t = 0``.
        goal: tool pose (world) at the end of the approach (event ``"goal"``).
        config: sampler parameters.
        rng: generator (or integer seed) every draw comes from.
        tool_frame: the tool (palm grasp) frame in the hand-root frame; default identity.
        duration: approach duration (s) instead of a random one (still rounded to a period).
        table_height: table top z (m, world), for the path clearance check.

    Returns:
        The hand-root trajectory (the tool frame passes through ``start`` and ``goal``).

    Raises:
        InfeasibleTrajectoryError: no duration meets the speed limits, or no path stays above
            the table, within ``config.max_attempts`` draws.
    """
    gen = as_generator(rng)
    frame = Pose() if tool_frame is None else tool_frame
    for _ in range(config.max_attempts):
        result = _try_plan(start, goal, config, gen, frame, duration, table_height)
        if isinstance(result, Trajectory):
            return result
    raise InfeasibleTrajectoryError(
        f"no trajectory met the constraints within {config.max_attempts} attempts: {result}"
    )


def _try_plan(
    start: Pose,
    goal: Pose,
    config: TrajectoryConfig,
    rng: np.random.Generator,
    tool_frame: Pose,
    duration: float | None,
    table_height: float,
    *,
    fast_rotations: bool = False,
) -> Trajectory | str:
    """One attempt; returns the trajectory or the reason it was rejected.

    ``fast_rotations``: compute the goal's rotation, the slerp and the root poses without
    scipy's Rotation objects (:func:`~prosthesis_grasp.transforms.unit_quat_slerp` and its
    kin: the same values to < 2e-15, not to the last bit; measured on this machine 1.12 ms
    a call with scipy, 0.47 ms without). Off by default, which keeps seed 004's trajectories
    bit for bit: :class:`~prosthesis_grasp.envs.approach.Seed004Approach` keeps the clearest
    of up to 50 paths, and for a low object (bowl_00) their clearances tie to 1e-17 m, so the
    last bit picks the path. The v2 sampler, whose choices have no such ties (Gumbel noise,
    margins), turns it on.
    """
    rate = config.control_rate
    n_mid = int(rng.integers(config.n_control_range[0], config.n_control_range[1] + 1))
    # With a pre-grasp distance the Bezier (and the slerp) end that far out along the goal's
    # approach axis; a straight segment then moves in along it with the goal orientation.
    insert = 0.0
    if config.pregrasp_distance is not None:
        insert = float(rng.uniform(*config.pregrasp_distance))
    # The goal's rotation once (Pose.rotation converts through scipy on every access).
    goal_rotation = unit_quat_to_matrix(goal.quat) if fast_rotations else goal.rotation
    axis = goal_rotation[:, 2]
    bezier_end = goal.pos - insert * axis
    # The start and goal are checked Poses and the configuration a checked TrajectoryConfig:
    # the curve's helpers run without their checks (the same operations, so the same numbers).
    controls = _random_control_points(
        start.pos, bezier_end, n_mid, config.control_spread, rng, axis, config.approach_length
    )
    arc_table = _arc_length_table(controls, _ARC_SAMPLES)
    length = float(arc_table[1][-1])
    if length < 1e-6:
        raise ConfigError(f"start and goal positions must differ; got a path of {length!r} m")
    floor = table_height + min(config.path_clearance, float(bezier_end[2]) - table_height)
    # The curve on a fixed grid: the grid's basis is cached (the same numbers as bezier()).
    if np.min((_grid_basis(controls.shape[0] - 1, 129) @ controls)[:, 2]) < floor - 1e-9:
        return f"the path dips below the table clearance {floor:g} m"
    factor = PEAK_SPEED_FACTOR[config.profile]
    if duration is None:
        lo = max(config.duration_range[0], factor * length / config.peak_speed_range[1])
        hi = min(config.duration_range[1], factor * length / config.peak_speed_range[0])
        k_lo, k_hi = int(np.ceil(lo * rate - 1e-9)), int(np.floor(hi * rate + 1e-9))
        if k_lo > k_hi or k_hi < 1:
            return (
                f"a path of {length:.3f} m has no duration in {config.duration_range} s with a "
                f"peak speed in {config.peak_speed_range} m/s"
            )
        steps = int(rng.integers(max(k_lo, 1), k_hi + 1))
    else:
        steps = _segment_steps(float(duration), rate)
    insert_steps = _segment_steps(config.insert_duration, rate) if insert > 0.0 else 0
    t_pregrasp_steps = steps
    t_goal_steps = steps + insert_steps
    t_lift_start = t_goal_steps + (round(config.dwell_duration * rate))
    lift_steps = _segment_steps(config.lift_duration, rate) if config.lift_height > 0 else 0
    t_lift_end = t_lift_start + lift_steps
    retreat_steps = (
        _segment_steps(config.retreat_duration, rate) if config.retreat_distance > 0 else 0
    )
    n_total = t_lift_end + retreat_steps + 1
    index = np.arange(n_total)
    times = index / rate
    approach_time = steps / rate

    positions = np.empty((n_total, 3))
    quats = np.empty((n_total, 4))
    velocities = np.zeros((n_total, 3))
    omegas = np.zeros((n_total, 3))
    a = index <= t_pregrasp_steps
    positions[a], quats[a], velocities[a], omegas[a] = _approach(
        controls,
        arc_table,
        start.quat,
        goal.quat,
        config.profile,
        approach_time,
        times[a],
        fast_rotations,
    )
    rest = ~a
    quats[rest] = goal.quat
    positions[rest] = goal.pos
    if insert_steps:
        m = (index > t_pregrasp_steps) & (index <= t_goal_steps)
        positions[m], velocities[m] = _straight(
            bezier_end, insert * axis, insert_steps / rate, times[m] - approach_time
        )
    lift = np.array([0.0, 0.0, config.lift_height])
    if lift_steps:
        m = (index > t_lift_start) & (index <= t_lift_end)
        positions[m], velocities[m] = _straight(
            goal.pos, lift, lift_steps / rate, times[m] - t_lift_start / rate
        )
    if retreat_steps:
        m = index > t_lift_end
        delta = config.retreat_distance * _retreat_direction(start.pos, goal, goal_rotation)
        positions[m], velocities[m] = _straight(
            goal.pos + lift, delta, retreat_steps / rate, times[m] - t_lift_end / rate
        )
    elif lift_steps:
        positions[index > t_lift_end] = goal.pos + lift

    to_root = _root_from_tool if fast_rotations else root_from_tool
    root_p, root_q = to_root(positions, quats, tool_frame)
    # Velocity of the root origin: v_root = v_tool + omega x (p_root - p_tool).
    root_v = velocities + _cross_rows(omegas, root_p - positions)
    events = {
        **({"pregrasp": t_pregrasp_steps / rate} if insert_steps else {}),
        "goal": t_goal_steps / rate,
        "lift_start": t_lift_start / rate,
        "lift_end": t_lift_end / rate,
        "end": (n_total - 1) / rate,
    }
    metadata: dict[str, Any] = {
        "control_points": controls.tolist(),
        "path_length": length,
        "approach_duration": approach_time,
        **({"pregrasp_distance": insert} if insert_steps else {}),
        "peak_speed": factor * length / approach_time,
        "profile": config.profile,
        "control_rate": rate,
        "start_tool_pose": start.pos.tolist() + start.quat.tolist(),
        "goal_tool_pose": goal.pos.tolist() + goal.quat.tolist(),
    }
    # The arrays were built here: taken over without Trajectory's copies and checks.
    return Trajectory._from_sampler(
        times=times,
        positions=root_p,
        quaternions=root_q,
        velocities=root_v,
        angular_velocities=omegas,
        tool_frame=tool_frame,
        events=events,
        metadata=metadata,
    )


def low_goal(
    mesh: trimesh.Trimesh,
    start: NDArray[np.float64],
    center: NDArray[np.float64],
    config: TrajectoryConfig,
    table_height: float,
) -> GoalPose:
    """The goal of a low object: palm tilted ``config.low_grasp_tilt`` from facing down.

    The bearing b is the horizontal direction from the start to the aim point. The approach
    axis is ``z = -cos(tilt) up + facing sin(tilt) b`` (facing -1: the palm faces down and back
    towards the start), the tool y axis ``sin(tilt) up + facing cos(tilt) b`` (normal to z in
    the vertical plane of b: the thumb's side up; ``facing b`` at tilt 0) and ``x = y x z``
    lies horizontal. The goal lies ``surface_offset`` before the mesh along the z line through
    the aim point, at least ``low_grasp_height`` above the table (moved back along z otherwise),
    shifted ``low_grasp_shift`` along b.
    """
    up = np.array([0.0, 0.0, 1.0])
    h = np.array([center[0] - start[0], center[1] - start[1], 0.0])
    n = float(np.linalg.norm(h))
    b = h / n if n > 1e-9 else np.array([1.0, 0.0, 0.0])  # a start right above: any bearing
    tilt = float(config.low_grasp_tilt or 0.0)
    facing = config.low_grasp_facing
    z = -np.cos(tilt) * up + facing * np.sin(tilt) * b
    y = np.sin(tilt) * up + facing * np.cos(tilt) * b
    x = np.cross(y, z)
    rotation = np.stack([x, y, z], axis=-1)
    # The ray starts 1 m back along the axis, outside any object of the catalog.
    origin = center - 1.0 * z
    first = first_hit(mesh, origin, z)
    surface, normal = first if first is not None else (center.copy(), -z)
    hit = first is not None
    pos = surface - config.surface_offset * z
    floor = table_height + config.low_grasp_height
    if pos[2] < floor:
        pos = pos - (floor - pos[2]) / max(-z[2], 1e-6) * z
    pos = pos + config.low_grasp_shift * b
    return GoalPose(Pose(pos, matrix_to_quat(rotation)), surface, normal, hit)


def sample_trajectory(
    mesh: trimesh.Trimesh,
    config: TrajectoryConfig | None = None,
    rng: np.random.Generator | int | None = None,
    *,
    tool_frame: Pose | None = None,
    table_height: float = 0.0,
    camera: CameraView | None = None,
) -> Trajectory:
    """Sample one human-like approach to ``mesh`` (seed 004 5.1).

    The palm (tool) frame starts on the dome around the object centre (5.1.3) oriented by
    Eq. 5.2, ends ``config.surface_offset`` off the mesh surface along its normal with the
    orientation of Eq. 5.4 (5.1.4), follows a random Bezier curve (Eq. 5.1) with slerped
    orientation and the configured timing, rests, lifts and optionally retreats. With a
    ``camera``, every approach sample is checked to keep the object centre in view and
    ``config.fov_policy`` says what a failure does.

    Args:
        mesh: the object in world coordinates (m).
        config: sampler parameters; default :class:`TrajectoryConfig()`.
        rng: a ``numpy.random.Generator`` or an integer seed (required).
        tool_frame: the palm's grasp frame in the hand-root frame (the hand spec's
            ``grasp_frame``): +z approaches, +x is the axis Eq. 5.2 points down. Default
            identity (the root itself).
        table_height: table top z (m, world).
        camera: the wrist camera (pose in the root frame, field of view) for the view check.

    Returns:
        The hand-root :class:`Trajectory`; ``metadata`` records the object centre, surface
        point and normal, whether the ray hit, the attempts used and the view check.

    Raises:
        InfeasibleTrajectoryError: nothing met the constraints within ``config.max_attempts``
            attempts, or the view check failed with ``fov_policy="raise"``.
        MeshError: the mesh is empty or not finite (:func:`check_object_mesh`; its size is
            not checked here, see :func:`sample_trajectories`).
        ConfigError: the table height lies outside the workspace (:data:`WORKSPACE_LIMIT`).
    """
    cfg = TrajectoryConfig() if config is None else config
    if not isinstance(cfg, TrajectoryConfig):
        raise ConfigError(f"config must be a TrajectoryConfig; got {cfg!r}")
    gen = as_generator(rng)
    frame = Pose() if tool_frame is None else tool_frame
    # Size is the caller's: the env scales catalog objects (checked at import) by up to 2.
    check_object_mesh(mesh, check_size=False)
    table = check_range(
        "table height", float(as_array("table height", table_height, ())),
        -WORKSPACE_LIMIT, WORKSPACE_LIMIT, unit="m",
    )  # fmt: skip
    center = object_center(mesh)
    low, high = np.asarray(mesh.bounds, dtype=float)[:, 2]
    center[2] = low + cfg.aim_height * (high - low)
    side = cfg.side_grasp_height is not None and high - low >= cfg.side_grasp_height
    tilted = cfg.low_grasp_tilt is not None and not side
    reason = ""
    for attempt in range(1, cfg.max_attempts + 1):
        p0 = sample_start_positions(center, cfg, gen, table_height=table, n=1)[0]
        r0 = look_at_rotation(p0, center)
        start = Pose(p0, matrix_to_quat(r0))
        # A side grasp meets the surface where the horizontal line from the start's bearing
        # towards the aim point does, at the aim height.
        origin = np.array([p0[0], p0[1], center[2]]) if side else p0
        if tilted:
            goal = low_goal(mesh, p0, center, cfg, table)
        else:
            goal = goal_from_mesh(mesh, origin, r0, offset=cfg.surface_offset, center=center)
        result = _try_plan(start, goal.pose, cfg, gen, frame, None, table)
        if isinstance(result, str):
            reason = result
            logger.debug("attempt %d rejected: %s", attempt, reason)
            continue
        meta = dict(result.metadata)
        meta.update(
            object_center=center.tolist(),
            surface_point=goal.surface_point.tolist(),
            surface_normal=goal.normal.tolist(),
            ray_hit=goal.hit,
            table_height=table,
            attempts=attempt,
        )
        if camera is not None:
            approach = result.times <= result.events["goal"]
            visible = in_field_of_view(
                camera,
                result.positions[approach],
                result.quaternions[approach],
                center,
                margin_deg=cfg.fov_margin,
            )
            violations = int(np.count_nonzero(~visible))
            meta.update(fov_checked=True, fov_violations=violations)
            if violations and cfg.fov_policy == "resample":
                reason = f"the object left the camera view at {violations} samples"
                logger.debug("attempt %d rejected: %s", attempt, reason)
                continue
            if violations and cfg.fov_policy == "raise":
                first = float(result.times[approach][~visible][0])
                raise InfeasibleTrajectoryError(
                    f"the object centre leaves the camera's field of view at {violations} "
                    f"approach samples (first at t = {first:g} s); fov_policy is 'raise'"
                )
        else:
            meta["fov_checked"] = False
        # result's arrays, already checked and read-only (shared, not copied).
        return Trajectory._from_sampler(
            times=result.times,
            positions=result.positions,
            quaternions=result.quaternions,
            velocities=result.velocities,
            angular_velocities=result.angular_velocities,
            tool_frame=frame,
            events=dict(result.events),
            metadata=meta,
        )
    raise InfeasibleTrajectoryError(
        f"no trajectory met the constraints within {cfg.max_attempts} attempts; last: {reason}"
    )


def sample_trajectories(
    mesh: trimesh.Trimesh,
    n: int,
    config: TrajectoryConfig | None = None,
    rng: np.random.Generator | int | None = None,
    *,
    tool_frame: Pose | None = None,
    table_height: float = 0.0,
    camera: CameraView | None = None,
    progress: bool = False,
) -> list[Trajectory]:
    """Sample ``n`` trajectories with :func:`sample_trajectory` from one generator.

    Args:
        mesh, config, rng, tool_frame, table_height, camera: as :func:`sample_trajectory`.
        n: how many trajectories (a positive integer).
        progress: show a tqdm progress bar on stderr (for command-line use; the draws, and so
            the result, do not depend on it).

    Raises:
        ConfigError: ``n`` is not a positive integer; and as :func:`sample_trajectory`.
        MeshError: the mesh is empty, not finite or not of a hand-held size in m
            (:func:`check_object_mesh`).
    """
    from tqdm import tqdm

    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ConfigError(f"n must be a positive integer (trajectories); got {n!r}")
    gen = as_generator(rng)
    check_object_mesh(mesh)
    out: list[Trajectory] = []
    for _ in tqdm(range(int(n)), desc="sampling trajectories", unit="traj", disable=not progress):
        out.append(
            sample_trajectory(
                mesh, config, gen, tool_frame=tool_frame, table_height=table_height, camera=camera
            )
        )
    attempts = sum(int(t.metadata["attempts"]) for t in out)
    logger.info("sampled %d trajectories in %d attempts", len(out), attempts)
    return out
