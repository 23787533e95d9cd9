"""Soft actor-critic (SB3's SAC) on the grasp env, with an optional behaviour-cloning term.

``prosthesis-grasp train --config sac --timesteps T [--dataset DIR]`` trains SAC (Haarnoja et
al. 2018, with the learned entropy temperature of their second paper) on the same env and with
the same PointNet extractor (``policies/pointnet.py``) as PPO, into the same run directory
(``training/train.py``'s: config, contract, args, git, ``model.zip``, ``vecnormalize.pkl``,
checkpoints, monitor logs, ``train.json``, ``eval/seen``), so ``eval --policy RUN``,
``record --agent RUN`` and ``load_policy`` take it as they take a PPO run.

With a dataset ``prosthesis-grasp record`` wrote (``--dataset DIR`` or the config's
``dataset``), the actor's loss gains a behaviour-cloning term, as TD3+BC (Fujimoto & Gu,
NeurIPS 2021) adds one to TD3's: at every gradient step, on a minibatch of demonstration
steps, ``w * mean((mu(s) - a_demo)^2)`` with ``mu(s)`` the actor's deterministic (squashed
mean) action and ``w`` the BC weight, decaying linearly from ``bc.weight`` to
``bc.final_weight`` over ``bc.decay_steps`` gradient steps. With ``bc.normalize_q`` the SAC
part of the actor loss is divided by the minibatch's mean ``|Q|`` (detached), TD3+BC's
``lambda = alpha / mean|Q|`` with ``bc.weight = 1 / alpha``, so the weight does not depend on
the reward's scale. ``bc.prefill`` also writes the demonstrations into the replay buffer before
the first step. Without a dataset it is plain SAC (the ``bc`` block is unused, and
``args.json`` says so: its ``sac.dataset`` is null).

The config's ``sac`` block (:class:`SacConfig`) holds SAC's own hyperparameters, its ``bc``
block (:class:`BcConfig`) the BC term's; the shared fields (``learning_rate``, ``batch_size``,
``gamma``, ``n_envs``, ``normalize``, the extractor's widths, ``checkpoint_freq``, ...) are
PPO's.

Replay buffer size. One transition of the default observation (256 observed + 64 imagined
points of 5 float32 channels, 6 + 7 float32 state values) is 6,452 B per observation; SB3's
``DictReplayBuffer`` keeps the observation and the next one (it has no memory-optimised mode
for Dict spaces), the action (3 float32), the reward, the done and the timeout flag (float32
each): :func:`transition_bytes` gives 12,928 B, so 100,000 transitions take 1.29 GB.

Resuming: a checkpoint is the model (``rl_model_<N>_steps.zip``, SB3's, with its optimisers
and entropy temperature) and its VecNormalize statistics, as PPO's. The replay buffer is saved
beside the latest checkpoint only with ``sac.save_replay_buffer`` (the filled part of a
100,000-transition buffer is up to 1.29 GB a save; off by default in ``sac.yaml``, on in the
CI-sized run); a resume without it starts from an empty buffer (refilled with the
demonstrations when ``bc.prefill``) and says so.
"""

from __future__ import annotations

import dataclasses
import functools
import logging
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.training.config import check_block_types

__all__ = [
    "REPLAY_BUFFER_FILE",
    "BcConfig",
    "Demonstrations",
    "SacConfig",
    "build_model",
    "load_demonstration_steps",
    "prefill_replay_buffer",
    "sac_bc_class",
    "transition_bytes",
]

logger = logging.getLogger(__name__)

#: The replay buffer saved beside the latest checkpoint (``sac.save_replay_buffer``), with
#: the checkpoint's step count in place of ``{steps}`` (SB3's CheckpointCallback's name).
REPLAY_BUFFER_FILE = "rl_model_replay_buffer_{steps}_steps.pkl"


# ------------------------------------------------------------------------------ config blocks
def _from_block(cls: Any, prefix: str, values: Mapping[str, Any]) -> Any:
    if not isinstance(values, Mapping):
        raise ConfigError(f"{prefix} must be a mapping of hyperparameters; got {values!r}")
    names = [f.name for f in dataclasses.fields(cls)]
    unknown = sorted(map(str, set(values) - set(names)))
    if unknown:
        raise ConfigError(
            f"unknown {prefix} key(s) {unknown}; accepted keys are: {', '.join(names)}"
        )
    return cls(**values)


