"""Tests of the bridge's policies: the scripted grasp, the grasp env's agents behind the
observation contract (observation, velocity integration), the named loaders."""

from __future__ import annotations

import re

import numpy as np
import pytest

from prosthesis_grasp.emg import TriggerState
from prosthesis_grasp.envs import ObservationContract
from prosthesis_grasp.errors import ConfigError, ObservationMismatchError
from prosthesis_grasp.hands import get_hand
from prosthesis_grasp.hardware import agents
from prosthesis_grasp.hardware.agents import (
    AgentPolicy,
    BridgeObservation,
    EnvFacts,
    PolicyContext,
    ScriptedGraspPolicy,
    in_reach,
    policy_env_kwargs,
    resolve_policy_loader,
)
from prosthesis_grasp.hardware.presets import preset_units
from prosthesis_grasp.hardware.transmission import units_to_rad
from prosthesis_grasp.policies.baselines import RuleBasedBaseline
from prosthesis_grasp.policies.loading import PolicyNotFoundError

SPEC = get_hand("mia_right")
CONTRACT = ObservationContract.for_env(SPEC, 8, 4, 20.0)


def _cloud(n_observed: int, n_imagined: int, x: float | None = None) -> np.ndarray:
    cloud = np.zeros((n_observed + n_imagined, 5), np.float32)
    cloud[:, 0] = np.arange(len(cloud)) if x is None else x  # x = row number, to follow picks
    cloud[:n_observed, 3] = 1.0
    cloud[n_observed:, 4] = 1.0
    return cloud


def _obs(
    cloud: np.ndarray,
    *,
    time_s: float = 0.0,
    goal_s: float = 0.7,
    speeds=(0.0, 0.0, 0.0),
    seen: bool = False,
) -> BridgeObservation:
    return BridgeObservation(
        cloud, np.zeros(3), np.asarray(speeds, float), time_s, goal_s, TriggerState.ENGAGED, seen
    )


def _context(contract: ObservationContract | None = CONTRACT, rate_hz: float = 20.0):
    return PolicyContext(SPEC, rate_hz, np.array([0.0, 0.1, 0.03]), 0.08, 2, contract)


class FixedAgent:
    def __init__(self, action) -> None:
        self.action = np.asarray(action, np.float32)
        self.seen: list[dict] = []

    def predict(self, obs, deterministic=True):
        self.seen.append(obs)
        return self.action, None


def test_agent_policy_builds_the_contracts_observation_and_integrates_at_the_loop_rate():
    agent = FixedAgent([0.0, 1.0, -0.5])
    policy = AgentPolicy(agent, SPEC, CONTRACT, rate_hz=50.0)
    mrl_speed = SPEC.motors[1].max_speed  # rad/s
    targets = [policy(_obs(_cloud(20, 6), speeds=(0.0, 0.5 * mrl_speed, 0.0))) for _ in range(5)]
    speed = np.array([m.max_speed for m in SPEC.motors])  # rad/s
    # Five 20 ms loop periods: MRL at full speed, index at half speed closing (negative).
    np.testing.assert_allclose(targets[-1], [0.0, 5 * 0.02 * speed[1], -2.5 * 0.02 * speed[2]])
    obs = agent.seen[0]
    assert obs["points"].shape == (12, 5) and obs["proprio"].shape == (6,)
    np.testing.assert_array_equal(obs["points"], CONTRACT.fit_points(_cloud(20, 6)))
    # Positions 0 rad map to -1 (thumb, mrl: range starts at 0) and 0 (index: symmetric range).
    np.testing.assert_allclose(obs["proprio"][:3], [-1.0, -1.0, 0.0], atol=1e-6)
    assert obs["proprio"][4] == pytest.approx(0.5, abs=1e-6)  # half the MRL's top speed
    assert obs["task"][0] == 0.0 and obs["task"][1] == pytest.approx(0.7)  # phase 0, 0.7 s left
    assert obs["task"][2 + int(TriggerState.ENGAGED)] == 1.0 and obs["task"][2:].sum() == 1.0
    CONTRACT.check(obs)  # what the agent saw is the contract's observation
    # Held at the motor ranges however long the agent pushes.
    for _ in range(200):
        last = policy(_obs(_cloud(20, 6)))
    np.testing.assert_allclose(last, [0.0, SPEC.motors[1].range[1], SPEC.motors[2].range[0]])
    policy.reset()
    assert policy.setpoints is None


def test_rule_based_baseline_closes_at_the_goal_on_the_contracts_facts():
    baseline = RuleBasedBaseline(EnvFacts.for_contract(SPEC, CONTRACT))
    policy = AgentPolicy(baseline, SPEC, CONTRACT)
    far = _cloud(20, 6, x=0.5)
    far[:, 1:3] = 0.5
    assert np.all(policy(_obs(far, time_s=0.0, goal_s=0.5)) == 0.0)  # open before the goal
    assert baseline.lead_steps >= 1
    for _ in range(baseline.lead_steps):  # the thumb's lead: it closes alone
        lead = policy(_obs(far, time_s=0.5, goal_s=0.5))
        assert lead[0] > 0.0 and lead[1] == 0.0 and lead[2] == 0.0
    closing = policy(_obs(far, time_s=0.6, goal_s=0.5))
    assert closing[1] > 0.0 and closing[2] < 0.0  # cylindrical: MRL flexes, index opposes


