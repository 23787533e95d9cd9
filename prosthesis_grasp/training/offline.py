"""Offline learners on recorded demonstrations: behaviour cloning and ACT-style action chunking.

``prosthesis-grasp train --config offline_bc --dataset DIR --out RUN`` (or ``offline_act``)
trains on a dataset ``prosthesis-grasp record`` wrote; ``prosthesis-grasp eval --policy RUN``
evaluates the result like any policy (protocol v2). The config is a
:class:`~prosthesis_grasp.training.config.TrainConfig` with ``algo: bc`` or ``algo: act``, the
dataset, and the learner's own hyperparameters in its ``offline`` block (:class:`OfflineConfig`).

The dataset must come from the config's env: the same env id, and env settings whose
observation contract (keys, shapes, point counts, control rate) equals the config's; anything
else is refused before training, naming both. Every step ``t < T`` of every episode is one
sample: the observation at ``t`` and the action the demonstrator took there (BC), or the
actions ``t .. t+k-1`` (ACT, masked past the episode's end). A fraction of the episodes
(``holdout``) is held out for a validation loss. Training is deterministic for a seed:
``torch.manual_seed`` before the network is built, and every shuffle and the holdout drawn from
a ``numpy.random.Generator`` of the seed.

A run directory holds::

    config.yaml      the config it ran with (keyed by env id; dataset as an absolute path)
    contract.json    the policy's observation contract
    args.json        seed, dataset (id, path, agent, episodes, steps, git commit), command line,
                     library versions
    git.json         the commit of the code
    policy.pt        the trained network (``policies/bc.py``'s format)
    train.json       samples, epochs, wall time, loss at initialisation and at the end on the
                     training samples, their ratio, the last validation loss
    training_log.csv per epoch: the mean training loss, the validation loss, the time
    eval/seen/       the evaluation at the end of training (as a PPO run's)

A run that fails or is interrupted before ``policy.pt`` is written leaves no run directory
behind (an empty ``--out`` stays empty); an offline run has no checkpoints to resume from (a
fit of minutes to tens of minutes is rerun, deterministically).
"""

from __future__ import annotations

import csv
import json
import logging
import math
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import yaml
from numpy.typing import NDArray

from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.training.config import check_block_types

if TYPE_CHECKING:
    from prosthesis_grasp.datasets.record import Demonstrations

__all__ = [
    "OFFLINE_FILES",
    "OfflineConfig",
    "OfflineData",
    "OfflineResult",
    "build_model",
    "check_dataset",
    "load_checked_dataset",
    "load_offline_data",
    "train_offline",
]

logger = logging.getLogger(__name__)

#: Files every finished offline run directory holds.
OFFLINE_FILES = (
    "config.yaml",
    "contract.json",
    "args.json",
    "git.json",
    "policy.pt",
    "train.json",
    "training_log.csv",
)
#: The loss each learner may use: BC mean squared error or Gaussian negative log-likelihood,
#: ACT the L1 of its paper.
LOSSES = {"bc": ("mse", "nll"), "act": ("l1",)}
#: Hyperparameters both learners take, and each one's own.
_COMMON = ("epochs", "weight_decay", "holdout", "successes_only", "loss")
_OWN = {
    "bc": ("head_hidden",),
    "act": ("chunk", "temporal_m", "d_model", "heads", "layers", "feedforward", "dropout"),
}


