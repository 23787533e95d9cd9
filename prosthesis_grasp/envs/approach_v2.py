"""The simulated user's approach v2: a grasp chosen from the object's geometry, then a reach that
finishes its rotation at a pre-grasp pose and moves straight in.

Where it departs from seed 004 (5.1) and why (measured with the close-at-goal baseline on the
catalog; ``docs/DESIGN.md``, "Approach v2"):

- The goal is not where the line from the start meets the mesh: it is the best of a candidate
  set over approach direction, roll about the approach axis and aim height
  (:func:`~prosthesis_grasp.trajectories.grasps.synthesize_grasps`), found on the convex hull
  (a ray through a mug's or a cup's opening put the palm inside the cavity) and scored by the
  open hand's clearance, the object's tipping ratio, its width across the closing direction and
  the side the thumb closes from. Seed 004 never turns the hand about the approach axis; a thin
  cylinder is grasped thumb-down from the side, which its rule cannot produce.
- The orientation slerp ends at a pre-grasp pose 6-8 cm out along the approach axis, and the
  palm then moves straight in (seed 004 rotates the hand all the way to the goal, so the open
  fingertips sweep through the object).
- The whole open-hand path is checked against the object as well as the table; a path that
  comes too close is resampled and ``info["approach_resamples"]`` counts them.

Still seed 004's: the dome starts (5.1.3, Eq. 5.2), the Bezier positions (Eq. 5.1), slerped
orientations, minimum-jerk timing and human speeds.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import logging
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_range
from prosthesis_grasp.envs.approach import (
    DEFAULT_TRAJECTORY,
    POWER_GRIP,
    ApproachContext,
    ApproachPlan,
    Grip,
    hand_shell_points,
    open_hand_points,
)
from prosthesis_grasp.errors import ConfigError, ModelError
from prosthesis_grasp.trajectories import TrajectoryConfig
from prosthesis_grasp.trajectories.grasps import (
    ClosingSweep,
    GraspCandidate,
    GraspConfig,
    GraspSet,
    HandGeometry,
    HandPoints,
    ObjectGeometry,
    _even_subsample,
    footprint_axes,
    rescored,
    sample_grasp_trajectory,
    synthesize_grasps,
    synthesize_precision_grasps,
)
from prosthesis_grasp.transforms import Pose

__all__ = ["V2_TRAJECTORY", "GraspSynthesisApproach", "PrecisionGrip", "cache_dir"]

logger = logging.getLogger(__name__)

#: The v2 approach's trajectories: the environment's (:data:`~prosthesis_grasp.envs.approach.
#: DEFAULT_TRAJECTORY`: dome, speeds, lift) with a pre-grasp pose 6-8 cm out and a 0.5 s straight
#: final segment; the goal rules of seed 004 (side, low and aim heights) do not apply, the grasp
#: synthesis chooses the goal.
V2_TRAJECTORY = dataclasses.replace(DEFAULT_TRAJECTORY, pregrasp_distance=(0.06, 0.08))


@dataclasses.dataclass(frozen=True)
class PrecisionGrip:
    """When the simulated user selects a precision grip (:class:`~prosthesis_grasp.envs.
    approach.Grip`), and how the hand takes it: on low objects, and on thin short ones.

    A power grasp from the open Mia cannot hold an object less than about 4 cm tall: its open
    thumb stands 82 mm ahead of the grasp site, so wherever the open hand clears the table the
    closing digits meet above such an object (close-at-goal with v2_sweep: 5 of 64 episodes on
    the 16 seen objects at most 35 mm tall or 30 mm across; 0 of 104 random candidates on the
    seen irregulars, flat boxes and small balls, whichever the preset). Pre-shaped part-way to
    the pinch, with the tips' midpoint at the object's mid-height and the line between them
    level across its narrow side, 12 of 12 seen irregular_08 episodes held (docs/DESIGN.md,
    "Approach v2").

    Attributes:
        max_height: objects at most this tall (m) get the grip (the seen objects' limit of the
            power grasp, above).
        max_width: so do objects at most this wide across their footprint's narrow axis (m)
            and at most ``max_thin_height`` tall: a thin, light cylinder is pushed away by the
            power grasp's faster fingers before the thumb meets it (seen cylinder_08 and
            cylinder_10, 19 mm across, 53 and 67 mm tall, 10-15 g: 0 of 16 with the power
            grasp, 8 of 16 with the precision grip on the same seeds) ...
        max_thin_height: ... while a tall one is caught along its height (cylinder_00, 22 x 158
            mm: 8 of 8 with the power grasp, 4 of 8 with the precision grip).
        preset: the hand preset the tips close (``pinch``: thumb and index, the others open).
        preshape: fraction of the preset's closure the hand takes during the reach (the tips
            part to about the object's width: 0.15 of the Mia's pinch leaves the thumb and
            index tip sites 7 cm apart; more pre-shape narrows the gap below the objects'
            widths).
        aims: height fractions of the object at which the tips' midpoint is placed, the
            lower preferred (``aim_weight``): mid-height held irregular_08 12 times in 12, 0.7 of
            its height 2 in 12; 0.6 admits 3-8 times as many poses on the lowest objects.
        aim_weight: the candidates' score per unit of aim fraction (log-odds; -5: 0.5 scores
            0.5 above 0.6).
        table_clearance: least height (m) of the pre-shaped and the closing hand above the
            table at the goal and on the final segment (the power grasp's 5 mm leaves no pose
            at mid-height on objects under about 3.3 cm; the tips brushing the table is how a
            precision grip picks up a flat object, and a table contact fails an episode only
            above 20 N).
        meet: fraction of the preset's closure by which the tips have passed each other (about
            0.6 on the Mia's pinch): the closing hand is checked against the table up to there,
            since beyond it the tips close on the object rather than further.
    """

    max_height: float = 0.04
    max_width: float = 0.03
    max_thin_height: float = 0.1
    preset: str = "pinch"
    preshape: float = 0.15
    aims: tuple[float, ...] = (0.5, 0.6)
    aim_weight: float = -5.0
    table_clearance: float = 0.002
    meet: float = 0.6

    def __post_init__(self) -> None:
        check_range("precision max_height", self.max_height, 0.0, 1.0, unit="m")
        check_range("precision max_width", self.max_width, 0.0, 1.0, unit="m")
        check_range("precision max_thin_height", self.max_thin_height, 0.0, 1.0, unit="m")
        check_range("precision preshape", self.preshape, 0.0, 0.9)
        object.__setattr__(self, "aims", tuple(float(a) for a in self.aims))
        if not self.aims:
            raise ConfigError("precision aims must hold at least one height fraction; got none")
        for aim in self.aims:
            check_range("precision aim", aim, 0.0, 1.0)
        check_range("precision table_clearance", self.table_clearance, 0.0, 0.05, unit="m")
        check_range("precision meet", self.meet, self.preshape, 1.0)

    @property
    def grip(self) -> Grip:
        """The grip an episode reports when the user takes it."""
        return Grip("precision", self.preset, self.preshape)


class GraspSynthesisApproach:
    """Approach v2: grasp synthesis per (object, scale), cached, then one sampled reach per
    episode (:func:`~prosthesis_grasp.trajectories.grasps.sample_grasp_trajectory`).

    Arguments:
        trajectory: the trajectory configuration (:data:`V2_TRAJECTORY` when ``None``); its
            ``control_rate`` is replaced by ``control_rate``, and a ``pregrasp_distance`` of
            ``None`` by V2_TRAJECTORY's.
        control_rate: the environment's control rate (Hz).
        grasp: the candidate set and score (:class:`~prosthesis_grasp.trajectories.grasps.
            GraspConfig` defaults when ``None``).
        name: the approach's name in results (``v2``; ``v2_sweep`` for
            :meth:`~prosthesis_grasp.trajectories.grasps.GraspConfig.with_closing_sweep`).
        precision: when the user selects a precision grip (``None``: never; every episode's
            grip is the power grasp): an object at most ``precision.max_height`` tall gets
            :func:`~prosthesis_grasp.trajectories.grasps.synthesize_precision_grasps`'
            candidates for the hand pre-shaped to the grip, or the power grasp's where none
            is feasible (``info["grip"]`` says which).
    """

    def __init__(
        self,
        trajectory: TrajectoryConfig | None = None,
        control_rate: float = 20.0,
        grasp: GraspConfig | None = None,
        name: str = "v2",
        precision: PrecisionGrip | None = None,
    ) -> None:
        self.name = name
        config = trajectory or V2_TRAJECTORY
        if config.pregrasp_distance is None:
            config = dataclasses.replace(config, pregrasp_distance=V2_TRAJECTORY.pregrasp_distance)
        self.config = dataclasses.replace(config, control_rate=control_rate)
        self.grasp = grasp or GraspConfig()
        self.precision = precision
        self._hands: dict[str, tuple[HandGeometry, HandPoints]] = {}
        self._precision_hands: dict[str, tuple[HandGeometry, HandPoints]] = {}
        self._objects: dict[tuple[str, float], tuple[ObjectGeometry, GraspSet]] = {}
        self._grips: dict[tuple[str, float], Grip] = {}

    def _hand(self, ctx: ApproachContext) -> tuple[HandGeometry, HandPoints]:
        """The open hand in the grasp frame and its points in the root frame (subsampled for
        the path checks), once per hand."""
        cached = self._hands.get(ctx.hand.name)
        if cached is None:
            model, data, scene, hand = ctx.scene.model, ctx.data, ctx.scene, ctx.hand
            root_points = open_hand_points(model, data, scene, hand)  # runs mj_forward
            root = model.body(scene.prefix + hand.links[0].name).id
            r_root, p_root = data.xmat[root].reshape(3, 3), data.xpos[root]
            grasp_inverse = hand.grasp_site.pose.inverse()

            def site(name: str) -> NDArray[np.float64]:
                world = data.site_xpos[model.site(scene.prefix + name).id]
                return grasp_inverse.apply(((world - p_root) @ r_root)[None])[0]

            tips = {s.name: s for s in hand.tip_sites}
            thumb_tip, finger_tip = site(_tip(tips, "thumb")), site(_tip(tips, "index"))
            closing = [grasp_inverse.apply(p) for p in _closing_postures(ctx)]
            sweep = _closing_sweep(ctx)
            geometry = HandGeometry(
                points=grasp_inverse.apply(root_points),
                thumb_tip=thumb_tip,
                finger_tip=finger_tip,
                aperture=hand.max_aperture,
                closing_points=np.vstack(closing) if closing else np.empty((0, 3)),
                sweep=sweep,
            )
            cached = (geometry, HandPoints.of(root_points, self.grasp.path_points))
            self._hands[hand.name] = cached
        return cached

    def _object(self, ctx: ApproachContext) -> tuple[ObjectGeometry, GraspSet]:
        """The object's geometry and its scored candidates, once per (object, scale)."""
        cached = self._objects.get(ctx.key)
        if cached is None:
            hand, _ = self._hand(ctx)
            spec = ctx.object_spec
            geometry = ObjectGeometry.from_pieces(
                ctx.mesh,
                spec.load_hulls(),
                spec.load_spheres(),
                friction=_table_friction(ctx),
                com=spec.com,
            )
            pregrasp = float(max(self.config.pregrasp_distance or (0.08,)))
            grip, candidates = POWER_GRIP, self._precision_candidates(ctx, geometry, pregrasp)
            if candidates:
                assert self.precision is not None  # _precision_candidates found some
                grip = self.precision.grip
            else:
                key = _cache_key(ctx, hand, self.grasp, pregrasp, geometry.friction)
                cached_candidates = _load_candidates(key)
                if cached_candidates is not None:
                    candidates = rescored(cached_candidates, self.grasp)
                else:
                    candidates = synthesize_grasps(
                        geometry,
                        hand,
                        self.grasp,
                        table_height=ctx.table_height,
                        pregrasp_distance=pregrasp,
                    )
                    _save_candidates(key, candidates)
            cached = (geometry, GraspSet.of(candidates))
            self._objects[ctx.key] = cached
            self._grips[ctx.key] = grip
        return cached

    def _precision_candidates(
        self, ctx: ApproachContext, geometry: ObjectGeometry, pregrasp: float
    ) -> list[GraspCandidate]:
        """The precision grip's candidates when the user selects it for this object (low, or
        thin and short: :class:`PrecisionGrip`), cached like the power grasp's; empty
        otherwise, or when no pose of the pre-shaped hand is feasible (an object too wide for
        its tips)."""
        grip = self.precision
        if grip is None or not _wants_precision(geometry, grip):
            return []
        hand, _ = self._precision_hand(ctx, grip)
        # Scored by the aim alone (the power grasp's weights were fitted on power grasps); the
        # start's bearing and the choice noise pick among the feasible poses.
        config = dataclasses.replace(
            self.grasp,
            weights=(("aim_fraction", grip.aim_weight),),
            min_table_clearance=grip.table_clearance,
        )
        key = _cache_key(
            ctx, hand, config, pregrasp, geometry.friction, variant=f"precision {grip!r}"
        )
        candidates = _load_candidates(key)
        if candidates is None:
            candidates = synthesize_precision_grasps(
                geometry,
                hand,
                config,
                aims=grip.aims,
                table_height=ctx.table_height,
                pregrasp_distance=pregrasp,
            )
            _save_candidates(key, candidates)
        if not candidates:
            logger.info(
                "%s: no feasible precision grip for the pre-shaped hand; the user takes the "
                "power grasp",
                ctx.key[0],
            )
        return candidates

    def _precision_hand(
        self, ctx: ApproachContext, grip: PrecisionGrip
    ) -> tuple[HandGeometry, HandPoints]:
        """The hand pre-shaped to ``grip`` (grasp frame) with the pinch's sweep from there,
        and its points in the root frame, once per hand."""
        cached = self._precision_hands.get(ctx.hand.name)
        if cached is None:
            cached = _preshaped_hand(ctx, grip, self.grasp.path_points)
            self._precision_hands[ctx.hand.name] = cached
        return cached

    def grip(self, ctx: ApproachContext) -> Grip:
        """The grip the user takes on this object (and scale)."""
        self._object(ctx)
        return self._grips[ctx.key]

    def candidates(self, ctx: ApproachContext) -> list[GraspCandidate]:
        """The object's feasible candidates, best first (computed once per object and scale)."""
        return list(self._object(ctx)[1].candidates)

    def sample(self, ctx: ApproachContext, rng: np.random.Generator) -> ApproachPlan:
        """Choose a grasp that suits a dome start and sample a clear reach to it."""
        geometry, candidates = self._object(ctx)
        grip = self._grips[ctx.key]
        if grip is POWER_GRIP or self.precision is None:
            _, hand_points = self._hand(ctx)
        else:
            _, hand_points = self._precision_hand(ctx, self.precision)
        result = sample_grasp_trajectory(
            candidates,
            geometry,
            hand_points,
            self.config,
            rng,
            grasp=self.grasp,
            tool_frame=ctx.hand.grasp_site.pose,
            table_height=ctx.table_height,
        )
        info: dict[str, Any] = {
            "approach_clearance": result.table_clearance,
            "approach_object_clearance": result.object_clearance,
            "approach_resamples": result.resamples,
            "grasp": result.candidate.describe(),
        }
        return ApproachPlan(result.trajectory, info, grip)


