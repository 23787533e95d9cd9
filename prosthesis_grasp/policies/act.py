"""ACT-style action chunking (Zhao et al., RSS 2023, "Learning Fine-Grained Bimanual
Manipulation with Low-Cost Hardware"; seed 003 of this project).

:class:`ACTNetwork` predicts the next ``chunk`` actions from one observation: three tokens (the
PointNet feature of the fused cloud, a proprioception feature, the task vector), each projected
to ``d_model`` with a learned position embedding, go through a transformer encoder; ``chunk``
learned query tokens attend to them through a transformer decoder, and a linear head gives one
action per query. It is fitted with an L1 loss on the demonstrated chunk (steps past an
episode's end masked out, as ACT pads them).

ACT's CVAE (a style variable inferred from the demonstrated chunk at training time, zero at
run time) is left out: it models several ways of doing the same task (human teleoperators'),
while a scripted demonstrator gives one action per observation, so the latent would carry
nothing. At run time the policy predicts a chunk at every step and acts on the temporal
ensemble of all chunks covering the step (:class:`TemporalEnsembler`).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import torch
from numpy.typing import ArrayLike, NDArray
from torch import nn

from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.policies.bc import STATE_KEYS, StateNormalizer, observation_space_of
from prosthesis_grasp.policies.pointnet import PointNetExtractor

__all__ = ["ACTNetwork", "TemporalEnsembler", "act_kwargs", "chunk_targets", "ensemble_weights"]

#: Observation tokens: the cloud's PointNet feature, the proprioception's feature, the task.
_TOKENS = 3


def ensemble_weights(count: int, m: float) -> NDArray[np.float64]:
    """ACT's temporal-ensemble weights ``w_i = exp(-m i)`` of ``count`` predictions of one
    step, ``i = 0`` the oldest (ACT's convention: ``m > 0`` favours older predictions, which
    keeps the action smooth; ``m = 0`` is the plain mean)."""
    return np.exp(-float(m) * np.arange(count))


class TemporalEnsembler:
    """The per-episode state of ACT's temporal ensembling.

    At each step the policy adds the chunk it predicted (``chunk`` actions: this step's and the
    next ones'); the action is the ``ensemble_weights``-weighted mean of this step's entries of
    the last ``chunk`` predictions (those made ``chunk - 1`` steps ago up to now).

    Args:
        chunk: actions per prediction (k).
        m: the weights' decay (``w_i = exp(-m i)``), >= 0.

    Raises:
        ConfigError: ``chunk`` below 1 or ``m`` negative.
    """

    def __init__(self, chunk: int, m: float) -> None:
        if chunk < 1:
            raise ConfigError(f"chunk must be a positive integer; got {chunk!r}")
        if not m >= 0.0:
            raise ConfigError(f"temporal_m must be a number >= 0; got {m!r}")
        self.chunk = int(chunk)
        self.m = float(m)
        self._chunks: deque[NDArray[np.float64]] = deque(maxlen=self.chunk)

    def reset(self) -> None:
        """Forget the predictions (a new episode)."""
        self._chunks.clear()

    def step(self, chunk: ArrayLike) -> NDArray[np.float64]:
        """Add this step's prediction ``(chunk, A)`` and return this step's action ``(A,)``.

        Raises:
            ConfigError: a prediction of another length than ``chunk``.
        """
        actions = np.asarray(chunk, dtype=np.float64)
        if actions.ndim != 2 or actions.shape[0] != self.chunk:
            raise ConfigError(
                f"a prediction is ({self.chunk}, n_actions) actions; got shape {actions.shape}"
            )
        self._chunks.append(actions)
        # The prediction made j steps ago holds this step's action at index j; the oldest first.
        n = len(self._chunks)
        entries = np.stack([c[n - 1 - i] for i, c in enumerate(self._chunks)])
        weights = ensemble_weights(n, self.m)
        return np.asarray((weights[:, None] * entries).sum(axis=0) / weights.sum())


class ACTNetwork(nn.Module):
    """Observation tokens -> transformer encoder-decoder -> ``chunk`` actions.

    Args:
        shapes: the observation's shapes (``points`` ``(N, 5)``, ``proprio``, ``task``).
        action_dim: the action's length.
        chunk: actions predicted per observation (k).
        point_hidden: widths of PointNet's per-point MLP.
        state_hidden: widths of the proprioception MLP.
        d_model: the tokens' width.
        heads: attention heads (dividing ``d_model``).
        layers: encoder layers, and as many decoder layers.
        feedforward: the transformer's feed-forward width.
        dropout: the transformer's dropout.

    Raises:
        ConfigError: ``heads`` does not divide ``d_model``.
    """

    def __init__(
        self,
        shapes: Mapping[str, Sequence[int]],
        action_dim: int,
        chunk: int,
        point_hidden: Sequence[int],
        state_hidden: Sequence[int],
        d_model: int,
        heads: int,
        layers: int,
        feedforward: int,
        dropout: float,
    ) -> None:
        super().__init__()
        if d_model % heads:
            raise ConfigError(f"heads ({heads}) must divide d_model ({d_model})")
        space = observation_space_of(shapes)
        self.normalizer = StateNormalizer({k: int(shapes[k][0]) for k in STATE_KEYS})
        # The extractor's state MLP on proprioception alone: its two feature blocks are the
        # cloud token and the proprioception token.
        self.extractor = PointNetExtractor(
            space, point_hidden, state_hidden, state_keys=("proprio",)
        )
        self.cloud_dim = int(point_hidden[-1])
        self.chunk = int(chunk)
        self.cloud_token = nn.Linear(self.cloud_dim, d_model)
        self.proprio_token = nn.Linear(int(state_hidden[-1]), d_model)
        self.task_token = nn.Linear(int(shapes["task"][0]), d_model)
        self.positions = nn.Parameter(torch.zeros(1, _TOKENS, d_model))
        self.queries = nn.Parameter(torch.zeros(1, self.chunk, d_model))
        nn.init.normal_(self.positions, std=0.02)
        nn.init.normal_(self.queries, std=0.02)
        self.transformer = nn.Transformer(
            d_model=d_model,
            nhead=heads,
            num_encoder_layers=layers,
            num_decoder_layers=layers,
            dim_feedforward=feedforward,
            dropout=dropout,
            batch_first=True,
        )
        self.head = nn.Linear(d_model, int(action_dim))

    def forward(self, obs: Mapping[str, torch.Tensor]) -> torch.Tensor:
        """The chunk of actions, shape ``(B, chunk, A)``."""
        normalised = self.normalizer(obs)
        features = self.extractor(normalised)
        tokens = torch.stack(
            [
                self.cloud_token(features[:, : self.cloud_dim]),
                self.proprio_token(features[:, self.cloud_dim :]),
                self.task_token(normalised["task"]),
            ],
            dim=1,
        )
        queries = self.queries.expand(tokens.shape[0], -1, -1)
        decoded = self.transformer(tokens + self.positions, queries)
        out: torch.Tensor = self.head(decoded)
        return out


def chunk_targets(actions: NDArray[Any], chunk: int) -> tuple[NDArray[np.float32], NDArray[Any]]:
    """Each step's demonstrated chunk and its mask: ``(T, chunk, A)`` actions ``t .. t+chunk-1``
    (zeros past the episode's end) and ``(T, chunk)`` booleans, true where an action exists."""
    steps, dim = actions.shape
    padded = np.concatenate([actions, np.zeros((chunk, dim), dtype=actions.dtype)])
    index = np.arange(steps)[:, None] + np.arange(chunk)[None, :]
    return padded[index].astype(np.float32), index < steps


def act_kwargs(values: Mapping[str, Any]) -> dict[str, Any]:
    """The constructor arguments of :class:`ACTNetwork` among ``values`` (which may hold the
    ensemble's ``temporal_m`` too)."""
    return {k: v for k, v in values.items() if k != "temporal_m"}
