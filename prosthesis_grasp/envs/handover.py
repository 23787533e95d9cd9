"""The handover task: a giver's hand brings the object to the prosthesis user, who takes it.

With ``MiaGraspEnv(task="handover")`` the object does not rest on the table. A giver's hand (a
mocap body with a palm-sized box, :func:`~prosthesis_grasp.envs.scene.build_scene` with
``giver=True``) holds it through a weld and carries it to an exchange pose in mid-air; the
simulated user's approach (the same ``approach=``, planned in the object's frame with the palm as
its support plane) reaches for it there; the giver lets go once the prosthesis holds the object,
then withdraws its hand, and the user lifts the object away.

A human handover has three phases (Mason & MacKenzie, "Grip forces when passing an object to a
partner", Exp Brain Res 163:173-187, 2005; Controzzi et al., "Humans adjust their grip force
when passing an object according to the observed speed of the partner's reaching out movement",
Exp Brain Res, 2018, doi:10.1007/s00221-018-5381-5): both partners reach the exchange site; the
receiver's grip rises while the giver's falls; once the receiver holds the object stably, the
giver releases and removes the hand. The giver times the start of the release from what it sees
and finishes it from what it feels. Here the giver releases after the prosthesis has held the
object with the thumb and another digit for :attr:`HandoverConfig.release_hold`, and withdraws
its palm downwards.

The two modes are those of HandoverSim (Chao et al., "HandoverSim: a simulation framework and
benchmark for human-to-robot object handovers", ICRA 2022), which seed 000 trains on:

- ``static``: the giver's hand reaches the exchange pose and stays; the user starts the approach
  once it has stopped, so the user plans on the pose it will be taken at.
- ``dynamic``: the user starts the approach as the giver starts moving (the receiver reaches out
  while the giver transports, Mason & MacKenzie 2005), planning on a predicted exchange pose.
  The giver's actual exchange pose misses that prediction by a random offset
  (:attr:`HandoverConfig.location_sigma`) and its arrival is off the user's goal time by a random
  delay (:attr:`HandoverConfig.arrival_offset`): the object may still be moving, or not yet
  there, when the hand reaches its goal.

Outcomes (:class:`~prosthesis_grasp.envs.rewards.Outcome`): ``success`` is the object taken from
the giver (released, then lifted and held by the prosthesis as in the grasp task); ``drop`` the
object falling after the giver let go; ``miss`` a hand that never touched the object (in
``dynamic`` mode typically a moving object missed); ``giver_contact`` the prosthesis touching the
giver's hand, which ends the episode as a failure (HandoverSim counts any robot-hand contact
with the human hand as one); ``early_close`` and ``timeout`` as in the grasp task. A push cannot
happen while the giver holds the object, so ``push`` is not judged.

Assumptions, with their reasons, are at each constant of :class:`HandoverConfig`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice, check_positive, check_range
from prosthesis_grasp.envs.contacts import Contacts
from prosthesis_grasp.envs.scene import ArmImpedance, CompiledScene
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.trajectories import minimum_jerk
from prosthesis_grasp.transforms import Pose

__all__ = ["HANDOVER_MODES", "TASKS", "Giver", "HandoverConfig", "HandoverPlan", "handover_config"]

#: ``MiaGraspEnv(task=...)`` names.
TASKS = ("grasp", "handover")
#: :attr:`HandoverConfig.mode` names.
HANDOVER_MODES = ("static", "dynamic")


@dataclass(frozen=True)
class HandoverConfig:
    """How the giver hands the object over.

    Attributes:
        mode: ``static`` (the giver stops, then the user approaches) or ``dynamic`` (both move
            at once, the exchange pose and time uncertain); see the module docstring.
        height: (low, high) height (m) of the object's base above the table top at the
            exchange, drawn uniformly. Seated partners across a table exchange objects in
            mid-air above it (as in the handover experiments of Mason & MacKenzie 2005); 15-25 cm
            keeps the user's dome starts and the giver's palm clear of the table (assumption).
        transport_distance: horizontal distance (m) the giver carries the object, from the far
            side of the exchange pose (away from the user's start). Partners meet about half-way
            between them (Hansen et al., "Human-human handover tasks and how distance and object
            mass matter", Percept Mot Skills, 2017,
            doi:10.1177/0031512516682668); 0.3 m is half of a 0.6 m
            seated interpersonal reach (assumption).
        transport_rise: how far (m) below the exchange height the giver starts: objects are
            lifted towards the partner (assumption).
        transport_duration: duration (s) of the giver's transport, minimum jerk (Flash & Hogan
            1985): 1.0 s gives a 0.56 m/s peak over 0.3 m, the speed of the user's own reach
            (assumption).
        arrival_offset: ``dynamic``: (low, high) delay (s) of the giver's arrival after the
            user's goal time, drawn uniformly; negative arrives first (assumption: the partners
            meet "at a given time" agreed without words, Controzzi et al. 2018, and a few tenths
            of a second of disagreement).
        location_sigma: ``dynamic``: per-axis standard deviation (m) of the giver's exchange
            position about the pose the user predicts and plans on (assumption).
        release_hold: how long (s) the prosthesis must hold the object with the thumb and
            another digit before the giver starts letting go (the giver releases once the
            receiver holds stably, Mason & MacKenzie 2005; the duration is an assumption).
        release_duration: how long (s) the release takes: the giver's hold (its stiffness,
            damping and the weight it carries) falls linearly to nothing over it, as the
            giver's grip force falls while the receiver's rises in the transfer phase (Mason &
            MacKenzie 2005; the duration is an assumption). A hold that vanished at once would
            leave the object in a grip that had closed on it while it was held, and it can
            shoot out of it.
        retreat_drop: how far (m) the giver's palm withdraws downwards after the release.
        retreat_duration: duration (s) of that withdrawal, minimum jerk (assumption).
        hold: the giver's hand-arm endpoint impedance on the object while holding it (the
            human arm figures of :class:`~prosthesis_grasp.envs.scene.ArmImpedance`); the giver
            carries the object's weight, and its hand yields to the prosthesis' grip.
    """

    mode: str = "static"
    height: tuple[float, float] = (0.15, 0.25)
    transport_distance: float = 0.30
    transport_rise: float = 0.05
    transport_duration: float = 1.0
    arrival_offset: tuple[float, float] = (-0.3, 0.3)
    location_sigma: float = 0.01
    release_hold: float = 0.15
    release_duration: float = 0.3
    retreat_drop: float = 0.10
    retreat_duration: float = 0.4
    hold: ArmImpedance = field(default_factory=ArmImpedance)

    def __post_init__(self) -> None:
        check_choice("handover mode", self.mode, HANDOVER_MODES)
        low, high = self.height
        if not 0.10 <= low <= high <= 0.6:
            raise ConfigError(
                f"handover height must be (low, high) with 0.10 <= low <= high <= 0.6 m (the "
                f"giver's palm and its start {self.transport_rise} m lower stay above the "
                f"table); got {self.height}"
            )
        if self.transport_rise >= low - 0.04:
            raise ConfigError(
                f"handover transport_rise {self.transport_rise} m must leave the giver's palm "
                f"above the table: below the lowest exchange height {low} m minus 0.04 m"
            )
        check_range("handover transport distance", self.transport_distance, 0.0, 1.0, unit="m")
        check_positive("handover transport duration", self.transport_duration, unit="s")
        a_low, a_high = self.arrival_offset
        if not -2.0 <= a_low <= a_high <= 2.0:
            raise ConfigError(
                "handover arrival_offset must be (low, high) with -2 <= low <= high <= 2 s; "
                f"got {self.arrival_offset}"
            )
        check_range("handover location sigma", self.location_sigma, 0.0, 0.1, unit="m")
        check_positive("handover release hold", self.release_hold, unit="s")
        check_range("handover release duration", self.release_duration, 0.0, 2.0, unit="s")
        check_range("handover retreat drop", self.retreat_drop, 0.0, 0.5, unit="m")
        check_positive("handover retreat duration", self.retreat_duration, unit="s")


def handover_config(handover: HandoverConfig | str | None) -> HandoverConfig:
    """The configuration ``handover`` names: a mode name, a config, or ``None`` (static)."""
    if handover is None:
        return HandoverConfig()
    if isinstance(handover, HandoverConfig):
        return handover
    if isinstance(handover, str):
        return HandoverConfig(mode=handover)
    raise ConfigError(
        f"handover must be a mode ({', '.join(HANDOVER_MODES)}), a HandoverConfig or None; "
        f"got {handover!r}"
    )


@dataclass(frozen=True)
class HandoverPlan:
    """One episode's handover, in the world frame.

    Attributes:
        start: the object's pose when the giver starts (its base on the giver's palm).
        exchange: the object's pose where the giver stops.
        predicted: the exchange pose the user plans the approach on (``exchange`` in ``static``
            mode).
        transport_start: episode time (s) at which the giver starts moving.
        arrival: episode time (s) at which it reaches ``exchange``.
        user_delay: time (s) the user waits at the start pose before the approach begins
            (``static``: until the giver has stopped; 0 in ``dynamic`` mode).
    """

    start: Pose
    exchange: Pose
    predicted: Pose
    transport_start: float
    arrival: float
    user_delay: float

    def info(self) -> dict[str, Any]:
        """The plan's figures for ``info["handover"]``."""
        return {
            "exchange_height": float(self.exchange.pos[2]),
            "exchange_error": float(np.linalg.norm(self.exchange.pos - self.predicted.pos)),
            "transport_start": self.transport_start,
            "arrival": self.arrival,
            "user_delay": self.user_delay,
        }


