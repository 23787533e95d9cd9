"""PPO training configs: a frozen dataclass read from YAML keyed by env id (rl-zoo style).

A config file maps env ids to hyperparameter blocks::

    prosthesis_grasp/MiaGrasp-v0:
      n_envs: 2
      n_steps: 512
      ...

:func:`load_config` reads one block into a :class:`TrainConfig`; the shipped files live in
``prosthesis_grasp/training/configs/`` and may be named without their folder or suffix
(``mia_grasp``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from prosthesis_grasp._checks import check_choice, check_positive, check_range
from prosthesis_grasp.errors import ConfigError, UnknownNameError

__all__ = [
    "CONFIG_DIR",
    "DEFAULT_ENV_ID",
    "VEC_ENVS",
    "TrainConfig",
    "config_path",
    "load_config",
    "shipped_configs",
]

#: Folder of the shipped YAML configs.
CONFIG_DIR = Path(__file__).resolve().parent / "configs"
#: The grasp environment's registered id.
DEFAULT_ENV_ID = "prosthesis_grasp/MiaGrasp-v0"
#: Vectorised env kinds: ``dummy`` steps the envs in turn in this process, ``subproc`` runs one
#: process per env.
VEC_ENVS = ("dummy", "subproc")


def _int_tuple(name: str, values: Sequence[int]) -> tuple[int, ...]:
    if isinstance(values, str | bytes) or not isinstance(values, Sequence):
        raise ConfigError(f"{name} must be a list of positive integers; got {values!r}")
    out = tuple(values)
    if not out or not all(isinstance(v, int) and not isinstance(v, bool) and v > 0 for v in out):
        raise ConfigError(f"{name} must be a non-empty list of positive integers; got {values!r}")
    return out


def _positive_int(name: str, value: int, *, allow_zero: bool = False) -> int:
    low = 0 if allow_zero else 1
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        what = "a non-negative" if allow_zero else "a positive"
        raise ConfigError(f"{name} must be {what} integer; got {value!r}")
    return value


@dataclass(frozen=True)
class TrainConfig:
    """Everything a PPO run needs besides the step budget and the seed.

    Attributes:
        env_id: gymnasium id of the environment.
        env_kwargs: keyword arguments of the env (``split``, ``n_points``, ``camera``, ...).
        env_variants: per-worker changes to ``env_kwargs`` for training only: worker ``i``
            adds ``env_variants[i % len(env_variants)]`` (``{}`` = nominal), so one run can
            train on the conditions it is deployed in (the EMG trigger, sensor noise) beside
            the nominal env; evaluation and the warm start's baseline probe use
            ``env_kwargs``. Empty: every worker nominal.
        n_envs: number of parallel envs.
        vec_env: ``dummy`` (one process) or ``subproc`` (one process per env).
        normalize: wrap the envs in ``VecNormalize``.
        norm_obs_keys: Dict observation keys whose running mean / std are normalised (never
            ``points``: the extractor reads the label channel as given).
        norm_reward: normalise rewards by a running estimate of the return's std.
        clip_obs: clip normalised observations to +/- this.
        n_steps: rollout steps per env between updates.
        batch_size: minibatch size.
        n_epochs: passes over each rollout.
        learning_rate: Adam step size.
        gamma: discount factor per control step.
        gae_lambda: GAE lambda.
        clip_range: PPO ratio clip.
        ent_coef: entropy bonus weight.
        vf_coef: value loss weight.
        max_grad_norm: gradient norm clip.
        target_kl: stop an update's epochs early beyond this KL (``None``: never).
        log_std_init: initial log standard deviation of the Gaussian policy.
        net_arch_pi: hidden widths of the policy head.
        net_arch_vf: hidden widths of the value head.
        point_hidden: widths of PointNet's per-point MLP.
        state_hidden: widths of the proprio + task MLP.
        checkpoint_freq: save a checkpoint every this many env steps (summed over envs).
        eval_episodes: episodes of the evaluation at the end of training, per seed (0: none).
        eval_seeds: seeds of that evaluation.
        torch_threads: torch intra-op threads per process.
        warm_start_baseline: a scripted baseline (``rule_based``, ``close_at_goal``) whose
            actions the policy imitates before PPO starts (behaviour cloning); ``None``: none.
        warm_start_steps: env steps (summed over envs) of the baseline's demonstrations.
        warm_start_epochs: passes of the imitation fit over the demonstrations.
        warm_start_dagger_rounds: DAgger rounds after the first fit: the policy drives the
            envs, the baseline labels the states it visits, the policy is refitted on all
            labels (0: behaviour cloning only).
        warm_start_dagger_steps: env steps (summed over envs) of each DAgger round.
    """

    env_id: str = DEFAULT_ENV_ID
    env_kwargs: Mapping[str, Any] = field(default_factory=dict)
    env_variants: tuple[Mapping[str, Any], ...] = ()
    n_envs: int = 2
    vec_env: str = "dummy"
    normalize: bool = True
    norm_obs_keys: tuple[str, ...] = ("proprio", "task")
    norm_reward: bool = True
    clip_obs: float = 10.0
    n_steps: int = 512
    batch_size: int = 256
    n_epochs: int = 10
    learning_rate: float = 3e-4
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip_range: float = 0.2
    ent_coef: float = 0.0
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5
    target_kl: float | None = None
    log_std_init: float = 0.0
    net_arch_pi: tuple[int, ...] = (256, 128)
    net_arch_vf: tuple[int, ...] = (256, 128)
    point_hidden: tuple[int, ...] = (64, 256)
    state_hidden: tuple[int, ...] = (64, 64)
    checkpoint_freq: int = 50_000
    eval_episodes: int = 10
    eval_seeds: int = 1
    torch_threads: int = 1
    warm_start_baseline: str | None = None
    warm_start_steps: int = 0
    warm_start_epochs: int = 10
    warm_start_dagger_rounds: int = 0
    warm_start_dagger_steps: int = 0

    def __post_init__(self) -> None:
        if not isinstance(self.env_id, str) or not self.env_id:
            raise ConfigError(f"env_id must be a non-empty string; got {self.env_id!r}")
        if not isinstance(self.env_kwargs, Mapping):
            raise ConfigError(f"env_kwargs must be a mapping; got {self.env_kwargs!r}")
        object.__setattr__(self, "env_kwargs", dict(self.env_kwargs))
        variants = self.env_variants
        if (
            isinstance(variants, Mapping | str | bytes)
            or not isinstance(variants, Sequence)
            or not all(isinstance(v, Mapping) for v in variants)
        ):
            raise ConfigError(f"env_variants must be a list of mappings; got {variants!r}")
        object.__setattr__(self, "env_variants", tuple(dict(v) for v in variants))
        _positive_int("n_envs", self.n_envs)
        check_choice("vec_env kind", self.vec_env, VEC_ENVS)
        keys = self.norm_obs_keys
        if isinstance(keys, str) or not all(isinstance(k, str) for k in keys):
            raise ConfigError(f"norm_obs_keys must be a list of Dict keys; got {keys!r}")
        object.__setattr__(self, "norm_obs_keys", tuple(keys))
        if "points" in self.norm_obs_keys:
            raise ConfigError(
                f"norm_obs_keys must not hold 'points' (the extractor reads its label channel "
                f"as given); got {list(self.norm_obs_keys)}"
            )
        check_positive("clip_obs", self.clip_obs)
        _positive_int("n_steps", self.n_steps)
        _positive_int("batch_size", self.batch_size)
        _positive_int("n_epochs", self.n_epochs)
        rollout = self.n_steps * self.n_envs
        if rollout < 2:
            raise ConfigError(f"n_steps * n_envs must be at least 2; got {rollout}")
        if self.batch_size > rollout:
            raise ConfigError(
                f"batch_size must be at most n_steps * n_envs = {rollout}; got {self.batch_size}"
            )
        check_positive("learning_rate", self.learning_rate)
        check_range("gamma", self.gamma, 0.0, 1.0)
        check_range("gae_lambda", self.gae_lambda, 0.0, 1.0)
        check_positive("clip_range", self.clip_range)
        check_positive("ent_coef", self.ent_coef, allow_zero=True)
        check_positive("vf_coef", self.vf_coef, allow_zero=True)
        check_positive("max_grad_norm", self.max_grad_norm)
        if self.target_kl is not None:
            check_positive("target_kl", self.target_kl)
        check_range("log_std_init", self.log_std_init, -5.0, 2.0)
        for name in ("net_arch_pi", "net_arch_vf", "point_hidden", "state_hidden"):
            object.__setattr__(self, name, _int_tuple(name, getattr(self, name)))
        _positive_int("checkpoint_freq", self.checkpoint_freq)
        _positive_int("eval_episodes", self.eval_episodes, allow_zero=True)
        _positive_int("eval_seeds", self.eval_seeds)
        _positive_int("torch_threads", self.torch_threads)
        _positive_int("warm_start_steps", self.warm_start_steps, allow_zero=True)
        _positive_int("warm_start_epochs", self.warm_start_epochs)
        _positive_int("warm_start_dagger_rounds", self.warm_start_dagger_rounds, allow_zero=True)
        _positive_int("warm_start_dagger_steps", self.warm_start_dagger_steps, allow_zero=True)
        if self.warm_start_dagger_rounds > 0 and self.warm_start_dagger_steps < self.n_envs:
            raise ConfigError(
                f"warm_start_dagger_steps must be at least n_envs = {self.n_envs} with DAgger "
                f"rounds; got {self.warm_start_dagger_steps}"
            )
        if self.warm_start_baseline is not None:
            check_choice(
                "warm-start baseline", self.warm_start_baseline, ("rule_based", "close_at_goal")
            )
            if self.warm_start_steps < self.n_envs:
                raise ConfigError(
                    f"warm_start_steps must be at least n_envs = {self.n_envs} with a "
                    f"warm-start baseline; got {self.warm_start_steps}"
                )

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> TrainConfig:
        """Build a config from a mapping (one YAML block).

        Raises:
            ConfigError: a key is unknown (the message lists those accepted) or a value invalid.
        """
        if not isinstance(values, Mapping):
            raise ConfigError(f"a config block must be a mapping; got {values!r}")
        names = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(values) - set(names))
        if unknown:
            raise ConfigError(
                f"unknown config key(s) {unknown}; accepted keys are: {', '.join(names)}"
            )
        converted: dict[str, Any] = {
            key: tuple(value) if isinstance(value, list) else value for key, value in values.items()
        }
        return cls(**converted)

    def to_dict(self) -> dict[str, Any]:
        """Return the config as plain YAML-friendly values (lists, dicts, numbers)."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if isinstance(value, tuple):
                value = list(value)
            elif isinstance(value, Mapping):
                value = dict(value)
            out[f.name] = value
        return out

    def replace(self, **changes: Any) -> TrainConfig:
        """Return a copy with ``changes`` applied (and validated)."""
        return dataclasses.replace(self, **changes)


