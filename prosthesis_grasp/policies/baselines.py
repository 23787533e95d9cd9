"""Scripted baselines for the grasp environment; the learned policy must beat them.

Each baseline has SB3's ``predict(observation, state=None, episode_start=None,
deterministic=False) -> (action, None)`` (the scripted ones are deterministic either way) and
works on one (unbatched) observation of :class:`~prosthesis_grasp.envs.MiaGraspEnv`. They see
what the policy sees (the fused cloud and the task vector) plus the hand spec and the grip the
user selected (``env.grip``: on a real prosthesis the controller knows the selected grip
pattern), never the simulator's state. A precision grip (``approach="v2_grip"``) overrides each
baseline's own choice of preset: the hand pre-shapes to it during the reach and closes it.

- :class:`RuleBasedBaseline`, after Dosen et al. and Castro et al. (seed 004 2.3.3.2-3): segment
  the object from the observed cloud (points far from the imagined hand), fit its size and shape
  by principal axes, choose a preset from them (pinch for small, spherical for round, cylindrical
  otherwise), and close when the object is within reach of the palm or the approach reaches its
  goal.
- :class:`CloseAtGoalBaseline`: keep the hand open and close the cylindrical grasp when the
  approach reaches its goal (the user's timing, no vision).
- :class:`RandomBaseline`: uniform random motor velocities (seeded).

The scripted baselines plan in motor velocities; on an env of position actions
(``action="position"``) each velocity is sent as the position it moves the commanded motor to
in one control period (the motor reaches it at that speed), so both action modes drive the same
motion.

Both scripted grasps close the thumb alone for one control period (``thumb_lead``, 0.05 s at
20 Hz), then every motor synchronised (all arrive at once), as a prosthesis controller that
coordinates its digits does: the thumb's head start keeps the faster fingers from reaching the
object first and tipping it away from the palm.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice, check_range
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hands import HandSpec, MotorModel

__all__ = [
    "BASELINES",
    "THUMB_LEAD",
    "CloseAtGoalBaseline",
    "RandomBaseline",
    "RuleBasedBaseline",
    "make_baseline",
]

#: Observed points within this distance (m) of an imagined hand point belong to the hand (the
#: imagined cloud's 96 points lie about 2 cm apart on the hand's surface).
HAND_MARGIN = 0.025
#: Fewest object points needed to trust a shape estimate.
MIN_OBJECT_POINTS = 20
#: How long (s) the thumb closes alone before the other motors start. Measured with
#: close-at-goal on 320 development episodes (base seeds 5000 and 6000, 80 per split each; not
#: the selection or report episodes): lead 0.05 s 75.3 %, synchronised 70.9 % (pushes 29
#: against 49); on seed 5000 alone 0.10 s 72.5 % and 0.15 s 70.0 %: longer leads press tilted
#: low grasps into the table (table collisions 12-14 of 80 unseen against 2).
THUMB_LEAD = 0.05


def _unwrapped(env: gym.Env) -> Any:
    return env.unwrapped


class _Baseline:
    """SB3's ``predict`` signature over two hooks: :meth:`_action`, then :meth:`_sent` (what is
    sent for it: the action itself unless a subclass converts it)."""

    def predict(
        self,
        observation: dict[str, NDArray],
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = False,
    ) -> tuple[NDArray, None]:
        """The action for one observation, and ``None`` for the (absent) recurrent state."""
        return self._sent(self._action(observation)), None

    def _action(self, observation: dict[str, NDArray]) -> NDArray[np.float32]:
        raise NotImplementedError

    def _sent(self, action: NDArray[np.float32]) -> NDArray[np.float32]:
        return action


class _Scripted(_Baseline):
    """Common part: motor targets -> normalised velocity actions at full speed."""

    def __init__(self, env: gym.Env, thumb_lead: float = THUMB_LEAD) -> None:
        base = _unwrapped(env)
        self.spec: HandSpec = base.spec_hand
        self.dt = float(base.control_dt)
        shape = env.action_space.shape
        if shape is None or len(shape) != 1:
            raise ConfigError(
                f"a scripted baseline needs a flat Box action space (motor velocities); got "
                f"{env.action_space}"
            )
        self.n_actions = int(shape[0])
        self.low = np.array([m.range[0] for m in self.spec.motors])
        self.high = np.array([m.range[1] for m in self.spec.motors])
        self.speed = np.array([m.max_speed for m in self.spec.motors])
        self.thumb_lead = check_range("thumb_lead", thumb_lead, 0.0, 1.0, unit="s")
        #: Control periods the thumb closes alone (the lead rounded to the control rate).
        self.lead_steps = round(self.thumb_lead / self.dt)
        self.thumb = np.array([m.finger_group == "thumb" for m in self.spec.motors])
        self.closing_steps = 0
        self.last_phase = 1.0
        self._env = base
        self._closures: dict[str, NDArray[np.float64]] = {}
        #: The grip the user selected this episode, set by whoever steps an env that is not
        #: this baseline's own (a vectorised env's worker, ``training/warmstart.py``);
        #: ``None`` reads the env's ``grip``.
        self.user_grip: Any = None
        #: Whether the env takes position targets (``action="position"``) instead of velocities.
        self.position_actions = getattr(base, "action_kind", "velocity") == "position"
        self._open = MotorModel(self.spec).preset_positions("open")
        #: The motor positions (rad) commanded so far this episode (position actions).
        self.commanded = self._open.copy()

    def _sent(self, velocity: NDArray[np.float32]) -> NDArray[np.float32]:
        """The baseline's velocities, or on an env of position actions the positions they move
        the commanded motors to in one control period."""
        if not self.position_actions:
            return velocity
        n = len(self.low)
        self.commanded = np.clip(
            self.commanded + velocity[:n] * self.speed * self.dt, self.low, self.high
        )
        action = velocity.copy()
        action[:n] = 2.0 * (self.commanded - self.low) / (self.high - self.low) - 1.0
        return action

    def selected_grip(self) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
        """The user's precision grip, if one is selected this episode (:attr:`user_grip`, else
        the env's ``grip``): the motor positions it pre-shapes to during the reach and those it
        closes to; ``None`` for the power grasp (the baseline's own preset) or an env without
        grips."""
        grip = self.user_grip if self.user_grip is not None else getattr(self._env, "grip", None)
        if grip is None or grip.name == "power":
            return None
        closed = self._closures.get(grip.preset)
        if closed is None:
            closed = self._closures[grip.preset] = self.full_closure(grip.preset)
        return grip.preshape * closed, closed

    def _new_episode(self, obs: dict[str, NDArray]) -> bool:
        """Whether ``obs`` starts a new episode (the approach phase fell back); resets the
        closing count when it does."""
        phase = float(obs["task"][0])
        new = phase < self.last_phase - 0.5
        self.last_phase = phase
        if new:
            self.closing_steps = 0
            self.commanded = self._open.copy()
        return new

    def _close(self, obs: dict[str, NDArray], target: NDArray[np.float64]) -> NDArray[np.float32]:
        """One closing step towards ``target``: the thumb alone at full speed for the first
        ``lead_steps`` periods, then :meth:`_synchronised`."""
        self.closing_steps += 1
        action = self._synchronised(obs, target)
        if self.closing_steps <= self.lead_steps:
            n = len(target)
            action[:n] = np.where(self.thumb, np.sign(action[:n]), 0.0)
        return action

    def _positions(self, obs: dict[str, NDArray]) -> NDArray[np.float64]:
        n = len(self.low)
        normalised = np.asarray(obs["proprio"][:n], dtype=float)
        return self.low + (normalised + 1.0) * 0.5 * (self.high - self.low)

    def _towards(self, obs: dict[str, NDArray], target: NDArray[np.float64]) -> NDArray[np.float32]:
        move = (target - self._positions(obs)) / (self.speed * self.dt)
        action = np.zeros(self.n_actions, dtype=np.float32)
        action[: len(target)] = np.clip(move, -1.0, 1.0)
        return action

    def _synchronised(
        self, obs: dict[str, NDArray], target: NDArray[np.float64]
    ) -> NDArray[np.float32]:
        """Velocities that bring every motor to ``target`` at the same time, the slowest at full
        speed. The Mia's MRL and index motors run at twice the thumb's speed (4.6 against 2.3
        rad/s): closed at full speed each, the fingers reach a can before the thumb and push it
        off the palm (measured: 7 pushes in 40 can episodes, against 3 synchronised)."""
        delta = target - self._positions(obs)
        duration = max(float(np.max(np.abs(delta) / self.speed)), self.dt)
        action = np.zeros(self.n_actions, dtype=np.float32)
        action[: len(target)] = np.clip(delta / (duration * self.speed), -1.0, 1.0)
        return action

    def full_closure(self, preset: str) -> NDArray[np.float64]:
        """Each motor driven to the end of its range in the preset's direction: on an object the
        fingers stop at contact and press with the motors' torque limits."""
        return MotorModel(self.spec).range_closure(preset)


class CloseAtGoalBaseline(_Scripted):
    """Open until the approach's goal, then close the cylindrical grasp fully (with a precision
    grip selected by the user: pre-shaped to it, then its preset closed)."""

    def __init__(
        self, env: gym.Env, preset: str = "cylindrical", thumb_lead: float = THUMB_LEAD
    ) -> None:
        super().__init__(env, thumb_lead)
        self.target = self.full_closure(preset)
        self.open = np.zeros(len(self.low))

    def _action(self, observation: dict[str, NDArray]) -> NDArray[np.float32]:
        self._new_episode(observation)
        hold, target = self.selected_grip() or (self.open, self.target)
        if float(observation["task"][1]) <= 0.0:
            return self._close(observation, target)
        return self._towards(observation, hold)


class RandomBaseline(_Baseline):
    """Uniform random actions in the action space, from a seeded Generator."""

    def __init__(self, env: gym.Env, seed: int = 0) -> None:
        self.shape = env.action_space.shape
        self.rng = np.random.default_rng(seed)

    def _action(self, observation: dict[str, NDArray]) -> NDArray[np.float32]:
        return self.rng.uniform(-1.0, 1.0, self.shape).astype(np.float32)


class RuleBasedBaseline(_Scripted):
    """Shape-and-size rules on the segmented cloud choose the grasp; proximity triggers it.

    Args:
        env: the environment (its hand spec and control rate are read).
        reach: close when an object point lies within this distance (m) of the grasp site.
        small: objects whose largest visible extent is under this (m) get a pinch.
        round_ratio: a visible patch at least this wide for its length may be round ...
        curved: ... and is, when its depth is at least this fraction of its width (spherical).
        thumb_lead: how long (s) the thumb closes alone before the other motors.
    """

    def __init__(
        self,
        env: gym.Env,
        reach: float = 0.01,
        small: float = 0.04,
        round_ratio: float = 0.75,
        curved: float = 0.25,
        thumb_lead: float = THUMB_LEAD,
    ) -> None:
        super().__init__(env, thumb_lead)
        self.reach, self.small, self.round_ratio, self.curved = reach, small, round_ratio, curved
        self.grasp_site = self.spec.grasp_site.pose.pos.copy()
        self.closing: NDArray[np.float64] | None = None
        self.preset = "cylindrical"

    def classify(self, points: NDArray[np.float64]) -> str:
        """The preset for an object's visible points (hand frame, m).

        A wrist camera sees one side of an object: the two largest principal extents span the
        visible patch, the smallest is its depth (how much it curves away). Small objects get a
        pinch, round curved patches a spherical grasp, everything else a cylindrical one.
        """
        centred = points - points.mean(axis=0)
        depth, width, length = 4.0 * np.sqrt(np.maximum(np.linalg.eigvalsh(np.cov(centred.T)), 0.0))
        if length < self.small:
            return "pinch"
        if width >= self.round_ratio * length and depth >= self.curved * width:
            return "spherical"
        return "cylindrical"

    def object_points(self, obs: dict[str, NDArray]) -> NDArray[np.float64]:
        """Observed points farther than :data:`HAND_MARGIN` from every imagined hand point."""
        cloud = np.asarray(obs["points"], dtype=float)
        observed = cloud[cloud[:, 3] > 0.5, :3]
        imagined = cloud[cloud[:, 4] > 0.5, :3]
        if len(observed) == 0 or len(imagined) == 0:
            return observed
        gap = np.min(np.linalg.norm(observed[:, None, :] - imagined[None, :, :], axis=2), axis=1)
        return observed[gap > HAND_MARGIN]

    def _action(self, observation: dict[str, NDArray]) -> NDArray[np.float32]:
        if self._new_episode(observation):
            self.closing = None
        grip = self.selected_grip()
        if self.closing is None:
            points = self.object_points(observation)
            near = bool(len(points)) and (
                float(np.min(np.linalg.norm(points - self.grasp_site, axis=1))) < self.reach
            )
            if len(points) >= MIN_OBJECT_POINTS:
                self.preset = self.classify(points)
            if near or float(observation["task"][1]) <= 0.0:
                self.closing = self.full_closure(self.preset) if grip is None else grip[1]
        if self.closing is not None:
            return self._close(observation, self.closing)
        return self._towards(observation, np.zeros(len(self.low)) if grip is None else grip[0])


#: Baselines by name: each a callable ``(env) -> baseline``.
BASELINES: dict[str, Callable[[gym.Env], Any]] = {
    "rule_based": RuleBasedBaseline,
    "close_at_goal": CloseAtGoalBaseline,
    "random": RandomBaseline,
}


def make_baseline(name: str, env: gym.Env) -> Any:
    """A baseline by name (``rule_based``, ``close_at_goal``, ``random``).

    Raises:
        UnknownNameError: listing the baselines that exist.
    """
    check_choice("baseline", name, BASELINES)
    return BASELINES[name](env)
