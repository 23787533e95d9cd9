"""The episode's judge: per-step reward terms and how (and whether) the episode has ended.

:class:`EpisodeJudge` keeps the episode's flags (touched, held, closed early, pushed, the
grasp's time, the hold's duration), tells the EMG trigger the events a user sees (near the goal,
grasp closed), and turns each step's :class:`~prosthesis_grasp.envs.contacts.Contacts` into the
reward terms of :class:`~prosthesis_grasp.envs.rewards.RewardConfig` and an
:class:`~prosthesis_grasp.envs.rewards.Outcome` once the episode ends.
"""

from __future__ import annotations

import math
from typing import Protocol

import mujoco
import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp.emg import EmgTrigger, EpisodeEvent
from prosthesis_grasp.envs.contacts import Contacts
from prosthesis_grasp.envs.rewards import Outcome, RewardConfig, SuccessConfig
from prosthesis_grasp.envs.scene import CompiledScene
from prosthesis_grasp.hands import MotorModel

__all__ = ["FAILURES", "EpisodeJudge", "HeldBy"]

#: Outcomes that pay the failure penalty.
FAILURES = (
    Outcome.TABLE_COLLISION,
    Outcome.PUSH,
    Outcome.DROP,
    Outcome.UNSTABLE,
    Outcome.GIVER_CONTACT,
)


class HeldBy(Protocol):
    """What the judge asks of a giver's hand (:class:`~prosthesis_grasp.envs.handover.Giver`)."""

    @property
    def released(self) -> bool:
        """Whether the giver has let go of the object."""
        ...