def _block_dict(config: Any) -> dict[str, Any]:
    return {
        f.name: list(v) if isinstance(v := getattr(config, f.name), tuple) else v
        for f in dataclasses.fields(config)
    }


@dataclass(frozen=True)
class SacConfig:
    """SAC's own hyperparameters (a config's ``sac`` block).

    Attributes:
        buffer_size: replay buffer capacity in transitions (summed over envs; see the module
            docstring for the bytes each takes).
        learning_starts: env steps (summed over envs) of uniformly random actions before the
            first gradient step.
        train_freq: env steps per env between two rounds of gradient steps.
        gradient_steps: gradient steps per round (-1: as many as env steps were collected).
        tau: Polyak coefficient of the target critics' update.
        ent_coef: the entropy temperature: a number (fixed), ``auto`` (learned from 1.0) or
            ``auto_<x>`` (learned from x).
        target_entropy: the learned temperature's target entropy (``auto``: minus the action
            dimension).
        target_update_interval: gradient steps between target updates.
        net_arch_pi: hidden widths of the actor's head.
        net_arch_qf: hidden widths of each critic's head.
        save_replay_buffer: save the buffer with the latest checkpoint (for ``--resume``).

    Raises:
        ConfigError: a value of the wrong type or out of range.
    """

    buffer_size: int = 100_000
    learning_starts: int = 1_000
    train_freq: int = 1
    gradient_steps: int = 1
    tau: float = 0.005
    ent_coef: str | float = "auto"
    target_entropy: str | float = "auto"
    target_update_interval: int = 1
    net_arch_pi: tuple[int, ...] = (256, 128)
    net_arch_qf: tuple[int, ...] = (256, 128)
    save_replay_buffer: bool = False

    def __post_init__(self) -> None:
        check_block_types(SacConfig, self, "sac")
        for name in ("buffer_size", "train_freq", "target_update_interval"):
            if getattr(self, name) < 1:
                raise ConfigError(
                    f"sac.{name} must be a positive integer; got {getattr(self, name)!r}"
                )
        if self.learning_starts < 0:
            raise ConfigError(
                f"sac.learning_starts must be a non-negative integer; got {self.learning_starts!r}"
            )
        if self.gradient_steps < 1 and self.gradient_steps != -1:
            raise ConfigError(
                "sac.gradient_steps must be a positive integer or -1 (as many as env steps); "
                f"got {self.gradient_steps!r}"
            )
        if not 0.0 < self.tau <= 1.0:
            raise ConfigError(f"sac.tau must lie in (0, 1]; got {self.tau!r}")
        _check_ent_coef(self.ent_coef)
        if isinstance(self.target_entropy, str) and self.target_entropy != "auto":
            raise ConfigError(
                f"sac.target_entropy must be a number or 'auto'; got {self.target_entropy!r}"
            )
        for name in ("net_arch_pi", "net_arch_qf"):
            widths = getattr(self, name)
            if not widths or any(w < 1 for w in widths):
                raise ConfigError(
                    f"sac.{name} must be a non-empty list of positive integers; got "
                    f"{list(widths)!r}"
                )

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> SacConfig:
        """The ``sac`` block of a config.

        Raises:
            ConfigError: not a mapping, an unknown key (lists those accepted), a bad value.
        """
        result: SacConfig = _from_block(cls, "sac", values)
        return result

    def to_dict(self) -> dict[str, Any]:
        """The block as plain values."""
        return _block_dict(self)


def _check_ent_coef(value: str | float) -> None:
    """``sac.ent_coef``: a positive number, ``auto`` or ``auto_<positive number>``."""
    accepted = "a positive number, 'auto' or 'auto_<initial value>' (e.g. 'auto_0.1')"
    if isinstance(value, str):
        if value == "auto":
            return
        head, _, tail = value.partition("_")
        try:
            ok = head == "auto" and float(tail) > 0 and math.isfinite(float(tail))
        except ValueError:
            ok = False
        if not ok:
            raise ConfigError(f"sac.ent_coef must be {accepted}; got {value!r}")
    elif not (value > 0 and math.isfinite(value)):
        raise ConfigError(f"sac.ent_coef must be {accepted}; got {value!r}")


