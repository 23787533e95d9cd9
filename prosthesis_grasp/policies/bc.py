"""Offline policies trained on recorded demonstrations: the behaviour-cloning network, and the
file format and runtime model shared with ACT (:mod:`prosthesis_grasp.policies.act`).

Behaviour cloning (BC) maps one observation to one action: the PointNet extractor
(:class:`~prosthesis_grasp.policies.pointnet.PointNetExtractor`) on the fused cloud and on the
proprioception and task vectors, then an MLP head. With ``loss: mse`` the head gives the action;
with ``loss: nll`` it gives a diagonal Gaussian's mean and log standard deviation and is fitted
by negative log-likelihood (the mean is the deterministic action).

An offline run directory holds :data:`OFFLINE_MODEL_FILE` (``policy.pt``): the learner's name,
its network's constructor arguments, the observation shapes and the weights (with the
proprioception and task normalisation statistics as buffers), read back with
``torch.load(weights_only=True)`` (plain containers and tensors, no pickled code).
:class:`OfflineModel` wraps the network with SB3's ``predict`` signature, so
:class:`~prosthesis_grasp.policies.loading.LoadedPolicy` (and so ``eval``, ``record`` and the
hardware agents) uses it as it uses a PPO model.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from numpy.typing import NDArray
from torch import nn

from prosthesis_grasp.errors import ConfigError, ModelError
from prosthesis_grasp.policies.pointnet import PointNetExtractor

__all__ = [
    "FORMAT_VERSION",
    "LOG_STD_RANGE",
    "OFFLINE_MODEL_FILE",
    "STATE_KEYS",
    "BCNetwork",
    "OfflineModel",
    "StateNormalizer",
    "load_offline_model",
    "observation_space_of",
]

#: The offline policy's file in a run directory.
OFFLINE_MODEL_FILE = "policy.pt"
#: Version of that file's layout; bumped when it changes meaning.
FORMAT_VERSION = 1
#: Observation keys normalised by their dataset mean and standard deviation (the cloud is
#: fed as given: the extractor reads its label channels).
STATE_KEYS = ("proprio", "task")
#: Bounds of the Gaussian head's log standard deviation (``loss: nll``): a collapsing variance
#: on a demonstrator's exactly repeated actions would otherwise drive the loss to -inf.
LOG_STD_RANGE = (-7.0, 2.0)
#: Standard deviations below this are taken as this (a constant input, e.g. a trigger state
#: that never changes in the demonstrations), so normalising never divides by zero.
_MIN_STD = 1e-3


def observation_space_of(shapes: Mapping[str, Sequence[int]]) -> gym.spaces.Dict:
    """A Dict space of float32 boxes of ``shapes`` (the grasp env's observation)."""
    return gym.spaces.Dict(
        {
            key: gym.spaces.Box(-np.inf, np.inf, tuple(int(n) for n in shape), dtype=np.float32)
            for key, shape in shapes.items()
        }
    )


class StateNormalizer(nn.Module):
    """Standardises the proprioception and task vectors with fixed statistics (buffers, so
    they are saved with the weights).

    Args:
        sizes: each key's vector length.
        mean: each key's mean (default zeros).
        std: each key's standard deviation (default ones; below 1e-3 taken as 1e-3).
    """

    def __init__(
        self,
        sizes: Mapping[str, int],
        mean: Mapping[str, NDArray[Any]] | None = None,
        std: Mapping[str, NDArray[Any]] | None = None,
    ) -> None:
        super().__init__()
        self.keys = tuple(sizes)
        for key, size in sizes.items():
            m = np.zeros(size) if mean is None else np.asarray(mean[key], dtype=np.float64)
            s = np.ones(size) if std is None else np.asarray(std[key], dtype=np.float64)
            self.register_buffer(f"mean_{key}", torch.as_tensor(m, dtype=torch.float32))
            s = np.maximum(s, _MIN_STD)
            self.register_buffer(f"std_{key}", torch.as_tensor(s, dtype=torch.float32))

    def forward(self, obs: Mapping[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        """A copy of ``obs`` with the state keys standardised."""
        out = dict(obs)
        for key in self.keys:
            out[key] = (obs[key] - getattr(self, f"mean_{key}")) / getattr(self, f"std_{key}")
        return out


def _mlp(sizes: Sequence[int], last_activation: bool = False) -> nn.Sequential:
    layers: list[nn.Module] = []
    for i in range(len(sizes) - 1):
        layers.append(nn.Linear(sizes[i], sizes[i + 1]))
        if i < len(sizes) - 2 or last_activation:
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


class BCNetwork(nn.Module):
    """PointNet features (cloud + proprio + task) -> MLP -> action (or Gaussian mean, log std).

    Args:
        shapes: the observation's shapes (``points`` ``(N, 5)``, ``proprio``, ``task``).
        action_dim: the action's length.
        point_hidden: widths of PointNet's per-point MLP.
        state_hidden: widths of the proprio + task MLP.
        head_hidden: widths of the head's hidden layers.
        gaussian: the head also gives a log standard deviation per action (``loss: nll``).
    """

    def __init__(
        self,
        shapes: Mapping[str, Sequence[int]],
        action_dim: int,
        point_hidden: Sequence[int],
        state_hidden: Sequence[int],
        head_hidden: Sequence[int],
        gaussian: bool = False,
    ) -> None:
        super().__init__()
        space = observation_space_of(shapes)
        self.normalizer = StateNormalizer({k: int(shapes[k][0]) for k in STATE_KEYS})
        self.extractor = PointNetExtractor(space, point_hidden, state_hidden)
        self.action_dim = int(action_dim)
        self.gaussian = bool(gaussian)
        outputs = self.action_dim * (2 if self.gaussian else 1)
        self.head = _mlp([self.extractor.features_dim, *head_hidden, outputs])

    def forward(self, obs: Mapping[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor | None]:
        """``(mean action (B, A), log std (B, A) or None)``."""
        out = self.head(self.extractor(self.normalizer(obs)))
        if not self.gaussian:
            return out, None
        mean, log_std = out.split(self.action_dim, dim=-1)
        return mean, log_std.clamp(*LOG_STD_RANGE)


class OfflineModel:
    """An offline network with SB3's ``predict`` (what ``LoadedPolicy.model`` holds).

    BC predicts each observation's action; ACT predicts a chunk per observation and acts on
    the temporal ensemble of the chunks that cover the current step (its state, reset when the
    approach phase ``task[0]`` falls back, i.e. a new episode began, or on ``episode_start``).
    Both are regressions: ``deterministic=False`` gives the same action (there is no
    distribution to sample), except BC with ``loss: nll``, which samples its Gaussian with
    :attr:`rng`.

    Attributes:
        algo: ``bc`` or ``act``.
        network: the torch module (eval mode, CPU).
        kwargs: the network's constructor arguments (saved with it).
        observation_space: the observation's Dict space.
        action_space: ``Box(-1, 1, (A,))``; actions are clipped to it.
        rng: the Generator of a Gaussian BC policy's samples.
    """

    def __init__(self, algo: str, network: nn.Module, kwargs: Mapping[str, Any]) -> None:
        self.algo = algo
        self.network = network.eval()
        self.kwargs = dict(kwargs)
        self.observation_space = observation_space_of(self.kwargs["shapes"])
        self.action_space = gym.spaces.Box(
            -1.0, 1.0, (int(self.kwargs["action_dim"]),), dtype=np.float32
        )
        self.rng = np.random.default_rng(0)
        self.ensembler: Any = None
        if algo == "act":
            from prosthesis_grasp.policies.act import TemporalEnsembler

            self.ensembler = TemporalEnsembler(
                int(self.kwargs["chunk"]), float(self.kwargs["temporal_m"])
            )
        self._last_phase = -np.inf

    @classmethod
    def build(cls, algo: str, kwargs: Mapping[str, Any]) -> OfflineModel:
        """A new (untrained) model of ``algo`` with the network's constructor ``kwargs``."""
        if algo == "bc":
            network: nn.Module = BCNetwork(**kwargs)
        elif algo == "act":
            from prosthesis_grasp.policies.act import ACTNetwork, act_kwargs

            network = ACTNetwork(**act_kwargs(kwargs))
        else:
            raise ConfigError(f"offline learner must be 'bc' or 'act'; got {algo!r}")
        return cls(algo, network, kwargs)

    def reset(self) -> None:
        """Forget the episode under way (ACT's chunks)."""
        if self.ensembler is not None:
            self.ensembler.reset()
        self._last_phase = -np.inf

    def _tensors(self, observation: Mapping[str, Any]) -> tuple[dict[str, torch.Tensor], bool]:
        """The observation's keys as float32 tensors with a batch axis, and whether it had one."""
        points = np.asarray(observation["points"])
        batched = points.ndim == len(self.kwargs["shapes"]["points"]) + 1
        obs = {}
        for key in self.observation_space.spaces:
            value = np.asarray(observation[key], dtype=np.float32)
            obs[key] = torch.as_tensor(value if batched else value[None])
        return obs, batched

    def predict(
        self,
        observation: Mapping[str, Any],
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = False,
    ) -> tuple[NDArray[np.float32], None]:
        """The action for one observation (or, for BC, a batch), clipped to [-1, 1].

        Raises:
            ConfigError: a batch of observations for ACT (its ensemble follows one episode).
        """
        obs, batched = self._tensors(observation)
        with torch.no_grad():
            if self.algo == "act":
                if batched:
                    raise ConfigError(
                        "an ACT policy acts on one observation at a time (its temporal "
                        "ensemble follows one episode); got a batch of "
                        f"{int(obs['points'].shape[0])}"
                    )
                action = self._act_step(obs, episode_start)
            else:
                mean, log_std = self.network(obs)
                if log_std is not None and not deterministic:
                    noise = self.rng.standard_normal(mean.shape).astype(np.float32)
                    mean = mean + torch.exp(log_std) * torch.as_tensor(noise)
                action = mean.numpy()
        action = np.clip(action, -1.0, 1.0).astype(np.float32)
        return (action if batched else action[0]), None

    def _act_step(self, obs: dict[str, torch.Tensor], episode_start: Any) -> NDArray[np.float32]:
        """ACT: this step's chunk into the ensemble, and the ensemble's action (1, A)."""
        phase = float(obs["task"][0, 0])
        # A new episode: the approach phase min(t / t_goal, 1) never falls within one.
        if phase < self._last_phase or (episode_start is not None and np.any(episode_start)):
            self.ensembler.reset()
        self._last_phase = phase
        chunk = self.network(obs)[0].numpy()
        return np.asarray(self.ensembler.step(chunk), dtype=np.float32)[None]

    def save(self, path: Path) -> Path:
        """Write the model to ``path`` (see the module docstring)."""
        torch.save(
            {
                "format_version": FORMAT_VERSION,
                "algo": self.algo,
                "kwargs": _plain(self.kwargs),
                "state_dict": self.network.state_dict(),
            },
            path,
        )
        return path


def _plain(value: Any) -> Any:
    """Tuples as lists, recursively (what ``torch.load(weights_only=True)`` reads back)."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def load_offline_model(path: Path) -> OfflineModel:
    """Read a model :meth:`OfflineModel.save` wrote.

    Raises:
        ModelError: not such a file, another format version, or weights that do not fit.
    """
    try:
        data = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:
        # torch.load fails in many ways on a file it did not write; each means the same here.
        raise ModelError(
            f"cannot load {str(path)!r} as an offline policy ({type(exc).__name__}: {exc}); "
            f"expected the {OFFLINE_MODEL_FILE} of `prosthesis-grasp train --config offline_*`"
        ) from exc
    if not isinstance(data, dict) or data.get("format_version") != FORMAT_VERSION:
        found = data.get("format_version") if isinstance(data, dict) else type(data).__name__
        raise ModelError(
            f"{str(path)!r} is not an offline policy of format version {FORMAT_VERSION} "
            f"(found {found!r}); retrain it with this version of the library"
        )
    try:
        model = OfflineModel.build(str(data["algo"]), data["kwargs"])
        model.network.load_state_dict(data["state_dict"])
    except (KeyError, RuntimeError, TypeError, ConfigError) as exc:
        raise ModelError(
            f"the offline policy {str(path)!r} does not fit its own network "
            f"({type(exc).__name__}: {exc})"
        ) from exc
    model.network.eval()
    return model
