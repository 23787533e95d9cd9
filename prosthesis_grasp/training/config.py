"""PPO training configs: a frozen dataclass read from YAML keyed by env id (rl-zoo style).

A config file maps env ids to hyperparameter blocks::

    prosthesis_grasp/MiaGrasp-v3:
      n_envs: 2
      n_steps: 512
      ...

:func:`load_config` reads one block into a :class:`TrainConfig`; the shipped files live in
``prosthesis_grasp/training/configs/`` and may be named without their folder or suffix
(``mia_grasp``).

A config is validated completely when it is made, before anything is written: every key must be
a field of :class:`TrainConfig`, every value of the field's type (checked by pydantic in strict
mode, so ``"2"`` is not an integer and ``1`` not a boolean), then its range, then the env's
keyword arguments against the env constructor's parameters. Numbers that YAML 1.1 reads as
strings (``3e-4``, ``1e5``: PyYAML's float pattern needs a dot) are read as numbers.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import re
import types
import typing
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Annotated, Any

import yaml
from pydantic import BaseModel, BeforeValidator, ConfigDict, ValidationError, create_model

from prosthesis_grasp._checks import check_choice, check_positive, check_range
from prosthesis_grasp._paths import resource_dir
from prosthesis_grasp.errors import ConfigError, UnknownNameError

__all__ = [
    "ALGOS",
    "CONFIG_DIR",
    "DEFAULT_ENV_ID",
    "EXTRACTORS",
    "VEC_ENVS",
    "TrainConfig",
    "check_block_types",
    "check_env_kwargs",
    "config_path",
    "env_kwarg_names",
    "load_config",
    "shipped_configs",
]

#: Folder of the shipped YAML configs.
CONFIG_DIR = resource_dir("prosthesis_grasp.training", "configs")
#: The grasp environment's registered id.
DEFAULT_ENV_ID = "prosthesis_grasp/MiaGrasp-v3"
#: Vectorised env kinds: ``dummy`` steps the envs in turn in this process, ``subproc`` runs one
#: process per env.
VEC_ENVS = ("dummy", "subproc")
#: Learners a config may name (``algo``): PPO and SAC online (SAC optionally with a
#: behaviour-cloning term on a recorded dataset, ``training/sac.py``), behaviour cloning and
#: ACT-style action chunking offline from a recorded dataset (``training/offline.py``).
ALGOS = ("ppo", "sac", "bc", "act")
#: Features extractors a PPO config may name (``extractor``).
EXTRACTORS = ("pointnet", "mlp")
#: The config blocks and fields that belong to some learners only, and which.
_ALGO_FIELDS = {
    "dataset": ("sac", "bc", "act"),
    "offline": ("bc", "act"),
    "sac": ("sac",),
    "bc": ("sac",),
}
#: Keyword arguments ``gymnasium.make`` takes itself, besides the env constructor's.
MAKE_KEYWORDS = ("max_episode_steps", "disable_env_checker")

#: A decimal or exponent number written as text (YAML 1.1 leaves ``3e-4`` a string).
_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


def _yaml_number(value: object) -> object:
    """Read a number that YAML 1.1 left as a string as a float; leave anything else to the
    type check (which refuses other strings)."""
    if isinstance(value, str) and _NUMBER.fullmatch(value.strip()):
        return float(value)
    return value


_Float = Annotated[float, BeforeValidator(_yaml_number)]

_SINGULAR = {int: "an integer", float: "a number", bool: "true or false", str: "a string"}
_PLURAL = {int: "integers", float: "numbers", bool: "booleans", str: "strings"}


def _describe(hint: Any, *, plural: bool = False) -> str:
    """Say in words what a field's type accepts (``a list of integers``)."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin in (types.UnionType, typing.Union):
        kinds = [_describe(a, plural=plural) for a in args if a is not type(None)]
        return " or ".join(kinds) + (" or null" if type(None) in args else "")
    if origin is tuple:
        return ("lists" if plural else "a list") + " of " + _describe(args[0], plural=True)
    if origin is Mapping:
        return "mappings" if plural else "a mapping with string keys"
    names = _PLURAL if plural else _SINGULAR
    return names.get(hint, getattr(hint, "__name__", str(hint)))