@dataclass(frozen=True)
class BcConfig:
    """The behaviour-cloning term's hyperparameters (a config's ``bc`` block).

    Attributes:
        weight: ``w`` at the first gradient step (0: no BC term).
        final_weight: ``w`` after ``decay_steps`` gradient steps (``None``: ``weight``, no
            decay); in between it falls linearly.
        decay_steps: gradient steps over which ``w`` goes from ``weight`` to ``final_weight``.
        batch_size: demonstration steps per gradient step.
        normalize_q: divide the SAC part of the actor loss by the minibatch's mean ``|Q|``
            (TD3+BC's normalisation).
        prefill: write the demonstrations into the replay buffer before the first step.

    Raises:
        ConfigError: a value of the wrong type or out of range.
    """

    weight: float = 0.0
    final_weight: float | None = None
    decay_steps: int = 0
    batch_size: int = 128
    normalize_q: bool = True
    prefill: bool = True

    def __post_init__(self) -> None:
        check_block_types(BcConfig, self, "bc")
        for name in ("weight", "final_weight"):
            value = getattr(self, name)
            if value is not None and not (value >= 0 and math.isfinite(value)):
                raise ConfigError(
                    f"bc.{name} must be a finite number >= 0 (0: no behaviour-cloning term); "
                    f"got {value!r}"
                )
        if self.decay_steps < 0:
            raise ConfigError(
                f"bc.decay_steps must be a non-negative integer; got {self.decay_steps!r}"
            )
        decays = self.final_weight is not None and self.final_weight != self.weight
        if decays and self.decay_steps < 1:
            raise ConfigError(
                f"bc.final_weight ({self.final_weight!r}) differs from bc.weight "
                f"({self.weight!r}) and needs bc.decay_steps >= 1 to decay over; got "
                f"{self.decay_steps!r}"
            )
        if self.batch_size < 1:
            raise ConfigError(f"bc.batch_size must be a positive integer; got {self.batch_size!r}")

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> BcConfig:
        """The ``bc`` block of a config.

        Raises:
            ConfigError: not a mapping, an unknown key (lists those accepted), a bad value.
        """
        result: BcConfig = _from_block(cls, "bc", values)
        return result

    def to_dict(self) -> dict[str, Any]:
        """The block as plain values."""
        return _block_dict(self)

    def weight_at(self, step: int) -> float:
        """``w`` at gradient step ``step`` (0 the first)."""
        final = self.weight if self.final_weight is None else self.final_weight
        if self.decay_steps < 1:
            return self.weight
        if step >= self.decay_steps:
            return final
        return self.weight + (final - self.weight) * step / self.decay_steps


def check_blocks(config: Any) -> None:
    """Validate a SAC config's ``sac`` and ``bc`` blocks (when the config is made)."""
    SacConfig.from_dict(config.sac)
    BcConfig.from_dict(config.bc)


def transition_bytes(observation_space: Any, action_space: Any) -> int:
    """Bytes one transition takes in SB3's ``DictReplayBuffer``: the observation and the next
    one in their dtypes, the action in its dtype, the reward, the done and the timeout flag as
    float32."""
    obs = sum(
        int(np.prod(sub.shape)) * np.dtype(sub.dtype).itemsize
        for sub in observation_space.spaces.values()
    )
    action = int(np.prod(action_space.shape)) * np.dtype(action_space.dtype).itemsize
    return 2 * obs + action + 3 * 4


# ------------------------------------------------------------------------------ demonstrations
@dataclass(frozen=True)
class Demonstrations:
    """Demonstration steps for the BC term and the buffer's prefill.

    Attributes:
        obs: each observation key's ``(N, ...)`` array, the observation an action was taken on.
        next_obs: each key's ``(N, ...)`` array, the observation after it.
        actions: ``(N, A)`` float32.
        rewards: ``(N,)`` float32.
        terminated: ``(N,)`` bool.
        truncated: ``(N,)`` bool.
        info: the dataset's id, path, agent, episodes and steps (for ``args.json``).
    """

    obs: dict[str, NDArray[Any]]
    next_obs: dict[str, NDArray[Any]]
    actions: NDArray[np.float32]
    rewards: NDArray[np.float32]
    terminated: NDArray[np.bool_]
    truncated: NDArray[np.bool_]
    info: dict[str, Any]

    def __len__(self) -> int:
        return len(self.actions)


