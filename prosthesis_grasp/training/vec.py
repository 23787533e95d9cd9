"""Building single and vectorised environments for training and evaluation (Dummy / Subproc;
Ray actors in :mod:`~prosthesis_grasp.training.cluster`)."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp.training.config import VEC_ENVS, check_env_kwargs

__all__ = ["MONITOR_KEYWORDS", "EnvFactory", "env_factories", "make_single_env", "make_vec_env"]

#: Keys of the final step's ``info`` that the Monitor wrapper logs per episode.
MONITOR_KEYWORDS = ("is_success", "outcome")


def make_single_env(env_id: str, env_kwargs: Mapping[str, Any] | None = None) -> gym.Env:
    """Return ``gymnasium.make(env_id, **env_kwargs)``, importing the package's envs first.

    Ids in the ``prosthesis_grasp/`` namespace are registered first (idempotent);
    ``module:Id`` ids import ``module`` (gymnasium's own rule). The keyword arguments are
    checked against the env constructor's (see :func:`~prosthesis_grasp.training.config.
    check_env_kwargs`).

    Raises:
        UnknownNameError: the id is not registered (lists the registered ids of its namespace).
        ConfigError: a keyword argument the env does not take (lists those it takes).
    """
    kwargs = dict(env_kwargs or {})
    check_env_kwargs(env_id, kwargs)
    return gym.make(env_id, **kwargs)


@dataclass(frozen=True)
class EnvFactory:
    """A picklable ``() -> env`` for one worker of a vectorised env.

    Attributes:
        env_id: gymnasium id.
        env_kwargs: the env's keyword arguments.
        monitor_file: where the Monitor wrapper writes the episode log (``None``: no file, but
            episode statistics are still recorded).
        append: append to an existing episode log (resuming) instead of replacing it.
    """

    env_id: str
    env_kwargs: Mapping[str, Any] = field(default_factory=dict)
    monitor_file: str | None = None
    append: bool = False

    def __call__(self) -> gym.Env:
        from stable_baselines3.common.monitor import Monitor

        env = make_single_env(self.env_id, self.env_kwargs)
        return Monitor(
            env,
            filename=self.monitor_file,
            info_keywords=MONITOR_KEYWORDS,
            override_existing=not self.append,
        )


def make_vec_env(
    env_id: str,
    env_kwargs: Mapping[str, Any] | None,
    n_envs: int,
    kind: str = "dummy",
    monitor_dir: Path | None = None,
    *,
    append: bool = False,
    variants: Sequence[Mapping[str, Any]] = (),
) -> Any:
    """Return a ``DummyVecEnv`` or ``SubprocVecEnv`` of ``n_envs`` Monitor-wrapped envs.

    Seeding is left to the caller (``VecEnv.seed(seed)`` seeds env ``i`` with ``seed + i`` at
    the next reset; SB3's algorithms do this from their ``seed``).

    Args:
        env_id: gymnasium id.
        env_kwargs: the env's keyword arguments.
        n_envs: number of envs.
        kind: ``dummy`` or ``subproc``.
        monitor_dir: folder for the ``<i>.monitor.csv`` episode logs (``None``: none written).
        append: append to existing episode logs (when resuming a run).
        variants: per-env changes to ``env_kwargs``: env ``i`` adds
            ``variants[i % len(variants)]`` (see ``TrainConfig.env_variants``).

    Raises:
        UnknownNameError: ``kind`` is not one of :data:`VEC_ENVS`.
    """
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    check_choice("vec_env kind", kind, VEC_ENVS)
    factories: list[Callable[[], gym.Env]] = list(
        env_factories(env_id, env_kwargs, n_envs, monitor_dir, append=append, variants=variants)
    )
    if kind == "subproc":
        return SubprocVecEnv(factories)
    return DummyVecEnv(factories)


def env_factories(
    env_id: str,
    env_kwargs: Mapping[str, Any] | None,
    n_envs: int,
    monitor_dir: Path | None = None,
    *,
    append: bool = False,
    variants: Sequence[Mapping[str, Any]] = (),
) -> list[EnvFactory]:
    """Return the ``n_envs`` env factories of a vectorised env (see :func:`make_vec_env`; env
    ``i`` logs its episodes to ``<monitor_dir>/<i>.monitor.csv``, which is created)."""
    if monitor_dir is not None:
        Path(monitor_dir).mkdir(parents=True, exist_ok=True)
    factories = []
    for rank in range(n_envs):
        monitor_file = None if monitor_dir is None else str(Path(monitor_dir) / str(rank))
        variant = variants[rank % len(variants)] if variants else {}
        kwargs = {**dict(env_kwargs or {}), **variant}
        factories.append(EnvFactory(env_id, kwargs, monitor_file, append))
    return factories
