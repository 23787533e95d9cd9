"""Behaviour-cloning warm start: the policy imitates a labeller before PPO.

PPO from a random policy spends most of a small CPU budget discovering when to close; the
scripted baselines already close at the right moment, and a trained privileged teacher acts on
state the camera policy cannot see. The warm start drives the training envs with a labeller
(:mod:`~prosthesis_grasp.training.labellers`: a baseline, or a teacher on each env's true state)
through the same ``VecNormalize`` wrapper, whose statistics PPO then keeps, fits the policy's
mean action to the labeller's actions (mean squared error) and the value head to the
demonstrations' discounted returns, then hands the policy to PPO. With a teacher as labeller
this is the teacher-student scheme's distillation. Each fit normalises every kept state with
the statistics of its time (those the policy then meets), not with those of the moment it was
recorded: fitted closely enough, a policy learns the early, still-moving normalisation's inputs
and fails on the same states normalised later. Deterministic for a seed.

Behaviour cloning alone learns the labeller's actions on the labeller's own states; the
imitation's small errors (a finger drifting closed on the approach, a late start of the
closing) lead it into states the demonstrations never held. DAgger (Ross, Gordon and Bagnell,
AISTATS 2011) fixes that: after the first fit, the policy drives the envs for
``dagger_rounds`` rounds of ``dagger_steps`` steps while the labeller labels every state it
visits with its own action, and the policy is refitted on all the labels gathered so far.
The baselines read only the observation (and the time since their closing began), the teacher
only the state, so their labels on the policy's states are what they would do there.
"""

from __future__ import annotations

import contextlib
import logging
import math
from collections.abc import Iterator
from typing import Any

import numpy as np
import torch as th
from numpy.typing import NDArray
from tqdm import tqdm

from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.training.finetune import CRITIC_PREFIXES, actor_parameters
from prosthesis_grasp.training.labellers import Labeller

__all__ = ["dataset_action_mse", "warm_start"]

logger = logging.getLogger(__name__)