class Giver:
    """The giver's hand of one episode at a time: its path, its hold on the object, its release.

    Arguments:
        config: the handover's configuration.
        control_dt: the environment's control period (s).
    """

    def __init__(self, config: HandoverConfig, control_dt: float) -> None:
        self.config = config
        self.control_dt = control_dt
        self.plan: HandoverPlan | None = None
        self._scene: CompiledScene | None = None
        self._data: mujoco.MjData | None = None
        #: Whether the giver has let go of the object.
        self.released = False
        #: Episode time (s) of the release (NaN before it).
        self.release_time = float("nan")
        self._held_for = 0.0
        self._retreat_from: NDArray[np.float64] | None = None
        self._mass = 0.0

    @property
    def mode(self) -> str:
        """``static`` or ``dynamic``."""
        return self.config.mode

    def sample(
        self,
        rng: np.random.Generator,
        predicted: Pose,
        user_start: NDArray[np.float64],
        t_goal: float,
    ) -> HandoverPlan:
        """Draw the episode's handover around the ``predicted`` exchange pose (world frame).

        Args:
            rng: the episode's generator (the offsets are drawn in ``dynamic`` mode only, so a
                ``static`` episode's later draws do not depend on the dynamic settings).
            predicted: the exchange pose the user plans the approach on.
            user_start: the hand's start position (m, world frame): the giver comes from the
                other side of the exchange pose.
            t_goal: the user's goal time (s) from the start of the approach.
        """
        cfg = self.config
        away = predicted.pos[:2] - np.asarray(user_start, dtype=np.float64)[:2]
        norm = float(np.linalg.norm(away))
        away = away / norm if norm > 1e-9 else np.array([1.0, 0.0])
        if cfg.mode == "static":
            exchange = predicted
            transport_start, user_delay = 0.0, cfg.transport_duration
        else:
            offset = rng.normal(0.0, cfg.location_sigma, 3)
            exchange = Pose(predicted.pos + offset, predicted.quat)
            arrival = t_goal + float(rng.uniform(*cfg.arrival_offset))
            transport_start, user_delay = max(arrival - cfg.transport_duration, 0.0), 0.0
        start_pos = exchange.pos + np.array(
            [
                away[0] * cfg.transport_distance,
                away[1] * cfg.transport_distance,
                -cfg.transport_rise,
            ]
        )
        return HandoverPlan(
            start=Pose(start_pos, exchange.quat),
            exchange=exchange,
            predicted=predicted,
            transport_start=transport_start,
            arrival=transport_start + cfg.transport_duration,
            user_delay=user_delay,
        )

    def reset(self, scene: CompiledScene, data: mujoco.MjData, plan: HandoverPlan) -> None:
        """Start an episode: the giver's hand and the object at ``plan.start``, held."""
        if scene.giver_mocap < 0:
            raise ConfigError("the handover task needs a scene built with giver=True")
        self._scene, self._data, self.plan = scene, data, plan
        self.released = False
        self.release_time = float("nan")
        self._held_for = 0.0
        self._retreat_from = None
        self._mass = float(scene.model.body_mass[scene.object_body])
        data.mocap_pos[scene.giver_mocap] = plan.start.pos
        data.mocap_quat[scene.giver_mocap] = plan.start.quat
        data.eq_active[scene.giver_weld] = 1
        self._set_hold(1.0)

    def position(self, time: float) -> NDArray[np.float64]:
        """Where the giver means the object (or, after the release, its palm's frame) to be at
        episode ``time`` (s)."""
        return self._path(time)[0]

    def _path(
        self, time: float
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """The intended position at ``time`` (m), its velocity (m/s) and acceleration (m/s^2):
        minimum jerk and its derivatives."""
        plan, cfg = self.plan, self.config
        assert plan is not None, "Giver.position() before reset()"
        if self._retreat_from is not None:
            start, delta = self._retreat_from, np.array([0.0, 0.0, -cfg.retreat_drop])
            t0, duration = self.release_time, cfg.retreat_duration
        else:
            start, delta = plan.start.pos, plan.exchange.pos - plan.start.pos
            t0, duration = plan.transport_start, cfg.transport_duration
        tau = min(max((time - t0) / duration, 0.0), 1.0)
        s = float(minimum_jerk(tau))
        # ds/dtau and d2s/dtau2 of 10 tau^3 - 15 tau^4 + 6 tau^5 (0 outside the move).
        ds = 30.0 * tau**2 * (1.0 - tau) ** 2
        dds = 60.0 * tau - 180.0 * tau**2 + 120.0 * tau**3 if 0.0 < tau < 1.0 else 0.0
        return start + s * delta, delta * (ds / duration), delta * (dds / duration**2)

    def mocap_position(self, time: float) -> NDArray[np.float64]:
        """The giver's mocap position at ``time`` (s): while it holds the object, the intended
        path led by the hold's lag ``(B v + m a) / K`` (the scene's capped hold,
        ``CompiledScene.giver_hold``; as
        :meth:`~prosthesis_grasp.envs.scene.ArmImpedance.equilibrium_lead` for the user's
        arm), so that the object follows the path in free space; after the release, the palm's
        own path."""
        position, velocity, acceleration = self._path(time)
        if self.released:
            return position
        assert self._scene is not None
        stiffness, damping, _ = self._scene.giver_hold
        return position + (damping * velocity + self._mass * acceleration) / stiffness

    def substep_positions(self, t0: float, fractions: NDArray[np.float64]) -> NDArray[np.float64]:
        """The giver's mocap positions over one control step from ``t0`` (s), linear between
        its ends as the hand's mocap path is (``fractions``: the substeps' ``(k + 1) / n``, a
        column)."""
        p0, p1 = self.mocap_position(t0), self.mocap_position(t0 + self.control_dt)
        return p0 + fractions * (p1 - p0)

    def _set_hold(self, fraction: float) -> None:
        """Scale the giver's hold (weld stiffness and damping, the weight it carries) to
        ``fraction`` of the full hold; at 0 the weld is switched off."""
        scene, data = self._scene, self._data
        assert scene is not None and data is not None
        scene.model.eq_solref[scene.giver_weld] = scene.giver_solref * fraction
        scene.model.body_gravcomp[scene.object_body] = fraction
        data.eq_active[scene.giver_weld] = fraction > 0.0

    def update(self, contacts: Contacts, time: float) -> None:
        """After a control step ending at ``time`` (s): start the release once the prosthesis
        has gripped the object (thumb and another digit) for ``release_hold``, and go on with
        it (the hold falls linearly over ``release_duration``)."""
        assert self._scene is not None and self._data is not None, "Giver.update() before reset()"
        cfg = self.config
        if self.released:
            if cfg.release_duration > 0.0:
                remaining = 1.0 - (time - self.release_time) / cfg.release_duration
                self._set_hold(max(remaining, 0.0) if remaining > 1e-9 else 0.0)
            return
        self._held_for = self._held_for + self.control_dt if contacts.grasp else 0.0
        if self._held_for >= cfg.release_hold - 1e-9:
            self._retreat_from = self._data.mocap_pos[self._scene.giver_mocap].copy()
            self.released = True
            self.release_time = time
            if cfg.release_duration == 0.0:
                self._set_hold(0.0)

    def info(self) -> dict[str, Any]:
        """The episode's handover for ``info["handover"]``."""
        assert self.plan is not None, "Giver.info() before reset()"
        return {
            "mode": self.config.mode,
            **self.plan.info(),
            "released": self.released,
            "release_time": self.release_time,
        }