@dataclass(frozen=True)
class OfflineConfig:
    """An offline learner's hyperparameters (a config's ``offline`` block).

    Attributes:
        algo: ``bc`` or ``act`` (the config's ``algo``).
        epochs: passes over the training samples.
        weight_decay: Adam's L2 weight decay.
        holdout: fraction of the episodes held out for the validation loss (rounded; 0: none).
        successes_only: train on the successful episodes only (default all: the policy
            imitates the demonstrator, failures included, as the target compares with it).
        loss: ``mse`` or ``nll`` (BC), ``l1`` (ACT); default ``mse`` / ``l1``.
        head_hidden: BC: widths of the MLP head's hidden layers.
        chunk: ACT: actions predicted per observation (k; 10 at 20 Hz is 0.5 s).
        temporal_m: ACT: decay of the temporal ensemble's weights ``w_i = exp(-m i)``.
        d_model: ACT: the tokens' width.
        heads: ACT: attention heads.
        layers: ACT: encoder layers and decoder layers.
        feedforward: ACT: the transformer's feed-forward width.
        dropout: ACT: the transformer's dropout.

    Raises:
        ConfigError: a key the learner does not take (lists those it does), a value of the
            wrong type or out of range.
    """

    algo: str
    epochs: int = 30
    weight_decay: float = 0.0
    holdout: float = 0.1
    successes_only: bool = False
    loss: str | None = None
    head_hidden: tuple[int, ...] = (256, 256)
    chunk: int = 10
    temporal_m: float = 0.01
    d_model: int = 128
    heads: int = 4
    layers: int = 2
    feedforward: int = 256
    dropout: float = 0.1

    def __post_init__(self) -> None:
        if self.algo not in LOSSES:
            raise ConfigError(f"offline learner must be 'bc' or 'act'; got {self.algo!r}")
        check_block_types(OfflineConfig, self, "offline")
        object.__setattr__(self, "head_hidden", tuple(self.head_hidden))
        if self.loss is None:
            object.__setattr__(self, "loss", LOSSES[self.algo][0])
        if self.loss not in LOSSES[self.algo]:
            raise ConfigError(
                f"offline.loss of {self.algo} must be one of {', '.join(LOSSES[self.algo])}; "
                f"got {self.loss!r}"
            )
        for name in ("epochs", "chunk", "d_model", "heads", "layers", "feedforward"):
            if getattr(self, name) < 1:
                raise ConfigError(
                    f"offline.{name} must be a positive integer; got {getattr(self, name)!r}"
                )
        if not self.head_hidden or any(w < 1 for w in self.head_hidden):
            raise ConfigError(
                f"offline.head_hidden must be a non-empty list of positive integers; got "
                f"{list(self.head_hidden)!r}"
            )
        for name, low, high in (
            ("weight_decay", 0.0, math.inf),
            ("holdout", 0.0, 0.5),
            ("temporal_m", 0.0, math.inf),
            ("dropout", 0.0, 0.9),
        ):
            value = getattr(self, name)
            if not low <= value <= high:
                raise ConfigError(f"offline.{name} must lie in [{low}, {high}]; got {value!r}")
        if self.d_model % self.heads:
            raise ConfigError(
                f"offline.heads ({self.heads}) must divide offline.d_model ({self.d_model})"
            )

    @classmethod
    def from_dict(cls, algo: str, values: Mapping[str, Any]) -> OfflineConfig:
        """The ``offline`` block of a config with ``algo``.

        Raises:
            ConfigError: not a mapping, or a key ``algo`` does not take (lists those it does).
        """
        if not isinstance(values, Mapping):
            raise ConfigError(f"offline must be a mapping of hyperparameters; got {values!r}")
        accepted = _COMMON + _OWN.get(algo, ())
        unknown = sorted(map(str, set(values) - set(accepted)))
        if unknown and algo in _OWN:
            raise ConfigError(
                f"unknown offline key(s) {unknown} for algo {algo}; accepted keys are: "
                f"{', '.join(accepted)}"
            )
        return cls(algo=algo, **values)

    def to_dict(self) -> dict[str, Any]:
        """The learner's own keys as plain values (what a config's ``offline`` block holds)."""
        keys = _COMMON + _OWN[self.algo]
        return {k: list(v) if isinstance(v := getattr(self, k), tuple) else v for k in keys}


# ------------------------------------------------------------------------------ data
@dataclass(frozen=True)
class OfflineData:
    """The samples of a dataset: one per step of each episode.

    Attributes:
        obs: each observation key's ``(N, ...)`` float32 array (the contract's keys).
        actions: ``(N, A)`` float32, the demonstrator's action at each sample.
        episode: ``(N,)`` the sample's episode (its position in the dataset).
        chunks: ``(N, k, A)`` the actions from the sample on (ACT; ``None`` for BC).
        chunk_mask: ``(N, k)`` true where ``chunks`` holds an action of the episode.
        info: the dataset's id, path, agent, episodes and steps (for ``args.json``).
    """

    obs: dict[str, NDArray[np.float32]]
    actions: NDArray[np.float32]
    episode: NDArray[np.int64]
    chunks: NDArray[np.float32] | None
    chunk_mask: NDArray[np.bool_] | None
    info: dict[str, Any]

    def __len__(self) -> int:
        return len(self.actions)