def test_scripted_policy_latches_the_sighting_and_closes_at_the_goal():
    policy = ScriptedGraspPolicy()
    cloud = _cloud(5, 0, x=0.5)
    assert np.all(policy(_obs(cloud, time_s=0.0, goal_s=0.5)) == 0.0) and not policy.seen
    # Seen in reach, the goal 0.5 s away: still open, the sighting latched.
    assert np.all(policy(_obs(cloud, time_s=0.0, goal_s=0.5, seen=True)) == 0.0) and policy.seen
    closed = policy(_obs(cloud, time_s=0.5, goal_s=0.5))  # out of view now: still closes
    np.testing.assert_allclose(closed, units_to_rad(preset_units("cylindrical")))
    assert closed[1] > 1.0 and closed[2] < -1.0  # MRL flexed, index opposing the thumb
    policy.reset()
    assert np.all(policy(_obs(cloud, time_s=1.0, goal_s=0.5)) == 0.0)


def test_reach_counts_observed_points_within_the_radius_only():
    centre = np.array([0.0, 0.1, 0.03])
    cloud = _cloud(4, 3, x=0.5)
    assert not in_reach(cloud, centre, 0.04, 3)
    cloud[:3, :3] = centre + 0.01  # three observed points 17 mm from the centre
    assert in_reach(cloud, centre, 0.04, 3) and not in_reach(cloud, centre, 0.04, 4)
    cloud[4:, :3] = centre  # imagined points at the centre do not count
    assert not in_reach(cloud, centre, 0.01, 1)


def test_named_policy_loaders_and_the_missing_shipped_policy(monkeypatch, tmp_path):
    assert resolve_policy_loader("rule_based") is agents.load_rule_based_policy
    assert resolve_policy_loader("shipped") is agents.load_shipped_policy
    assert resolve_policy_loader("scripted") is agents.load_scripted_policy
    assert resolve_policy_loader("prosthesis_grasp.hardware.agents:in_reach") is in_reach
    with pytest.raises(ConfigError, match=re.escape("a policy is one of ['close_at_goal', 'rule")):
        resolve_policy_loader("ppo")
    with pytest.raises(ConfigError, match="cannot import policy module 'no_such_module'"):
        resolve_policy_loader("no_such_module:load")
    with pytest.raises(ConfigError, match="module 'numpy' has no callable 'nope'"):
        resolve_policy_loader("numpy:nope")
    with pytest.raises(ConfigError, match="the rule_based policy needs the session's observation"):
        agents.load_rule_based_policy(_context(contract=None))
    monkeypatch.setattr("prosthesis_grasp.policies.loading.SHIPPED_DIR", tmp_path)
    with pytest.raises(PolicyNotFoundError, match="no shipped policy"):
        agents.load_shipped_policy(_context())


def test_shipped_policy_refuses_a_session_whose_observation_differs_from_its_contract():
    kwargs = policy_env_kwargs("shipped")
    assert (kwargs["n_points"], kwargs["n_imagined"], kwargs["control_hz"]) == (256, 64, 20.0)
    assert policy_env_kwargs("close_at_goal") == {}
    env_default = ObservationContract.for_env_kwargs({})  # 512 + 96 points
    with pytest.raises(ObservationMismatchError, match="the shipped policy") as err:
        agents.load_shipped_policy(_context(contract=env_default))
    assert "n_observed" in str(err.value) and "n_imagined" in str(err.value)
    ok = ObservationContract.for_env_kwargs(kwargs)
    policy = agents.load_shipped_policy(_context(contract=ok))
    assert isinstance(policy, AgentPolicy) and policy.contract.n_imagined == 64


def test_agent_policy_moves_to_position_actions_at_the_motors_top_speeds():
    contract = ObservationContract.for_env(SPEC, 8, 4, 20.0, action="position")
    assert EnvFacts.for_contract(SPEC, contract).action_kind == "position"
    # Thumb to the top of its range, MRL to its middle, index to its bottom (opposed).
    agent = FixedAgent([1.0, 0.0, -1.0])
    policy = AgentPolicy(agent, SPEC, contract, rate_hz=50.0)
    speed = np.array([m.max_speed for m in SPEC.motors])  # rad/s
    first = policy(_obs(_cloud(20, 6)))
    np.testing.assert_allclose(first, [0.02 * speed[0], 0.02 * speed[1], -0.02 * speed[2]])
    for _ in range(100):
        last = policy(_obs(_cloud(20, 6)))
    high = np.array([m.range[1] for m in SPEC.motors])
    np.testing.assert_allclose(last, [high[0], high[1] / 2.0, -high[2]], atol=1e-12)
