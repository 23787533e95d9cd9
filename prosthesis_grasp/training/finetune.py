"""PPO fine-tuning of an imitation without undoing it: a start from another run's checkpoint,
and a critic warm-up with the actor held.

A policy distilled from a teacher (or cloned from a baseline) acts well and has a value head
fitted to returns of the demonstrations, not of its own behaviour. PPO's first advantages then
come from that critic; where it is wrong they are noise, and with a features extractor shared
by actor and critic the value loss's gradients rewrite the features the actor imitated. The
remedies here, each a :class:`~prosthesis_grasp.training.config.TrainConfig` field, follow the
practice of fine-tuning pre-trained policies (Rajeswaran et al., "Learning complex dexterous
manipulation with deep reinforcement learning and demonstrations", RSS 2018, DAPG; Nair et al.,
"AWAC", 2020; the actor-frozen critic pre-training of Uchendu et al., "Jump-start
reinforcement learning", ICML 2023):

- ``init_from``: a run's checkpoint (policy weights and observation statistics) as the start
  of a new run, so each stage of a pipeline is its own config and run directory;
- ``share_extractor: false``: actor and critic with extractors of their own (SB3's
  ``share_features_extractor``), so the critic cannot move the actor's features;
- ``critic_warmup_steps``: PPO's first updates train the critic only (:class:`CriticWarmup`);
- ``freeze_normalization``: the observation and reward statistics stop moving once PPO starts,
  so the inputs the actor was fitted on stay what it sees.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback

from prosthesis_grasp.errors import ConfigError

__all__ = ["CRITIC_PREFIXES", "CriticWarmup", "actor_parameters", "initialise_from"]

logger = logging.getLogger(__name__)

#: Parameter-name prefixes of the critic alone: its head, a critic-only MLP branch, its own
#: extractor.
CRITIC_PREFIXES = ("value_net.", "mlp_extractor.value_net.", "vf_features_extractor.")
#: The extractor's names in a policy with one shared extractor, and in one with two.
_SHARED, _ACTOR_EXTRACTOR, _CRITIC_EXTRACTOR = (
    "features_extractor.",
    "pi_features_extractor.",
    "vf_features_extractor.",
)


def actor_parameters(policy: Any) -> list[th.nn.Parameter]:
    """The parameters that shape the policy's mean action and its spread: every one but the
    critic's (a shared extractor is the actor's too)."""
    return [p for name, p in policy.named_parameters() if not name.startswith(CRITIC_PREFIXES)]


def _mapped_state(
    source: dict[str, th.Tensor], target: dict[str, th.Tensor]
) -> dict[str, th.Tensor]:
    """``source``'s weights under ``target``'s names: a shared extractor's go to both of the
    target's own extractors, two own extractors' to a shared one from the actor's."""
    out: dict[str, th.Tensor] = {}
    for name in target:
        candidates = [name]
        if name.startswith((_ACTOR_EXTRACTOR, _CRITIC_EXTRACTOR)):
            candidates.append(_SHARED + name.split(".", 1)[1])
        elif name.startswith(_SHARED):
            candidates.append(_ACTOR_EXTRACTOR + name[len(_SHARED) :])
        found = next((c for c in candidates if c in source), None)
        if found is None:
            raise ConfigError(
                f"init_from: the checkpoint has no weights for {name!r} (nor "
                f"{', '.join(repr(c) for c in candidates[1:]) or 'another name'}); its network "
                "is not this config's: give a checkpoint of the same net_arch, extractor and "
                "point / state widths"
            )
        if tuple(source[found].shape) != tuple(target[name].shape):
            raise ConfigError(
                f"init_from: the checkpoint's {found!r} has shape {tuple(source[found].shape)}, "
                f"this config's {name!r} {tuple(target[name].shape)}: give a checkpoint of the "
                "same net_arch, extractor and point / state widths"
            )
        out[name] = source[found].detach().clone()
    return out


