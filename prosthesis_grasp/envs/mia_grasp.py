"""MiaGraspEnv: a prosthesis user's approach, grasp, lift and hold with the Mia hand."""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from prosthesis_grasp._checks import as_array, check_choice, check_range
from prosthesis_grasp.emg import (
    AUTONOMY_MODES,
    EmgTrigger,
    EpisodeEvent,
    SimulatedSource,
    TriggerConfig,
    TriggerState,
    UserConfig,
)
from prosthesis_grasp.envs.rewards import Outcome, RewardConfig, SuccessConfig
from prosthesis_grasp.envs.scene import GEOM_CODES, TABLE_HEIGHT, CompiledScene, build_scene
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hands import MotorModel, get_hand
from prosthesis_grasp.objects import Catalog, ObjectSpec
from prosthesis_grasp.perception import (
    CAMERA_PRESETS,
    NoiseConfig,
    PerceptionConfig,
    PerceptionPipeline,
    camera_preset,
)
from prosthesis_grasp.trajectories import TrajectoryConfig, sample_trajectory
from prosthesis_grasp.transforms import (
    Pose,
    quat_from_scipy,
    quat_multiply,
    quat_to_matrix,
)

__all__ = ["RESET_OPTIONS", "DomainRandomization", "MiaGraspEnv"]

#: Trigger states in the observation's one-hot, in TriggerState order.
_TRIGGER_STATES = tuple(TriggerState)
#: Extra time after the trajectory's end during which the hand holds still (s): covers the
#: success hold time with margin.
_END_HOLD_S = 1.0
#: Largest magnitude of any state value before the episode is declared unstable (m, rad, m/s).
_STATE_LIMIT = 1e3
#: Approach trajectories tried per reset for one whose open hand keeps this clearance (m) above
#: the table during the approach.
_TRAJECTORY_ATTEMPTS = 50
_TABLE_CLEARANCE = 0.005
#: Keys ``reset(options=...)`` accepts.
RESET_OPTIONS = ("object", "scale")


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
class DomainRandomization:
    """Per-episode randomisation, every draw from the episode's seed.

    Attributes:
        mass_scale: (low, high) factor on the object's mass.
        friction_scale: (low, high) factor on the object's sliding friction.
        scales: object scale factors to choose from (each compiled once and cached).
        position_jitter: half-width (m) of the object's uniform x-y placement around the table
            centre.
        yaw: randomise the object's yaw uniformly over a turn.
        mount_translation: sigma (m) of the per-episode camera mount offset per axis.
        mount_rotation: sigma (rad) of the per-episode camera mount rotation per axis.
    """

    mass_scale: tuple[float, float] = (0.8, 1.2)
    friction_scale: tuple[float, float] = (0.8, 1.2)
    scales: tuple[float, ...] = (0.9, 1.0, 1.1)
    position_jitter: float = 0.03
    yaw: bool = True
    mount_translation: float = 0.003
    mount_rotation: float = 0.02

    def __post_init__(self) -> None:
        for name in ("mass_scale", "friction_scale"):
            low, high = getattr(self, name)
            if not 0.0 < low <= high:
                raise ConfigError(
                    f"{name} must be (low, high) with 0 < low <= high; got {getattr(self, name)}"
                )
        if not self.scales or any(not 0.5 <= s <= 2.0 for s in self.scales):
            raise ConfigError(f"scales must be factors in [0.5, 2]; got {self.scales}")
        check_range("position jitter", self.position_jitter, 0.0, 0.2, unit="m")

    @classmethod
    def none(cls) -> DomainRandomization:
        """No randomisation (nominal object, centred, no yaw, no mount error)."""
        return cls((1.0, 1.0), (1.0, 1.0), (1.0,), 0.0, False, 0.0, 0.0)


def _open_viewer(model: mujoco.MjModel, data: mujoco.MjData) -> Any:
    """MuJoCo's passive viewer on ``model`` and ``data``.

    GLFW is initialised here first because MuJoCo's viewer ends the process (exit status 1,
    "could not initialize GLFW") instead of raising when it cannot open a window.

    Raises:
        ConfigError: no display can be opened (GLFW does not initialise).
    """
    import mujoco.viewer

    reasons: list[str] = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            import glfw

            ok = bool(glfw.init())
        except Exception as exc:  # no GLFW library, or glfw.ERROR_REPORTING = "raise"
            ok = False
            reasons.append(str(exc))
    reasons[:0] = [str(w.message) for w in caught]
    if not ok:
        reason = "; ".join(reasons) or "glfw.init() failed"
        raise ConfigError(
            "render_mode 'human' needs a display for MuJoCo's viewer and none can be opened "
            f"({reason}); on a headless machine use render_mode 'rgb_array' or 'depth_array'"
        )
    return mujoco.viewer.launch_passive(model, data)