def shipped_configs() -> list[str]:
    """Return the names of the shipped config files (without ``.yaml``)."""
    return sorted(p.stem for p in CONFIG_DIR.glob("*.yaml"))


def config_path(config: str | Path) -> Path:
    """Resolve ``config`` (a file path, or the name of a shipped config) to a file.

    Raises:
        UnknownNameError: no such file and no such shipped config; lists the shipped ones.
    """
    path = Path(config)
    if path.is_file():
        return path
    shipped = CONFIG_DIR / f"{config}.yaml"
    if shipped.is_file():
        return shipped
    raise UnknownNameError(
        f"no config file {str(config)!r}; give a YAML path or a shipped config: "
        f"{', '.join(shipped_configs())}"
    )


def load_config(
    config: str | Path,
    env_id: str | None = None,
    overrides: Mapping[str, Any] | None = None,
) -> TrainConfig:
    """Read the block of ``env_id`` from a YAML config file.

    Args:
        config: a YAML path or the name of a shipped config.
        env_id: which block; may be omitted when the file holds exactly one.
        overrides: values that replace the file's (``{"n_envs": 1}``).

    Raises:
        UnknownNameError: the config or the env id does not exist (lists those that do).
        ConfigError: the file is not valid YAML of the expected form, or a value is invalid.
    """
    path = config_path(config)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise ConfigError(f"cannot read config {str(path)!r}: {exc}") from exc
    if not isinstance(data, dict) or not data:
        raise ConfigError(
            f"config {str(path)!r} must map env ids to hyperparameter blocks; got {data!r}"
        )
    if env_id is None:
        if len(data) != 1:
            raise ConfigError(
                f"config {str(path)!r} holds several env ids ({', '.join(map(str, data))}); "
                "choose one with --env"
            )
        env_id = str(next(iter(data)))
    check_choice("env id in " + path.name, env_id, map(str, data))
    block = data[env_id] or {}
    if not isinstance(block, dict):
        raise ConfigError(f"config block {env_id!r} in {str(path)!r} must be a mapping")
    values = {**block, **(overrides or {})}
    values.setdefault("env_id", env_id)
    return TrainConfig.from_dict(values)