def _shapes_text(shapes: Mapping[str, Sequence[int]]) -> str:
    return ", ".join(f"{k!r} {tuple(v)}" for k, v in shapes.items())


def check_dataset(config: Any, demos: Any) -> None:
    """Refuse a dataset that was not recorded on ``config``'s env.

    Raises:
        ConfigError: another env id; env settings whose observation contract differs from the
            config's (points, motors, control rate, ...); arrays of other shapes than the
            config's observation and action; no episode.
    """
    from prosthesis_grasp.envs.contract import ObservationContract
    from prosthesis_grasp.policies.loading import contract_for_config

    where = f"dataset {str(demos.data_path)!r}"
    env_id = demos.info.get("env_id")
    if env_id != config.env_id:
        raise ConfigError(
            f"{where} was recorded on env {env_id!r}; the config trains for env "
            f"{config.env_id!r}: record the dataset on the config's env or choose the config "
            "of the dataset's env"
        )
    if not demos.episodes:
        raise ConfigError(f"{where} holds no episode")
    ours = contract_for_config(config)
    if ours is None:
        raise ConfigError(f"env {config.env_id!r} has no observation contract to train for")
    theirs = ObservationContract.for_env_kwargs(demos.info.get("env_kwargs", {}))
    differences = ours.differences(theirs)
    first = demos.episodes[0]
    recorded = {
        k: tuple(first.observations[k].shape[1:]) for k in ours.shapes if k in first.observations
    }
    recorded["action"] = tuple(first.actions.shape[1:])
    wanted = {**ours.shapes, "action": tuple(ours.action_space().shape or ())}
    if differences or recorded != wanted:
        raise ConfigError(
            f"{where} does not match the config's env: the dataset's env {env_id} with "
            f"{demos.info.get('env_kwargs')} observes {_shapes_text(recorded)}, the config's "
            f"env {config.env_id} with {dict(config.env_kwargs)} observes "
            f"{_shapes_text(wanted)}"
            + (f" (contracts differ in: {'; '.join(differences)})" if differences else "")
        )


def load_checked_dataset(config: Any, dataset: str | Path) -> Demonstrations:
    """The demonstrations in ``dataset``, checked to be of ``config``'s env
    (:func:`check_dataset`).

    Raises:
        ConfigError: no such folder, or a dataset of another env or observation contract.
        DataFormatError: the folder holds no dataset ``record`` wrote.
        MissingExtraError: minari is not installed (the extra ``datasets``).
    """
    from prosthesis_grasp.datasets import load_demonstrations

    path = Path(dataset)
    if not path.exists():
        raise ConfigError(
            f"dataset {str(path)!r} does not exist; record one with `prosthesis-grasp record "
            "--agent close_at_goal --episodes N --out DIR` and give that DIR"
        )
    demos = load_demonstrations(path)
    check_dataset(config, demos)
    return demos