def _where(loc: Sequence[int | str]) -> str:
    """Name the part of a value an error is about (``item 1``, ``key 3 of item 0``)."""
    parts = []
    for i, part in enumerate(loc):
        if part == "[key]":
            continue
        is_key = i + 1 < len(loc) and loc[i + 1] == "[key]"
        parts.append(f"{'key' if is_key else 'item'} {part!r}")
    return " of ".join(reversed(parts))


def _a(noun: str) -> str:
    """``noun`` with its indefinite article (``an int``, ``a str``)."""
    return f"{'an' if noun[:1].lower() in 'aeiou' else 'a'} {noun}"


def _either(names: Sequence[str]) -> str:
    """``a``, ``a or b``, ``a, b or c``."""
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} or {names[-1]}"


def _int_tuple(name: str, values: tuple[int, ...]) -> tuple[int, ...]:
    if not values or not all(v > 0 for v in values):
        raise ConfigError(f"{name} must be a non-empty list of positive integers; got {values!r}")
    return values


def _positive_int(name: str, value: int, *, allow_zero: bool = False) -> int:
    low = 0 if allow_zero else 1
    if value < low:
        what = "a non-negative" if allow_zero else "a positive"
        raise ConfigError(f"{name} must be {what} integer; got {value!r}")
    return value


def env_kwarg_names(env_id: str) -> tuple[str, ...] | None:
    """Return the keyword arguments ``gymnasium.make(env_id, ...)`` accepts.

    Those are the named parameters of the env's constructor (its registered entry point) and
    :data:`MAKE_KEYWORDS`. ``None`` when any name is accepted (the constructor takes
    ``**kwargs``) or the id is not registered in this process (an id of another package, which
    ``gymnasium.make`` imports itself).

    Raises:
        UnknownNameError: an id in the ``prosthesis_grasp/`` namespace that does not exist
            (lists those that do).
    """
    import gymnasium as gym
    from gymnasium.envs.registration import load_env_creator

    if env_id.startswith("prosthesis_grasp/"):
        from prosthesis_grasp._registration import register_envs

        register_envs()
        registered = [k for k in gym.registry if k.startswith("prosthesis_grasp/")]
        check_choice("env id", env_id, registered)
    spec = gym.registry.get(env_id)
    if spec is None or spec.entry_point is None:
        return None
    entry = spec.entry_point
    creator = load_env_creator(entry) if isinstance(entry, str) else entry
    params = inspect.signature(creator).parameters.values()
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params):
        return None
    named = (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)
    return tuple(p.name for p in params if p.kind in named) + MAKE_KEYWORDS


def check_env_kwargs(env_id: str, kwargs: Mapping[str, Any], what: str = "env_kwargs") -> None:
    """Refuse keyword arguments the env ``env_id`` does not take (see :func:`env_kwarg_names`).

    Raises:
        ConfigError: a name the env's constructor has no parameter of; lists those it has.
        UnknownNameError: no such env id in the ``prosthesis_grasp/`` namespace.
    """
    names = env_kwarg_names(env_id)
    if names is None:
        return
    unknown = sorted(set(kwargs) - set(names))
    if unknown:
        raise ConfigError(
            f"unknown {what} key(s) {unknown} for {env_id}; accepted keys are: {', '.join(names)}"
        )