def initialise_from(model: Any, venv: Any, source: str | Path) -> dict[str, Any]:
    """Load the policy weights of ``source`` (a run directory or checkpoint ``.zip``, loaded by
    :func:`~prosthesis_grasp.policies.loading.load_policy`) into ``model`` and its
    ``VecNormalize`` statistics (observation and return) into ``venv``.

    Returns:
        What was loaded, for the run directory: the source and its number of steps.

    Raises:
        ConfigError: the checkpoint's observation or action space, network or normalised keys
            are not this run's.
        PolicyNotFoundError: nothing loadable at ``source``.
    """
    from prosthesis_grasp.policies.loading import load_policy

    loaded = load_policy(source)
    theirs, ours = loaded.model.observation_space, model.observation_space
    if set(theirs.spaces) != set(ours.spaces) or any(
        tuple(theirs[k].shape) != tuple(ours[k].shape) for k in ours.spaces
    ):
        raise ConfigError(
            f"init_from {str(source)!r} observes {_shapes(theirs)}, this run's envs "
            f"{_shapes(ours)}: start from a checkpoint of the same env settings"
        )
    if tuple(loaded.model.action_space.shape) != tuple(model.action_space.shape):
        raise ConfigError(
            f"init_from {str(source)!r} acts with shape {tuple(loaded.model.action_space.shape)}, "
            f"this run's envs take {tuple(model.action_space.shape)}"
        )
    target = model.policy.state_dict()
    model.policy.load_state_dict(_mapped_state(loaded.model.policy.state_dict(), target))
    normalizer = loaded.normalizer
    if hasattr(venv, "obs_rms"):
        if normalizer is None:
            raise ConfigError(
                f"init_from {str(source)!r} has no VecNormalize statistics beside it and this "
                "run normalises its observations: its policy was fitted to other inputs"
            )
        if set(normalizer.obs_rms) != set(venv.obs_rms):
            raise ConfigError(
                f"init_from {str(source)!r} normalised {sorted(normalizer.obs_rms)}, this run "
                f"normalises {sorted(venv.obs_rms)}: set norm_obs_keys as the checkpoint's run"
            )
        for key, rms in normalizer.obs_rms.items():
            venv.obs_rms[key].mean = np.array(rms.mean, copy=True)
            venv.obs_rms[key].var = np.array(rms.var, copy=True)
            venv.obs_rms[key].count = rms.count
        venv.ret_rms.mean = np.array(normalizer.ret_rms.mean, copy=True)
        venv.ret_rms.var = np.array(normalizer.ret_rms.var, copy=True)
        venv.ret_rms.count = normalizer.ret_rms.count
    logger.info("initialised from %s (%d steps)", loaded.source, loaded.model.num_timesteps)
    return {"source": str(loaded.source), "timesteps": int(loaded.model.num_timesteps)}


def _shapes(space: Any) -> str:
    return ", ".join(f"{k!r} {tuple(s.shape)}" for k, s in space.spaces.items())


class CriticWarmup(BaseCallback):
    """Hold the actor's parameters for PPO's updates until ``steps`` env steps (summed over
    envs) have been collected: those updates train the critic alone on the imitation's own
    returns, and the actor's updates start from advantages of a critic that knows them.

    A held parameter gets no gradient (``requires_grad`` off), so neither the loss nor Adam
    moves it; the updates after the warm-up train both.
    """

    def __init__(self, steps: int) -> None:
        super().__init__()
        self.steps = steps
        self._held: list[th.nn.Parameter] = []

    def _on_training_start(self) -> None:
        if self.model.num_timesteps < self.steps:
            self._held = [p for p in actor_parameters(self.model.policy) if p.requires_grad]
            for p in self._held:
                p.requires_grad_(False)
            logger.info("critic warm-up: the actor is held until step %d", self.steps)

    def _on_rollout_end(self) -> None:
        # Called before each update: the update that follows a rollout ending past the
        # warm-up trains the actor too.
        if self._held and self.model.num_timesteps >= self.steps:
            self._release()

    def _on_training_end(self) -> None:
        self._release()

    def _release(self) -> None:
        if self._held:
            for p in self._held:
                p.requires_grad_(True)
            self._held = []
            logger.info("critic warm-up over at step %d", self.model.num_timesteps)

    def _on_step(self) -> bool:
        return True
