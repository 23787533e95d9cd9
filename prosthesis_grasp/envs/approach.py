"""The simulated user's approach: how the hand is brought to the object in each episode.

An :class:`Approach` turns one episode's :class:`ApproachContext` (the hand, the compiled scene,
the object and its mesh, the table) and the episode's generator into an :class:`ApproachPlan`:
the hand root's trajectory in the object's frame and what the episode's ``info`` reports about
it. The environment moves the plan into the world and follows it; it knows nothing else of
how the plan was made, so approaches can be swapped (``MiaGraspEnv(approach=...)``).

:class:`Seed004Approach` is seed 004's rule (5.1, ``docs/DESIGN.md``): a dome start, a goal
where the aim line meets the mesh, Bezier position and slerp orientation on minimum-jerk timing,
resampled until the open hand keeps above the table.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import mujoco
import numpy as np
import trimesh
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice, check_range
from prosthesis_grasp.envs.scene import CompiledScene
from prosthesis_grasp.errors import ConfigError, UnknownNameError
from prosthesis_grasp.hands import HandSpec
from prosthesis_grasp.objects import ObjectSpec
from prosthesis_grasp.trajectories import Trajectory, TrajectoryConfig, sample_trajectory
from prosthesis_grasp.transforms import quat_to_matrix

__all__ = [
    "APPROACHES",
    "DEFAULT_TRAJECTORY",
    "GRIPS",
    "POWER_GRIP",
    "Approach",
    "ApproachContext",
    "ApproachPlan",
    "Grip",
    "Seed004Approach",
    "hand_shell_points",
    "make_approach",
    "open_hand_points",
]

#: Approach trajectories tried per reset for one whose open hand keeps this clearance (m) above
#: the table during the approach.
_TRAJECTORY_ATTEMPTS = 50
_TABLE_CLEARANCE = 0.005

#: The environment's approach trajectories. Against the trajectory module's defaults: the palm
#: ends 5 mm off the surface (the Mia's rigid fingers only hold what lies against the palm), the
#: user lifts 15 cm (so a held object clears the 10 cm success height with margin), starts lie
#: at least 21 deg above the horizontal (max polar angle 1.2 rad: a seated or standing user
#: reaches down to a table; horizontal approaches put the little finger into the table), the
#: palm's path keeps 5 cm above the table (the little finger reaches 7 cm below it), objects at
#: least 10 cm tall are grasped from the side and every object at three quarters of its height.
#: The last two because the open Mia spans 88 mm from the little fingertip (72 mm below the grasp
#: site) to the thumb tip (16 mm above it): aimed at mid-height, a high start's line meets a
#: can's upper side or top, the thumb closes over the rim and tips the can, and a lower grasp
#: puts the little finger into the table. Measured with the rule-based baseline (synchronised
#: closing), 160 seeded episodes of the seen split: 59 % with both, 49 % with neither; the seen
#: cans 26 of 28 with both, 17 of 28 with neither.
DEFAULT_TRAJECTORY = TrajectoryConfig(
    lift_height=0.15,
    surface_offset=0.005,
    max_start_polar=1.2,
    path_clearance=0.05,
    aim_height=0.75,
    side_grasp_height=0.10,
    # Objects under 10 cm (bowls, flat boxes, irregular): a top grasp puts the open thumb, 95 mm
    # out of the palm, into the table. The palm tilted 40 deg (0.7 rad) from facing down, thumb
    # side up and fingers pointing away from the user, lifts the thumb to 39 mm below the grasp
    # site (fingers' sweep 47 mm); the site at least 4 cm above the table and 2 cm beyond the
    # aim line. Measured (rule-based, seeds 0-39 of the seen low objects): 25 of 40 successes
    # with the tilt, 2 of 40 with a top grasp.
    low_grasp_tilt=0.7,
    low_grasp_height=0.04,
    low_grasp_shift=0.02,
)


@dataclass(frozen=True)
class ApproachContext:
    """What an approach may use to plan one episode's approach.

    Attributes:
        hand: the hand.
        scene: the episode's compiled scene (its ``model`` is shared by the episodes of this
            object and scale: read it, do not change it).
        data: the episode's MuJoCo data on ``scene.model``, object placed, hand not yet; an
            approach may run forward kinematics on it (the environment sets the hand and runs
            ``mj_forward`` after the plan).
        object_spec: the object, already scaled.
        key: ``(object name, scale)``, the key to cache per-object work under.
        mesh: the object's visual mesh in the object frame, scaled (cached per ``key``).
        table_height: the table top's z in the object frame (m).
        control_rate: the environment's control rate (Hz): the trajectory's sample rate.
    """

    hand: HandSpec
    scene: CompiledScene
    data: mujoco.MjData
    object_spec: ObjectSpec
    key: tuple[str, float]
    mesh: trimesh.Trimesh
    table_height: float
    control_rate: float


@dataclass(frozen=True)
class Grip:
    """The grip pattern the simulated user selected for an episode, as a prosthesis user picks
    one (the Mia's grip presets, by app or an EMG gesture) before reaching: the preset the hand
    closes and how far towards it the hand pre-shapes during the reach.

    Attributes:
        name: ``power`` (the open hand closes the cylindrical grasp around the object) or
            ``precision`` (the thumb and index tips close on the sides of a low or small one).
        preset: the hand preset the grip closes (a key of the hand's presets).
        preshape: fraction (0-1) of the preset's closure the hand takes during the reach.
    """

    name: str
    preset: str
    preshape: float = 0.0

    def __post_init__(self) -> None:
        check_choice("grip", self.name, GRIPS)
        check_range("grip pre-shape", self.preshape, 0.0, 1.0)


#: Grip names (:class:`Grip`).
GRIPS = ("power", "precision")
#: The grip of every approach that selects none: the open hand, closed cylindrically.
POWER_GRIP = Grip("power", "cylindrical")


@dataclass(frozen=True)
class ApproachPlan:
    """One episode's approach.

    Attributes:
        trajectory: the hand root's trajectory in the object frame, sampled at the control rate,
            with the events ``goal`` and ``end``.
        info: what the episode reports about the approach, merged into reset()'s ``info`` and
            the last step's.
        grip: the grip the user selected (:data:`POWER_GRIP` unless the approach selects one).
    """

    trajectory: Trajectory
    info: dict[str, Any]
    grip: Grip = POWER_GRIP


@runtime_checkable
class Approach(Protocol):
    """A simulated user's approach: one plan per episode, every draw from ``rng``."""

    name: str

    def sample(self, ctx: ApproachContext, rng: np.random.Generator) -> ApproachPlan:
        """The approach of one episode."""
        ...


def open_hand_points(
    model: mujoco.MjModel, data: mujoco.MjData, scene: CompiledScene, hand: HandSpec
) -> NDArray[np.float64]:
    """Vertices of the open hand's visual shells in the hand root frame (m), ``(N, 3)``.

    Runs ``mj_forward`` on ``data``, whose hand joints must be at zero (the open hand, to within
    0.02 rad): call it on data fresh from ``mj_resetData``.
    """
    return hand_shell_points(model, data, scene, hand)[0]


def hand_shell_points(
    model: mujoco.MjModel, data: mujoco.MjData, scene: CompiledScene, hand: HandSpec
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Vertices of the hand's visual shells in its current posture, in the hand root frame
    (m), ``(N, 3)``, and the body each belongs to, ``(N,)``. Runs ``mj_forward`` on ``data``."""
    root = model.body(scene.prefix + hand.links[0].name).id
    mujoco.mj_forward(model, data)
    r_root, p_root = data.xmat[root].reshape(3, 3), data.xpos[root]
    points, bodies = [], []
    for g in range(model.ngeom):
        if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_MESH or model.geom_group[g] != 2:
            continue
        if model.body_rootid[model.geom_bodyid[g]] != model.body_rootid[root]:
            continue
        mesh = model.geom_dataid[g]
        start, count = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
        world = (
            model.mesh_vert[start : start + count] @ data.geom_xmat[g].reshape(3, 3).T
            + data.geom_xpos[g]
        )
        points.append((world - p_root) @ r_root)
        bodies.append(np.full(count, model.geom_bodyid[g], dtype=np.int64))
    return np.vstack(points), np.concatenate(bodies)


class Seed004Approach:
    """Seed 004's approach (5.1): :func:`~prosthesis_grasp.trajectories.sample_trajectory` with
    :data:`DEFAULT_TRAJECTORY`, resampled until the open hand stays above the table.

    A user does not drive the hand into the table; the trajectory module knows only the palm
    point, so the whole hand's shells are checked here (vectorised over poses and points). Low
    objects may have no clear approach with the open Mia (its thumb stands 77 mm off the palm):
    then the trajectory with the most clearance of 50 is used, and ``info["approach_clearance"]``
    (m, negative = the open hand would reach below the table top) says so.

    Arguments:
        trajectory: the trajectory configuration (:data:`DEFAULT_TRAJECTORY` when ``None``);
            its ``control_rate`` is replaced by ``control_rate``.
        control_rate: the environment's control rate (Hz).
    """

    name = "seed004"

    def __init__(self, trajectory: TrajectoryConfig | None = None, control_rate: float = 20.0):
        self.config = dataclasses.replace(
            trajectory or DEFAULT_TRAJECTORY, control_rate=control_rate
        )
        self._hand_points: dict[str, NDArray[np.float64]] = {}

    def sample(self, ctx: ApproachContext, rng: np.random.Generator) -> ApproachPlan:
        """Sample trajectories until the open hand keeps 5 mm above the table all along the
        approach, or return the clearest of 50."""
        points = self._hand_points.get(ctx.hand.name)
        if points is None:
            points = open_hand_points(ctx.scene.model, ctx.data, ctx.scene, ctx.hand)
            self._hand_points[ctx.hand.name] = points
        table_height = ctx.table_height
        best, best_clearance = None, -np.inf
        for _ in range(_TRAJECTORY_ATTEMPTS):
            trajectory = sample_trajectory(
                ctx.mesh,
                self.config,
                rng,
                tool_frame=ctx.hand.grasp_site.pose,
                table_height=table_height,
            )
            approach = np.asarray(trajectory.times) <= trajectory.events["goal"]
            rotations = quat_to_matrix(np.asarray(trajectory.quaternions)[approach])
            # Only the rotations' z rows are needed: the points' world heights.
            heights = (
                rotations[:, 2, :] @ points.T
                + np.asarray(trajectory.positions)[approach, 2][:, None]
            )
            clearance = float(heights.min()) - table_height
            if clearance > best_clearance:
                best, best_clearance = trajectory, clearance
            if clearance >= _TABLE_CLEARANCE:
                break
        assert best is not None  # the first attempt's clearance beats -inf
        return ApproachPlan(best, {"approach_clearance": best_clearance})


#: Approaches by name: each makes the approach from the environment's trajectory configuration
#: (``None`` for the approach's default) and control rate (Hz).
def _grasp_synthesis(trajectory: TrajectoryConfig | None, control_rate: float) -> Approach:
    # Imported here: approach_v2 builds on this module's interface.
    from prosthesis_grasp.envs.approach_v2 import GraspSynthesisApproach

    return GraspSynthesisApproach(trajectory, control_rate)


def _grasp_synthesis_sweep(trajectory: TrajectoryConfig | None, control_rate: float) -> Approach:
    from prosthesis_grasp.envs.approach_v2 import GraspSynthesisApproach
    from prosthesis_grasp.trajectories.grasps import GraspConfig

    return GraspSynthesisApproach(
        trajectory, control_rate, GraspConfig.with_closing_sweep(), name="v2_sweep"
    )


def _grasp_synthesis_dense(trajectory: TrajectoryConfig | None, control_rate: float) -> Approach:
    from prosthesis_grasp.envs.approach_v2 import GraspSynthesisApproach
    from prosthesis_grasp.trajectories.grasps import GraspConfig

    return GraspSynthesisApproach(
        trajectory, control_rate, GraspConfig(dense_path=True), name="v2_dense"
    )


def _grasp_synthesis_grip(trajectory: TrajectoryConfig | None, control_rate: float) -> Approach:
    from prosthesis_grasp.envs.approach_v2 import GraspSynthesisApproach, PrecisionGrip
    from prosthesis_grasp.trajectories.grasps import GraspConfig

    return GraspSynthesisApproach(
        trajectory,
        control_rate,
        GraspConfig.with_closing_sweep(),
        name="v2_grip",
        precision=PrecisionGrip(),
    )


APPROACHES: dict[str, Callable[[TrajectoryConfig | None, float], Approach]] = {
    "seed004": Seed004Approach,
    "v2": _grasp_synthesis,
    # v2 with standoffs and lateral shifts for every roll, scored with the closing sweep
    # (docs/DESIGN.md, "Approach v2"): a tie with v2 in success, more pushes before the goal.
    "v2_sweep": _grasp_synthesis_sweep,
    # v2's candidates with every hand point checked along the path (GraspConfig.dense_path).
    "v2_dense": _grasp_synthesis_dense,
    # v2_sweep, and a precision grip (pre-shaped pinch) on objects at most 4 cm tall, or at most
    # 3 cm across and 10 cm tall.
    "v2_grip": _grasp_synthesis_grip,
}


def make_approach(
    approach: str | Approach, trajectory: TrajectoryConfig | None, control_rate: float
) -> Approach:
    """The approach named ``approach`` (a key of :data:`APPROACHES`) made with ``trajectory``
    and ``control_rate``, or ``approach`` itself when it implements :class:`Approach`.

    Raises:
        UnknownNameError: a name :data:`APPROACHES` does not hold.
        ConfigError: neither a name nor an :class:`Approach`.
    """
    if isinstance(approach, str):
        if approach not in APPROACHES:
            raise UnknownNameError(
                f"approach must be one of: {', '.join(sorted(APPROACHES))}; got {approach!r}"
            )
        return APPROACHES[approach](trajectory, control_rate)
    if isinstance(approach, Approach):
        return approach
    raise ConfigError(
        f"approach must be one of: {', '.join(sorted(APPROACHES))}, or an object with a name "
        f"and sample(ctx, rng) -> ApproachPlan; got {approach!r}"
    )