#: Bumped whenever the synthesis changes what it computes, so cached candidates are recomputed.
_CACHE_VERSION = 3


def cache_dir() -> Path:
    """Where synthesised candidates are kept between processes (the user cache folder's
    ``grasps/``, :func:`~prosthesis_grasp._paths.user_cache_dir`): a (object, scale) costs
    1-4 s to synthesise and every evaluation worker would otherwise repeat it."""
    from prosthesis_grasp._paths import user_cache_dir

    return user_cache_dir() / "grasps"


def _file_digest(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _cache_key(
    ctx: ApproachContext,
    hand: HandGeometry,
    grasp: GraspConfig,
    pregrasp: float,
    friction: float,
    variant: str = "",
) -> str:
    """A digest of everything the candidates depend on: the object's files and scale, the
    hand's points, the configuration, the table, the code's version and the candidate family
    (``variant``: empty for the power grasp's, so that their keys stay what they were)."""
    spec = ctx.object_spec
    digest = hashlib.sha256()
    for part in (
        f"v{_CACHE_VERSION}",
        spec.name,
        _file_digest(spec.visual_mesh),
        _file_digest(spec.collision_file),
        repr(float(spec.scale)),
        repr(tuple(float(v) for v in spec.com)),
        ctx.hand.name,
        repr(grasp.synthesis_key()),
        repr((pregrasp, float(friction), float(ctx.table_height))),
        *((variant,) if variant else ()),
    ):
        digest.update(part.encode())
    arrays = [hand.points, hand.closing_points, hand.thumb_tip, hand.finger_tip]
    if hand.sweep is not None:
        arrays += [hand.sweep.fractions, hand.sweep.thumb, hand.sweep.fingers]
    for array in arrays:
        digest.update(np.ascontiguousarray(array, dtype=np.float64).tobytes())
    return digest.hexdigest()[:32]


def _load_candidates(key: str) -> list[GraspCandidate] | None:
    """The cached candidates under ``key``, or ``None`` (absent or unreadable: recomputed)."""
    path = cache_dir() / f"{key}.json"
    try:
        rows = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    try:
        return [
            GraspCandidate(
                pose=Pose(r["pos"], r["quat"]),
                azimuth=float(r["azimuth"]),
                elevation=float(r["elevation"]),
                roll=float(r["roll"]),
                aim_fraction=float(r["aim_fraction"]),
                features={k: float(v) for k, v in r["features"].items()},
                score=float(r["score"]),
            )
            for r in rows
        ]
    except (KeyError, TypeError, ValueError):
        logger.warning("ignoring a malformed grasp cache file %s", path)
        return None


def _save_candidates(key: str, candidates: list[GraspCandidate]) -> None:
    """Write the candidates under ``key`` (atomically; a failure only costs a recomputation)."""
    from prosthesis_grasp._paths import atomic_write

    rows = [
        {
            "pos": c.pose.pos.tolist(),
            "quat": c.pose.quat.tolist(),
            "azimuth": c.azimuth,
            "elevation": c.elevation,
            "roll": c.roll,
            "aim_fraction": c.aim_fraction,
            "features": {k: float(v) for k, v in c.features.items()},
            "score": c.score,
        }
        for c in candidates
    ]
    try:
        cache_dir().mkdir(parents=True, exist_ok=True)
        with atomic_write(cache_dir() / f"{key}.json") as handle:
            handle.write(json.dumps(rows).encode("utf-8"))
    except OSError as exc:
        logger.warning("could not cache grasp candidates in %s: %s", cache_dir(), exc)


#: Preset and fractions of it whose postures stand for the closing sweep: the power grasp's
#: (the Mia's cylindrical preset, docs/MIA_HAND.md) half and fully closed.
_CLOSING_PRESET = "cylindrical"
_CLOSING_FRACTIONS = (0.5, 1.0)


def _closing_postures(ctx: ApproachContext) -> list[NDArray[np.float64]]:
    """The hand's shell points (root frame) in the closing postures; ``ctx.data``'s joint
    positions are restored afterwards. A hand without the preset gives none."""
    from prosthesis_grasp.hands import MotorModel

    hand, model, data, scene = ctx.hand, ctx.scene.model, ctx.data, ctx.scene
    if _CLOSING_PRESET not in hand.presets:
        return []
    motors = MotorModel(hand)
    closed = motors.preset_positions(_CLOSING_PRESET)
    saved = data.qpos.copy()
    out = []
    try:
        for fraction in _CLOSING_FRACTIONS:
            for joint, value in motors.joint_targets(fraction * closed).items():
                data.qpos[model.joint(scene.prefix + joint).qposadr[0]] = value
            out.append(open_hand_points(model, data, scene, hand))
    finally:
        data.qpos[:] = saved
        mujoco.mj_forward(model, data)
    return out


#: Closure fractions of the closing sweep's postures (:class:`~prosthesis_grasp.trajectories.
#: grasps.ClosingSweep`), every motor at that fraction of its range in the closing preset's
#: direction, as the scripted baselines close (synchronised): an eighth of the closure apart,
#: about 8 mm of fingertip travel on the Mia.
_SWEEP_FRACTIONS = tuple((k + 1) / 8 for k in range(8))
#: Points kept per digit group and posture (an even subsample of its shells' vertices).
_SWEEP_POINTS = 64


def _digit_bodies(ctx: ApproachContext) -> tuple[list[int], list[int]]:
    """The body ids of the thumb's links and of every other digit's."""
    model, scene, links = ctx.scene.model, ctx.scene, ctx.hand.finger_links
    thumb = [model.body(scene.prefix + link).id for link in links["thumb"]]
    others = [
        model.body(scene.prefix + link).id
        for group, names in links.items()
        if group != "thumb"
        for link in names
    ]
    return thumb, others


def _closing_sweep(ctx: ApproachContext) -> ClosingSweep | None:
    """The thumb's and the other digits' shell points (grasp frame) on the way to the closing
    preset closed as far as the motors go; ``ctx.data``'s joint positions are restored
    afterwards. ``None`` for a hand without the preset or without a thumb group."""
    from prosthesis_grasp.hands import MotorModel

    hand, model, data, scene = ctx.hand, ctx.scene.model, ctx.data, ctx.scene
    if _CLOSING_PRESET not in hand.presets or "thumb" not in hand.finger_links:
        return None
    motors = MotorModel(hand)
    closed = motors.range_closure(_CLOSING_PRESET)
    thumb_bodies, finger_bodies = _digit_bodies(ctx)
    grasp_inverse = hand.grasp_site.pose.inverse()
    saved = data.qpos.copy()
    thumb, fingers = [], []
    try:
        for fraction in _SWEEP_FRACTIONS:
            for joint, value in motors.joint_targets(fraction * closed).items():
                data.qpos[model.joint(scene.prefix + joint).qposadr[0]] = value
            points, bodies = hand_shell_points(model, data, scene, hand)
            points = grasp_inverse.apply(points)
            thumb.append(_even_subsample(points[np.isin(bodies, thumb_bodies)], _SWEEP_POINTS))
            fingers.append(_even_subsample(points[np.isin(bodies, finger_bodies)], _SWEEP_POINTS))
    finally:
        data.qpos[:] = saved
        mujoco.mj_forward(model, data)
    return ClosingSweep(np.array(_SWEEP_FRACTIONS), np.stack(thumb), np.stack(fingers))


def _wants_precision(geometry: ObjectGeometry, grip: PrecisionGrip) -> bool:
    """Whether the user selects ``grip`` for this object: at most ``grip.max_height`` tall, or
    at most ``grip.max_width`` across its footprint's narrow axis and ``grip.max_thin_height``
    tall."""
    low, high = geometry.bounds[:, 2]
    height = float(high - low)
    if height <= grip.max_height:
        return True
    return height <= grip.max_thin_height and footprint_axes(geometry)[1] <= grip.max_width


#: Postures of the precision grip's sweep, from the pre-shape to the preset closed.
_PRECISION_SWEEP_STEPS = 8


def _preshaped_hand(
    ctx: ApproachContext, grip: PrecisionGrip, path_points: int
) -> tuple[HandGeometry, HandPoints]:
    """The hand pre-shaped to ``grip.preshape`` of ``grip.preset``: its shells and tips (grasp
    frame), the closing sweep of the thumb and the other digits from there to the preset
    closed (fractions of the closure beyond the pre-shape), the postures up to ``grip.meet``
    as its closing points (checked against the table), the gap between the tips as its
    aperture; and its shells in the root frame for the path checks. ``ctx.data``'s joint
    positions are restored afterwards.

    Raises:
        ModelError: the hand has no ``grip.preset``, or no thumb or index tip site.
    """
    from prosthesis_grasp.hands import MotorModel

    hand, model, data, scene = ctx.hand, ctx.scene.model, ctx.data, ctx.scene
    if grip.preset not in hand.presets or "thumb" not in hand.finger_links:
        raise ModelError(
            f"a precision grip needs the {grip.preset!r} preset and a thumb on hand "
            f"{hand.name!r}; its presets are: {', '.join(sorted(hand.presets))}"
        )
    motors = MotorModel(hand)
    closed = motors.range_closure(grip.preset)
    tips = {s.name: s for s in hand.tip_sites}
    thumb_site, finger_site = _tip(tips, "thumb"), _tip(tips, "index")
    root = model.body(scene.prefix + hand.links[0].name).id
    thumb_bodies, finger_bodies = _digit_bodies(ctx)
    grasp_inverse = hand.grasp_site.pose.inverse()
    saved = data.qpos.copy()

    def pose(fraction: float) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        for joint, value in motors.joint_targets(fraction * closed).items():
            data.qpos[model.joint(scene.prefix + joint).qposadr[0]] = value
        return hand_shell_points(model, data, scene, hand)  # runs mj_forward

    def site(name: str) -> NDArray[np.float64]:
        r_root, p_root = data.xmat[root].reshape(3, 3), data.xpos[root]
        world = data.site_xpos[model.site(scene.prefix + name).id]
        return grasp_inverse.apply(((world - p_root) @ r_root)[None])[0]

    try:
        root_points, _ = pose(grip.preshape)
        thumb_tip, finger_tip = site(thumb_site), site(finger_site)
        steps = np.arange(1, _PRECISION_SWEEP_STEPS + 1) / _PRECISION_SWEEP_STEPS
        thumb, fingers, closing = [], [], []
        for step in steps:
            fraction = grip.preshape + (1.0 - grip.preshape) * float(step)
            points, bodies = pose(fraction)
            points = grasp_inverse.apply(points)
            thumb.append(_even_subsample(points[np.isin(bodies, thumb_bodies)], _SWEEP_POINTS))
            fingers.append(_even_subsample(points[np.isin(bodies, finger_bodies)], _SWEEP_POINTS))
            if fraction <= grip.meet + 1e-9:
                closing.append(points)
    finally:
        data.qpos[:] = saved
        mujoco.mj_forward(model, data)
    geometry = HandGeometry(
        points=grasp_inverse.apply(root_points),
        thumb_tip=thumb_tip,
        finger_tip=finger_tip,
        aperture=float(np.linalg.norm(thumb_tip - finger_tip)),
        closing_points=np.vstack(closing) if closing else np.empty((0, 3)),
        sweep=ClosingSweep(steps, np.stack(thumb), np.stack(fingers)),
    )
    return geometry, HandPoints.of(root_points, path_points)


def _tip(tips: dict[str, Any], finger: str) -> str:
    """The tip site of ``finger`` (``<finger>_tip``)."""
    name = f"{finger}_tip"
    if name not in tips:
        raise ModelError(
            f"the v2 approach needs a {name!r} tip site on the hand; its tip sites are "
            f"{', '.join(sorted(tips))}"
        )
    return name


def _table_friction(ctx: ApproachContext) -> float:
    """The object-table sliding friction the tipping ratio uses, as compiled (a reset's
    randomisation must not change the cached candidates): the explicit object-table pairs'
    coefficient, or MuJoCo's rule for the two geoms (the larger) in a scene without pairs."""
    scene = ctx.scene
    if len(scene.table_pairs):
        return float(np.min(scene.default_table_friction[:, 0]))
    table = float(scene.model.geom_friction[scene.table_geom, 0])
    return float(np.min(np.maximum(scene.default_friction[:, 0], table)))