@dataclass(frozen=True)
class TrainConfig:
    """Everything a PPO run (or an offline learner's, ``algo``) needs besides the step budget
    and the seed.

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
        extractor: the features extractor: ``pointnet`` (the fused cloud's PointNet beside an
            MLP on proprio and task) or ``mlp`` (every observation key flattened into one
            vector: the privileged teacher's, whose observation has no cloud).
        share_extractor: actor and critic share one features extractor (SB3's default);
            ``False``: each has its own, so the value loss cannot rewrite the features the
            actor imitated (:mod:`~prosthesis_grasp.training.finetune`).
        point_hidden: widths of PointNet's per-point MLP.
        state_hidden: widths of the proprio + task MLP.
        checkpoint_freq: save a checkpoint every this many env steps (summed over envs).
        eval_episodes: episodes of the evaluation at the end of training, per seed (0: none).
        eval_seeds: seeds of that evaluation.
        torch_threads: torch intra-op threads per process.
        warm_start_baseline: a scripted baseline (``rule_based``, ``close_at_goal``) whose
            actions the policy imitates before PPO starts (behaviour cloning); ``None``: none.
        warm_start_teacher: a trained privileged teacher (its run directory or model file,
            relative to the working directory) whose deterministic actions on the true state
            the policy imitates before PPO starts (distillation by DAgger with the teacher as
            labeller, :mod:`~prosthesis_grasp.training.labellers`); ``None``: none. At most one
            of it and ``warm_start_baseline``.
        warm_start_steps: env steps (summed over envs) of the labeller's demonstrations.
        warm_start_epochs: passes of the imitation fit over the demonstrations.
        warm_start_dagger_rounds: DAgger rounds after the first fit: the policy drives the
            envs, the labeller labels the states it visits, the policy is refitted on all
            labels (0: behaviour cloning only).
        warm_start_dagger_steps: env steps (summed over envs) of each DAgger round.
        warm_start_lr: step size of an Adam optimizer of the imitation's own, fitting the
            actor's parameters to the action labels alone (the value head is fitted after it);
            ``None``: PPO's optimizer at ``learning_rate`` on the actions and the values jointly
            (the shipped policy's run).
        warm_start_threads: torch intra-op threads of the warm start's fits, which run while
            the envs wait for their next actions (their cores are free); ``None``:
            ``torch_threads``.
        init_from: a checkpoint ``.zip`` or run directory (relative to the working directory)
            whose policy weights and ``VecNormalize`` statistics the run starts from: the next
            stage of a pipeline, in a run directory of its own (a shared extractor's weights go
            to both extractors of ``share_extractor: false``); ``None``: a new policy. Not
            with a warm start.
        critic_warmup_steps: PPO's updates until this many env steps (summed over envs)
            train the critic alone, the actor's parameters held (0: none).
        freeze_normalization: the ``VecNormalize`` statistics stop moving once PPO starts
            (after the warm start or ``init_from``): the actor keeps the inputs it was fitted on.
        algo: the learner: ``ppo`` (online, the fields above), ``sac`` (online, with the
            hyperparameters of ``sac`` and ``bc``; of the fields above it uses the env's,
            ``n_envs``, ``vec_env``, the normalisation's, ``learning_rate``, ``batch_size``,
            ``gamma``, ``point_hidden``, ``state_hidden``, ``checkpoint_freq``,
            ``torch_threads`` and the evaluation's), or ``bc`` / ``act`` (offline from
            ``dataset``, with the hyperparameters of ``offline``; of the fields above they
            use ``env_id``, ``env_kwargs``, ``point_hidden``, ``state_hidden``,
            ``learning_rate``, ``batch_size``, ``max_grad_norm``, ``torch_threads``,
            ``eval_episodes`` and ``eval_seeds``).
        dataset: the recorded dataset an offline learner trains on, or SAC's behaviour-cloning
            term imitates (the folder ``prosthesis-grasp record --out`` wrote); ``train
            --dataset`` sets it. Only with ``sac``, ``bc`` / ``act``.
        offline: the offline learner's own hyperparameters
            (:class:`~prosthesis_grasp.training.offline.OfflineConfig`'s fields); only with
            ``bc`` / ``act``.
        sac: SAC's own hyperparameters (:class:`~prosthesis_grasp.training.sac.SacConfig`'s
            fields); only with ``sac``.
        bc: SAC's behaviour-cloning term (:class:`~prosthesis_grasp.training.sac.BcConfig`'s
            fields); only with ``sac``.

    Raises:
        ConfigError: a value of the wrong type (the message names the key, the value and the
            type expected; every such key at once), out of range, or an env keyword argument
            the env does not take.
        UnknownNameError: an unknown vec_env kind, warm-start baseline or
            ``prosthesis_grasp/`` env id.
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
    extractor: str = "pointnet"
    share_extractor: bool = True
    point_hidden: tuple[int, ...] = (64, 256)
    state_hidden: tuple[int, ...] = (64, 64)
    checkpoint_freq: int = 50_000
    eval_episodes: int = 10
    eval_seeds: int = 1
    torch_threads: int = 1
    warm_start_baseline: str | None = None
    warm_start_teacher: str | None = None
    warm_start_steps: int = 0
    warm_start_epochs: int = 10
    warm_start_dagger_rounds: int = 0
    warm_start_dagger_steps: int = 0
    warm_start_lr: float | None = None
    warm_start_threads: int | None = None
    init_from: str | None = None
    critic_warmup_steps: int = 0
    freeze_normalization: bool = False
    algo: str = "ppo"
    dataset: str | None = None
    offline: Mapping[str, Any] = field(default_factory=dict)
    sac: Mapping[str, Any] = field(default_factory=dict)
    bc: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for name, value in _check_types(self).items():
            object.__setattr__(self, name, value)
        if not self.env_id:
            raise ConfigError(f"env_id must be a non-empty string; got {self.env_id!r}")
        object.__setattr__(self, "env_kwargs", dict(self.env_kwargs))
        for name in ("offline", "sac", "bc"):
            object.__setattr__(self, name, dict(getattr(self, name)))
        self._check_algo()
        object.__setattr__(self, "env_variants", tuple(dict(v) for v in self.env_variants))
        _positive_int("n_envs", self.n_envs)
        check_choice("vec_env kind", self.vec_env, VEC_ENVS)
        check_choice("extractor", self.extractor, EXTRACTORS)
        privileged = self.env_kwargs.get("observation", "camera") == "privileged"
        if privileged and self.extractor == "pointnet":
            raise ConfigError(
                "extractor 'pointnet' reads the fused cloud, which observation='privileged' does "
                "not have; use extractor: mlp"
            )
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
        if self.algo == "ppo" and self.batch_size > rollout:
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
            _int_tuple(name, getattr(self, name))
        _positive_int("checkpoint_freq", self.checkpoint_freq)
        _positive_int("eval_episodes", self.eval_episodes, allow_zero=True)
        _positive_int("eval_seeds", self.eval_seeds)
        _positive_int("torch_threads", self.torch_threads)
        _positive_int("warm_start_steps", self.warm_start_steps, allow_zero=True)
        _positive_int("warm_start_epochs", self.warm_start_epochs)
        _positive_int("warm_start_dagger_rounds", self.warm_start_dagger_rounds, allow_zero=True)
        _positive_int("warm_start_dagger_steps", self.warm_start_dagger_steps, allow_zero=True)
        if self.warm_start_lr is not None:
            check_positive("warm_start_lr", self.warm_start_lr)
        if self.warm_start_dagger_rounds > 0 and self.warm_start_dagger_steps < self.n_envs:
            raise ConfigError(
                f"warm_start_dagger_steps must be at least n_envs = {self.n_envs} with DAgger "
                f"rounds; got {self.warm_start_dagger_steps}"
            )
        if self.warm_start_baseline is not None and self.warm_start_teacher is not None:
            raise ConfigError(
                f"the warm start has one labeller: warm_start_baseline "
                f"({self.warm_start_baseline!r}) or warm_start_teacher "
                f"({self.warm_start_teacher!r}); set the other to null"
            )
        _positive_int("critic_warmup_steps", self.critic_warmup_steps, allow_zero=True)
        if self.warm_start_threads is not None:
            _positive_int("warm_start_threads", self.warm_start_threads)
        if self.init_from is not None and (
            self.warm_start_baseline is not None or self.warm_start_teacher is not None
        ):
            raise ConfigError(
                f"init_from ({self.init_from!r}) starts from a trained policy, a warm start "
                f"fits a new one ({self.warm_start_baseline or self.warm_start_teacher!r}): set "
                "one of them to null"
            )
        ppo_only = {
            "init_from": self.init_from is not None,
            "critic_warmup_steps": self.critic_warmup_steps > 0,
            "freeze_normalization": self.freeze_normalization,
            "share_extractor": not self.share_extractor,
        }
        for name, set_ in ppo_only.items():
            if set_ and self.algo != "ppo":
                raise ConfigError(
                    f"{name} ({getattr(self, name)!r}) is PPO's; algo {self.algo} does not use "
                    "it: leave it at its default"
                )
        if self.freeze_normalization and not self.normalize:
            raise ConfigError(
                "freeze_normalization holds VecNormalize's statistics; this config has "
                "normalize: false"
            )
        if self.warm_start_teacher is not None:
            if self.algo != "ppo":
                raise ConfigError(
                    f"warm_start_teacher ({self.warm_start_teacher!r}) is PPO's warm start; "
                    f"algo {self.algo} has none: set warm_start_teacher: null"
                )
            if self.warm_start_steps < self.n_envs:
                raise ConfigError(
                    f"warm_start_steps must be at least n_envs = {self.n_envs} with a "
                    f"warm-start teacher; got {self.warm_start_steps}"
                )
        if self.warm_start_baseline is not None:
            if self.algo != "ppo":
                raise ConfigError(
                    f"warm_start_baseline ({self.warm_start_baseline!r}) is PPO's warm start; "
                    f"algo {self.algo} has none (SAC imitates a recorded dataset through its bc "
                    "block and --dataset): set warm_start_baseline: null"
                )
            check_choice(
                "warm-start baseline", self.warm_start_baseline, ("rule_based", "close_at_goal")
            )
            if self.warm_start_steps < self.n_envs:
                raise ConfigError(
                    f"warm_start_steps must be at least n_envs = {self.n_envs} with a "
                    f"warm-start baseline; got {self.warm_start_steps}"
                )
        check_env_kwargs(self.env_id, self.env_kwargs)
        for i, variant in enumerate(self.env_variants):
            check_env_kwargs(self.env_id, variant, f"env_variants[{i}]")

    def _check_algo(self) -> None:
        """The learner's name, and the fields and blocks that belong to some learners only
        (dataset, offline, sac, bc)."""
        check_choice("algo", self.algo, ALGOS)
        foreign = [
            name
            for name, algos in _ALGO_FIELDS.items()
            if getattr(self, name) and self.algo not in algos
        ]
        if foreign:
            owners = [_either(_ALGO_FIELDS[name]) for name in foreign]
            parts = [
                f"{name} belongs to algo {who}" for name, who in zip(foreign, owners, strict=True)
            ]
            values = ", ".join(f"{n}={getattr(self, n)!r}" for n in foreign)
            them = "it" if len(foreign) == 1 else "them"
            raise ConfigError(f"{'; '.join(parts)}; got {them} with algo: {self.algo} ({values})")
        if self.dataset is not None and not self.dataset:
            raise ConfigError("dataset must be a folder path or null; got an empty string")
        if self.algo == "ppo":
            return
        if self.algo == "sac":
            from prosthesis_grasp.training.sac import check_blocks

            check_blocks(self)
            return
        # The offline block is checked by its own dataclass (strict types, ranges), here so
        # that a bad block fails when the config is made, before anything is written.
        from prosthesis_grasp.training.offline import OfflineConfig

        OfflineConfig.from_dict(self.algo, self.offline)

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> TrainConfig:
        """Build a config from a mapping (one YAML block).

        Raises:
            ConfigError: a key is unknown (the message lists those accepted) or a value invalid.
        """
        if not isinstance(values, Mapping):
            raise ConfigError(f"a config block must be a mapping; got {values!r}")
        names = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(map(str, set(values) - set(names)))
        if unknown:
            raise ConfigError(
                f"unknown config key(s) {unknown}; accepted keys are: {', '.join(names)}"
            )
        return cls(**values)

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


@functools.cache
def _hints() -> dict[str, Any]:
    """The resolved type of every field of :class:`TrainConfig`."""
    return typing.get_type_hints(TrainConfig)


@functools.cache
def _schema() -> type[BaseModel]:
    """A strict pydantic model of :class:`TrainConfig`'s fields (floats also read from text)."""

    def schema_type(hint: Any) -> Any:
        if hint is float:
            return _Float
        if typing.get_origin(hint) is types.UnionType and float in typing.get_args(hint):
            return _Float | None
        return hint

    definitions: dict[str, Any] = {
        name: (schema_type(hint), ...) for name, hint in _hints().items()
    }
    model: type[BaseModel] = create_model(
        "TrainConfigValues", __config__=ConfigDict(strict=True, extra="forbid"), **definitions
    )
    return model