class MiaGraspEnv(gym.Env, EzPickle):
    """Grasp with a free-floating Prensilia Mia hand moved along a human-like approach.

    ## Description
    A simulated user moves the hand (free joint behind a mocap weld, so contacts stay physical)
    from a start pose on a dome around an object to a goal pose at the object's surface
    (seed 004 5.1; ``docs/DESIGN.md`` names the sources), dwells, lifts it and holds. The agent
    drives the three finger motors, sees a fused point cloud (wrist depth camera + the hand's
    imagined cloud, seed 004 5.2) and its proprioception. An optional EMG trigger gates closing
    as a prosthesis user would.
    Approaches (``DEFAULT_TRAJECTORY``): objects at least 10 cm tall are met from the side at
    three quarters of their height, lower ones with the palm tilted 0.7 rad from facing down
    (the thumb's side up), so that the open thumb clears the table.

    ## Action Space
    ``Box(-1, 1, (3,))`` (``(6,)`` with ``wrist_correction``); values outside are clipped to
    it (with a warning, once per env), NaN or infinite values raise.

    | index | meaning | range | unit | MJCF |
    |---|---|---|---|---|
    | 0 | thumb motor velocity | [-1, 1] | fraction of 2.30 rad/s | ``thumb`` |
    | 1 | MRL motor velocity | [-1, 1] | fraction of 4.60 rad/s | ``mrl`` |
    | 2 | index motor velocity (signed: < 0 opposes the thumb) | [-1, 1] | fraction of 4.60 rad/s | ``index``, ``thumb_opp`` |
    | 3-5 | wrist correction rate about the grasp frame's x, y, z | [-1, 1] | fraction of 1 rad/s | mocap |

    ## Observation Space
    ``Dict``:

    | key | shape | meaning |
    |---|---|---|
    | ``points`` | (N, 5) | fused cloud in the hand (palm) frame (m): x, y, z, then one-hot observed / imagined ([0, 0] = padding); N = ``n_points`` + ``n_imagined`` |
    | ``proprio`` | (6,) | motor positions normalised to [-1, 1] over each range, then velocities as fractions of max speed |
    | ``task`` | (7,) | approach phase in [0, 1], time to the goal (s), one-hot trigger state (idle, engaged, closing, holding, releasing) |
    | ``depth`` | (H, W) | optional (``obs_images``): the wrist depth image (m, 0 = no return) |
    | ``rgb`` | (480, 640, 3) | optional (``obs_images``): the scene camera |

    ## Rewards
    Weighted terms of :class:`~prosthesis_grasp.envs.rewards.RewardConfig` (each in
    ``info["reward_terms"]``): reach (fingertips to object, late in the approach), contact (any;
    thumb + another group), lift while gripped, control penalty, success bonus, failure penalty.
    ``sparse_reward=True``: 1 on success, else 0.

    ## Starting State
    Hand open at the trajectory's start pose, object at rest on the table (pose, mass, friction,
    scale randomised, :class:`DomainRandomization`), trigger idle (engaged when no EMG is used).

    ## Episode End
    Terminated on success, table collision, drop, instability, cancel, or at the end of the
    trajectory plus 1 s of hold (outcome by :class:`~prosthesis_grasp.envs.rewards.Outcome`).
    ``info["outcome"]``, ``info["is_success"]``, ``info["time_to_grasp"]`` at the last step.

    ## Arguments
    ``hand`` (``mia_right``), ``split`` (``seen``/``unseen``), ``split_kind``
    (``instance``/``category``), ``objects`` (names, overrides the split), ``camera``
    (``realsense_d415``/``picoflexx``), ``render_size`` ((64, 48) px), ``control_hz`` (20),
    ``n_points`` (512), ``n_imagined`` (96), ``memory_frames`` (8), ``wrist_correction``,
    ``action_noise`` and ``obs_noise`` (fractions of the range, Gaussian sigma), ``reward``,
    ``success``, ``sparse_reward``, ``randomization``, ``trajectory``, ``emg``
    (``None``/``"simulated"``), ``autonomy`` (``autonomous``/``confirm``), ``preshape_limit``
    (0.35), ``obs_images``, ``render_mode``.

    ## Version History
    - v0: first release.
    """

    #: ``render_fps`` is the default control rate; each env's own ``metadata`` carries its
    #: ``control_hz`` (one rendered frame per step). Not a ClassVar: gymnasium.Env declares
    #: ``metadata`` an instance attribute, and __init__ sets each env's own.
    metadata: dict[str, Any] = {  # noqa: RUF012
        "render_modes": ["rgb_array", "depth_array", "human"],
        "render_fps": 20.0,
    }

    def __init__(
        self,
        hand: str = "mia_right",
        split: str = "seen",
        split_kind: str = "instance",
        objects: Sequence[str] | None = None,
        camera: str = "picoflexx",
        render_size: tuple[int, int] = (64, 48),
        control_hz: float = 20.0,
        n_points: int = 512,
        n_imagined: int = 96,
        memory_frames: int = 8,
        wrist_correction: bool = False,
        action_noise: float = 0.0,
        obs_noise: float = 0.0,
        reward: RewardConfig | None = None,
        success: SuccessConfig | None = None,
        sparse_reward: bool = False,
        randomization: DomainRandomization | None = None,
        trajectory: TrajectoryConfig | None = None,
        emg: str | None = None,
        autonomy: str = "autonomous",
        preshape_limit: float = 0.35,
        obs_images: bool = False,
        render_mode: str | None = None,
        catalog: Catalog | None = None,
    ) -> None:
        EzPickle.__init__(
            self,
            hand,
            split,
            split_kind,
            objects,
            camera,
            render_size,
            control_hz,
            n_points,
            n_imagined,
            memory_frames,
            wrist_correction,
            action_noise,
            obs_noise,
            reward,
            success,
            sparse_reward,
            randomization,
            trajectory,
            emg,
            autonomy,
            preshape_limit,
            obs_images,
            render_mode,
            catalog,
        )
        if render_mode is not None:
            check_choice("render mode", render_mode, self.metadata["render_modes"])
        check_choice("camera preset", camera, CAMERA_PRESETS)
        check_choice("autonomy mode", autonomy, AUTONOMY_MODES)
        if emg is not None:
            check_choice("emg source", emg, ("simulated",))
        check_range("control rate", control_hz, 5.0, 100.0, unit="Hz")
        check_range("action noise", action_noise, 0.0, 1.0)
        check_range("observation noise", obs_noise, 0.0, 1.0)
        check_range("pre-shape limit", preshape_limit, 0.0, 1.0)
        self.render_mode = render_mode
        self.metadata = {**type(self).metadata, "render_fps": float(control_hz)}
        self.spec_hand = get_hand(hand)
        self.catalog = catalog if catalog is not None else Catalog.load()
        if objects is not None:
            # One name is a one-object list (a str is a Sequence of its letters otherwise).
            names = (objects,) if isinstance(objects, str) else tuple(objects)
            if not names:
                raise ConfigError(
                    "objects must name at least one catalog object; got an empty list "
                    "(give objects=None to use the split)"
                )
            self.object_names = tuple(self.catalog.get(n).name for n in names)
        else:
            check_choice("split kind", split_kind, ("instance", "category"))
            check_choice("split", split, ("seen", "unseen"))
            self.object_names = tuple(o.name for o in self.catalog.split(split_kind, split))
            if not self.object_names:
                raise ConfigError(f"split {split_kind}:{split} holds no objects")
        self.camera_spec = camera_preset(camera).with_render_size(*render_size)
        self.randomization = randomization or DomainRandomization()
        self.reward_config = reward or RewardConfig()
        self.success_config = success or SuccessConfig()
        self.sparse_reward = sparse_reward
        self.wrist_correction = wrist_correction
        self.action_noise = action_noise
        self.obs_noise = obs_noise
        self.preshape_limit = preshape_limit
        self.obs_images = obs_images
        self.control_dt = 1.0 / control_hz
        self.trajectory_config = dataclasses.replace(
            trajectory or DEFAULT_TRAJECTORY, control_rate=control_hz
        )
        self.perception_config = PerceptionConfig(
            camera=self.camera_spec,
            n_observed=n_points,
            n_imagined=n_imagined,
            memory_frames=memory_frames,
            table_height=TABLE_HEIGHT,
            # 15 mm: the PicoFlexx's depth noise (2 % at 1 m, growing with distance) lifts table
            # points above a 5 mm margin; 0.6 m: beyond the dome's 0.55 m nothing matters.
            table_margin=0.015,
            workspace_radius=0.6,
            # Measured in this scene (bench/env.py, 64 x 48): the GL render takes 0.7-1.9 ms per
            # frame against 1.9-4.2 ms for mj_multiRay, whose cost grows with the objects'
            # visual mesh triangles (1,500-2,500 here); both agree within 2 mm.
            backend="gl",
            noise=NoiseConfig(
                mount_translation=self.randomization.mount_translation,
                mount_rotation=self.randomization.mount_rotation,
            ),
        )
        self.motors = MotorModel(self.spec_hand)
        self._m_low = np.array([m.range[0] for m in self.spec_hand.motors])
        self._m_high = np.array([m.range[1] for m in self.spec_hand.motors])
        self._m_speed = np.array([m.max_speed for m in self.spec_hand.motors])
        self._open = self.motors.preset_positions("open")
        #: Largest |motor position| (rad) while the trigger allows pre-shaping only.
        self._preshape_span = preshape_limit * np.maximum(np.abs(self._m_low), np.abs(self._m_high))
        self._emg_mode = emg
        self._autonomy = autonomy
        self._trigger: EmgTrigger | None = None
        self._scenes: dict[tuple[str, float], tuple[CompiledScene, PerceptionPipeline]] = {}
        self._renderer: mujoco.Renderer | None = None
        self._viewer: Any = None
        self._viewer_model: mujoco.MjModel | None = None
        #: Whether the last reset() completed: step() refuses to continue an episode whose
        #: reset raised part-way (its state mixes two episodes).
        self._episode_ready = False
        #: Whether the out-of-range action warning has been given (once per env).
        self._clip_warned = False
        n_motors = len(self.spec_hand.motors)
        self.action_space = spaces.Box(
            -1.0, 1.0, (n_motors + (3 if wrist_correction else 0),), dtype=np.float32
        )
        n_total = n_points + n_imagined
        obs: dict[str, spaces.Space[Any]] = {
            "points": spaces.Box(-np.inf, np.inf, (n_total, 5), dtype=np.float32),
            "proprio": spaces.Box(-1.0, 1.0, (2 * n_motors,), dtype=np.float32),
            "task": spaces.Box(-np.inf, np.inf, (2 + len(_TRIGGER_STATES),), dtype=np.float32),
        }
        if obs_images:
            w, h = render_size
            obs["depth"] = spaces.Box(0.0, np.inf, (h, w), dtype=np.float32)
            obs["rgb"] = spaces.Box(0, 255, (480, 640, 3), dtype=np.uint8)
        self.observation_space = spaces.Dict(obs)
        self._scene: CompiledScene | None = None
        self.data: mujoco.MjData | None = None
        self._data_model: mujoco.MjModel | None = None
        self._open_hand_points: NDArray[np.float64] | None = None
        self._meshes: dict[tuple[str, float], Any] = {}
        self._renderer_model: mujoco.MjModel | None = None
        # Step-path constants: the substep fractions per physics timestep (_substep_fractions);
        # set at each reset, where the scene and MjData change: views of the mocap row and the
        # controls (indexing data.mocap_pos and friends builds a new array object each time, 3
        # per substep; measured 16 us per step with the views, 23 us indexing) and the geoms'
        # codes as a Python list
        # (fast to index one by one in _contacts).
        self._fractions_cache: tuple[float, int, NDArray[np.float64]] | None = None
        self._substep_views: tuple[NDArray[np.float64], ...] = ()
        self._geom_codes: list[int] = []
        # The motor ranges as Python floats for _proprio.
        self._proprio_ranges = (
            self._m_low.tolist(),
            (self._m_high - self._m_low).tolist(),
            self._m_speed.tolist(),
            (self._m_low < 0.0).tolist(),
        )

    # ------------------------------------------------------------------------------ scenes
    def _scene_for(self, name: str, scale: float) -> tuple[CompiledScene, PerceptionPipeline]:
        key = (name, scale)
        if key not in self._scenes:
            obj: ObjectSpec = self.catalog.get(name)
            if scale != 1.0:
                obj = obj.with_scale(scale)
            compiled = build_scene(self.spec_hand, obj, self.camera_spec)
            pipeline = PerceptionPipeline(
                compiled.model,
                compiled.camera,
                self.perception_config,
                hand_bodies=compiled.hand_bodies,
                hand_body=compiled.hand_bodies[0],
            )
            self._scenes[key] = (compiled, pipeline)
        return self._scenes[key]

    @property
    def model(self) -> mujoco.MjModel:
        """The compiled model of the current episode."""
        if self._scene is None:
            raise ConfigError("the environment has no episode yet; call reset() first")
        return self._scene.model

    # ------------------------------------------------------------------------------ reset
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, NDArray], dict[str, Any]]:
        """Start an episode; ``options`` may name ``object`` (a catalog name) and ``scale``.

        Raises:
            UnknownNameError: an option other than those in :data:`RESET_OPTIONS`, or an object
                the catalog does not hold.
            ConfigError: ``scale`` outside [0.5, 2].
        """
        self._episode_ready = False
        super().reset(seed=seed)
        rng = self.np_random
        if options is None:
            options = {}
        elif not isinstance(options, Mapping):
            raise ConfigError(
                f"reset options must be a dict with keys among {', '.join(RESET_OPTIONS)}; "
                f"got {options!r}"
            )
        for key in options:
            check_choice("reset option", key, RESET_OPTIONS)
        rand = self.randomization
        name = options.get("object") or self.object_names[int(rng.integers(len(self.object_names)))]
        self.catalog.get(name)  # an unknown name raises, listing the catalog's
        # Drawn even when the options give a scale, so the episode's later draws are the same
        # either way.
        drawn_scale = float(rand.scales[int(rng.integers(len(rand.scales)))])
        if options.get("scale") is None:
            scale = drawn_scale
        else:
            scale = check_range("reset option scale", options["scale"], 0.5, 2.0)
        scene, pipeline = self._scene_for(name, scale)
        self._scene, self._pipeline = scene, pipeline
        model = scene.model
        if self.data is None or self._data_model is not model:
            self.data = mujoco.MjData(model)
            self._data_model = model
        data = self.data
        mujoco.mj_resetData(model, data)
        mocap = scene.mocap_id
        self._substep_views = (data.mocap_pos[mocap], data.mocap_quat[mocap], data.ctrl)
        self._geom_codes = scene.geom_code.tolist()
        obj = self.catalog.get(name)
        self._object_name, self._category = name, obj.category

        # Object: mass, friction, pose on the table.
        model.body_mass[scene.object_body] = scene.default_mass * rng.uniform(*rand.mass_scale)
        model.geom_friction[scene.object_geoms, 0] = scene.default_friction[:, 0] * rng.uniform(
            *rand.friction_scale
        )
        xy = rng.uniform(-rand.position_jitter, rand.position_jitter, 2)
        yaw = rng.uniform(-np.pi, np.pi) if rand.yaw else 0.0
        object_pose = Pose(
            (xy[0], xy[1], TABLE_HEIGHT + 0.0005), (np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2))
        )
        adr = scene.object_qpos
        data.qpos[adr : adr + 3] = object_pose.pos
        data.qpos[adr + 3 : adr + 7] = object_pose.quat

        # The trajectory is sampled in the object's frame, on its cached mesh (and ray tree),
        # then moved into the world: the object's pose is a yaw and a horizontal shift, which
        # keep the vertical that the dome and Eq. 5.2 use, so this equals sampling in the world.
        self.trajectory = self._sample_clear_trajectory(
            self._mesh_for(name, scale), rng, table_height=TABLE_HEIGHT - object_pose.pos[2]
        )
        self.object_pose = object_pose  # the trajectory's frame in the world
        traj = self.trajectory
        self._traj_pos = object_pose.apply(np.asarray(traj.positions))
        self._traj_quat = quat_multiply(
            np.broadcast_to(object_pose.quat, np.shape(traj.quaternions)), traj.quaternions
        )
        self._t_goal = float(traj.events["goal"])
        self._t_end = float(traj.events["end"]) + _END_HOLD_S
        hand = scene.hand_root_qpos
        data.qpos[hand : hand + 3] = self._traj_pos[0]
        data.qpos[hand + 3 : hand + 7] = self._traj_quat[0]
        data.mocap_pos[scene.mocap_id] = self._traj_pos[0]
        data.mocap_quat[scene.mocap_id] = self._traj_quat[0]
        self._wrist = np.zeros(3)

        self.motors.reset("open")
        data.ctrl[:] = self.motors.servo_targets()
        mujoco.mj_forward(model, data)
        for j, v in self.motors.joint_targets().items():
            data.qpos[model.joint(scene.prefix + j).qposadr[0]] = v
        mujoco.mj_forward(model, data)
        pipeline.reset(rng)

        # The EMG trigger: the user initiates when the approach starts.
        if self._emg_mode is not None:
            if self._trigger is None:
                config = TriggerConfig(mode=self._autonomy)
                source = SimulatedSource(user=UserConfig(autonomy=self._autonomy))
                calibration = source.calibrate(config, np.random.default_rng(0))
                self._trigger = EmgTrigger(config, calibration, source)
            self._trigger.reset(rng)
            self._trigger.notify(EpisodeEvent.APPROACH_STARTED)

        self._time = 0.0
        self._step_index = 0
        self._rest_height = float(data.xpos[scene.object_body][2])
        self._rest_xy = data.xpos[scene.object_body][:2].copy()
        self._touched = False
        self._held = False
        self._closed_early = False
        self._pushed = False
        self._grasp_time = float("nan")
        self._hold_elapsed = 0.0
        self._near_goal_sent = False
        self._grasp_sent = False
        self._last_obs: dict[str, NDArray] | None = None
        self._baseline_warnings = self._warning_count()
        obs = self._observation(self._contacts())
        info = {
            "object": name,
            "category": obj.category,
            "scale": scale,
            "approach_clearance": self._approach_clearance,
        }
        if self.render_mode == "human":
            self.render()
        self._episode_ready = True
        return obs, info

    def _hand_points(self) -> NDArray[np.float64]:
        """Vertices of the open hand's visual shells in the hand root frame (m), computed once:
        what a trajectory must keep above the table."""
        if self._open_hand_points is None:
            assert self._scene is not None and self.data is not None
            spec = self.spec_hand
            model, data = self._scene.model, self.data
            root = model.body(self._scene.prefix + spec.links[0].name).id
            mujoco.mj_forward(model, data)  # joints at zero: the open hand, to within 0.02 rad
            r_root, p_root = data.xmat[root].reshape(3, 3), data.xpos[root]
            points = []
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
            self._open_hand_points = np.vstack(points)
        return self._open_hand_points

    def _mesh_for(self, name: str, scale: float) -> Any:
        """The object's visual mesh (object frame, scaled), loaded once per (object, scale)."""
        key = (name, scale)
        if key not in self._meshes:
            obj = self.catalog.get(name)
            self._meshes[key] = (obj if scale == 1.0 else obj.with_scale(scale)).load_mesh()
        return self._meshes[key]

    def _sample_clear_trajectory(
        self, mesh: Any, rng: np.random.Generator, *, table_height: float
    ) -> Any:
        """Sample approach trajectories until the open hand stays above the table all along.

        A user does not drive the hand into the table; the trajectory module knows only the palm
        point, so the whole hand's shells are checked here (vectorised over poses and points).
        Low objects may have no clear approach with the open Mia (its thumb stands 77 mm off
        the palm): then the trajectory with the most clearance of :data:`_TRAJECTORY_ATTEMPTS`
        is used, and ``info["approach_clearance"]`` (m, negative = the open hand would reach
        below the table top) says so.
        """
        points = self._hand_points()
        best, best_clearance = None, -np.inf
        for _ in range(_TRAJECTORY_ATTEMPTS):
            trajectory = sample_trajectory(
                mesh,
                self.trajectory_config,
                rng,
                tool_frame=self.spec_hand.grasp_site.pose,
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
        self._approach_clearance = best_clearance
        return best

    # ------------------------------------------------------------------------------ step
    def step(self, action: NDArray) -> tuple[dict[str, NDArray], float, bool, bool, dict[str, Any]]:
        """Advance one control step (``1 / control_hz`` s) under a normalised action.

        Raises:
            ConfigError: before the first reset(), after a reset() that raised, or an action of
                the wrong shape or with NaN / infinite values.
        """
        if self._scene is None or self.data is None:
            raise ConfigError("step() before reset(): call reset() first")
        if not self._episode_ready:
            raise ConfigError(
                "step() after a reset() that raised: the episode it began is incomplete; "
                "call reset() first"
            )
        a = self._checked_action(action)
        rng = self.np_random
        if self.action_noise > 0.0:
            a = np.clip(a + rng.normal(0.0, 2.0 * self.action_noise, a.shape), -1.0, 1.0)
        data, model = self.data, self._scene.model
        n_motors = len(self._m_low)
        velocity = a[:n_motors]

        # The trigger gates the motors: no motion before initiation, pre-shape only until
        # closing is allowed, forced opening on cancel or release.
        c0 = self.motors.servo_targets()
        trigger = self._trigger
        if self._trigger_state() == TriggerState.IDLE:
            pass  # before the user's initiation nothing moves
        elif trigger is not None and trigger.opening_requested:
            self.motors.set_position_targets(self._open)
            self.motors.step(self.control_dt)
        else:
            # The action is checked and clipped to [-1, 1] (again after noise): the motors skip
            # checking it again.
            self.motors.advance_velocity(velocity, self.control_dt)
            if trigger is not None and not trigger.closing_allowed:
                span = self._preshape_span
                limited = np.clip(self.motors.positions, -span, span)
                self.motors.positions = np.clip(limited, self._m_low, self._m_high)
                self.motors.set_position_targets(self.motors.positions)
        c1 = self.motors.servo_targets()

        # Mocap along the trajectory (with the optional wrist correction), servo targets
        # interpolated over the physics substeps.
        i0 = min(self._step_index, len(self._traj_pos) - 1)
        i1 = min(self._step_index + 1, len(self._traj_pos) - 1)
        p0, p1 = self._traj_pos[i0], self._traj_pos[i1]
        q0, q1 = self._traj_quat[i0], self._traj_quat[i1]
        if self.wrist_correction:
            self._wrist = np.clip(self._wrist + a[n_motors:] * 1.0 * self.control_dt, -0.3, 0.3)
        timestep = model.opt.timestep
        n_sub, fractions = self._substep_fractions(timestep)
        positions = p0 + fractions * (p1 - p0)
        if np.dot(q0, q1) < 0.0:
            q1 = -q1
        quats = self._unit_quats(q0 + fractions * (q1 - q0))
        if self.wrist_correction and np.any(self._wrist != 0.0):
            positions, quats = self._apply_wrist(positions, quats)
        ctrl = c0 + fractions * (c1 - c0)
        mocap_pos, mocap_quat, data_ctrl = self._substep_views
        step = mujoco.mj_step
        for k in range(n_sub):
            mocap_pos[:] = positions[k]
            mocap_quat[:] = quats[k]
            data_ctrl[:] = ctrl[k]
            step(model, data)
        self._time += n_sub * timestep
        self._step_index += 1

        if self._unstable():
            return self._finish_unstable()
        if self._trigger is not None:
            self._trigger.advance(self.control_dt)
        contacts = self._contacts()
        reward, terms, outcome = self._evaluate(contacts, a)
        obs = self._observation(contacts)
        info: dict[str, Any] = {"reward_terms": terms}
        if outcome is not None:
            info.update(self._final_info(outcome))
        if self.render_mode == "human":
            self.render()
        return obs, reward, outcome is not None, False, info

    def _checked_action(self, action: NDArray) -> NDArray[np.float64]:
        """The action as a new float64 array, checked for shape and finiteness and clipped to
        the action space [-1, 1] (as SB3 clips a policy's actions; the first clipped action of
        an env is warned about)."""
        shape = self.action_space.shape
        if type(action) is np.ndarray and action.dtype.kind == "f" and action.shape == shape:
            # The common case (a float array of the right shape): the same float64 copy as
            # as_array without its generic conversion, and the tests on Python floats (3 or 6
            # of them), 3 us per step against 9 us for the numpy calls.
            a = action.astype(np.float64)
            values = a.tolist()
            if all(math.isfinite(v) for v in values):
                if max(abs(v) for v in values) <= 1.0:
                    return a
                return self._clipped(a)
        # Anything else (lists, wrong shapes, non-finite values): as_array words the error.
        a = as_array("action", action, shape)
        if np.any(np.abs(a) > 1.0):
            return self._clipped(a)
        return a

    def _clipped(self, action: NDArray[np.float64]) -> NDArray[np.float64]:
        """``action`` clipped to [-1, 1], warning the first time an env clips one."""
        clipped = action.clip(-1.0, 1.0)
        if not self._clip_warned:
            self._clip_warned = True
            warnings.warn(
                f"action {action.tolist()} lies outside the action space [-1, 1]; clipped to "
                f"{clipped.tolist()} (warned once per environment; clip to "
                "env.action_space.low / high to silence this)",
                UserWarning,
                stacklevel=4,  # the caller of step()
            )
        return clipped

    def _substep_fractions(self, timestep: float) -> tuple[int, NDArray[np.float64]]:
        """The substep count and the interpolation fractions ``(k + 1) / n`` as a column,
        computed once per physics timestep."""
        cached = self._fractions_cache
        if cached is None or cached[0] != timestep:
            n_sub = max(1, round(self.control_dt / timestep))
            fractions = (np.arange(n_sub) + 1.0) / n_sub
            cached = (timestep, n_sub, fractions[:, None])
            self._fractions_cache = cached
        return cached[1], cached[2]

    @staticmethod
    def _unit_quats(quats: NDArray[np.float64]) -> NDArray[np.float64]:
        """:func:`~prosthesis_grasp.transforms.quat_normalize` of the interpolated quaternions,
        the same operations without its input checks: they blend two unit quaternions of the
        episode's trajectory (checked when sampled) with a non-negative dot product, so they are
        finite and of norm >= 1 / sqrt(2). Measured: 8 us per step, 40 us with the checks
        (bench/env.py)."""
        # np.linalg.norm(q, axis=-1, keepdims=True) is this expression for real arrays.
        norm = np.sqrt(np.add.reduce(quats * quats, axis=-1, keepdims=True))
        q = quats / norm
        return np.where(q[..., :1] < 0.0, -q, q)

    def _apply_wrist(self, positions: NDArray, quats: NDArray) -> tuple[NDArray, NDArray]:
        """Rotate the hand about its grasp frame by the accumulated wrist correction."""
        grasp = self.spec_hand.grasp_site.pose
        rotation = quat_from_scipy(Rotation.from_rotvec(self._wrist))
        correction = grasp @ Pose(quat=rotation) @ grasp.inverse()
        new_q = quat_multiply(quats, np.broadcast_to(correction.quat, quats.shape))
        new_p = positions + np.einsum("nij,j->ni", quat_to_matrix(quats), correction.pos)
        return new_p, new_q

    # ------------------------------------------------------------------------------ state
    def _trigger_state(self) -> TriggerState:
        if self._trigger is None:
            return TriggerState.ENGAGED
        return self._trigger.state

    def _warning_count(self) -> int:
        assert self.data is not None
        return int(self.data.warning.number.sum())

    def _unstable(self) -> bool:
        data = self.data
        assert data is not None
        # The same tests as np.all / np.max with fewer dispatch layers, and without a separate
        # finiteness test of qvel: a NaN or infinite velocity already fails the bound (NaN
        # compares false). Measured: 7 us per step, 21 us with np.all / np.max (bench/env.py).
        finite = bool(np.isfinite(data.qpos).all())
        bounded = finite and np.abs(data.qvel).max() < _STATE_LIMIT
        return not bounded or self._warning_count() > self._baseline_warnings

    def _finish_unstable(self) -> tuple[dict[str, NDArray], float, bool, bool, dict[str, Any]]:
        obs = self._last_obs if self._last_obs is not None else self.observation_space.sample()
        terms = {"failure": -self.reward_config.failure}
        info = {"reward_terms": terms, **self._final_info(Outcome.UNSTABLE)}
        reward = 0.0 if self.sparse_reward else -self.reward_config.failure
        return obs, reward, True, False, info

    def _contacts(self) -> dict[str, Any]:
        """Which finger groups touch the object, and the largest hand-table contact force."""
        assert self._scene is not None and self.data is not None
        scene, data = self._scene, self.data
        n = data.ncon
        touching: set[int] = set()
        table_force = 0.0
        obj, palm, table = GEOM_CODES["object"], GEOM_CODES["palm"], GEOM_CODES["table"]
        if n:
            # One pass over the contacts in Python on the geoms' codes as a list: a step has a
            # few dozen contacts at most, where the 24 numpy calls of the vectorised version
            # cost more. Same tests: an object contact's other geom counts when it is the palm
            # or a finger; a table contact counts when its other geom is the palm or a finger.
            # Measured with 7 contacts: 6 us per step, 39 us vectorised (bench/env.py).
            codes = self._geom_codes
            hand_table: list[int] = []
            for i, (g1, g2) in enumerate(data.contact.geom[:n].tolist()):
                c1, c2 = codes[g1], codes[g2]
                if c1 == obj or c2 == obj:
                    other = c1 if c2 == obj else c2
                    if other >= palm and other != table and other != obj:
                        touching.add(other)
                if (c1 == table and (c2 >= 4 or c2 == palm)) or (
                    c2 == table and (c1 >= 4 or c1 == palm)
                ):
                    hand_table.append(i)
            if hand_table:
                wrench = np.zeros(6)
                for i in hand_table:
                    mujoco.mj_contactForce(scene.model, data, i, wrench)
                    table_force = max(table_force, abs(wrench[0]))
        groups = {g for g, code in scene.group_codes.items() if code in touching}
        return {
            "groups": groups,
            "palm": palm in touching,
            "grasp": "thumb" in groups and len(groups) >= 2,
            "table_force": table_force,
        }

    def _closure(self) -> float:
        """Mean closure of the motors as a fraction of their flexion ranges."""
        q = np.abs(self.motors.positions)
        return float(np.mean(q / np.maximum(np.abs(self._m_low), np.abs(self._m_high))))

    def _evaluate(
        self, contacts: dict[str, Any], action: NDArray
    ) -> tuple[float, dict[str, float], Outcome | None]:
        # The ufuncs that np.linalg.norm, np.mean, np.sum and np.clip dispatch to, called directly
        # (same operations, same order), and the object's pose indexed once: 30 us per step
        # against 63 us with the numpy functions (bench/env.py).
        assert self._scene is not None and self.data is not None
        scene, data = self._scene, self.data
        sc, rc = self.success_config, self.reward_config
        phase = min(self._time / self._t_goal, 1.0) if self._t_goal > 0 else 1.0
        any_contact = bool(contacts["groups"]) or contacts["palm"]
        self._touched |= any_contact
        grasp = contacts["grasp"]
        body = scene.object_body
        object_pos = data.xpos[body]
        height = float(object_pos[2]) - self._rest_height
        if grasp and math.isnan(self._grasp_time):
            self._grasp_time = self._time
        if self._trigger is not None:
            if phase >= 0.8 and not self._near_goal_sent:
                self._trigger.notify(EpisodeEvent.NEAR_GOAL)
                self._near_goal_sent = True
            if grasp and not self._grasp_sent:
                self._trigger.notify(EpisodeEvent.GRASP_CLOSED)
                self._grasp_sent = True
        if (
            not self._touched
            and phase < sc.early_close_phase
            and self._closure() > sc.early_close_fraction
        ):
            self._closed_early = True
        if not self._held and math.isnan(self._grasp_time):
            shift = object_pos[:2] - self._rest_xy
            displacement = np.sqrt(shift.dot(shift))  # np.linalg.norm of a vector
            up_z = data.xmat[body, 8]  # the object's z axis' world z
            # np.clip of one value, spelled out (NaN and -0.0 pass through as in np.clip).
            up_z = -1.0 if up_z < -1.0 else (1.0 if up_z > 1.0 else up_z)
            tilt = float(np.arccos(up_z))
            self._pushed |= displacement > sc.push_distance or tilt > sc.push_tilt
        if grasp and height > 2 * sc.drop_height:
            self._held = True
        if grasp and height >= sc.lift_height:
            self._hold_elapsed += self.control_dt
        else:
            self._hold_elapsed = 0.0

        outcome: Outcome | None = None
        if contacts["table_force"] > sc.table_force:
            outcome = Outcome.TABLE_COLLISION
        elif self._trigger is not None and self._trigger.cancelled:
            outcome = Outcome.CANCELLED
        elif self._hold_elapsed >= sc.hold_time - 1e-9:
            outcome = Outcome.SUCCESS
        elif self._held and not any_contact and height < sc.drop_height:
            outcome = Outcome.DROP
        elif self._time >= self._t_end - 1e-9:
            outcome = self._end_outcome()

        reach = 0.0
        if phase >= rc.reach_phase:
            # Only paid late in the approach: the tips' distance is computed only then, as
            # np.mean(np.linalg.norm(tips - centre, axis=1)) spelled out.
            offsets = data.site_xpos[scene.tip_sites] - data.xipos[body]
            tip_distances = np.sqrt(np.add.reduce(offsets * offsets, axis=1))
            distance = float(np.add.reduce(tip_distances, axis=None) / tip_distances.size)
            reach = -rc.reach * min(distance, rc.reach_clip)
        # np.clip of a Python float: lower bound if below, upper if above, else the value
        # (NaN and -0.0 pass through, as in np.clip).
        lift = height / sc.lift_height
        lift = 0.0 if lift < 0.0 else (1.0 if lift > 1.0 else lift)
        terms = {
            "reach": reach,
            "contact": rc.contact_any * any_contact + rc.contact_grasp * grasp,
            "lift": rc.lift * lift * grasp,
            "control": -rc.control * float(np.add.reduce(action * action, axis=None)),
            "success": rc.success * (outcome == Outcome.SUCCESS),
            "failure": -rc.failure
            * (outcome in (Outcome.TABLE_COLLISION, Outcome.PUSH, Outcome.DROP, Outcome.UNSTABLE)),
        }
        if self.sparse_reward:
            reward = float(outcome == Outcome.SUCCESS)
        else:
            reward = float(sum(terms.values()))
        return reward, terms, outcome

    def _end_outcome(self) -> Outcome:
        # A push only counts when the grasp failed: a grasp that tilts the object while the
        # fingers close on it and then lifts it is a success.
        if self._pushed:
            return Outcome.PUSH
        if self._held:
            return Outcome.DROP
        if self._closed_early:
            return Outcome.EARLY_CLOSE
        if not self._touched:
            return Outcome.MISS
        return Outcome.TIMEOUT

    def _final_info(self, outcome: Outcome) -> dict[str, Any]:
        info: dict[str, Any] = {
            "outcome": outcome.value,
            "is_success": outcome == Outcome.SUCCESS,
            "object": self._object_name,
            "category": self._category,
            "time_to_grasp": self._grasp_time,
            "episode_time": self._time,
            "approach_clearance": self._approach_clearance,
        }
        if self._trigger is not None:
            info["emg"] = self._trigger.summary()
        return info

    # ------------------------------------------------------------------------------ observation
    def _observation(self, contacts: dict[str, Any]) -> dict[str, NDArray]:
        assert self._scene is not None and self.data is not None
        scene, data = self._scene, self.data
        points = self._pipeline.observe(scene.model, data)
        proprio = np.array(self._proprio(data))
        phase = min(self._time / self._t_goal, 1.0) if self._t_goal > 0 else 1.0
        # Built in float32 directly: a Python float assigned to a float32 array rounds as
        # astype does.
        task = np.zeros(2 + len(_TRIGGER_STATES), dtype=np.float32)
        task[0] = phase
        task[1] = max(self._t_goal - self._time, 0.0)
        task[2 + int(self._trigger_state())] = 1.0
        if self.obs_noise > 0.0:
            rng = self.np_random
            points = points.copy()
            points[:, :3] += rng.normal(0.0, self.obs_noise * 0.1, points[:, :3].shape)
            proprio = np.clip(
                proprio + rng.normal(0.0, 2.0 * self.obs_noise, proprio.shape), -1.0, 1.0
            )
        obs: dict[str, NDArray] = {
            "points": points.astype(np.float32, copy=False),
            "proprio": proprio.astype(np.float32),
            "task": task,
        }
        if self.obs_images:
            obs["depth"] = self._pipeline.render_depth(data).astype(np.float32)
            obs["rgb"] = self._render_rgb()
        self._last_obs = obs
        return obs

    def _proprio(self, data: mujoco.MjData) -> list[float]:
        """Motor positions normalised to [-1, 1] over each range, then velocities as fractions
        of max speed, clipped to [-1, 1] (float64 values, in a list).

        Per motor on Python floats: the same IEEE operations in the same order as the array
        expressions they replace (``2 (q - low) / (high - low) - 1``, ``qdot / speed``, then
        np.clip's rule), without some twenty numpy calls on 3-element arrays: 15 us per step of
        _observation's own time against 37 us for the array expressions (bench/env.py).
        """
        assert self._scene is not None
        scene = self._scene
        low, span, speed, signed = self._proprio_ranges
        joint_q = data.qpos[scene.motor_joint_qpos].tolist()
        joint_v = data.qvel[scene.motor_joint_dof].tolist()
        motor_q = self.motors.positions.tolist()
        values = []
        for i, q in enumerate(joint_q):
            if signed[i]:
                # The index motor's sign is not in its joint (the finger flexes by |q|): take it
                # from the motor set-point, as the real hand's encoder reports the signed motor
                # position.
                q = (-1.0 if motor_q[i] < 0.0 else 1.0) * abs(q)
            values.append(2.0 * (q - low[i]) / span[i] - 1.0)
        values.extend(v / s for v, s in zip(joint_v, speed, strict=True))
        # np.clip(x, -1, 1) of one value: NaN and -0.0 pass through.
        return [-1.0 if v < -1.0 else (1.0 if v > 1.0 else v) for v in values]

    # ------------------------------------------------------------------------------ rendering
    def _render_rgb(self) -> NDArray[np.uint8]:
        assert self._scene is not None and self.data is not None
        model = self._scene.model
        if self._renderer is None or self._renderer_model is not model:
            if self._renderer is not None:
                self._renderer.close()
            self._renderer = mujoco.Renderer(model, height=480, width=640)
            self._renderer_model = model
        self._renderer.update_scene(self.data, camera="scene")
        return self._renderer.render().copy()

    def render(self) -> NDArray | None:
        """``rgb_array``: the scene camera (480 x 640 x 3); ``depth_array``: the wrist depth
        image (m); ``human``: MuJoCo's passive viewer, which reset() and step() update
        themselves (Gymnasium's convention; needs a display).

        Raises:
            ConfigError: before reset(), or ``human`` where no display can be opened.
        """
        if self._scene is None or self.data is None:
            raise ConfigError("render() before reset(): call reset() first")
        if self.render_mode == "rgb_array":
            return self._render_rgb()
        if self.render_mode == "depth_array":
            return self._pipeline.render_depth(self.data).astype(np.float32)
        if self.render_mode == "human":
            model = self._scene.model
            if self._viewer is not None and self._viewer_model is not model:
                # A viewer shows one model: a reset onto another object's scene reopens it.
                self._viewer.close()
                self._viewer = None
            if self._viewer is None:
                self._viewer = _open_viewer(model, self.data)
                self._viewer_model = model
            self._viewer.sync()
        return None

    def close(self) -> None:
        """Release renderers and the viewer."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        for _, pipeline in self._scenes.values():
            pipeline.close()
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
            self._viewer_model = None