def load_demonstration_steps(config: Any, dataset: str | Path) -> Demonstrations:
    """Every step of every episode of ``dataset``, after checking that it was recorded on
    ``config``'s env (``training.offline.check_dataset``: env id, observation contract,
    shapes).

    Raises:
        ConfigError: no such folder, or a dataset of another env or observation contract.
        DataFormatError: the folder holds no dataset ``record`` wrote.
        MissingExtraError: minari is not installed (the extra ``datasets``).
    """
    from prosthesis_grasp.policies.loading import contract_for_config
    from prosthesis_grasp.training.offline import load_checked_dataset

    demos = load_checked_dataset(config, dataset)
    keys = list(contract_for_config(config).shapes)  # type: ignore[union-attr]
    episodes = demos.episodes
    obs = {k: np.concatenate([e.observations[k][:-1] for e in episodes]) for k in keys}
    next_obs = {k: np.concatenate([e.observations[k][1:] for e in episodes]) for k in keys}
    actions = np.concatenate([e.actions for e in episodes]).astype(np.float32)
    info = {
        "id": demos.dataset_id,
        "path": str(demos.data_path.resolve()),
        "agent": demos.info.get("agent"),
        "split": demos.info.get("split"),
        "episodes": len(episodes),
        "successes": int(sum(bool(e.metadata.get("is_success")) for e in episodes)),
        "steps": len(actions),
        "git": demos.info.get("git"),
    }
    return Demonstrations(
        obs=obs,
        next_obs=next_obs,
        actions=actions,
        rewards=np.concatenate([e.rewards for e in episodes]).astype(np.float32),
        terminated=np.concatenate([e.terminations for e in episodes]).astype(bool),
        truncated=np.concatenate([e.truncations for e in episodes]).astype(bool),
        info=info,
    )


def prefill_replay_buffer(buffer: Any, demos: Demonstrations) -> int:
    """Write the demonstration steps into SB3's replay ``buffer`` (raw observations, as SB3
    stores the env's; a truncation is a timeout, not a terminal state); return how many.

    The buffer holds ``n_envs`` columns per row, so the steps are written ``n_envs`` at a
    time and the last ``len(demos) % n_envs`` are left out (at most ``n_envs - 1``).
    """
    n_envs = int(buffer.n_envs)
    rows = len(demos) // n_envs
    for row in range(rows):
        i = slice(row * n_envs, (row + 1) * n_envs)
        terminated, truncated = demos.terminated[i], demos.truncated[i]
        buffer.add(
            {k: v[i] for k, v in demos.obs.items()},
            {k: v[i] for k, v in demos.next_obs.items()},
            demos.actions[i],
            demos.rewards[i],
            terminated | truncated,
            [
                {"TimeLimit.truncated": bool(tr and not te)}
                for te, tr in zip(terminated, truncated, strict=True)
            ],
        )
    written = rows * n_envs
    if written < len(demos):
        logger.info("prefill: left out the last %d of %d demonstration steps (n_envs %d)",
                    len(demos) - written, len(demos), n_envs)  # fmt: skip
    return written


