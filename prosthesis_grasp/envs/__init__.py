"""Environments: the grasp environment ``mia_grasp`` and its registration with gymnasium.

``prosthesis_grasp.make_env("mia_grasp", **kwargs)`` is a thin alias of
``gymnasium.make("prosthesis_grasp/MiaGrasp-v0", **kwargs)``.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp.envs.mia_grasp import DomainRandomization, MiaGraspEnv
from prosthesis_grasp.envs.rewards import OUTCOMES, Outcome, RewardConfig, SuccessConfig

__all__ = [
    "ENV_IDS",
    "OUTCOMES",
    "DomainRandomization",
    "MiaGraspEnv",
    "Outcome",
    "RewardConfig",
    "SuccessConfig",
    "make_env",
    "register_envs",
]

#: Short names accepted by :func:`make_env` -> registered gymnasium ids.
ENV_IDS = {"mia_grasp": "prosthesis_grasp/MiaGrasp-v0"}
#: Longest episode (control steps): the longest trajectory (2 s approach, 0.5 s dwell, 1 s lift)
#: plus 1 s of hold is 90 steps at 20 Hz; the limit leaves room for slower control rates.
MAX_EPISODE_STEPS = 400


def register_envs() -> None:
    """Register every environment once (idempotent)."""
    for env_id in ENV_IDS.values():
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point="prosthesis_grasp.envs.mia_grasp:MiaGraspEnv",
                max_episode_steps=MAX_EPISODE_STEPS,
            )


def make_env(name: str = "mia_grasp", **kwargs: Any) -> gym.Env:
    """Make an environment by short name (``mia_grasp``) or registered id.

    Raises:
        UnknownNameError: listing the names that exist.
    """
    register_envs()
    env_id = ENV_IDS.get(name, name)
    check_choice("environment", env_id, [*ENV_IDS, *ENV_IDS.values()])
    return gym.make(env_id, **kwargs)