def _demonstrations(
    venv: Any,
    labeller: Labeller,
    steps: int,
    gamma: float,
    actor: Any = None,
    description: str = "warm start: demonstrations",
) -> dict[str, Any]:
    """``steps`` env steps (summed over envs) labelled with ``labeller``'s actions.

    The envs are driven by the labeller itself, or by ``actor`` (the policy being fitted:
    deterministic actions on the normalised observations) for DAgger's rounds. A progress bar
    labelled ``description`` counts the steps on a terminal.

    The observations and rewards are kept as the envs gave them, before ``VecNormalize``:
    its statistics move while the demonstrations run, and :func:`_fit_set` normalises every
    labelled state with those of the fit's time, which the policy then meets.
    """
    n_envs = venv.num_envs
    obs = venv.reset()
    raw = venv.get_original_obs()
    observations: dict[str, list[np.ndarray]] = {key: [] for key in raw}
    actions, rewards, dones = [], [], []
    successes = 0
    rounds = max(1, steps // n_envs)
    for _ in tqdm(range(rounds), desc=description, unit="step", unit_scale=n_envs, disable=None):
        act = labeller.label(venv, raw, policy_drives=actor is not None)
        for key, value in raw.items():
            observations[key].append(np.asarray(value, dtype=np.float32).copy())
        actions.append(act.astype(np.float32))
        drive = act if actor is None else actor.predict(obs, deterministic=True)[0]
        obs, _, done, infos = venv.step(np.asarray(drive, dtype=np.float32))
        raw = venv.get_original_obs()
        rewards.append(np.asarray(venv.get_original_reward(), dtype=np.float64))
        dones.append(np.asarray(done, dtype=bool))
        successes += sum(
            bool(info.get("is_success")) for info, d in zip(infos, done, strict=True) if d
        )
    done_arr = np.stack(dones)
    return {
        "obs": {key: np.concatenate(values) for key, values in observations.items()},
        "actions": np.concatenate(actions),
        # Per set of demonstrations: (steps, envs) streams, for the returns at fit time.
        "rewards": [np.stack(rewards)],
        "dones": [done_arr],
        "gamma": gamma,
        "episodes": int(done_arr.sum()),
        "successes": successes,
    }


def _fit_set(venv: Any, demos: dict[str, Any]) -> dict[str, Any]:
    """The demonstrations as the policy meets them now: observations normalised with the
    envs' current statistics, and the discounted returns of the rewards normalised so, per env
    stream and cut at episode ends (the last, unfinished stretch of a stream is bootstrapped
    with zero: the value fit only needs to be roughly right before PPO)."""
    returns = []
    for reward_arr, done_arr in zip(demos["rewards"], demos["dones"], strict=True):
        scaled = venv.normalize_reward(reward_arr).astype(np.float64)
        out = np.zeros_like(scaled)
        running = np.zeros(scaled.shape[1])
        for t in range(len(scaled) - 1, -1, -1):
            running = scaled[t] + demos["gamma"] * running * (~done_arr[t])
            out[t] = running
        returns.append(out.reshape(-1))
    return {
        "obs": venv.normalize_obs(demos["obs"]),
        "actions": demos["actions"],
        "returns": np.concatenate(returns).astype(np.float32),
    }


def _aggregate(a: dict[str, Any], b: dict[str, Any]) -> dict[str, Any]:
    """DAgger's data set: both sets of labelled states."""
    return {
        "obs": {k: np.concatenate([a["obs"][k], b["obs"][k]]) for k in a["obs"]},
        "actions": np.concatenate([a["actions"], b["actions"]]),
        "rewards": a["rewards"] + b["rewards"],
        "dones": a["dones"] + b["dones"],
        "gamma": a["gamma"],
        "episodes": a["episodes"] + b["episodes"],
    }


def _minibatches(
    demos: dict[str, Any],
    epochs: int,
    batch_size: int,
    rng: np.random.Generator,
    description: str,
) -> Iterator[tuple[dict[str, th.Tensor], NDArray[np.int64]]]:
    """Shuffled minibatches of the labelled states, ``epochs`` passes: the observation
    tensors and the indices (to take the labels and returns). A progress bar labelled
    ``description`` counts the minibatches on a terminal."""
    n = len(demos["actions"])
    total = epochs * math.ceil(n / batch_size)
    with tqdm(total=total, desc=description, unit="batch", disable=None) as bar:
        for _ in range(epochs):
            order = rng.permutation(n)
            for start in range(0, n, batch_size):
                idx = order[start : start + batch_size]
                yield {k: th.as_tensor(v[idx]) for k, v in demos["obs"].items()}, idx
                bar.update(1)


@contextlib.contextmanager
def _torch_threads(threads: int | None) -> Iterator[None]:
    """Run the block with ``threads`` torch intra-op threads (``None``: as they are), then
    restore them. The fits run while every env waits for its next action, so the cores the
    envs' processes hold during the rollouts are free for them."""
    if threads is None:
        yield
        return
    before = th.get_num_threads()
    th.set_num_threads(threads)
    try:
        yield
    finally:
        th.set_num_threads(before)


def _actor_parameters(policy: Any) -> list[th.nn.Parameter]:
    """The parameters that shape the policy's mean action: the actor's
    (:func:`~prosthesis_grasp.training.finetune.actor_parameters`) but the action's log std."""
    log_std = getattr(policy, "log_std", None)
    return [p for p in actor_parameters(policy) if p is not log_std]


def _fit_policy(
    model: Any,
    demos: dict[str, Any],
    epochs: int,
    batch_size: int,
    rng: np.random.Generator,
    lr: float | None = None,
) -> tuple[float, float]:
    """Fit the policy's mean action to the labels; return the last minibatch's action and value
    losses.

    With ``lr``, an Adam optimizer of its own at that step size fits the actor's parameters to
    the actions alone (the value loss is NaN: :func:`_fit_value` fits the value head after it).
    Without, PPO's optimizer at PPO's step size fits the actions and the values jointly: the
    two losses then share one gradient-norm clip, and returns far larger than the actions'
    unit scale take most of it.
    """
    policy = model.policy
    policy.set_training_mode(True)
    joint = lr is None
    optimizer = policy.optimizer if lr is None else th.optim.Adam(_actor_parameters(policy), lr=lr)
    action_loss = value_loss = float("nan")
    batches = _minibatches(demos, epochs, batch_size, rng, "warm start: imitation fit")
    for obs, idx in batches:
        target = th.as_tensor(demos["actions"][idx])
        mean = policy.get_distribution(obs).distribution.mean
        loss_a = th.mean((mean - target) ** 2)
        loss = loss_a
        if joint:
            returns = th.as_tensor(demos["returns"][idx])
            loss_v = th.mean((policy.predict_values(obs).flatten() - returns) ** 2)
            loss = loss_a + 0.5 * loss_v
            value_loss = float(loss_v.detach())
        optimizer.zero_grad()
        loss.backward()
        th.nn.utils.clip_grad_norm_(policy.parameters(), model.max_grad_norm)
        optimizer.step()
        action_loss = float(loss_a.detach())
    return action_loss, value_loss


def _fit_value(
    model: Any, demos: dict[str, Any], epochs: int, batch_size: int, rng: np.random.Generator
) -> float:
    """Fit the critic alone (its head, and its own extractor if it has one) to the returns;
    return the last minibatch's loss."""
    policy = model.policy
    policy.set_training_mode(True)
    value_params = [p for name, p in policy.named_parameters() if name.startswith(CRITIC_PREFIXES)]
    value_optimizer = th.optim.Adam(value_params, lr=1e-3)
    value_loss = float("nan")
    for obs, idx in _minibatches(demos, epochs, batch_size, rng, "warm start: value fit"):
        if policy.share_features_extractor:
            # The actor's features too: held, the fit moves the critic's head alone.
            with th.no_grad():
                features = policy.extract_features(obs)
            values = policy.value_net(policy.mlp_extractor.forward_critic(features)).flatten()
        else:  # the critic's own extractor is fitted with its head
            values = policy.predict_values(obs).flatten()
        loss_v = th.mean((values - th.as_tensor(demos["returns"][idx])) ** 2)
        value_optimizer.zero_grad()
        loss_v.backward()
        value_optimizer.step()
        value_loss = float(loss_v.detach())
    return value_loss


def dataset_action_mse(model: Any, demos: dict[str, Any], batch_size: int = 1024) -> float:
    """Mean squared error of the policy's mean action against the labels over the whole of a
    fit set (:func:`_fit_set`), in evaluation mode: how closely the imitation matches its
    labeller on the states it was fitted to."""
    policy = model.policy
    policy.set_training_mode(False)
    n = len(demos["actions"])
    total = 0.0
    with th.no_grad():
        for start in range(0, n, batch_size):
            obs = {k: th.as_tensor(v[start : start + batch_size]) for k, v in demos["obs"].items()}
            mean = policy.get_distribution(obs).distribution.mean
            target = th.as_tensor(demos["actions"][start : start + batch_size])
            total += float(th.sum((mean - target) ** 2))
    return total / (n * demos["actions"].shape[1])


def warm_start(
    model: Any,
    venv: Any,
    labeller: Labeller,
    steps: int,
    epochs: int,
    batch_size: int,
    gamma: float,
    value_epochs: int = 20,
    dagger_rounds: int = 0,
    dagger_steps: int = 0,
    lr: float | None = None,
    fit_threads: int | None = None,
) -> dict[str, Any]:
    """Collect ``steps`` demonstration steps from ``labeller`` (a scripted baseline or a
    privileged teacher, :mod:`~prosthesis_grasp.training.labellers`), fit ``model.policy`` to
    them, then run ``dagger_rounds`` DAgger rounds of ``dagger_steps`` steps each.

    ``lr`` is the imitation's own Adam step size (``None``: PPO's optimizer, jointly with the
    values; see :func:`_fit_policy`). ``fit_threads``: torch threads of the fits (``None``: the
    process's setting), restored after each.

    Returns:
        Figures for the run directory: labelled steps and episodes, the labeller's own
        episodes and successes, the last minibatch's action and value losses, the action MSE
        over every label (``dataset_action_mse``) beside the labels' variance
        (``label_variance``, per action dimension and averaged: the MSE of predicting their
        mean), and per DAgger round the policy's own episodes and successes.

    Raises:
        ConfigError: DAgger rounds without steps, or a negative count.
    """
    if dagger_rounds < 0 or dagger_steps < 0 or (dagger_rounds > 0 and dagger_steps < 1):
        raise ConfigError(
            f"DAgger needs a non-negative number of rounds and, with rounds, a positive number "
            f"of steps; got {dagger_rounds} rounds of {dagger_steps} steps"
        )
    demos = _demonstrations(venv, labeller, steps, gamma)
    demonstrated = {"episodes": demos["episodes"], "successes": demos["successes"]}
    logger.info(
        "warm start: %s demonstrated %d steps, %d episodes, %d successes",
        labeller.name,
        len(demos["actions"]),
        demos["episodes"],
        demos["successes"],
    )
    rng = np.random.default_rng(int(model.seed or 0))
    with _torch_threads(fit_threads):
        action_loss, value_loss = _fit_policy(
            model, _fit_set(venv, demos), epochs, batch_size, rng, lr
        )
    logger.info("warm start: imitation fit, action MSE %.4f", action_loss)
    rounds = []
    for k in range(dagger_rounds):
        visited = _demonstrations(
            venv,
            labeller,
            dagger_steps,
            gamma,
            actor=model.policy,
            description=f"warm start: DAgger round {k + 1}/{dagger_rounds}",
        )
        rounds.append(
            {
                "steps": len(visited["actions"]),
                "episodes": visited["episodes"],
                "successes": visited["successes"],
            }
        )
        logger.info(
            "warm start: DAgger round %d/%d, the policy's %d episodes, %d successes",
            k + 1,
            dagger_rounds,
            visited["episodes"],
            visited["successes"],
        )
        demos = _aggregate(demos, visited)
        with _torch_threads(fit_threads):
            action_loss, value_loss = _fit_policy(
                model, _fit_set(venv, demos), epochs, batch_size, rng, lr
            )
        logger.info(
            "warm start: refit on %d labels, action MSE %.4f", len(demos["actions"]), action_loss
        )
    # Then the value head alone: PPO's first advantages come from it, and a poor fit makes
    # them noise that walks the imitated policy away (measured: with the value fitted jointly
    # only, deterministic success falls from the baseline's level to 17 % within 40k steps).
    final = _fit_set(venv, demos)
    with _torch_threads(fit_threads):
        if value_epochs > 0:
            value_loss = _fit_value(model, final, value_epochs, batch_size, rng)
        dataset_mse = dataset_action_mse(model, final)
    logger.info(
        "warm start: action MSE over all %d labels %.4f", len(final["actions"]), dataset_mse
    )
    return {
        "labeller": labeller.name,
        "steps": float(len(demos["actions"])),
        "episodes": float(demos["episodes"]),
        "demonstrations": demonstrated,
        "action_mse": action_loss,
        "value_mse": value_loss,
        "dataset_action_mse": dataset_mse,
        "label_variance": float(np.var(final["actions"], axis=0).mean()),
        "dagger_rounds": rounds,
    }