# ------------------------------------------------------------------------------ the learner
@functools.cache
def sac_bc_class() -> Any:
    """SB3's ``SAC`` with the behaviour-cloning term in its actor loss (built on first use, so
    importing this module does not import torch)."""
    import torch
    import torch.nn.functional as F
    from stable_baselines3 import SAC
    from stable_baselines3.common.utils import polyak_update

    class SACBC(SAC):
        """SAC whose actor loss may add ``w * MSE(mu(s_demo), a_demo)`` (module docstring).

        The demonstrations and the BC settings are not part of the saved model (they are
        attached again, from the run's config and dataset, when a checkpoint is resumed); a
        saved ``SACBC`` loads with plain ``SAC.load`` for inference.
        """

        bc: BcConfig | None = None
        _demos: Demonstrations | None = None
        _demo_rng: np.random.Generator | None = None

        def attach_demonstrations(
            self, demos: Demonstrations | None, bc: BcConfig, rng: np.random.Generator
        ) -> None:
            """Use ``demos`` for the BC term with ``bc``'s settings (``None``: plain SAC)."""
            self._demos = demos
            self.bc = bc
            self._demo_rng = rng

        def bc_weight(self) -> float:
            """The BC weight of the next gradient step (0 without demonstrations)."""
            if self._demos is None or self.bc is None:
                return 0.0
            return self.bc.weight_at(self._n_updates)

        def _demo_batch(self) -> tuple[Any, Any]:
            """A minibatch of demonstration observations (normalised as the replay buffer's
            are) and actions (scaled to the policy's [-1, 1]), as tensors."""
            from stable_baselines3.common.utils import obs_as_tensor

            assert self._demos is not None and self.bc is not None and self._demo_rng is not None
            idx = np.sort(self._demo_rng.integers(0, len(self._demos), self.bc.batch_size))
            obs: Any = {k: v[idx] for k, v in self._demos.obs.items()}
            if self._vec_normalize_env is not None:
                obs = self._vec_normalize_env.normalize_obs(obs)
            actions = self.policy.scale_action(self._demos.actions[idx])
            return obs_as_tensor(obs, self.device), torch.as_tensor(actions, device=self.device)

        def train(self, gradient_steps: int, batch_size: int = 64) -> None:
            """``gradient_steps`` updates of the critics, the actor (with the BC term when
            demonstrations are attached) and the temperature, each on a replay minibatch of
            ``batch_size``; then the target critics follow by Polyak averaging."""
            self.policy.set_training_mode(True)
            optimizers = [self.actor.optimizer, self.critic.optimizer]
            if self.ent_coef_optimizer is not None:
                optimizers.append(self.ent_coef_optimizer)
            self._update_learning_rate(optimizers)
            logs: dict[str, list[float]] = {
                "ent_coef": [], "ent_coef_loss": [], "actor_loss": [], "critic_loss": [],
                "bc_loss": [], "bc_weight": [], "q_scale": [],
            }  # fmt: skip
            for step in range(gradient_steps):
                assert self.replay_buffer is not None
                batch = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)
                discount = batch.discounts if batch.discounts is not None else self.gamma
                if self.use_sde:
                    self.actor.reset_noise()
                # The current actor's reparameterised sample on the replay states: it feeds the
                # temperature's loss now and the actor's loss after the critic has moved.
                sampled, log_prob = self.actor.action_log_prob(batch.observations)
                log_prob = log_prob.reshape(-1, 1)
                if self.ent_coef_optimizer is not None and self.log_ent_coef is not None:
                    # alpha is pushed up when the policy's entropy (-log_prob) falls below the
                    # target, down when above; log_prob is a constant for this loss.
                    alpha = torch.exp(self.log_ent_coef.detach())
                    alpha_loss = -(
                        self.log_ent_coef * (log_prob.detach() + float(self.target_entropy))
                    ).mean()
                    self.ent_coef_optimizer.zero_grad()
                    alpha_loss.backward()
                    self.ent_coef_optimizer.step()
                    logs["ent_coef_loss"].append(alpha_loss.item())
                else:
                    alpha = self.ent_coef_tensor
                logs["ent_coef"].append(float(alpha))

                # Critics: regress both Q(s, a) on the soft Bellman target built from the target
                # critics' smaller estimate at the next state and the actor's next action.
                with torch.no_grad():
                    next_action, next_log_prob = self.actor.action_log_prob(batch.next_observations)
                    next_q = (
                        torch.cat(self.critic_target(batch.next_observations, next_action), dim=1)
                        .min(dim=1, keepdim=True)
                        .values
                    )
                    soft_next = next_q - alpha * next_log_prob.reshape(-1, 1)
                    target = batch.rewards + (1.0 - batch.dones) * discount * soft_next
                estimates = self.critic(batch.observations, batch.actions)
                critic_loss = 0.5 * sum(F.mse_loss(q, target) for q in estimates)
                assert isinstance(critic_loss, torch.Tensor)
                self.critic.optimizer.zero_grad()
                critic_loss.backward()
                self.critic.optimizer.step()
                logs["critic_loss"].append(critic_loss.item())

                # Actor: maximise the smaller critic's value of its sample minus alpha log pi,
                # plus the BC term on a demonstration minibatch.
                q_pi = torch.cat(self.critic(batch.observations, sampled), dim=1)
                q_pi = q_pi.min(dim=1, keepdim=True).values
                actor_loss = (alpha * log_prob - q_pi).mean()
                weight = self.bc_weight()
                if weight > 0.0:
                    assert self.bc is not None
                    if self.bc.normalize_q:
                        scale = q_pi.abs().mean().detach().clamp(min=1e-6)
                        actor_loss = actor_loss / scale
                        logs["q_scale"].append(float(scale))
                    demo_obs, demo_actions = self._demo_batch()
                    bc_loss = F.mse_loss(self.actor(demo_obs, deterministic=True), demo_actions)
                    actor_loss = actor_loss + weight * bc_loss
                    logs["bc_loss"].append(bc_loss.item())
                    logs["bc_weight"].append(weight)
                self.actor.optimizer.zero_grad()
                actor_loss.backward()
                self.actor.optimizer.step()
                logs["actor_loss"].append(actor_loss.item())
                self._n_updates += 1

                if step % self.target_update_interval == 0:
                    polyak_update(
                        self.critic.parameters(), self.critic_target.parameters(), self.tau
                    )
                    # Batch-norm running statistics are copied, not averaged (none in
                    # PointNetExtractor; kept for any extractor that has them).
                    polyak_update(self.batch_norm_stats, self.batch_norm_stats_target, 1.0)

            self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
            for name, values in logs.items():
                if values:
                    self.logger.record(f"train/{name}", float(np.mean(values)))

        def _excluded_save_params(self) -> list[str]:
            return [*super()._excluded_save_params(), "bc", "_demos", "_demo_rng"]

    return SACBC