def _check_types(config: TrainConfig) -> dict[str, Any]:
    """Return the fields' values checked against their types (lists as tuples, numbers written
    as text as floats).

    Raises:
        ConfigError: naming every key whose value has the wrong type, its value and the type
            expected.
    """
    hints = _hints()
    values: dict[str, Any] = {}
    for name, hint in hints.items():
        value = getattr(config, name)
        if typing.get_origin(hint) is tuple and isinstance(value, list):
            value = tuple(value)
        values[name] = value
    try:
        checked = _schema().model_validate(values)
    except ValidationError as exc:
        problems: dict[str, str] = {}
        for error in exc.errors():
            name = str(error["loc"][0])
            if name in problems:
                continue
            value = getattr(config, name)
            message = f"{name} must be {_describe(hints[name])}; got {value!r}"
            if len(error["loc"]) > 1:
                part = error["input"]
                message += f" ({_where(error['loc'][1:])} is {_a(type(part).__name__)} {part!r})"
            else:
                message += f" ({_a(type(value).__name__)})"
            problems[name] = message
        raise ConfigError("; ".join(problems.values())) from None
    return {name: getattr(checked, name) for name in hints}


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
    flat = sorted(str(key) for key in data if str(key) in _FIELD_NAMES)
    if flat:
        raise ConfigError(
            f"config {str(path)!r} has hyperparameters at the top level ({', '.join(flat)}); "
            f"a config maps env ids to blocks (rl-baselines3-zoo style): put them under "
            f"'{DEFAULT_ENV_ID}:'"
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


#: The hyperparameter names a config block may hold.
_FIELD_NAMES = frozenset(f.name for f in fields(TrainConfig))


def check_block_types(cls: type, config: Any, prefix: str) -> None:
    """Refuse values of the wrong type (``"2"`` is not an integer, ``1`` not a boolean) in a
    config block's dataclass ``config`` (of class ``cls``; ``prefix`` names the block in the
    messages), as the rest of a config; set numbers YAML left as text as floats and lists as
    tuples, in place.

    Raises:
        ConfigError: naming every such key, its value and the type expected.
    """
    hints = typing.get_type_hints(cls)
    values = {}
    for f in dataclasses.fields(config):
        value = getattr(config, f.name)
        values[f.name] = tuple(value) if isinstance(value, list) else value
    try:
        checked = _block_schema(cls).model_validate(values)
    except ValidationError as exc:
        names = dict.fromkeys(str(e["loc"][0]) for e in exc.errors())
        raise ConfigError(
            "; ".join(
                f"{prefix}.{n} must be {_describe(hints[n])}; got {getattr(config, n)!r}"
                for n in names
            )
        ) from None
    for name in hints:
        object.__setattr__(config, name, getattr(checked, name))


@functools.cache
def _block_schema(cls: type) -> Any:
    """A strict pydantic model of a block's fields (floats also read from text)."""

    def schema_type(hint: Any) -> Any:
        if hint is float:
            return _Float
        args = typing.get_args(hint)
        if float in args:
            return typing.Union[tuple(_Float if a is float else a for a in args)]  # noqa: UP007
        return hint

    hints = typing.get_type_hints(cls)
    definitions: dict[str, Any] = {name: (schema_type(h), ...) for name, h in hints.items()}
    return create_model(
        f"{cls.__name__}Values", __config__=ConfigDict(strict=True, extra="forbid"), **definitions
    )
