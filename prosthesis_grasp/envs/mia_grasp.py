"""MiaGraspEnv: a prosthesis user's approach, grasp, lift and hold with the Mia hand.

The environment composes its parts along one episode's data flow (``docs/DESIGN.md``):

- :mod:`~prosthesis_grasp.envs.scene`: the compiled scene of each object and scale (cached);
- :mod:`~prosthesis_grasp.envs.approach`: the simulated user's approach (``approach=``), one
  trajectory per episode;
- :mod:`~prosthesis_grasp.envs.gate`: the EMG trigger gating the finger motors;
- :mod:`~prosthesis_grasp.envs.handover`: the giver's hand of the handover task
  (``task="handover"``), which brings the object and lets go of it;
- :mod:`~prosthesis_grasp.envs.contacts`: the contacts after each step;
- :mod:`~prosthesis_grasp.envs.outcome`: rewards and the episode's outcome;
- :mod:`~prosthesis_grasp.envs.observation`: the agent's observation;
- :mod:`~prosthesis_grasp.envs.visibility`: how much of the object the wrist camera saw in its
  last looks before the grasp was triggered (``info["visible_fraction"]``), measured once per
  episode.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import gymnasium as gym
import mujoco
import numpy as np
import trimesh
from gymnasium.utils import EzPickle
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from prosthesis_grasp._checks import as_array, check_choice, check_range
from prosthesis_grasp.emg import EmgTrigger
from prosthesis_grasp.envs.approach import (
    DEFAULT_TRAJECTORY,
    POWER_GRIP,
    Approach,
    ApproachContext,
    Grip,
    make_approach,
)
from prosthesis_grasp.envs.contacts import ContactReader, Contacts
from prosthesis_grasp.envs.contract import ACTIONS, ObservationContract
from prosthesis_grasp.envs.gate import TriggerGate
from prosthesis_grasp.envs.handover import TASKS, Giver, HandoverConfig, handover_config
from prosthesis_grasp.envs.observation import (
    ObservationBuilder,
    ObservationFrame,
    SceneCamera,
    perception_config,
)
from prosthesis_grasp.envs.outcome import EpisodeJudge
from prosthesis_grasp.envs.privileged import PrivilegedState
from prosthesis_grasp.envs.rewards import Outcome, RewardConfig, SuccessConfig, reward_config
from prosthesis_grasp.envs.scene import (
    GIVER_GAP,
    TABLE_HEIGHT,
    ArmImpedance,
    CompiledScene,
    build_scene,
)
from prosthesis_grasp.envs.visibility import LastView, VisibilityProbe
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hands import MotorModel, get_hand
from prosthesis_grasp.objects import Catalog, ObjectSpec
from prosthesis_grasp.perception import CAMERA_PRESETS, PerceptionPipeline, camera_preset
from prosthesis_grasp.trajectories import TrajectoryConfig
from prosthesis_grasp.transforms import (
    Pose,
    quat_from_scipy,
    quat_multiply,
    quat_to_matrix,
    unit_quat_multiply,
)

__all__ = [
    "DEFAULT_TRAJECTORY",
    "OBSERVATIONS",
    "RESET_OPTIONS",
    "DomainRandomization",
    "MiaGraspEnv",
]

#: Extra time after the trajectory's end during which the hand holds still (s): covers the
#: success hold time with margin.
_END_HOLD_S = 1.0
#: Largest magnitude of any state value before the episode is declared unstable (m, rad, m/s).
_STATE_LIMIT = 1e3
#: Observation kinds (``observation=``): the fused cloud, or the simulator's state for a
#: privileged teacher (nothing rendered).
OBSERVATIONS = ("camera", "privileged")
#: Keys ``reset(options=...)`` accepts.
RESET_OPTIONS = ("object", "scale")
#: Mean closure of the finger motors (fraction of each one's flexion range) at which the grasp
#: counts as triggered for ``info["visible_fraction"]``: the fingers have started to close. The
#: open hand sits at 0-0.01 and a closing hand passes 0.1 within one or two control steps
#: (measured on the scripted baselines and the shipped policy), so the step is the closing's
#: first, not a pre-shape's wobble.
GRASP_ONSET_CLOSURE = 0.1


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


#: ``arm=`` names: the stiff weld, or a human arm's endpoint impedance (ArmImpedance's defaults).
ARMS = ("rigid", "human")


def _arm(arm: str | ArmImpedance | None) -> ArmImpedance | None:
    """The arm impedance ``arm`` names (or is)."""
    if arm is None or isinstance(arm, ArmImpedance):
        return arm
    if isinstance(arm, str):
        check_choice("arm", arm, ARMS)
        return None if arm == "rigid" else ArmImpedance()
    raise ConfigError(f"arm must be one of {', '.join(ARMS)} or an ArmImpedance; got {arm!r}")


class _ObjectScene(NamedTuple):
    """One object at one scale: its compiled scene, perception pipeline and (scaled) spec."""

    scene: CompiledScene
    pipeline: PerceptionPipeline
    spec: ObjectSpec


class MiaGraspEnv(gym.Env, EzPickle):
    """Grasp with a free-floating Prensilia Mia hand moved along a human-like approach.

    ## Description
    A simulated user moves the hand (free joint behind a mocap weld, so contacts stay physical)
    from a start pose on a dome around an object to a goal pose at the object's surface
    (seed 004 5.1; ``docs/DESIGN.md`` names the sources), dwells, lifts it and holds. The agent
    drives the three finger motors, sees a fused point cloud (wrist depth camera + the hand's
    imagined cloud, seed 004 5.2) and its proprioception. An optional EMG trigger gates closing
    as a prosthesis user would.
    The approach is the ``approach`` argument's (:mod:`~prosthesis_grasp.envs.approach`). With
    ``v2`` the goal is the best-scored grasp candidate of the object's geometry that suits the
    start, reached through a pre-grasp pose 6-8 cm out with the rotation done, then straight
    in (``info["grasp"]``, ``info["approach_resamples"]``). ``v2_grip`` (the default) is that
    approach with the closing sweep in the score and, on low or thin short objects, the
    user's choice of a precision grip, the hand pre-shaped to a pinch (``info["grip"]``,
    :attr:`grip`). With ``seed004``
    (``DEFAULT_TRAJECTORY``) objects at least 10 cm tall are met from the side at
    three quarters of their height, lower ones with the palm tilted 0.7 rad from facing down
    (the thumb's side up), so that the open thumb clears the table.

    With ``task="handover"`` a giver's hand carries the object to an exchange pose 15-25 cm
    above the table and holds it there; the approach is planned on that pose, the giver lets
    go once the hand holds the object, and the outcome adds ``giver_contact`` (the hand touched
    the giver's hand). ``handover="static"`` (the giver stops before the user starts) or
    ``"dynamic"`` (both move at once; the exchange pose and time miss the user's prediction),
    or a :class:`~prosthesis_grasp.envs.handover.HandoverConfig`
    (:mod:`~prosthesis_grasp.envs.handover` has the model and its sources).

    ## Action Space
    ``Box(-1, 1, (3,))`` (``(6,)`` with ``wrist_correction``); values outside are clipped to
    it (with a warning, once per env), NaN or infinite values raise.

    | index | meaning | range | unit | MJCF |
    |---|---|---|---|---|
    | 0 | thumb motor velocity | [-1, 1] | fraction of 2.30 rad/s | ``thumb`` |
    | 1 | MRL motor velocity | [-1, 1] | fraction of 4.60 rad/s | ``mrl`` |
    | 2 | index motor velocity (signed: < 0 opposes the thumb) | [-1, 1] | fraction of 4.60 rad/s | ``index``, ``thumb_opp`` |
    | 3-5 | wrist correction rate about the grasp frame's x, y, z | [-1, 1] | fraction of 1 rad/s | mocap |

    ``action="position"``: indices 0-2 are the motors' position targets instead, mapped from
    [-1, 1] onto each motor's range (thumb 0-1.13 rad, MRL 0-1.40 rad, index -1.40-1.40 rad:
    ``low + (a + 1) (high - low) / 2``), which each motor moves to at its top speed, as the
    Mia's firmware does with its position commands; the EMG trigger holds them to the
    pre-shape span until it allows closing, as it holds velocities.

    ## Observation Space
    ``Dict``:

    | key | shape | meaning |
    |---|---|---|
    | ``points`` | (N, 5) | fused cloud in the hand (palm) frame (m): x, y, z, then one-hot observed / imagined ([0, 0] = padding); N = ``n_points`` + ``n_imagined`` |
    | ``proprio`` | (6,) | motor positions normalised to [-1, 1] over each range, then velocities as fractions of max speed |
    | ``task`` | (7,) | approach phase in [0, 1], time to the goal (s), one-hot trigger state (idle, engaged, closing, holding, releasing) |
    | ``depth`` | (H, W) | optional (``obs_images``): the wrist depth image (m, 0 = no return) |
    | ``rgb`` | (480, 640, 3) | optional (``obs_images``): the scene camera |

    ``observation="privileged"`` (a teacher's observation): ``privileged`` (29,), the object's
    pose, size and velocities in the hand frame, the contacts, the motors' targets and
    tracking errors, the user's grip (:mod:`~prosthesis_grasp.envs.privileged`), with ``proprio`` and ``task``
    and without ``points``: nothing is rendered, and ``info["visible_fraction"]`` is NaN.

    ## Rewards
    Weighted terms of :class:`~prosthesis_grasp.envs.rewards.RewardConfig` (each in
    ``info["reward_terms"]``), ``reward="v2"`` by default (``MiaGrasp-v2``; ``"v1"`` in
    ``MiaGrasp-v1``, :data:`~prosthesis_grasp.envs.rewards.REWARDS`):

    | term | v2 | v1 |
    |---|---|---|
    | ``reach`` | -0.5 x mean fingertip distance to the object's centre (m, clipped at 0.2), from the goal on | the same from 0.7 of the approach |
    | ``contact`` | +0.5 while the thumb and another group touch | the same, +0.1 while anything touches |
    | ``lift`` | +1 x lift / 10 cm (clipped to [0, 1]) while gripped | the same |
    | ``control`` | -0.01 x the squared norm of the action | the same |
    | ``disturbance`` | -(2 x speed (m/s) + 0.2 x spin (rad/s) + 1 x tilt (rad)) of the object while no grasp holds it, at most 1 per step | none |
    | ``success`` | +10, plus 1.5 (the most any step pays) for every step left | +10 |
    | ``failure`` | -10 on a push or tip, which ends the episode at once; -1 on a table collision, drop, instability or giver contact | -1 on every failure, a push judged at the episode's end |

    With v2 a success at any step returns more than going on could, and a push less than a
    timeout. ``sparse_reward=True``: 1 on success, else 0.

    ## Starting State
    Hand open at the trajectory's start pose, object at rest on the table (pose, mass, friction,
    scale randomised, :class:`DomainRandomization`), trigger idle (engaged when no EMG is used).

    ## Episode End
    Terminated on success, table collision, drop, instability, cancel, a touch of the giver's
    hand (handover task), a push or tip before the grasp (reward v2), or at the end of the trajectory plus 1 s of hold (outcome by
    :class:`~prosthesis_grasp.envs.rewards.Outcome`; ``info["handover"]`` in the handover
    task: mode, exchange height and error, the giver's times, whether and when it let go).
    ``info["outcome"]``, ``info["is_success"]``, ``info["time_to_grasp"]`` at the last step,
    and ``info["visible_fraction"]``: the visible fraction of the object's projected area in the
    wrist camera (:mod:`~prosthesis_grasp.envs.visibility`), pooled over the latest steps (up to
    :data:`~prosthesis_grasp.envs.visibility.VIEW_FRAMES`), up to the grasp's trigger, at which
    the object was in the image: the camera loses it shortly before the hand reaches it. The
    trigger (``info["grasp_trigger_time"]``, s) is the first step at which the gate lets the
    fingers close and their mean closure reaches :data:`GRASP_ONSET_CLOSURE`; an episode that
    never closes uses its last step instead (trigger time NaN). The fraction is NaN when the
    object was never in view by then; ``info["visibility_time"]`` (s) is the latest step
    pooled.

    ## Arguments
    ``hand`` (``mia_right``), ``split`` (``seen``/``unseen``), ``split_kind``
    (``instance``/``category``), ``objects`` (names, overrides the split), ``camera``
    (``realsense_d415``/``picoflexx``), ``render_size`` ((64, 48) px), ``control_hz`` (20),
    ``n_points`` (512), ``n_imagined`` (96), ``memory_frames`` (8), ``wrist_correction``,
    ``action_noise`` and ``obs_noise`` (fractions of the range, Gaussian sigma), ``reward``,
    ``success``, ``sparse_reward``, ``randomization``, ``trajectory``, ``approach``
    (``v2``: grasp synthesis, :mod:`~prosthesis_grasp.envs.approach_v2`; ``v2_sweep``: its
    larger candidate set; ``v2_dense``: v2 with every hand point checked along the path;
    ``v2_grip``: v2_sweep with a precision grip on low or thin short objects; ``seed004``:
    the report's rule; or an :class:`~prosthesis_grasp.envs.approach.Approach`), ``arm``
    (``rigid``; ``human``: a human arm's endpoint impedance, or an
    :class:`~prosthesis_grasp.envs.scene.ArmImpedance`), ``emg``
    (``None``/``"simulated"``), ``autonomy`` (``autonomous``/``confirm``), ``preshape_limit``
    (0.35), ``obs_images``, ``render_mode``, ``task`` (``grasp``; ``handover``: a giver brings
    the object), ``handover`` (``static``/``dynamic`` or a
    :class:`~prosthesis_grasp.envs.handover.HandoverConfig`; handover task only),
    ``observation`` (``camera``; ``privileged``: the simulator's state, nothing rendered),
    ``action`` (``velocity``; ``position``: motor position targets).

    ## Version History
    - v0: first release.
    - v1: the environment split into parts (approach, trigger gate, contacts, judge,
      observation: :mod:`prosthesis_grasp.envs`); ``approach=`` selects the simulated user's
      approach, ``v2`` by default (grasp synthesis, a pre-grasp pose, paths checked against
      the object); ``seed004`` gives v0's goal poses for the same seed and object. Contact
      physics: object-table friction 0.4 from explicit contact pairs (v0: the object's own,
      by MuJoCo's maximum rule), randomised with the object's friction; ``arm=`` makes the
      simulated arm compliant. The catalog holds 108 objects (v0: 36). ``v2_sweep``: v2's
      candidates at every standoff and lateral shift, scored with the closing sweep (where
      the thumb and the fingers first meet the object), its paths checked with every point
      of the hand's shells (``GraspConfig.dense_path``); ``v2_dense``: v2's candidates with
      that check. ``task="handover"``: a giver's hand brings the object (outcome
      ``giver_contact``); the grasp task is unchanged. ``v2_grip``: the user selects a
      precision grip (a pre-shaped pinch, its tips at the object's mid-height) on objects at
      most 4 cm tall, or at most 3 cm across and 10 cm tall (``info["grip"]``, :attr:`grip`);
      every other approach reports ``power``.
    - v2: reward v2 (``reward="v2"``, the table above): contact only for a grasp, the
      object's disturbance costs until a grasp holds it, a push or tip ends the episode with a
      penalty as large as the success bonus, and a success pays the best per-step reward for
      every step it leaves. ``MiaGrasp-v1`` stays registered with ``reward="v1"``; nothing
      else differs between the two. New options, defaults unchanged: ``observation=
      "privileged"`` (a teacher's observation) and ``action="position"`` (motor position
      targets).
    - v3: ``approach="v2_grip"`` by default (v2: ``"v2"``): every agent gains 12-33 points of
      success with it (``docs/DESIGN.md``, "Approach v2"). ``MiaGrasp-v2`` stays registered
      with ``approach="v2"``; nothing else differs between the two.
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
        reward: RewardConfig | str | None = None,
        success: SuccessConfig | None = None,
        sparse_reward: bool = False,
        randomization: DomainRandomization | None = None,
        trajectory: TrajectoryConfig | None = None,
        approach: str | Approach = "v2_grip",
        arm: str | ArmImpedance | None = "rigid",
        emg: str | None = None,
        autonomy: str = "autonomous",
        preshape_limit: float = 0.35,
        obs_images: bool = False,
        render_mode: str | None = None,
        catalog: Catalog | None = None,
        task: str = "grasp",
        handover: HandoverConfig | str | None = None,
        observation: str = "camera",
        action: str = "velocity",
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
            approach,
            arm,
            emg,
            autonomy,
            preshape_limit,
            obs_images,
            render_mode,
            catalog,
            task,
            handover,
            observation,
            action,
        )
        if render_mode is not None:
            check_choice("render mode", render_mode, self.metadata["render_modes"])
        check_choice("camera preset", camera, CAMERA_PRESETS)
        check_range("control rate", control_hz, 5.0, 100.0, unit="Hz")
        check_range("action noise", action_noise, 0.0, 1.0)
        check_range("observation noise", obs_noise, 0.0, 1.0)
        check_choice("task", task, TASKS)
        check_choice("observation", observation, OBSERVATIONS)
        check_choice("action", action, ACTIONS)
        if observation == "privileged" and obs_images:
            raise ConfigError(
                "observation='privileged' renders nothing; obs_images=True needs the camera "
                "observation (observation='camera')"
            )
        if task != "handover" and handover is not None:
            raise ConfigError(
                f"handover={handover!r} configures the handover task; give task='handover' "
                f"with it (task is {task!r})"
            )
        self.render_mode = render_mode
        self.metadata = {**type(self).metadata, "render_fps": float(control_hz)}
        self.spec_hand = get_hand(hand)
        self.motors = MotorModel(self.spec_hand)
        #: The EMG trigger's gate on the motors (:mod:`~prosthesis_grasp.envs.gate`).
        self.gate = TriggerGate(self.motors, emg, autonomy, preshape_limit)
        self.catalog = catalog if catalog is not None else Catalog.load()
        self.object_names = self._object_names(objects, split, split_kind)
        self.camera_spec = camera_preset(camera).with_render_size(*render_size)
        self.randomization = randomization or DomainRandomization()
        self.reward_config = reward_config(reward)
        self.success_config = success or SuccessConfig()
        self.sparse_reward = sparse_reward
        self.wrist_correction = wrist_correction
        self.action_noise = action_noise
        self.obs_noise = obs_noise
        self.preshape_limit = preshape_limit
        self.obs_images = obs_images
        self.control_dt = 1.0 / control_hz
        #: ``grasp`` (the object on the table) or ``handover`` (a giver brings it).
        self.task = task
        #: The giver's hand of the handover task (``None`` in the grasp task).
        self.giver = (
            Giver(handover_config(handover), self.control_dt) if task == "handover" else None
        )
        #: The simulated user's approach (:mod:`~prosthesis_grasp.envs.approach`).
        self.approach = make_approach(approach, trajectory, control_hz)
        #: The simulated arm's endpoint impedance (``None``: the stiff weld).
        self.arm = _arm(arm)
        #: The approach's trajectory configuration (``None`` for an approach without one).
        self.trajectory_config: TrajectoryConfig | None = getattr(self.approach, "config", None)
        self.perception_config = perception_config(
            self.camera_spec,
            n_points,
            n_imagined,
            memory_frames,
            self.randomization.mount_translation,
            self.randomization.mount_rotation,
        )
        self.contacts = ContactReader()
        #: Rewards and outcome of the episode (:mod:`~prosthesis_grasp.envs.outcome`).
        self.judge = EpisodeJudge(
            self.motors, self.reward_config, self.success_config, sparse_reward, self.control_dt
        )
        self._camera = SceneCamera()
        self._render_size = render_size
        # The teacher's observation of this env's state (privileged_observation()), built on
        # first use.
        self._privileged_builder: ObservationBuilder | None = None
        #: ``camera`` (the fused cloud) or ``privileged`` (the simulator's state, nothing
        #: rendered: :mod:`~prosthesis_grasp.envs.privileged`).
        self.observation_kind = observation
        #: ``velocity`` (each motor's velocity, a fraction of its top speed) or ``position``
        #: (each motor's position target over its range, reached at its top speed).
        self.action_kind = action
        privileged = observation == "privileged"
        #: The observation and its space (:mod:`~prosthesis_grasp.envs.observation`).
        self.observations = ObservationBuilder(
            self.motors,
            n_points,
            n_imagined,
            obs_noise,
            self._camera if obs_images else None,
            render_size,
            (PrivilegedState(self.motors),) if privileged else (),
            cloud=not privileged,
            contract=ObservationContract.for_env(
                self.spec_hand,
                n_points,
                n_imagined,
                control_hz,
                wrist_correction=wrist_correction,
                action=action,
            ),
        )
        self.observation_space = self.observations.space
        n_motors = len(self.spec_hand.motors)
        # A position action's map onto the motors' ranges: low + (a + 1) * (high - low) / 2.
        self._motor_low = np.array([m.range[0] for m in self.spec_hand.motors])
        self._motor_half_span = (
            np.array([m.range[1] for m in self.spec_hand.motors]) - self._motor_low
        ) / 2.0
        self.action_space = gym.spaces.Box(
            -1.0, 1.0, (n_motors + (3 if wrist_correction else 0),), dtype=np.float32
        )
        self._scenes: dict[tuple[str, float], _ObjectScene] = {}
        # Per compiled model (by id, with the model to tell a reused id): the motors' joints'
        # qpos addresses (_hand_joint_adrs).
        self._joint_adrs: dict[int, tuple[mujoco.MjModel, tuple[int, ...]]] = {}
        self._meshes: dict[tuple[str, float], trimesh.Trimesh] = {}
        self._scene: CompiledScene | None = None
        self._pipeline: PerceptionPipeline | None = None
        self.data: mujoco.MjData | None = None
        self._data_model: mujoco.MjModel | None = None
        self._viewer: Any = None
        self._viewer_model: mujoco.MjModel | None = None
        #: Whether the last reset() completed: step() refuses to continue an episode whose
        #: reset raised part-way (its state mixes two episodes).
        self._episode_ready = False
        #: Whether the out-of-range action warning has been given (once per env).
        self._clip_warned = False
        # Step-path constants: the substep fractions per physics timestep (_substep_fractions);
        # set at each reset, where the scene and MjData change: views of the mocap row and the
        # controls (indexing data.mocap_pos and friends builds a new array object each time, 3
        # per substep; measured 16 us per step with the views, 23 us indexing).
        self._fractions_cache: tuple[float, int, NDArray[np.float64]] | None = None
        self._substep_views: tuple[NDArray[np.float64], ...] = ()
        self._last_obs: dict[str, NDArray] | None = None
        self._approach_info: dict[str, Any] = {}
        self._grip = POWER_GRIP
        # Handover task: control steps the user waits before the approach (static mode), and a
        # view of the giver's mocap position row (set at each reset).
        self._user_delay_steps = 0
        self._giver_view: NDArray[np.float64] = np.zeros(3)
        # The object's last view per (object, scale) (visibility.py), made at the first reset
        # on that scene; the episode's visible fraction, the step it was measured at and the
        # grasp's trigger time (s; NaN: not yet or never).
        self._views: dict[tuple[str, float], LastView] = {}
        self._view: LastView | None = None
        self._visible_fraction = float("nan")
        self._visibility_time = float("nan")
        self._trigger_time = float("nan")
        self._visibility_measured = False

    def _object_names(
        self, objects: Sequence[str] | None, split: str, split_kind: str
    ) -> tuple[str, ...]:
        """The names episodes draw from: ``objects`` or the split's."""
        if objects is not None:
            # One name is a one-object list (a str is a Sequence of its letters otherwise).
            names = (objects,) if isinstance(objects, str) else tuple(objects)
            if not names:
                raise ConfigError(
                    "objects must name at least one catalog object; got an empty list "
                    "(give objects=None to use the split)"
                )
            return tuple(self.catalog.get(n).name for n in names)
        check_choice("split kind", split_kind, ("instance", "category"))
        check_choice("split", split, ("seen", "unseen"))
        found = tuple(o.name for o in self.catalog.split(split_kind, split))
        if not found:
            raise ConfigError(f"split {split_kind}:{split} holds no objects")
        return found

    # ------------------------------------------------------------------------------ scenes
    def _scene_for(self, name: str, scale: float) -> _ObjectScene:
        key = (name, scale)
        if key not in self._scenes:
            obj: ObjectSpec = self.catalog.get(name)
            if scale != 1.0:
                obj = obj.with_scale(scale)
            compiled = build_scene(
                self.spec_hand,
                obj,
                self.camera_spec,
                arm=self.arm,
                giver=None if self.giver is None else self.giver.config.hold,
            )
            pipeline = PerceptionPipeline(
                compiled.model,
                compiled.camera,
                self.perception_config,
                hand_bodies=compiled.hand_bodies,
                hand_body=compiled.hand_bodies[0],
            )
            self._scenes[key] = _ObjectScene(compiled, pipeline, obj)
        return self._scenes[key]

    def _equilibrium_path(
        self, scene: CompiledScene, object_pose: Pose
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The mocap path that makes a compliant hand follow the trajectory
        (:meth:`~prosthesis_grasp.envs.scene.ArmImpedance.equilibrium_lead`), world frame."""
        assert self.arm is not None
        rotation = object_pose.rotation
        velocity = np.asarray(self.trajectory.velocities) @ rotation.T
        omega = np.asarray(self.trajectory.angular_velocities) @ rotation.T
        acceleration = np.gradient(velocity, self.control_dt, axis=0)
        lead, turn = self.arm.equilibrium_lead(velocity, acceleration, omega, scene.hand_mass)
        quats = quat_multiply(quat_from_scipy(Rotation.from_rotvec(turn)), self._traj_quat)
        return self._traj_pos + lead, quats

    def _mesh_for(self, key: tuple[str, float], obj: ObjectSpec) -> trimesh.Trimesh:
        """The object's visual mesh (object frame, scaled), loaded once per (object, scale)."""
        if key not in self._meshes:
            self._meshes[key] = obj.load_mesh()
        return self._meshes[key]

    @property
    def model(self) -> mujoco.MjModel:
        """The compiled model of the current episode."""
        return self.scene.model

    @property
    def scene(self) -> CompiledScene:
        """The compiled scene of the current episode (model, ids and addresses)."""
        if self._scene is None:
            raise ConfigError("the environment has no episode yet; call reset() first")
        return self._scene

    @property
    def pipeline(self) -> PerceptionPipeline:
        """The perception pipeline of the current episode's scene."""
        if self._pipeline is None:
            raise ConfigError("the environment has no episode yet; call reset() first")
        return self._pipeline

    @property
    def contract(self) -> ObservationContract:
        """The policy's observation contract: keys, shapes, point counts, normalisation, trigger
        states, control rate and action (:mod:`~prosthesis_grasp.envs.contract`)."""
        return self.observations.contract

    @property
    def trigger(self) -> EmgTrigger | None:
        """The EMG trigger (``None`` without EMG, or before the first reset)."""
        return self.gate.trigger

    @property
    def motor_targets(self) -> NDArray[np.float64]:
        """The motors' position targets (rad, a copy): where the last actions sent them. An
        agent that labels states another one drove (DAgger's demonstrator) reads them here."""
        return np.array(self.motors.targets, dtype=float)

    @property
    def grip(self) -> Grip:
        """The grip the simulated user selected for this episode (``info["grip"]`` names it):
        the power grasp unless the approach selects a precision grip (``approach="v2_grip"``),
        as a prosthesis user picks a grip pattern before reaching; the scripted baselines
        close the grip's preset. Not in the observation (a learned policy does not see it)."""
        return self._grip

    @property
    def emg_mode(self) -> str | None:
        """The EMG source (``None`` or ``"simulated"``)."""
        return self.gate.emg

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
        if name not in self.catalog.specs:
            # An unknown name raises, listing the catalog's (the check sorts the catalog's
            # names on every call, 4 us on the shipped catalog: the membership test first).
            self.catalog.get(name)
        # Drawn even when the options give a scale, so the episode's later draws are the same
        # either way.
        drawn_scale = float(rand.scales[int(rng.integers(len(rand.scales)))])
        if options.get("scale") is None:
            scale = drawn_scale
        else:
            scale = check_range("reset option scale", options["scale"], 0.5, 2.0)
        scene, pipeline, obj = self._scene_for(name, scale)
        self._scene, self._pipeline = scene, pipeline
        # A privileged observation renders nothing: no view of the object is kept.
        self._view = None
        if self.observation_kind == "camera":
            self._view = self._view_for((name, scale), scene, pipeline)
            self._view.reset()
        self._visible_fraction = float("nan")
        self._visibility_time = float("nan")
        self._trigger_time = float("nan")
        self._visibility_measured = False
        model = scene.model
        if self.data is None or self._data_model is not model:
            self.data = mujoco.MjData(model)
            self._data_model = model
        data = self.data
        mujoco.mj_resetData(model, data)
        mocap = scene.mocap_id
        self._substep_views = (data.mocap_pos[mocap], data.mocap_quat[mocap], data.ctrl)
        self.contacts.reset(scene)
        self._object_name, self._category = name, obj.category

        # Object: mass, friction, pose on the table.
        model.body_mass[scene.object_body] = scene.default_mass * rng.uniform(*rand.mass_scale)
        # One factor for the object's surface: its friction against the fingers (the geoms'
        # own, MuJoCo's maximum rule) and against the table (the explicit pairs').
        friction = rng.uniform(*rand.friction_scale)
        model.geom_friction[scene.object_geoms, 0] = scene.default_friction[:, 0] * friction
        if len(scene.table_pairs):
            model.pair_friction[scene.table_pairs, :2] = (
                scene.default_table_friction[:, :2] * friction
            )
        xy = rng.uniform(-rand.position_jitter, rand.position_jitter, 2)
        yaw = rng.uniform(-np.pi, np.pi) if rand.yaw else 0.0
        giver = self.giver
        # The object's base rests on its support: the table top, or (handover task, where the
        # pose is the exchange pose the user plans on) the giver's palm in mid-air.
        base = TABLE_HEIGHT + 0.0005
        if giver is not None:
            base = TABLE_HEIGHT + float(rng.uniform(*giver.config.height))
        object_pose = Pose((xy[0], xy[1], base), (np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)))
        # The support's height in the object's frame: the same float for the table and the
        # palm (both 0.5 mm under the base), so that the grasp synthesis' cache, keyed by it,
        # serves both tasks.
        support = TABLE_HEIGHT - object_pose.pos[2] if giver is None else -GIVER_GAP
        adr = scene.object_qpos
        data.qpos[adr : adr + 3] = object_pose.pos
        data.qpos[adr + 3 : adr + 7] = object_pose.quat

        # The approach is planned in the object's frame, on its cached mesh (and ray tree),
        # then moved into the world: the object's pose is a yaw and a horizontal shift, which
        # keep the vertical that the dome and Eq. 5.2 use, so this equals planning in the world.
        scene_key = (name, scale)
        plan = self.approach.sample(
            ApproachContext(
                hand=self.spec_hand,
                scene=scene,
                data=data,
                object_spec=obj,
                key=scene_key,
                mesh=self._mesh_for(scene_key, obj),
                table_height=support,
                control_rate=1.0 / self.control_dt,
            ),
            rng,
        )
        self._approach_info = {**plan.info, "grip": plan.grip.name}
        self._grip = plan.grip
        self.trajectory = plan.trajectory
        self.object_pose = object_pose  # the trajectory's frame in the world
        traj = self.trajectory
        self._traj_pos = object_pose.apply(np.asarray(traj.positions))
        # unit_quat_multiply: quat_multiply's operations without its checks (both factors are
        # checked unit quaternions), bit for bit the same product; 32 us -> 16 us a reset.
        self._traj_quat = unit_quat_multiply(
            np.broadcast_to(object_pose.quat, np.shape(traj.quaternions)), traj.quaternions
        )
        t_goal = float(traj.events["goal"])
        t_end = float(traj.events["end"]) + _END_HOLD_S
        # The handover: the giver's path (from the far side of the exchange pose), the object on
        # its palm at the start, and (static mode) the user's wait until the giver has stopped.
        self._user_delay_steps = 0
        if giver is not None:
            handover = giver.sample(rng, object_pose, self._traj_pos[0], t_goal)
            self._user_delay_steps = round(handover.user_delay / self.control_dt)
            delay = self._user_delay_steps * self.control_dt
            t_goal, t_end = t_goal + delay, t_end + delay
            data.qpos[adr : adr + 3] = handover.start.pos
            data.qpos[adr + 3 : adr + 7] = handover.start.quat
            giver.reset(scene, data, handover)
            self._giver_view = data.mocap_pos[scene.giver_mocap]
            self._approach_info["handover"] = giver.info()
        hand = scene.hand_root_qpos
        data.qpos[hand : hand + 3] = self._traj_pos[0]
        data.qpos[hand + 3 : hand + 7] = self._traj_quat[0]
        if self.arm is not None:
            # A compliant arm's equilibrium (the mocap pose) leads the path so that the hand
            # follows it in free space; a contact still pushes the hand back by force / K.
            self._traj_pos, self._traj_quat = self._equilibrium_path(scene, object_pose)
        data.mocap_pos[scene.mocap_id] = self._traj_pos[0]
        data.mocap_quat[scene.mocap_id] = self._traj_quat[0]
        self._wrist = np.zeros(3)

        self.motors.reset("open")
        data.ctrl[:] = self.motors.servo_targets()
        mujoco.mj_forward(model, data)
        targets = self.motors.joint_targets().values()
        for adr, v in zip(self._hand_joint_adrs(scene), targets, strict=True):
            data.qpos[adr] = v
        mujoco.mj_forward(model, data)
        pipeline.reset(rng)
        # The EMG trigger: the user initiates when the approach starts.
        self.gate.reset(rng)

        self._time = 0.0
        self._step_index = 0
        if giver is None:
            self.judge.reset(scene, data, self.gate.trigger, t_goal, t_end)
        else:
            assert giver.plan is not None
            self.judge.reset(
                scene, data, self.gate.trigger, t_goal, t_end, giver, giver.plan.exchange.pos
            )
        self._last_obs = None
        self._baseline_warnings = self._warning_count()
        obs = self._observation(self.contacts.read(data))
        info = {"object": name, "category": obj.category, "scale": scale, **self._approach_info}
        if self.render_mode == "human":
            self.render()
        self._episode_ready = True
        return obs, info

    def _hand_joint_adrs(self, scene: CompiledScene) -> tuple[int, ...]:
        """The qpos addresses of the motors' joints (in ``joint_targets()`` order) in
        ``scene``, looked up once per scene (7 us a reset for the 6 name lookups)."""
        key = id(scene.model)
        cached = self._joint_adrs.get(key)
        if cached is None or cached[0] is not scene.model:
            model = scene.model
            adrs = tuple(
                int(model.joint(scene.prefix + j).qposadr[0]) for j in self.motors.joint_targets()
            )
            cached = (model, adrs)
            self._joint_adrs[key] = cached
        return cached[1]

    # ------------------------------------------------------------------------------ step
    def step(self, action: NDArray) -> tuple[dict[str, NDArray], float, bool, bool, dict[str, Any]]:
        """Advance one control step (``1 / control_hz`` s) under a normalised action.

        Raises:
            ConfigError: before the first reset(), after a reset() that raised, or an action of
                the wrong shape or with NaN / infinite values.
        """
        reward, terminated, info, contacts = self._advance(action)
        if contacts is None:  # unstable: the last observation stands
            obs = self._last_obs if self._last_obs is not None else self.observation_space.sample()
        else:
            obs = self._observation(contacts)
        if self.render_mode == "human":
            self.render()
        return obs, reward, terminated, False, info

    def advance(self, action: NDArray) -> tuple[float, bool, dict[str, Any]]:
        """Advance one control step as :meth:`step` does, without building the observation.

        For a plant whose observation is made elsewhere: the hardware bridge renders the wrist
        camera itself and builds the policy's observation from what the hand reports. The
        physics, the trigger, the reward and the outcome are :meth:`step`'s; only the
        observation's draws (its noise) are not taken.

        Returns:
            ``(reward, terminated, info)`` as :meth:`step` returns them.

        Raises:
            ConfigError: as :meth:`step`.
        """
        reward, terminated, info, _ = self._advance(action)
        return reward, terminated, info

    @property
    def episode_time(self) -> float:
        """Time since the episode's reset, s."""
        return self._time

    @property
    def goal_time(self) -> float:
        """Episode time at which the approach reaches its goal, s (0 before a reset)."""
        return float(self.judge.t_goal) if self._scene is not None else 0.0

    def _advance(self, action: NDArray) -> tuple[float, bool, dict[str, Any], Contacts | None]:
        """One control step's physics, trigger and judge; the step's contacts (``None`` when
        the simulation went unstable)."""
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
        n_motors = len(self.spec_hand.motors)

        # The trigger gates the motors (gate.py); the servo targets before and after the
        # control step are interpolated over the physics substeps.
        c0 = self.motors.servo_targets()
        if self.action_kind == "position":
            self.gate.drive_to(
                self._motor_low + (a[:n_motors] + 1.0) * self._motor_half_span, self.control_dt
            )
        else:
            self.gate.drive(a[:n_motors], self.control_dt)
        c1 = self.motors.servo_targets()

        # Mocap along the trajectory (with the optional wrist correction); in a static handover
        # the hand holds its start pose until the giver has stopped.
        last = len(self._traj_pos) - 1
        i0 = min(max(self._step_index - self._user_delay_steps, 0), last)
        i1 = min(max(self._step_index + 1 - self._user_delay_steps, 0), last)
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
        giver = self.giver
        if giver is None:
            for k in range(n_sub):
                mocap_pos[:] = positions[k]
                mocap_quat[:] = quats[k]
                data_ctrl[:] = ctrl[k]
                step(model, data)
        else:
            giver_pos, giver_mocap = (
                giver.substep_positions(self._time, fractions),
                self._giver_view,
            )
            for k in range(n_sub):
                mocap_pos[:] = positions[k]
                mocap_quat[:] = quats[k]
                data_ctrl[:] = ctrl[k]
                giver_mocap[:] = giver_pos[k]
                step(model, data)
        self._time += n_sub * timestep
        self._step_index += 1

        if self._unstable():
            reward, terms = self.judge.unstable()
            return reward, True, {"reward_terms": terms, **self._final_info(Outcome.UNSTABLE)}, None
        self.gate.advance(self.control_dt)
        contacts = self.contacts.read(data)
        if giver is not None:
            giver.update(contacts, self._time)
        reward, terms, outcome = self.judge.update(contacts, a, self._time)
        if not self._visibility_measured:
            self._track_visibility()
        info: dict[str, Any] = {"reward_terms": terms}
        if outcome is not None:
            info.update(self._final_info(outcome))
        return reward, outcome is not None, info, contacts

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

    # ------------------------------------------------------------------------------ visibility
    def _grasp_triggered(self) -> bool:
        """Whether the grasp has been triggered: the gate lets the fingers close (always
        without EMG; not while a ``confirm`` trigger allows pre-shaping only) and their mean
        closure has reached :data:`GRASP_ONSET_CLOSURE`."""
        trigger = self.gate.trigger
        if trigger is not None and not trigger.closing_allowed:
            return False
        return self.judge.closure() >= GRASP_ONSET_CLOSURE

    def _view_for(
        self, key: tuple[str, float], scene: CompiledScene, pipeline: PerceptionPipeline
    ) -> LastView:
        """The object's last view in the wrist camera of ``scene`` (made once per scene): the
        depth camera's image size, geom groups, hidden geoms and far range."""
        if key not in self._views:
            backend = pipeline.backend
            probe = VisibilityProbe(
                scene.model,
                pipeline.camera_id,
                pipeline.intrinsics,
                scene.object_body,
                geom_groups=backend.geom_groups,
                hidden_geoms=backend.hidden_geoms,
                max_depth=backend.max_depth,
            )
            self._views[key] = LastView(probe)
        return self._views[key]

    def _track_visibility(self, end: bool = False) -> None:
        """Keep this step's view of the object if it is in the image (from the episode's true
        mount, the pose the depth image is rendered from); at the grasp's trigger, or at the
        episode's ``end`` without one, measure the visible fraction of the latest such steps."""
        assert self._pipeline is not None and self.data is not None
        data, view = self.data, self._view
        if not end:
            if view is not None:
                view.update(data, self._pipeline.camera_pose(data), self._time)
            if not self._grasp_triggered():
                return
            self._trigger_time = self._time
        if view is not None:
            self._visible_fraction = view.measure(data)
            self._visibility_time = view.time
        self._visibility_measured = True

    def _final_info(self, outcome: Outcome) -> dict[str, Any]:
        if not self._visibility_measured:
            # No trigger: the episode's last kept view (an unstable step is not kept, its state
            # has diverged; the steps before it were).
            self._track_visibility(end=True)
        info: dict[str, Any] = {
            "outcome": outcome.value,
            "is_success": outcome == Outcome.SUCCESS,
            "object": self._object_name,
            "category": self._category,
            "time_to_grasp": self.judge.grasp_time,
            "episode_time": self._time,
            "visible_fraction": self._visible_fraction,
            "visibility_time": self._visibility_time,
            "grasp_trigger_time": self._trigger_time,
            **self._approach_info,
        }
        if self.giver is not None:
            info["handover"] = self.giver.info()
        trigger = self.gate.trigger
        if trigger is not None:
            info["emg"] = trigger.summary()
        return info

    # ------------------------------------------------------------------------------ observation
    def _frame(self, contacts: Contacts) -> ObservationFrame:
        assert self._scene is not None and self.data is not None and self._pipeline is not None
        return ObservationFrame(
            self._scene,
            self.data,
            self._pipeline,
            contacts,
            self._time,
            self.judge.t_goal,
            self.gate.state,
            self.np_random,
            self._grip.name == "precision",
        )

    def _observation(self, contacts: Contacts) -> dict[str, NDArray]:
        obs = self.observations.observe(self._frame(contacts))
        self._last_obs = obs
        return obs

    def privileged_observation(self) -> dict[str, NDArray]:
        """The privileged teacher's observation of the current state (``privileged``,
        ``proprio``, ``task``: what ``observation="privileged"`` gives), without observation
        noise and whatever this env's own observation is.

        A teacher that labels the states a point-cloud student visits (distillation,
        :mod:`prosthesis_grasp.training.labellers`) reads the true state here; the student's
        observation and its noise draws are untouched.

        Raises:
            ConfigError: before reset().
        """
        if not self._episode_ready or self.data is None:
            raise ConfigError("privileged_observation() before reset(): call reset() first")
        if self._privileged_builder is None:
            self._privileged_builder = ObservationBuilder(
                self.motors,
                self.observations.contract.n_observed,
                self.observations.contract.n_imagined,
                0.0,
                None,
                self._render_size,
                (PrivilegedState(self.motors),),
                cloud=False,
                contract=self.observations.contract,
            )
        return self._privileged_builder.observe(self._frame(self.contacts.read(self.data)))

    # ------------------------------------------------------------------------------ rendering
    def render_rgb(self) -> NDArray[np.uint8]:
        """The scene camera's image of the current state (480 x 640 x 3).

        Raises:
            ConfigError: before reset().
        """
        if self._scene is None or self.data is None:
            raise ConfigError("render_rgb() before reset(): call reset() first")
        return self._camera.render(self._scene.model, self.data)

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
            return self.render_rgb()
        if self.render_mode == "depth_array":
            return self.pipeline.render_depth(self.data).astype(np.float32)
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
        self._camera.close()
        for entry in self._scenes.values():
            entry.pipeline.close()
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
            self._viewer_model = None