def build_model(config: Any, venv: Any, seed: int, tensorboard_log: Path | None) -> Any:
    """A new SAC (:func:`sac_bc_class`) with the PointNet extractor and the config's
    hyperparameters; no demonstrations attached yet."""
    from prosthesis_grasp.policies.pointnet import PointNetExtractor

    sac = SacConfig.from_dict(config.sac)
    policy_kwargs = {
        "features_extractor_class": PointNetExtractor,
        "features_extractor_kwargs": {
            "point_hidden": list(config.point_hidden),
            "state_hidden": list(config.state_hidden),
        },
        "net_arch": {"pi": list(sac.net_arch_pi), "qf": list(sac.net_arch_qf)},
    }
    cls = sac_bc_class()
    return cls(
        "MultiInputPolicy",
        venv,
        learning_rate=config.learning_rate,
        buffer_size=sac.buffer_size,
        learning_starts=sac.learning_starts,
        batch_size=config.batch_size,
        tau=sac.tau,
        gamma=config.gamma,
        train_freq=sac.train_freq,
        gradient_steps=sac.gradient_steps,
        ent_coef=sac.ent_coef,
        target_update_interval=sac.target_update_interval,
        target_entropy=sac.target_entropy,
        policy_kwargs=policy_kwargs,
        tensorboard_log=None if tensorboard_log is None else str(tensorboard_log),
        seed=seed,
        device="cpu",
        verbose=0,
    )


