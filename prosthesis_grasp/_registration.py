"""The environments' gymnasium registration, in one place and free of heavy imports.

``import prosthesis_grasp`` calls :func:`register_envs`, so ``gymnasium.make("prosthesis_grasp/
MiaGrasp-v2")`` works without importing MuJoCo until an environment is made.
"""

from __future__ import annotations

__all__ = [
    "ENV_IDS",
    "MAX_EPISODE_STEPS",
    "VERSIONS",
    "latest_version",
    "register_envs",
    "same_environment",
]

#: Short names accepted by ``make_env`` -> registered gymnasium ids.
ENV_IDS = {"mia_grasp": "prosthesis_grasp/MiaGrasp-v2"}
#: Every registered id with the keyword arguments that set its version apart: v1 is v2 with
#: reward v1 (the shipped policy was trained on it), kept so that its runs can be reproduced.
VERSIONS: dict[str, dict[str, str]] = {
    "prosthesis_grasp/MiaGrasp-v1": {"reward": "v1"},
    "prosthesis_grasp/MiaGrasp-v2": {},
}
#: Longest episode (control steps): the longest trajectory (2 s approach, 0.5 s dwell, 1 s lift)
#: plus 1 s of hold is 90 steps at 20 Hz; the limit leaves room for slower control rates.
MAX_EPISODE_STEPS = 400


def register_envs() -> None:
    """Register every environment once (idempotent)."""
    import gymnasium as gym

    for env_id, kwargs in VERSIONS.items():
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point="prosthesis_grasp.envs.mia_grasp:MiaGraspEnv",
                max_episode_steps=MAX_EPISODE_STEPS,
                kwargs=dict(kwargs),
            )


def latest_version(env_id: str) -> str:
    """The latest registered version of ``env_id``'s environment (``env_id`` itself for an id
    not registered here). The versions differ in their reward only, never in what an agent
    observes or does, so a policy trained on one version runs on any other: evaluations run
    every agent on the latest, so that their episodes end by the same rules."""
    return ENV_IDS["mia_grasp"] if env_id in VERSIONS else env_id


def same_environment(env_id: str, other: str) -> bool:
    """Whether the two ids are versions of one environment (or the same id)."""
    return env_id == other or (env_id in VERSIONS and other in VERSIONS)
