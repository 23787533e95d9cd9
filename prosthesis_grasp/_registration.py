"""The environments' gymnasium registration, in one place and free of heavy imports.

``import prosthesis_grasp`` calls :func:`register_envs`, so ``gymnasium.make("prosthesis_grasp/
MiaGrasp-v3")`` works without importing MuJoCo until an environment is made.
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
ENV_IDS = {"mia_grasp": "prosthesis_grasp/MiaGrasp-v3"}
#: Every registered id with the keyword arguments that set its version apart from the env
#: class's defaults (which are v3's): v2 is v3 with approach v2 (the power grasp on every
#: object), v1 is v2 with reward v1 (the shipped policy was trained on it). Older versions
#: stay registered so that their runs can be reproduced.
VERSIONS: dict[str, dict[str, str]] = {
    "prosthesis_grasp/MiaGrasp-v1": {"reward": "v1", "approach": "v2"},
    "prosthesis_grasp/MiaGrasp-v2": {"approach": "v2"},
    "prosthesis_grasp/MiaGrasp-v3": {},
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
    not registered here). The versions differ in their reward and in the simulated user's
    approach, never in what an agent observes or does, so a policy trained on one version
    runs on any other: evaluations run every agent on the latest, so that every agent meets
    the same user and its episodes end by the same rules (``--approach`` and an agent's own
    ``env_kwargs`` still choose another approach)."""
    return ENV_IDS["mia_grasp"] if env_id in VERSIONS else env_id


def same_environment(env_id: str, other: str) -> bool:
    """Whether the two ids are versions of one environment (or the same id)."""
    return env_id == other or (env_id in VERSIONS and other in VERSIONS)
