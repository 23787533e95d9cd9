"""Environments: the grasp environment ``mia_grasp`` and its registration with gymnasium.

``MiaGraspEnv`` (``mia_grasp.py``) composes its parts: the simulated user's approach
(``approach.py``, the ``approach=`` argument), the EMG trigger gate (``gate.py``), the contacts
(``contacts.py``), rewards and the outcome (``rewards.py``, ``outcome.py``), the observation
(``observation.py``, its one definition in ``contract.py``: ``env.contract``), the scene
(``scene.py``) and how much of the object the wrist camera sees before the grasp
(``visibility.py``, ``info["visible_fraction"]``).

``prosthesis_grasp.make_env("mia_grasp", **kwargs)`` is a thin alias of
``gymnasium.make("prosthesis_grasp/MiaGrasp-v3", **kwargs)``; ``MiaGrasp-v2`` (approach v2)
and ``MiaGrasp-v1`` (approach v2 and reward v1, the shipped policy's) stay registered.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp._registration import ENV_IDS, MAX_EPISODE_STEPS, VERSIONS, register_envs
from prosthesis_grasp.envs.approach import (
    APPROACHES,
    Approach,
    ApproachContext,
    ApproachPlan,
    make_approach,
)
from prosthesis_grasp.envs.contract import CONTRACT_FILE, ObservationContract
from prosthesis_grasp.envs.mia_grasp import DomainRandomization, MiaGraspEnv
from prosthesis_grasp.envs.rewards import OUTCOMES, REWARDS, Outcome, RewardConfig, SuccessConfig

__all__ = [
    "APPROACHES",
    "CONTRACT_FILE",
    "ENV_IDS",
    "MAX_EPISODE_STEPS",
    "OUTCOMES",
    "REWARDS",
    "VERSIONS",
    "Approach",
    "ApproachContext",
    "ApproachPlan",
    "DomainRandomization",
    "MiaGraspEnv",
    "ObservationContract",
    "Outcome",
    "RewardConfig",
    "SuccessConfig",
    "make_approach",
    "make_env",
    "register_envs",
]


def make_env(name: str = "mia_grasp", **kwargs: Any) -> gym.Env:
    """Make an environment by short name (``mia_grasp``: the latest version) or registered id
    (:data:`~prosthesis_grasp._registration.VERSIONS`).

    Raises:
        UnknownNameError: listing the names that exist.
    """
    register_envs()
    env_id = ENV_IDS.get(name, name)
    check_choice("environment", env_id, [*ENV_IDS, *VERSIONS])
    return gym.make(env_id, **kwargs)