def prepare_model(
    config: Any, venv: Any, seed: int, run_dir: Path, checkpoint: Path | None
) -> tuple[Any, dict[str, Any]]:
    """The run's SAC: new, or loaded from ``checkpoint`` (with the replay buffer saved beside
    it, when there is one); the config's dataset attached for the BC term and, with
    ``bc.prefill`` and no buffer resumed, written into the replay buffer. Returns the model
    and what ``args.json`` records of it (dataset, buffer bytes, what was resumed).

    Raises:
        ConfigError: a dataset that does not exist or was recorded on another env or
            observation contract.
        DataFormatError: the dataset folder holds no dataset ``record`` wrote.
    """
    from stable_baselines3.common.logger import configure

    bc = BcConfig.from_dict(config.bc)
    if config.dataset is None:
        logger.info("no dataset: plain SAC (the bc block applies with --dataset DIR only)")
    # The dataset is checked before any model is built or loaded: a bad one fails fast.
    demos = None if config.dataset is None else load_demonstration_steps(config, config.dataset)
    buffer_resumed = False
    if checkpoint is None:
        model = build_model(config, venv, seed, None)
        log_dir = run_dir / "tb"
    else:
        model = sac_bc_class().load(checkpoint, env=venv, device="cpu")
        steps = int(model.num_timesteps)
        buffer = checkpoint.with_name(REPLAY_BUFFER_FILE.format(steps=steps))
        if buffer.is_file():
            model.load_replay_buffer(buffer)
            buffer_resumed = True
        else:
            logger.warning(
                "no replay buffer saved with %s (sac.save_replay_buffer is off): SAC resumes "
                "from an empty buffer%s", checkpoint,
                " refilled with the demonstrations" if demos is not None and bc.prefill else "",
            )  # fmt: skip
        log_dir = run_dir / "tb" / f"resume_{steps}"
    # SB3's logger with a CSV beside TensorBoard: train/bc_loss, critic and actor losses,
    # the temperature, per log interval (progress.csv).
    model.set_logger(configure(str(log_dir), ["csv", "tensorboard"]))
    # The BC minibatches' Generator: from the seed and the step count, so that a resumed run
    # draws its own, reproducible sequence.
    rng = np.random.default_rng(np.random.SeedSequence([seed, int(model.num_timesteps)]))
    model.attach_demonstrations(demos, bc, rng)
    prefilled = 0
    if demos is not None and bc.prefill and not buffer_resumed:
        prefilled = prefill_replay_buffer(model.replay_buffer, demos)
    per_transition = transition_bytes(model.observation_space, model.action_space)
    sac = SacConfig.from_dict(config.sac)
    logger.info(
        "SAC replay buffer: %d transitions of %d B (%.2f GB when full)%s",
        sac.buffer_size, per_transition, sac.buffer_size * per_transition / 1e9,
        f"; {prefilled} demonstration steps prefilled" if prefilled else "",
    )  # fmt: skip
    info = {
        "dataset": None if demos is None else demos.info,
        "transition_bytes": per_transition,
        "buffer_bytes_full": sac.buffer_size * per_transition,
        "prefilled_steps": prefilled,
        "replay_buffer_resumed": buffer_resumed,
    }
    return model, info


def checkpoint_callback(config: Any, options: Mapping[str, Any]) -> Any:
    """SB3's ``CheckpointCallback`` with ``options``, which with ``sac.save_replay_buffer``
    also saves the replay buffer and keeps only the latest checkpoint's (one buffer on disk,
    up to ``buffer_size`` x :func:`transition_bytes`)."""
    from stable_baselines3.common.callbacks import CheckpointCallback

    save_buffer = SacConfig.from_dict(config.sac).save_replay_buffer

    class LatestBufferCheckpoint(CheckpointCallback):
        def _on_step(self) -> bool:
            result = bool(super()._on_step())
            if save_buffer and self.n_calls % self.save_freq == 0:
                keep = REPLAY_BUFFER_FILE.format(steps=self.num_timesteps)
                for old in Path(self.save_path).glob(REPLAY_BUFFER_FILE.format(steps="*")):
                    if old.name != keep:
                        old.unlink()
            return result

    return LatestBufferCheckpoint(**options, save_replay_buffer=save_buffer)


def train_figures(model: Any) -> dict[str, Any]:
    """What ``train.json`` records of a SAC run besides the steps and the time."""
    return {
        "gradient_steps": int(model._n_updates),
        "replay_buffer_transitions": int(model.replay_buffer.size()) * int(model.n_envs),
        "bc_weight_last": model.bc_weight(),
        "ent_coef_last": float(
            np.exp(float(model.log_ent_coef.detach()))
            if model.log_ent_coef is not None
            else float(model.ent_coef_tensor)
        ),
    }