def load_offline_data(config: Any, dataset: str | Path, offline: OfflineConfig) -> OfflineData:
    """Read ``dataset`` (after :func:`check_dataset`) into samples for ``offline``'s learner.

    Raises:
        ConfigError: no such folder, a dataset of another env (see :func:`check_dataset`), or
            no successful episode with ``successes_only``.
        DataFormatError: the folder holds no dataset ``record`` wrote.
        MissingExtraError: minari is not installed (the extra ``datasets``).
    """
    from prosthesis_grasp.policies.act import chunk_targets
    from prosthesis_grasp.policies.loading import contract_for_config

    demos = load_checked_dataset(config, dataset)
    episodes = list(demos.episodes)
    if offline.successes_only:
        episodes = [e for e in episodes if e.metadata.get("is_success")]
        if not episodes:
            raise ConfigError(
                f"dataset {str(dataset)!r} holds no successful episode and offline.successes_only "
                "is true"
            )
    keys = list(contract_for_config(config).shapes)  # type: ignore[union-attr]
    # Observation t is the one the action t was taken on; the last (T + 1-th) has no action.
    obs = {
        k: np.concatenate([e.observations[k][: e.steps] for e in episodes]).astype(np.float32)
        for k in keys
    }
    actions = np.concatenate([e.actions for e in episodes]).astype(np.float32)
    index = np.concatenate([np.full(e.steps, i, dtype=np.int64) for i, e in enumerate(episodes)])
    chunks = mask = None
    if offline.algo == "act":
        pairs = [chunk_targets(np.asarray(e.actions, np.float32), offline.chunk) for e in episodes]
        chunks = np.concatenate([p[0] for p in pairs])
        mask = np.concatenate([p[1] for p in pairs])
    info = {
        "id": demos.dataset_id,
        "path": str(demos.data_path.resolve()),
        "agent": demos.info.get("agent"),
        "split": demos.info.get("split"),
        "episodes": len(episodes),
        "episodes_in_dataset": len(demos.episodes),
        "successes": int(sum(bool(e.metadata.get("is_success")) for e in episodes)),
        "steps": len(actions),
        "git": demos.info.get("git"),
    }
    return OfflineData(obs, actions, index, chunks, mask, info)


# ------------------------------------------------------------------------------ fitting
def build_model(config: Any, offline: OfflineConfig, data: OfflineData) -> Any:
    """A new :class:`~prosthesis_grasp.policies.bc.OfflineModel` for ``data``, its state
    normalisation set from the training samples' mean and standard deviation."""
    from prosthesis_grasp.policies.bc import STATE_KEYS, OfflineModel

    shapes = {k: list(v.shape[1:]) for k, v in data.obs.items()}
    common = {
        "shapes": shapes,
        "action_dim": int(data.actions.shape[1]),
        "point_hidden": list(config.point_hidden),
        "state_hidden": list(config.state_hidden),
    }
    if offline.algo == "bc":
        kwargs = {
            **common,
            "head_hidden": list(offline.head_hidden),
            "gaussian": offline.loss == "nll",
        }
    else:
        kwargs = {
            **common,
            "chunk": offline.chunk,
            "temporal_m": offline.temporal_m,
            "d_model": offline.d_model,
            "heads": offline.heads,
            "layers": offline.layers,
            "feedforward": offline.feedforward,
            "dropout": offline.dropout,
        }
    model = OfflineModel.build(offline.algo, kwargs)
    _set_normalisation(model.network.normalizer, {k: data.obs[k] for k in STATE_KEYS})
    return model


def _set_normalisation(normalizer: Any, values: Mapping[str, NDArray[np.float32]]) -> None:
    import torch

    for key, array in values.items():
        flat = np.asarray(array, dtype=np.float64)
        getattr(normalizer, f"mean_{key}").copy_(torch.as_tensor(flat.mean(axis=0)))
        std = np.maximum(flat.std(axis=0), 1e-3)
        getattr(normalizer, f"std_{key}").copy_(torch.as_tensor(std))


def _batch_loss(network: Any, offline: OfflineConfig, data: OfflineData, idx: NDArray[Any]) -> Any:
    """The learner's loss on the samples ``idx`` (a scalar tensor)."""
    import torch

    obs = {k: torch.as_tensor(v[idx]) for k, v in data.obs.items()}
    if offline.algo == "act":
        assert data.chunks is not None and data.chunk_mask is not None
        target = torch.as_tensor(data.chunks[idx])
        mask = torch.as_tensor(data.chunk_mask[idx]).unsqueeze(-1).to(target.dtype)
        error = (network(obs) - target).abs() * mask
        return error.sum() / (mask.sum() * target.shape[-1]).clamp(min=1.0)
    target = torch.as_tensor(data.actions[idx])
    mean, log_std = network(obs)
    if log_std is None:
        return ((mean - target) ** 2).mean()
    # Gaussian NLL without its constant 0.5 log(2 pi).
    return (0.5 * ((target - mean) * torch.exp(-log_std)) ** 2 + log_std).mean()


