"""Policies of the bridge: what one loop cycle hands a policy, the scripted grasp, and the grasp
environment's agents (the shipped PPO policy, the scripted baselines) behind the observation
contract.

A bridge policy is a callable ``policy(observation) -> joint targets (rad, thumb, mrl, index)``
of a :class:`BridgeObservation`; a policy *loader* is a callable ``loader(context) -> policy``
of a :class:`PolicyContext` (what a policy may know of its session: the hand, the loop rate,
the observation contract, the env behind a simulated hand). Loaders are named on the command
line (:data:`NAMED_POLICIES`: ``scripted``, ``rule_based``, ``close_at_goal``, ``shipped``) or
imported from ``module:function`` (:func:`resolve_policy_loader`).

An agent of :class:`~prosthesis_grasp.envs.MiaGraspEnv` has SB3's ``predict(obs) -> (action,
None)`` on the env's dict observation and returns normalised motor velocities.
:class:`AgentPolicy` builds that observation through the agent's
:class:`~prosthesis_grasp.envs.contract.ObservationContract` (the env's own definition of the
keys, point counts, labels and normalisation) and integrates the velocities over the contract's
control period to joint targets, as the env's motor model does.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp.errors import ConfigError

if TYPE_CHECKING:
    import gymnasium as gym

    from prosthesis_grasp.emg import TriggerState
    from prosthesis_grasp.envs.contract import ObservationContract
    from prosthesis_grasp.hands import HandSpec

__all__ = [
    "DEFAULT_POLICY",
    "NAMED_POLICIES",
    "AgentPolicy",
    "BridgeObservation",
    "EnvFacts",
    "Policy",
    "PolicyContext",
    "PolicyLoader",
    "ScriptedGraspPolicy",
    "load_baseline_policy",
    "load_rule_based_policy",
    "load_scripted_policy",
    "load_shipped_policy",
    "policy_env_kwargs",
    "resolve_policy_loader",
]

#: The loader used when ``--policy`` is not given.
DEFAULT_POLICY = "scripted"


@dataclass(frozen=True)
class BridgeObservation:
    """What one loop cycle hands the policy.

    Attributes:
        cloud: the fused one-hot cloud (N, 5) float32 in the hand frame, m (x, y, z, observed,
            imagined).
        positions_rad: measured motor angles, rad (thumb, mrl, index; signed index; zeros
            before the hand's first status frame).
        speeds_rad_s: measured motor speeds, rad/s.
        time_s: time since the approach began, s.
        goal_time_s: time at which the approach reaches its goal, s (the simulated user's
            trajectory; on a real hand the moment the object was first seen in reach).
        trigger_state: the EMG trigger's state.
        in_reach: whether the object is within reach in this cycle's cloud.
        fresh: whether the cloud is this cycle's: perception runs at the contract's control
            rate, and on the loop's cycles between the last cloud stands.
    """

    cloud: NDArray[np.float32]
    positions_rad: NDArray[np.float64]
    speeds_rad_s: NDArray[np.float64]
    time_s: float
    goal_time_s: float
    trigger_state: TriggerState
    in_reach: bool
    fresh: bool = True


#: A policy: one cycle's observation -> joint targets, rad (thumb, mrl, index).
Policy = Callable[[BridgeObservation], NDArray[np.float64]]


@dataclass(frozen=True)
class PolicyContext:
    """What a policy loader may read of its session.

    Attributes:
        spec: the hand.
        rate_hz: the loop rate, Hz.
        grasp_point_hand: the grasp point in the hand frame, m (the reach test's centre).
        reach_radius_m: reach radius around it, m.
        reach_points: observed points in reach needed to count the object as in reach.
        contract: the observation the session's perception builds (point counts, control
            rate), or ``None`` when the policy brings its own.
        env: the env behind a simulated hand (its spec, rate and spaces), else ``None``.
    """

    spec: HandSpec
    rate_hz: float
    grasp_point_hand: NDArray[np.float64]
    reach_radius_m: float
    reach_points: int
    contract: ObservationContract | None = None
    env: Any = None


#: A policy loader: the session's context -> a policy.
PolicyLoader = Callable[[PolicyContext], Policy]


def in_reach(
    cloud: NDArray[np.float32], centre: NDArray[np.float64], radius_m: float, points: int
) -> bool:
    """Whether at least ``points`` observed rows of ``cloud`` lie within ``radius_m`` (m) of
    ``centre`` (hand frame, m)."""
    observed = cloud[:, 3] > 0.5  # one-hot label: column 3 marks observed rows
    d2 = np.sum((cloud[:, :3] - centre) ** 2, axis=1)
    return int(np.count_nonzero(observed & (d2 < radius_m**2))) >= points


class ScriptedGraspPolicy:
    """Close the cylindrical preset at the approach's goal once the object has been seen within
    reach in the cloud; open before.

    The wrist depth camera sees nothing nearer than its minimum range (0.1 m for the
    PicoFlexx, seed 004 Table 4.2), so an object in the grasp is out of its view: the policy
    latches the sighting.

    Attributes:
        seen: whether the object has been seen in reach (latched until :meth:`reset`).
    """

    def __init__(self) -> None:
        from prosthesis_grasp.hardware.presets import preset_units
        from prosthesis_grasp.hardware.transmission import units_to_rad

        self.closed = units_to_rad(preset_units("cylindrical"))
        self.seen = False

    def reset(self) -> None:
        """Forget the sighting (a new approach)."""
        self.seen = False

    def __call__(self, obs: BridgeObservation) -> NDArray[np.float64]:
        """Joint targets, rad: the cylindrical preset once seen in reach and at the goal, the
        open pose otherwise."""
        self.seen = self.seen or obs.in_reach
        at_goal = obs.time_s >= obs.goal_time_s
        return self.closed.copy() if self.seen and at_goal else np.zeros(3)


def load_scripted_policy(context: PolicyContext) -> Policy:
    """The default policy loader: a :class:`ScriptedGraspPolicy`."""
    return ScriptedGraspPolicy()


@dataclass(frozen=True)
class EnvFacts:
    """What an agent reads from its environment at construction, from an observation contract
    (a stand-in for the env on a real hand).

    Attributes:
        spec_hand: the hand.
        control_dt: the control period, s.
        action_space: the agent's action space (a ``gymnasium.spaces.Box``).
        observation_space: the agent's observation space (a ``gymnasium.spaces.Dict``).
        action_kind: ``velocity`` or ``position`` (the env's ``action=``, from the contract's
            action mode).
    """

    spec_hand: HandSpec
    control_dt: float
    action_space: Any
    observation_space: Any
    action_kind: str = "velocity"

    @property
    def unwrapped(self) -> EnvFacts:
        """The environment itself (as ``gymnasium.Env.unwrapped``)."""
        return self

    @classmethod
    def for_contract(cls, spec: HandSpec, contract: ObservationContract) -> EnvFacts:
        """The facts of a contract: its control period, action and observation spaces."""
        from prosthesis_grasp.envs.contract import ACTIONS

        kind = next(k for k, mode in ACTIONS.items() if mode == contract.action_mode)
        return cls(spec, contract.control_dt, contract.action_space(), contract.space(), kind)


class AgentPolicy:
    """A ``predict``-style agent as a bridge policy, its observation built by its contract.

    The agent's actions are motor velocities (fractions of each motor's top speed), integrated
    over the loop's period, or (a contract of ``motor_position_fraction`` actions) position
    targets over each motor's range, which the set-points move to at the motors' top speeds, as
    in the simulation. The agent acts on fresh observations only (the contract's control rate,
    the rate it was trained at); a loop faster than that moves on by the last action on the
    cycles between, so the motors move at the agent's speeds in finer steps.

    Args:
        agent: an object with ``predict(obs, deterministic=True) -> (action, state)``.
        spec: the hand (motor ranges and top speeds for the integration).
        contract: the agent's observation contract.
        rate_hz: the loop rate, Hz (default: the contract's control rate).

    Attributes:
        setpoints: the integrated motor targets, rad (``None`` before the first call).
    """

    def __init__(
        self,
        agent: Any,
        spec: HandSpec,
        contract: ObservationContract,
        rate_hz: float | None = None,
    ) -> None:
        self.agent = agent
        self.contract = contract
        self._low = np.array([m.range[0] for m in spec.motors])
        self._high = np.array([m.range[1] for m in spec.motors])
        self._speed = np.array([m.max_speed for m in spec.motors])  # rad/s
        self._dt = 1.0 / (contract.control_hz if rate_hz is None else rate_hz)
        self.setpoints: NDArray[np.float64] | None = None
        self._velocity: NDArray[np.float64] | None = None
        self._positions = contract.action_mode == "motor_position_fraction"

    def reset(self) -> None:
        """Forget the set-points and the last action (a new approach starts from the measured
        pose)."""
        self.setpoints = None
        self._velocity = None

    def observation(self, obs: BridgeObservation) -> dict[str, NDArray[np.float32]]:
        """The env observation of this cycle, as the contract defines it."""
        c = self.contract
        return {
            "points": c.fit_points(obs.cloud),
            "proprio": c.proprio(obs.positions_rad, obs.speeds_rad_s),
            "task": c.task(obs.time_s, obs.goal_time_s, obs.trigger_state),
        }

    def __call__(self, obs: BridgeObservation) -> NDArray[np.float64]:
        """Joint targets, rad: the set-points moved by the agent's velocities for one loop
        period, or towards its position targets at the motors' top speeds."""
        if obs.fresh or self._velocity is None:
            action, _ = self.agent.predict(self.observation(obs), deterministic=True)
            flat = np.asarray(action, float).reshape(-1)[: len(self._low)]
            self._velocity = np.clip(flat, -1.0, 1.0)
        if self.setpoints is None:
            self.setpoints = np.clip(np.asarray(obs.positions_rad, float), self._low, self._high)
        step = self._speed * self._dt
        if self._positions:
            target = self._low + (self._velocity + 1.0) * 0.5 * (self._high - self._low)
            move = np.clip(target - self.setpoints, -step, step)
        else:
            move = self._velocity * step
        self.setpoints = np.clip(self.setpoints + move, self._low, self._high)
        return self.setpoints.copy()


def _context_contract(context: PolicyContext, who: str) -> ObservationContract:
    if context.contract is None:
        raise ConfigError(f"the {who} policy needs the session's observation contract; got none")
    return context.contract


def load_baseline_policy(context: PolicyContext, name: str) -> Policy:
    """A scripted baseline (``rule_based``, ``close_at_goal``) as a bridge policy: built on the
    simulated hand's env when there is one, else on the session's contract.

    Raises:
        UnknownNameError: not one of those baselines.
    """
    from prosthesis_grasp.policies.baselines import BASELINES

    check_choice("bridge baseline", name, ("rule_based", "close_at_goal"))
    contract = _context_contract(context, name)
    env = context.env if context.env is not None else EnvFacts.for_contract(context.spec, contract)
    # The baselines are typed for a gymnasium env but read only what EnvFacts holds.
    agent = BASELINES[name](cast("gym.Env[Any, Any]", env))
    return AgentPolicy(agent, context.spec, contract, context.rate_hz)


def load_rule_based_policy(context: PolicyContext) -> Policy:
    """:class:`~prosthesis_grasp.policies.baselines.RuleBasedBaseline` as a bridge policy."""
    return load_baseline_policy(context, "rule_based")


def _close_at_goal(context: PolicyContext) -> Policy:
    return load_baseline_policy(context, "close_at_goal")


def load_shipped_policy(context: PolicyContext) -> Policy:
    """The shipped PPO policy as a bridge policy, its observation built by its own contract.

    Raises:
        PolicyNotFoundError: no policy has been shipped.
        ObservationMismatchError: the session's perception does not build the observation the
            policy's contract names.
    """
    import torch

    from prosthesis_grasp.policies.loading import load_policy

    # One intra-op thread: the loop's other stages and the simulated hand share the cores, and
    # torch's default thread pool then contends with them (measured: the policy stage took
    # 35 ms median with the default threads while another job ran, against 0.8 ms on one
    # thread in bench/policy.py).
    torch.set_num_threads(1)
    loaded = load_policy()
    contract = loaded.contract
    if context.contract is not None:
        context.contract.require_compatible(contract, f"the shipped policy {loaded.name!r}")
    return AgentPolicy(loaded, context.spec, contract, context.rate_hz)


def policy_env_kwargs(name: str) -> dict[str, Any]:
    """The env keyword arguments a named trained policy was trained on (``shipped``: its
    config's ``env_kwargs``); none for the scripted policies, which fit any env."""
    if name != "shipped":
        return {}
    from prosthesis_grasp.policies.loading import load_policy

    return dict(load_policy().config.env_kwargs)


#: Policy loaders by name (``loader(context) -> policy``).
NAMED_POLICIES: dict[str, PolicyLoader] = {
    "scripted": load_scripted_policy,
    "rule_based": load_rule_based_policy,
    "close_at_goal": _close_at_goal,
    "shipped": load_shipped_policy,
}


def resolve_policy_loader(name: str) -> PolicyLoader:
    """Return the policy loader a name stands for: a named one (:data:`NAMED_POLICIES`) or one
    imported from ``module:function``.

    Raises:
        ConfigError: neither a known name nor of that form, or the module or function cannot be
            found, or it is not callable.
    """
    if name in NAMED_POLICIES:
        return NAMED_POLICIES[name]
    module_name, sep, attr = name.partition(":")
    if not sep or not module_name or not attr:
        raise ConfigError(
            f"a policy is one of {sorted(NAMED_POLICIES)} or a loader named 'module:function'; "
            f"got {name!r}"
        )
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise ConfigError(f"cannot import policy module {module_name!r}: {exc}") from exc
    loader = getattr(module, attr, None)
    if not callable(loader):
        raise ConfigError(f"module {module_name!r} has no callable {attr!r}")
    return cast("PolicyLoader", loader)
