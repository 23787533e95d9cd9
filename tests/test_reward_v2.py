"""Reward v2 on real episodes of the grasp env: a push returns less than a timeout, and a success
more than any failure of the same length (the judge's terms one by one are tested in
``test_env_parts.py``)."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import prosthesis_grasp as pg
from prosthesis_grasp.envs.rewards import REWARDS
from prosthesis_grasp.policies.baselines import CloseAtGoalBaseline

OBJECT = "can_00"  # close_at_goal grasps it on every seed of the test suite's other checks
SEED = 3
#: When (control step) and how fast (m/s, along world x) the object is shoved in a pushed
#: episode: early in the approach, far from the hand; at 1.5 m/s it slides past the 5 cm push
#: distance within a few steps on the table's friction.
SHOVE_STEP, SHOVE_SPEED = 10, 1.5


class _OpenHand:
    """Holds every motor still (the hand stays open): it never grasps."""

    def __init__(self, env: Any) -> None:
        self.shape = env.action_space.shape

    def predict(self, observation: Any, deterministic: bool = True) -> tuple[Any, None]:
        return np.zeros(self.shape, dtype=np.float32), None


def _episode(env: Any, agent: Any, shove: bool = False) -> tuple[list[float], str]:
    """(each step's reward, outcome) of one episode of ``agent``; ``shove`` pushes the object."""
    base = env.unwrapped
    obs, _ = env.reset(seed=SEED)
    rewards: list[float] = []
    while True:
        if shove and len(rewards) == SHOVE_STEP:
            root = int(base.model.body_rootid[base.scene.object_body])  # its free joint's
            dof = int(base.model.body_dofadr[root])
            base.data.qvel[dof : dof + 3] = (SHOVE_SPEED, 0.0, 0.0)
        action, _ = agent.predict(obs, deterministic=True)
        obs, reward, terminated, truncated, info = env.step(action)
        rewards.append(float(reward))
        if terminated or truncated:
            return rewards, str(info["outcome"])


@pytest.fixture(scope="module")
def episodes() -> dict[str, tuple[list[float], str]]:
    env = pg.make_env("mia_grasp", objects=[OBJECT])
    try:
        grasping = CloseAtGoalBaseline(env)
        return {
            "success": _episode(env, grasping),
            "push": _episode(env, grasping, shove=True),
            "never_closes": _episode(env, _OpenHand(env)),
        }
    finally:
        env.close()


def test_a_push_ends_early_and_returns_less_than_a_timeout(episodes: dict) -> None:
    push, push_outcome = episodes["push"]
    never, never_outcome = episodes["never_closes"]
    assert push_outcome == "push"
    assert never_outcome in ("timeout", "miss")  # touched or not, it ran out of time
    assert len(push) < len(never)  # the push ended the episode at once
    assert sum(push) < sum(never) - 5.0  # the push penalty (10) dominates


def test_a_success_returns_more_than_any_failure_of_its_length(episodes: dict) -> None:
    success, outcome = episodes["success"]
    assert outcome == "success"
    steps = len(success)
    for name in ("push", "never_closes"):
        failure, _ = episodes[name]
        # The failure's return over as many steps as the success took (all of it if shorter).
        assert sum(success) > sum(failure[:steps]), name
        assert sum(success) > sum(failure), name
    # The success's last step pays the bonus and the best step reward for every step left,
    # so that no continuation from there returns more.
    v2 = REWARDS["v2"]
    never_steps = len(episodes["never_closes"][0])  # the episode's full length
    assert success[-1] >= v2.success + v2.max_step_reward * (never_steps - steps) - 1.0


def test_reward_v1_judges_the_same_push_only_at_the_end() -> None:
    env = pg.make_env("prosthesis_grasp/MiaGrasp-v1", objects=[OBJECT])
    try:
        push, outcome = _episode(env, _OpenHand(env), shove=True)
        never, _ = _episode(env, _OpenHand(env))
    finally:
        env.close()
    assert outcome == "push" and len(push) == len(never)
    # v1's push penalty is the common failure penalty, 1 (plus the step's shaped terms).
    assert -1.5 < push[-1] < -0.9


def test_versions_differ_in_reward_and_approach_only_and_evaluations_run_the_latest() -> None:
    from prosthesis_grasp._registration import VERSIONS, latest_version, same_environment
    from prosthesis_grasp.errors import ConfigError
    from prosthesis_grasp.training.evaluation import resolve_agent

    assert VERSIONS["prosthesis_grasp/MiaGrasp-v1"] == {"reward": "v1", "approach": "v2"}
    assert VERSIONS["prosthesis_grasp/MiaGrasp-v2"] == {"approach": "v2"}
    assert VERSIONS["prosthesis_grasp/MiaGrasp-v3"] == {}
    assert latest_version("prosthesis_grasp/MiaGrasp-v1") == "prosthesis_grasp/MiaGrasp-v3"
    assert latest_version("Other-v0") == "Other-v0"
    assert same_environment("prosthesis_grasp/MiaGrasp-v1", "prosthesis_grasp/MiaGrasp-v3")
    assert not same_environment("prosthesis_grasp/MiaGrasp-v1", "Other-v0")
    # Each registered version makes the approach and reward it names; v3 the class defaults.
    made = {}
    for env_id in VERSIONS:
        env = gym.make(env_id, objects=["can_00"])
        try:
            base = env.unwrapped
            made[env_id] = (base.approach.name, base.reward_config)
        finally:
            env.close()
    assert made == {
        "prosthesis_grasp/MiaGrasp-v1": ("v2", REWARDS["v1"]),
        "prosthesis_grasp/MiaGrasp-v2": ("v2", REWARDS["v2"]),
        "prosthesis_grasp/MiaGrasp-v3": ("v2_grip", REWARDS["v2"]),
    }
    # The shipped policy was trained on v1; evaluated with the defaults, it runs on v3, as the
    # baselines do, and on v1 when asked.
    shipped = resolve_agent()
    assert shipped.config.env_id == "prosthesis_grasp/MiaGrasp-v3"
    assert resolve_agent(baseline="close_at_goal").config.env_id == shipped.config.env_id
    asked = resolve_agent(env_id="prosthesis_grasp/MiaGrasp-v1")
    assert asked.config.env_id == "prosthesis_grasp/MiaGrasp-v1"
    with pytest.raises(ConfigError, match="a policy runs on any version of the env it was"):
        resolve_agent(env_id="CartPole-v1")