def _mean_loss(
    network: Any, offline: OfflineConfig, data: OfflineData, idx: NDArray[Any], batch: int
) -> float | None:
    """The loss over the samples ``idx`` in eval mode (``None`` when there are none)."""
    import torch

    if len(idx) == 0:
        return None
    network.eval()
    total = 0.0
    with torch.no_grad():
        for start in range(0, len(idx), batch):
            part = idx[start : start + batch]
            total += float(_batch_loss(network, offline, data, part)) * len(part)
    return total / len(idx)


def _split(data: OfflineData, holdout: float, rng: np.random.Generator) -> tuple[Any, Any]:
    """Training and validation sample indices, split by episode (``holdout`` of them,
    rounded, at least one episode left to train on)."""
    episodes = int(data.episode.max()) + 1
    held = min(round(holdout * episodes), episodes - 1)
    validation = rng.permutation(episodes)[:held]
    is_val = np.isin(data.episode, validation)
    return np.flatnonzero(~is_val), np.flatnonzero(is_val)


def fit(
    model: Any,
    config: Any,
    offline: OfflineConfig,
    data: OfflineData,
    rng: np.random.Generator,
    on_epoch: Callable[[dict[str, Any]], None] | None = None,
) -> dict[str, Any]:
    """Fit ``model``'s network to ``data`` (Adam at the config's ``learning_rate``, minibatches
    of ``batch_size``, gradients clipped to ``max_grad_norm``); return the figures of
    ``train.json`` and call ``on_epoch`` with each epoch's log row."""
    import torch

    network = model.network
    train_idx, val_idx = _split(data, offline.holdout, rng)
    batch = int(config.batch_size)
    initial = _mean_loss(network, offline, data, train_idx, batch)
    optimizer = torch.optim.Adam(
        network.parameters(), lr=config.learning_rate, weight_decay=offline.weight_decay
    )
    validation = None
    start = time.perf_counter()
    for epoch in range(offline.epochs):
        network.train()
        order = rng.permutation(train_idx)
        total = 0.0
        for first in range(0, len(order), batch):
            idx = np.sort(order[first : first + batch])
            loss = _batch_loss(network, offline, data, idx)
            optimizer.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(network.parameters(), config.max_grad_norm)
            optimizer.step()
            total += float(loss.detach()) * len(idx)
        validation = _mean_loss(network, offline, data, val_idx, batch)
        row = {
            "epoch": epoch + 1,
            "train_loss": total / len(train_idx),
            "validation_loss": validation,
            "elapsed_s": time.perf_counter() - start,
        }
        logger.info(
            "%s epoch %d/%d: training loss %.5f, validation loss %s",
            offline.algo, epoch + 1, offline.epochs, row["train_loss"],
            "-" if validation is None else f"{validation:.5f}",
        )  # fmt: skip
        if on_epoch is not None:
            on_epoch(row)
    final = _mean_loss(network, offline, data, train_idx, batch)
    network.eval()
    assert initial is not None and final is not None
    return {
        "algo": offline.algo,
        "loss": offline.loss,
        "samples": len(train_idx),
        "validation_samples": len(val_idx),
        "epochs": offline.epochs,
        "gradient_steps": offline.epochs * math.ceil(len(train_idx) / batch),
        "initial_loss": initial,
        "final_loss": final,
        "final_over_initial": final / initial if initial else None,
        "validation_loss": validation,
        "wall_time_s": time.perf_counter() - start,
    }


# ------------------------------------------------------------------------------ runs
@dataclass(frozen=True)
class OfflineResult:
    """A finished offline run.

    Attributes:
        run_dir: the run directory.
        figures: ``train.json``'s figures (losses, samples, epochs, wall time).
    """

    run_dir: Path
    figures: dict[str, Any]


def _write_json(path: Path, data: Any) -> None:
    path.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n", encoding="utf-8")


