"""Grasp-environment agents (the shipped PPO policy, the scripted baselines) as bridge policies.

An agent of :class:`~prosthesis_grasp.envs.MiaGraspEnv` has SB3's ``predict(obs) -> (action,
None)``: it reads a dict observation (``points`` (N, 5) fused cloud in the hand frame, m;
``proprio`` motor positions and speeds normalised to [-1, 1]; ``task`` approach phase, time to
the approach's goal (s) and the EMG trigger state one-hot) and returns normalised motor
velocities (fractions of each motor's top speed, rad/s). :class:`AgentPolicy` builds that
observation from a :class:`~prosthesis_grasp.hardware.session.BridgeSession` each cycle and
integrates the velocities to joint targets (rad), as the environment's motor model does.

The bridge has no approach trajectory: the phase is 1 once the session's reach test has seen
the object around the grasp point (0 before), and the time to goal is the time left in the
object's hand-over (:meth:`~prosthesis_grasp.hardware.session.BridgeSession.time_to_goal`).

Named policies (``bridge --policy NAME``): ``scripted`` (the session's
:class:`~prosthesis_grasp.hardware.session.ScriptedGraspPolicy`), ``rule_based``,
``close_at_goal`` (:mod:`prosthesis_grasp.policies.baselines`) and ``shipped``
(:func:`prosthesis_grasp.policies.loading.load_policy`, when a policy has been shipped).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp.errors import ConfigError, DataFormatError
from prosthesis_grasp.hardware.transmission import speed_units_to_rad_s

if TYPE_CHECKING:
    import gymnasium as gym

    from prosthesis_grasp.hands import HandSpec
    from prosthesis_grasp.hardware.session import BridgeSession, Policy

__all__ = [
    "NAMED_POLICIES",
    "AgentPolicy",
    "EnvFacts",
    "fit_cloud",
    "load_baseline_policy",
    "load_rule_based_policy",
    "load_shipped_policy",
]


def fit_cloud(cloud: NDArray[np.float32], n_observed: int, n_imagined: int) -> NDArray[np.float32]:
    """Resample a fused one-hot cloud to ``n_observed`` observed then ``n_imagined`` imagined
    rows (evenly spaced picks, repeated when there are fewer), the layout an agent was trained
    on. Rows are (x, y, z in m, observed flag, imagined flag); a kind with no rows at all (the
    camera saw nothing) becomes the environment's padding, zero rows with both flags 0.

    Raises:
        ConfigError: the cloud is not (N, 5).
    """
    if cloud.ndim != 2 or cloud.shape[1] != 5:
        raise ConfigError(f"a fused one-hot cloud has shape (N, 5); got {cloud.shape}")
    parts = []
    for column, count in ((3, n_observed), (4, n_imagined)):
        rows = cloud[cloud[:, column] > 0.5]
        if count == 0:
            continue
        if len(rows) == 0:  # the environment's padding: zero rows with both labels 0
            parts.append(np.zeros((count, 5), np.float32))
            continue
        picks = np.floor(np.arange(count) * (len(rows) / count)).astype(np.intp)
        parts.append(rows[picks])
    return np.concatenate(parts).astype(np.float32, copy=False)


@dataclass(frozen=True)
class EnvFacts:
    """What an agent reads from its environment at construction (a stand-in for the env).

    Attributes:
        spec_hand: the hand.
        control_dt: the control period, s.
        action_space: the agent's action space (a ``gymnasium.spaces.Box``).
        observation_space: the agent's observation space (a ``gymnasium.spaces.Dict``).
    """

    spec_hand: HandSpec
    control_dt: float
    action_space: Any
    observation_space: Any

    @property
    def unwrapped(self) -> EnvFacts:
        """The environment itself (as ``gymnasium.Env.unwrapped``)."""
        return self

    @classmethod
    def for_session(cls, session: BridgeSession, n_observed: int, n_imagined: int) -> EnvFacts:
        """The facts of a session: its hand and rate, three motor actions, and a cloud of
        ``n_observed + n_imagined`` points."""
        from gymnasium import spaces

        from prosthesis_grasp.emg import TriggerState

        n = len(session.plant.spec.motors)
        obs = spaces.Dict(
            {
                "points": spaces.Box(-np.inf, np.inf, (n_observed + n_imagined, 5), np.float32),
                "proprio": spaces.Box(-1.0, 1.0, (2 * n,), np.float32),
                "task": spaces.Box(-np.inf, np.inf, (2 + len(TriggerState),), np.float32),
            }
        )
        return cls(
            session.plant.spec,
            1.0 / session.config.rate_hz,
            spaces.Box(-1.0, 1.0, (n,), np.float32),
            obs,
        )


class AgentPolicy:
    """A ``predict``-style agent as a bridge policy ``(cloud, positions_rad) -> targets``.

    Args:
        agent: an object with ``predict(obs, deterministic=True) -> (action, state)``.
        session: the bridge session it runs in (trigger state, reach test, hand speeds).
        n_observed: observed points the agent expects.
        n_imagined: imagined points the agent expects.

    Attributes:
        setpoints: the integrated motor targets, rad (``None`` before the first call).
    """

    def __init__(
        self, agent: Any, session: BridgeSession, n_observed: int, n_imagined: int
    ) -> None:
        self.agent = agent
        self.session = session
        self.n_observed, self.n_imagined = n_observed, n_imagined
        spec = session.plant.spec
        self._low = np.array([m.range[0] for m in spec.motors])
        self._high = np.array([m.range[1] for m in spec.motors])
        self._speed = np.array([m.max_speed for m in spec.motors])  # rad/s
        self._dt = 1.0 / session.config.rate_hz
        self.setpoints: NDArray[np.float64] | None = None

    def observation(
        self, cloud: NDArray[np.float32], positions_rad: NDArray[np.float64]
    ) -> dict[str, NDArray[np.float32]]:
        """The environment-style observation of this cycle."""
        from prosthesis_grasp.emg import TriggerState

        session = self.session
        state = session.client.state()
        speeds = np.nan_to_num(state.speeds)
        units = np.nan_to_num(state.positions)
        omega = speed_units_to_rad_s(speeds, units)
        q = np.asarray(positions_rad, float)
        proprio = np.concatenate(
            [2.0 * (q - self._low) / (self._high - self._low) - 1.0, omega / self._speed]
        )
        seen = session.in_reach_at is not None or session.reach.in_reach(cloud)
        onehot = np.zeros(len(TriggerState))
        onehot[int(session.trigger.state)] = 1.0
        task = np.concatenate([[1.0 if seen else 0.0, session.time_to_goal()], onehot])
        return {
            "points": fit_cloud(cloud, self.n_observed, self.n_imagined),
            "proprio": np.clip(proprio, -1.0, 1.0).astype(np.float32),
            "task": task.astype(np.float32),
        }

    def __call__(
        self, cloud: NDArray[np.float32], positions_rad: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Joint targets, rad: the set-points moved by the agent's velocities for one period."""
        obs = self.observation(cloud, positions_rad)
        action, _ = self.agent.predict(obs, deterministic=True)
        velocity = np.clip(np.asarray(action, float).reshape(-1)[: len(self._low)], -1.0, 1.0)
        if self.setpoints is None:
            self.setpoints = np.clip(np.asarray(positions_rad, float), self._low, self._high)
        self.setpoints = np.clip(
            self.setpoints + velocity * self._speed * self._dt, self._low, self._high
        )
        return self.setpoints.copy()