class EpisodeJudge:
    """Rewards and outcome of one episode at a time (:meth:`reset` at each episode's start).

    Arguments:
        motors: the hand's motors (their closure tells an early close).
        reward: the reward weights.
        success: the success and failure thresholds.
        sparse: pay 1 on success and nothing else.
        control_dt: the control period (s): the hold time counts in these.
    """

    def __init__(
        self,
        motors: MotorModel,
        reward: RewardConfig,
        success: SuccessConfig,
        sparse: bool,
        control_dt: float,
    ) -> None:
        self.motors = motors
        self.reward = reward
        self.success = success
        self.sparse = sparse
        self.control_dt = control_dt
        spec = motors.spec
        low = np.array([m.range[0] for m in spec.motors])
        high = np.array([m.range[1] for m in spec.motors])
        self._flexion = np.maximum(np.abs(low), np.abs(high))
        self.reset_flags()

    def reset_flags(self) -> None:
        """Clear the episode's flags (no scene: :meth:`update` needs :meth:`reset`)."""
        self._scene: CompiledScene | None = None
        self._data: mujoco.MjData | None = None
        self._trigger: EmgTrigger | None = None
        self.t_goal = 0.0
        self.t_end = 0.0
        self.rest_height = 0.0
        self.rest_xy = np.zeros(2)
        #: Any contact of the hand with the object so far.
        self.touched = False
        #: The object was gripped above twice the drop height.
        self.held = False
        #: The fingers closed before the hand reached the object.
        self.closed_early = False
        #: The object moved or tilted past the push thresholds before a grasp.
        self.pushed = False
        #: Episode time (s) of the first grasp (NaN before one).
        self.grasp_time = float("nan")
        #: How long (s) the object has been gripped at the lift height.
        self.hold_elapsed = 0.0
        self._near_goal_sent = False
        self._grasp_sent = False
        self._giver: HeldBy | None = None

    def reset(
        self,
        scene: CompiledScene,
        data: mujoco.MjData,
        trigger: EmgTrigger | None,
        t_goal: float,
        t_end: float,
        giver: HeldBy | None = None,
        exchange: NDArray[np.float64] | None = None,
    ) -> None:
        """Start judging an episode on ``scene`` and ``data`` (the object at rest), whose hand
        reaches the goal at ``t_goal`` and whose last step is at ``t_end`` (s).

        In the handover task, ``giver`` holds the object until it releases it, and the lift is
        measured from the ``exchange`` position (m, world frame) rather than the resting pose;
        a push is not judged (the giver holds the object), the object is held by the hand only
        once released, and a drop is a fall below the exchange height after the release.
        """
        if (giver is None) != (exchange is None):
            raise ValueError("EpisodeJudge.reset(): give both giver and exchange, or neither")
        self.reset_flags()
        self._scene, self._data, self._trigger = scene, data, trigger
        self.t_goal, self.t_end = t_goal, t_end
        self._giver = giver
        rest = data.xpos[scene.object_body] if exchange is None else exchange
        self.rest_height = float(rest[2])
        self.rest_xy = np.array(rest[:2], dtype=np.float64)

    def phase(self, time: float) -> float:
        """The approach phase at ``time`` (s): 0 at the start, 1 from the goal on."""
        return min(time / self.t_goal, 1.0) if self.t_goal > 0 else 1.0

    def closure(self) -> float:
        """Mean closure of the motors as a fraction of their flexion ranges."""
        q = np.abs(self.motors.positions)
        return float(np.mean(q / self._flexion))

    def update(
        self, contacts: Contacts, action: NDArray[np.float64], time: float
    ) -> tuple[float, dict[str, float], Outcome | None]:
        """The reward, its terms and the outcome (``None`` while the episode runs) of the step
        that ended at ``time`` (s) under ``action`` with ``contacts``."""
        # The ufuncs that np.linalg.norm, np.mean, np.sum and np.clip dispatch to, called directly
        # (same operations, same order), and the object's pose indexed once: 30 us per step
        # against 63 us with the numpy functions (bench/env.py).
        scene, data = self._scene, self._data
        assert scene is not None and data is not None, "EpisodeJudge.update() before reset()"
        sc, rc = self.success, self.reward
        phase = min(time / self.t_goal, 1.0) if self.t_goal > 0 else 1.0
        any_contact = bool(contacts.groups) or contacts.palm
        self.touched |= any_contact
        grasp = contacts.grasp
        body = scene.object_body
        object_pos = data.xpos[body]
        height = float(object_pos[2]) - self.rest_height
        if grasp and math.isnan(self.grasp_time):
            self.grasp_time = time
        trigger = self._trigger
        if trigger is not None:
            if phase >= 0.8 and not self._near_goal_sent:
                trigger.notify(EpisodeEvent.NEAR_GOAL)
                self._near_goal_sent = True
            if grasp and not self._grasp_sent:
                trigger.notify(EpisodeEvent.GRASP_CLOSED)
                self._grasp_sent = True
        if (
            not self.touched
            and phase < sc.early_close_phase
            and self.closure() > sc.early_close_fraction
        ):
            self.closed_early = True
        giver = self._giver
        released = giver is None or giver.released
        # The object's tilt from upright, computed only when a push or the disturbance cost
        # needs it (np.clip of one value spelled out: NaN and -0.0 pass through as in np.clip).
        tilt = 0.0
        loose = released and not (grasp or self.held)
        judge_push = giver is None and not self.held and math.isnan(self.grasp_time)
        if judge_push or (loose and rc.disturbance_tilt > 0.0):
            up_z = data.xmat[body, 8]  # the object's z axis' world z
            up_z = -1.0 if up_z < -1.0 else (1.0 if up_z > 1.0 else up_z)
            tilt = float(np.arccos(up_z))
        if judge_push:
            shift = object_pos[:2] - self.rest_xy
            displacement = np.sqrt(shift.dot(shift))  # np.linalg.norm of a vector
            self.pushed |= displacement > sc.push_distance or tilt > sc.push_tilt
        if grasp and (height > 2 * sc.drop_height if giver is None else released):
            self.held = True
        if grasp and released and height >= sc.lift_height:
            self.hold_elapsed += self.control_dt
        else:
            self.hold_elapsed = 0.0
        # A handover's object is dropped when it falls below where it was taken.
        drop_below = sc.drop_height if giver is None else -sc.drop_height

        outcome: Outcome | None = None
        if contacts.table_force > sc.table_force:
            outcome = Outcome.TABLE_COLLISION
        elif contacts.giver:
            outcome = Outcome.GIVER_CONTACT
        elif trigger is not None and trigger.cancelled:
            outcome = Outcome.CANCELLED
        elif self.hold_elapsed >= sc.hold_time - 1e-9:
            outcome = Outcome.SUCCESS
        elif self.pushed and rc.end_on_push:
            outcome = Outcome.PUSH
        elif self.held and not any_contact and height < drop_below:
            outcome = Outcome.DROP
        elif time >= self.t_end - 1e-9:
            outcome = self.end_outcome()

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
        disturbance = 0.0
        if loose and rc.disturbance_clip > 0.0:
            # cvel is the body's [angular, linear] velocity, the linear part at the centre of
            # mass of its kinematic tree: for the object (a rigid tree moved by one free
            # joint), its own centre of mass.
            velocity = data.cvel[body]
            spin, linear = velocity[:3], velocity[3:]
            disturbance = (
                rc.disturbance_speed * math.sqrt(linear.dot(linear))
                + rc.disturbance_spin * math.sqrt(spin.dot(spin))
                + rc.disturbance_tilt * tilt
            )
            disturbance = -min(disturbance, rc.disturbance_clip)
        success = 0.0
        if outcome == Outcome.SUCCESS:
            success = rc.success
            if rc.success_pays_remaining:
                left = max(round((self.t_end - time) / self.control_dt), 0)
                success += rc.max_step_reward * left
        failure = 0.0
        if outcome == Outcome.PUSH:
            failure = -rc.push
        elif outcome in FAILURES:
            failure = -rc.failure
        terms = {
            "reach": reach,
            "contact": rc.contact_any * any_contact + rc.contact_grasp * grasp,
            "lift": rc.lift * lift * grasp,
            "control": -rc.control * float(np.add.reduce(action * action, axis=None)),
            "disturbance": disturbance,
            "success": success,
            "failure": failure,
        }
        reward = float(outcome == Outcome.SUCCESS) if self.sparse else float(sum(terms.values()))
        return reward, terms, outcome

    def end_outcome(self) -> Outcome:
        """The outcome of an episode that ran out of time."""
        # A push only counts when the grasp failed: a grasp that tilts the object while the
        # fingers close on it and then lifts it is a success.
        if self.pushed:
            return Outcome.PUSH
        if self.held:
            return Outcome.DROP
        if self.closed_early:
            return Outcome.EARLY_CLOSE
        if not self.touched:
            return Outcome.MISS
        return Outcome.TIMEOUT

    def unstable(self) -> tuple[float, dict[str, float]]:
        """The reward and terms of a step whose simulation diverged (the episode ends)."""
        terms = {"failure": -self.reward.failure}
        reward = 0.0 if self.sparse else -self.reward.failure
        return reward, terms