def train_offline(
    config: Any,
    seed: int,
    out: Path | None = None,
    *,
    dataset: str | Path | None = None,
    eval_episodes: int | None = None,
    runs_root: Path = Path("runs"),
    argv: list[str] | None = None,
) -> OfflineResult:
    """Train ``config``'s offline learner (``algo: bc`` or ``act``) and fill a run directory.

    Args:
        config: the run's :class:`~prosthesis_grasp.training.config.TrainConfig`.
        seed: seeds torch (the network's initial weights, ACT's dropout) and the Generator of
            the holdout and the shuffles.
        out: the run directory (must not exist or be empty); default a new one in ``runs_root``.
        dataset: the recorded dataset (default ``config.dataset``).
        eval_episodes: episodes of the final evaluation on seen objects, as :func:`train`'s
            (default ``config.eval_episodes``; 0 skips it).
        runs_root: where a default run directory goes.
        argv: the command line to record (default ``sys.argv``).

    Raises:
        ConfigError: a PPO config, no dataset given or none there, a dataset of another env,
            a bad ``out``.
        DataFormatError: the dataset folder holds no recorded dataset.
    """
    import torch

    from prosthesis_grasp.policies.bc import OFFLINE_MODEL_FILE
    from prosthesis_grasp.training.provenance import git_info, library_versions
    from prosthesis_grasp.training.train import _FreshRunDir, new_run_dir, write_contract

    if config.algo not in LOSSES:
        raise ConfigError(
            f"train_offline trains algo bc or act; the config's algo is {config.algo!r} (PPO "
            "runs go through training.train.train)"
        )
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise ConfigError(f"seed must be an integer; got {seed!r}")
    source = dataset if dataset is not None else config.dataset
    if source is None:
        raise ConfigError(
            f"algo {config.algo} trains on a recorded dataset and none was given: pass "
            "--dataset DIR (the folder `prosthesis-grasp record --out` wrote) or set dataset: "
            "in the config"
        )
    offline = OfflineConfig.from_dict(config.algo, config.offline)
    torch.set_num_threads(config.torch_threads)
    data = load_offline_data(config, source, offline)
    config = config.replace(dataset=data.info["path"], offline=offline.to_dict())
    run_dir = Path(out) if out is not None else new_run_dir(runs_root, config, seed)
    git = git_info()
    fresh = _FreshRunDir.create(run_dir)
    try:
        (run_dir / "config.yaml").write_text(
            yaml.safe_dump({config.env_id: config.to_dict()}, sort_keys=False), encoding="utf-8"
        )
        write_contract(run_dir, config)
        _write_json(
            run_dir / "args.json",
            {
                "algo": config.algo,
                "seed": seed,
                "dataset": data.info,
                "argv": list(sys.argv if argv is None else argv),
                "versions": library_versions(),
            },
        )
        _write_json(run_dir / "git.json", git)
        # The same seed gives the same initial weights, holdout and shuffles.
        torch.manual_seed(seed)
        rng = np.random.default_rng(seed)
        model = build_model(config, offline, data)
        log_path = run_dir / "training_log.csv"
        with log_path.open("w", newline="", encoding="utf-8") as handle:
            columns = ["epoch", "train_loss", "validation_loss", "elapsed_s"]
            writer = csv.DictWriter(handle, fieldnames=columns)
            writer.writeheader()

            def log_row(row: dict[str, Any]) -> None:
                writer.writerow(row)
                handle.flush()

            logger.info(
                "training %s on %d samples of %d episodes from %s in %s",
                config.algo, len(data), data.info["episodes"], data.info["path"], run_dir,
            )  # fmt: skip
            figures = fit(model, config, offline, data, rng, on_epoch=log_row)
        model.save(run_dir / OFFLINE_MODEL_FILE)
        _write_json(run_dir / "train.json", {**figures, "seed": seed})
    except BaseException:
        fresh.discard()
        raise
    from prosthesis_grasp.training.train import evaluate_run

    evaluate_run(
        run_dir, config, seed, config.eval_episodes if eval_episodes is None else eval_episodes
    )
    return OfflineResult(run_dir=run_dir, figures=figures)