def load_baseline_policy(session: BridgeSession, name: str) -> Policy:
    """A scripted baseline (``rule_based``, ``close_at_goal``) as a bridge policy.

    Raises:
        UnknownNameError: not one of those baselines.
    """
    from prosthesis_grasp.policies.baselines import BASELINES

    check_choice("bridge baseline", name, ("rule_based", "close_at_goal"))
    cfg = session.config
    facts = EnvFacts.for_session(session, cfg.n_observed, cfg.n_imagined)
    # The baselines are typed for a gymnasium env but read only what EnvFacts holds.
    agent = BASELINES[name](cast("gym.Env[Any, Any]", facts))
    return AgentPolicy(agent, session, cfg.n_observed, cfg.n_imagined)


def load_rule_based_policy(session: BridgeSession) -> Policy:
    """:class:`~prosthesis_grasp.policies.baselines.RuleBasedBaseline` as a bridge policy."""
    return load_baseline_policy(session, "rule_based")


def _close_at_goal(session: BridgeSession) -> Policy:
    return load_baseline_policy(session, "close_at_goal")


def load_shipped_policy(session: BridgeSession) -> Policy:
    """The shipped PPO policy as a bridge policy, its cloud sized to its observation space.

    Raises:
        PolicyNotFoundError: no policy has been shipped.
        ConfigError: the policy's observations or actions do not fit the bridge.
    """
    import torch

    from prosthesis_grasp.policies.loading import load_policy

    # One intra-op thread: the loop's other stages and the simulated hand share the cores, and
    # torch's default thread pool then contends with them (measured: the policy stage took
    # 35 ms median with the default threads while another job ran, against 0.8 ms on one
    # thread in bench/policy.py).
    torch.set_num_threads(1)
    loaded = load_policy()
    space = loaded.model.observation_space
    try:
        n_points = int(space["points"].shape[0])
        n_actions = int(loaded.model.action_space.shape[0])
    except (KeyError, TypeError, AttributeError, IndexError) as exc:
        raise ConfigError(
            f"the shipped policy {loaded.name!r} has no (N, 5) 'points' observation: {exc}"
        ) from exc
    n_motors = len(session.plant.spec.motors)
    if n_actions < n_motors:
        raise ConfigError(
            f"the shipped policy {loaded.name!r} has {n_actions} actions; the bridge needs at "
            f"least {n_motors} motor velocities"
        )
    n_imagined = _trained_n_imagined(loaded.config_file)
    if not 0 <= n_imagined < n_points:
        raise ConfigError(
            f"the shipped policy {loaded.name!r} sees {n_points} points, but its config names "
            f"n_imagined {n_imagined}; expected 0 <= n_imagined < {n_points}"
        )
    return AgentPolicy(loaded, session, n_points - n_imagined, n_imagined)


def _trained_n_imagined(config_file: Path | None) -> int:
    """The imagined points of the training env: its config's ``env_kwargs.n_imagined``, else
    the env's default (96, :class:`~prosthesis_grasp.envs.MiaGraspEnv`)."""
    default = 96
    if config_file is None:
        return default
    import yaml

    try:
        data = yaml.safe_load(config_file.read_text(encoding="utf-8")) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise DataFormatError(
            f"cannot read the policy's config {str(config_file)!r}: {exc}"
        ) from exc
    kwargs = data.get("env_kwargs") or {} if isinstance(data, dict) else {}
    return int(kwargs.get("n_imagined", default))


def _scripted(session: BridgeSession) -> Policy:
    from prosthesis_grasp.hardware.session import load_scripted_policy

    return load_scripted_policy(session)


#: Policy loaders by name (``loader(session) -> policy``).
NAMED_POLICIES: dict[str, Callable[[BridgeSession], Policy]] = {
    "scripted": _scripted,
    "rule_based": load_rule_based_policy,
    "close_at_goal": _close_at_goal,
    "shipped": load_shipped_policy,
}
