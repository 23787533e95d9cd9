"""Sim-to-bridge parity: the bridge builds the env's observation for the same state, and the
shipped policy succeeds through the whole chain (CAN -> bridge -> serial over a pty -> simulated
firmware -> the env's episode) as often as in the env, on the same objects and seeds."""

from __future__ import annotations

import numpy as np
import pytest

import prosthesis_grasp
from prosthesis_grasp.emg import TriggerState
from prosthesis_grasp.hardware.agents import policy_env_kwargs, resolve_policy_loader
from prosthesis_grasp.hardware.env_plant import EnvHandPlant
from prosthesis_grasp.hardware.faults import classify
from prosthesis_grasp.hardware.session import BridgeSession, SessionConfig
from prosthesis_grasp.hardware.transmission import speed_units_to_rad_s, units_to_rad
from prosthesis_grasp.policies.loading import load_policy
from prosthesis_grasp.training.evaluation import make_plan, run_episodes
from prosthesis_grasp.training.report import wilson_interval

KWARGS = policy_env_kwargs("shipped")


def test_the_bridge_builds_the_envs_observation_for_the_same_state():
    """Two envs on one seed and one action sequence: one observes itself (``step``), the other
    is stepped as the bridge's plant (``advance``) and observed the bridge's way: its wrist
    camera rendered from the plant's snapshot through the env's pipeline, proprioception from
    the motor readings in firmware units, the task from the plant's clock, all through the
    shipped policy's contract."""
    contract = load_policy().contract
    env = prosthesis_grasp.make_env("mia_grasp", **KWARGS)
    twin = prosthesis_grasp.make_env("mia_grasp", **KWARGS)
    plant = EnvHandPlant(twin)
    try:
        obs, _ = env.reset(seed=11, options={"object": "mug_00"})
        plant.begin_episode(seed=11, options={"object": "mug_00"})
        rng = np.random.default_rng(0)
        checked = 0
        for _ in range(12):
            action = rng.uniform(-1.0, 1.0, 3).astype(np.float32)
            obs, _, terminated, _, _ = env.step(action)
            twin.unwrapped.advance(action)
            model, data = plant.snapshot()
            cloud = twin.unwrapped.pipeline.observe(model, data)
            speeds = plant.speeds()
            bridge = contract.observation(
                cloud,
                units_to_rad(plant.positions()),
                speed_units_to_rad_s(speeds, plant.positions()),
                plant.time,
                plant.goal_time,
                TriggerState.ENGAGED,
            )
            assert set(bridge) == set(obs)
            np.testing.assert_array_equal(bridge["points"], obs["points"])
            np.testing.assert_allclose(bridge["proprio"], obs["proprio"], atol=1e-5)
            np.testing.assert_allclose(bridge["task"], obs["task"], atol=1e-6)
            checked += 1
            if terminated:
                break
        assert checked >= 5
        assert np.count_nonzero(obs["points"][:, 3]) > 0  # the camera saw something
    finally:
        env.close()
        twin.close()


@pytest.mark.slow
def test_the_shipped_policy_succeeds_through_the_bridge_as_in_the_env():
    """Four planned episodes (protocol v2's seeds) on four categories: the bridge's success
    count lies within the env's 95 % Wilson interval, with no fault and no malformed frame."""
    env = prosthesis_grasp.make_env("mia_grasp", **KWARGS)
    objects = ["can_00", "cup_00", "box_01", "bottle_02"]
    plan = make_plan(objects, 0, episodes_per_object=1)
    records = run_episodes(env, load_policy(), plan)
    env.close()
    config = SessionConfig(env_kwargs=KWARGS, emg="none", watchdog_timeout_s=1.0)
    with BridgeSession(config, resolve_policy_loader("shipped")) as session:
        runs = [session.run_episode(p.object, p.reset_seed) for p in plan]
        faults = session.bridge.safe.faults_seen
        malformed = (session.bridge.stats.malformed, session.firmware.malformed)
    assert [r.object for r in runs] == objects
    assert all(r.outcome != "unfinished" for r in runs)  # the env judged every episode
    env_successes = sum(r.is_success for r in records)
    bridge_successes = sum(r.is_success for r in runs)
    low, high = wilson_interval(env_successes, len(plan))
    assert low <= bridge_successes / len(plan) <= high, (
        [r.outcome for r in records],
        [r.outcome for r in runs],
    )
    assert classify(faults) == [] and malformed == (0, 0)  # only the pauses between episodes
