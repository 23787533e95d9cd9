"""Tests of the grasp-environment agents as bridge policies (cloud fitting, observation,
velocity integration, the named policy loaders)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from prosthesis_grasp.emg import TriggerState
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hands import get_hand
from prosthesis_grasp.hardware import agents
from prosthesis_grasp.hardware.agents import AgentPolicy, EnvFacts, fit_cloud
from prosthesis_grasp.hardware.interface import HandState
from prosthesis_grasp.hardware.session import ScriptedGraspPolicy, resolve_policy_loader
from prosthesis_grasp.policies.baselines import RuleBasedBaseline
from prosthesis_grasp.policies.loading import PolicyNotFoundError


def _cloud(n_observed: int, n_imagined: int) -> np.ndarray:
    cloud = np.zeros((n_observed + n_imagined, 5), np.float32)
    cloud[:, 0] = np.arange(len(cloud))  # x = row number, to follow the picks
    cloud[:n_observed, 3] = 1.0
    cloud[n_observed:, 4] = 1.0
    return cloud


def _session(time_to_goal: float = 0.0, grasp_point=(0.0, 0.1, 0.03)) -> SimpleNamespace:
    """The parts of a BridgeSession that AgentPolicy reads."""
    spec = get_hand("mia_right")
    state = HandState(positions=np.zeros(3), speeds=np.array([0.0, 45.0, 0.0]), connected=True)
    return SimpleNamespace(
        plant=SimpleNamespace(spec=spec),
        config=SimpleNamespace(rate_hz=50.0, n_observed=8, n_imagined=4),
        client=SimpleNamespace(state=lambda: state),
        reach=ScriptedGraspPolicy(np.asarray(grasp_point), 0.08, 2),
        trigger=SimpleNamespace(state=TriggerState.ENGAGED),
        in_reach_at=None,
        time_to_goal=lambda: time_to_goal,
    )


class FixedAgent:
    def __init__(self, action) -> None:
        self.action = np.asarray(action, np.float32)
        self.seen: list[dict] = []

    def predict(self, obs, deterministic=True):
        self.seen.append(obs)
        return self.action, None


def test_fit_cloud_resamples_each_kind_in_order_and_pads_an_empty_view():
    cloud = _cloud(10, 4)
    fitted = fit_cloud(cloud, 5, 8)
    assert fitted.shape == (13, 5) and fitted.dtype == np.float32
    np.testing.assert_array_equal(fitted[:5, 0], [0, 2, 4, 6, 8])  # every other observed row
    np.testing.assert_array_equal(fitted[5:, 0], [10, 10, 11, 11, 12, 12, 13, 13])  # repeated
    assert np.all(fitted[:5, 3] == 1.0) and np.all(fitted[5:, 4] == 1.0)
    blind = cloud.copy()
    blind[:10, 3] = 0.0  # the camera saw nothing
    padded = fit_cloud(blind, 6, 2)
    assert np.all(padded[:6] == 0.0) and np.all(padded[6:, 4] == 1.0)
    with pytest.raises(
        ConfigError, match=r"a fused one-hot cloud has shape \(N, 5\); got \(4, 4\)"
    ):
        fit_cloud(np.zeros((4, 4), np.float32), 2, 2)


def test_agent_policy_builds_the_env_observation_and_integrates_velocities():
    session = _session(time_to_goal=0.7)
    agent = FixedAgent([0.0, 1.0, -0.5])
    policy = AgentPolicy(agent, session, 8, 4)
    targets = [policy(_cloud(20, 6), np.zeros(3)) for _ in range(5)]
    spec = session.plant.spec
    speed = np.array([m.max_speed for m in spec.motors])  # rad/s
    # Five 20 ms periods: MRL at full speed, index at half speed closing (negative).
    np.testing.assert_allclose(targets[-1], [0.0, 5 * 0.02 * speed[1], -2.5 * 0.02 * speed[2]])
    obs = agent.seen[0]
    assert obs["points"].shape == (12, 5) and obs["proprio"].shape == (6,)
    # Positions 0 rad map to -1 (thumb, mrl: range starts at 0) and 0 (index: symmetric range).
    np.testing.assert_allclose(obs["proprio"][:3], [-1.0, -1.0, 0.0], atol=1e-6)
    # MRL speed 45 of 90: half its top speed.
    assert obs["proprio"][4] == pytest.approx(0.5, abs=1e-6)
    assert obs["task"][0] == 0.0 and obs["task"][1] == pytest.approx(0.7)  # not seen yet
    assert obs["task"][2 + int(TriggerState.ENGAGED)] == 1.0 and obs["task"][2:].sum() == 1.0
    # Held at the motor ranges however long the agent pushes.
    for _ in range(200):
        last = policy(_cloud(20, 6), np.zeros(3))
    np.testing.assert_allclose(last, [0.0, spec.motors[1].range[1], spec.motors[2].range[0]])


def test_rule_based_baseline_closes_at_the_goal_through_the_adapter():
    session = _session(time_to_goal=0.5)
    baseline = RuleBasedBaseline(EnvFacts.for_session(session, 8, 4))
    policy = AgentPolicy(baseline, session, 8, 4)
    far = _cloud(20, 6)
    far[:, :3] = [0.5, 0.5, 0.5]
    assert np.all(policy(far, np.zeros(3)) == 0.0)  # open before the goal
    session.time_to_goal = lambda: 0.0
    assert baseline.lead_steps >= 1
    for _ in range(baseline.lead_steps):  # the thumb's lead: it closes alone
        lead = policy(far, np.zeros(3))
        assert lead[0] > 0.0 and lead[1] == 0.0 and lead[2] == 0.0
    closing = policy(far, np.zeros(3))
    assert closing[1] > 0.0 and closing[2] < 0.0  # cylindrical: MRL flexes, index opposes


def test_named_policy_loaders_and_the_missing_shipped_policy(monkeypatch, tmp_path):
    assert resolve_policy_loader("rule_based") is agents.load_rule_based_policy
    assert resolve_policy_loader("shipped") is agents.load_shipped_policy
    assert resolve_policy_loader("scripted") is agents.NAMED_POLICIES["scripted"]
    monkeypatch.setattr("prosthesis_grasp.policies.loading.SHIPPED_DIR", tmp_path)
    with pytest.raises(PolicyNotFoundError, match="no shipped policy"):
        agents.load_shipped_policy(_session())
    with pytest.raises(ConfigError, match="a policy is one of"):
        resolve_policy_loader("ppo")
