"""PointNet features extractor for SB3 over the grasp env's Dict observation.

A shared per-point MLP runs on every point of the labelled cloud (x, y, z in the hand frame, m,
then the one-hot observed / imagined label), a max-pool over the valid points gives one cloud
feature; a second MLP runs on the proprioception and task vectors; the two are concatenated.
This is DexPoint's design (Qin et al., CoRL 2022: per-point MLP 3-64-256 then max-pool), widened
to 5 input channels for the label.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import gymnasium as gym
import torch
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn

from prosthesis_grasp.errors import ConfigError

__all__ = ["POINT_CHANNELS", "PointNetExtractor", "masked_max_pool"]

#: Channels of one point: x, y, z (m, hand frame), then the one-hot label (observed, imagined).
POINT_CHANNELS = 5


def masked_max_pool(features: torch.Tensor, valid: torch.Tensor) -> torch.Tensor:
    """Max over the points axis, ignoring padding.

    Args:
        features: per-point features, shape (B, N, C).
        valid: which points are real (not padding), boolean shape (B, N).

    Returns:
        shape (B, C); a cloud with no valid point pools to zeros.
    """
    masked = features.masked_fill(~valid.unsqueeze(-1), float("-inf"))
    pooled = masked.max(dim=1).values
    return torch.where(torch.isfinite(pooled), pooled, torch.zeros_like(pooled))


def _mlp(sizes: Sequence[int]) -> nn.Sequential:
    layers: list[nn.Module] = []
    for fan_in, fan_out in itertools.pairwise(sizes):
        layers += [nn.Linear(fan_in, fan_out), nn.ReLU()]
    return nn.Sequential(*layers)


def _check_widths(name: str, widths: Sequence[int]) -> tuple[int, ...]:
    values = tuple(int(w) for w in widths)
    if not values or any(w <= 0 for w in values) or len(values) != len(widths):
        raise ConfigError(
            f"{name} must be a non-empty list of positive layer widths; got {list(widths)!r}"
        )
    return values


class PointNetExtractor(BaseFeaturesExtractor):
    """Features of the fused point cloud (PointNet) concatenated with a state MLP's.

    The observation space must be a ``gymnasium.spaces.Dict`` with ``"points"`` of shape
    ``(N, 5)`` (x, y, z in the hand frame, m; one-hot label observed / imagined, ``[0, 0]`` for
    padding) and the 1-D Box keys named in ``state_keys`` (default proprio and task). Padding
    points (label sum below 0.5) are left out of the max-pool.

    Args:
        observation_space: the env's Dict observation space.
        point_hidden: widths of the shared per-point MLP (the last is the cloud feature size).
        state_hidden: widths of the MLP on the concatenated state keys.
        state_keys: Dict keys fed to the state MLP, in order.
        points_key: Dict key of the point cloud.

    Raises:
        ConfigError: the space lacks a key, has the wrong shape, or a width list is invalid.
    """

    def __init__(
        self,
        observation_space: gym.spaces.Dict,
        point_hidden: Sequence[int] = (64, 256),
        state_hidden: Sequence[int] = (64, 64),
        state_keys: Sequence[str] = ("proprio", "task"),
        points_key: str = "points",
    ) -> None:
        if not isinstance(observation_space, gym.spaces.Dict):
            raise ConfigError(
                "PointNetExtractor needs a Dict observation space with 'points' and state keys; "
                f"got {type(observation_space).__name__}"
            )
        spaces = observation_space.spaces
        needed = [points_key, *state_keys]
        missing = [key for key in needed if key not in spaces]
        if missing:
            raise ConfigError(
                f"observation space lacks key(s) {missing}; it has {sorted(spaces)}, and the "
                f"extractor needs {needed}"
            )
        point_shape = spaces[points_key].shape
        if point_shape is None or len(point_shape) != 2 or point_shape[1] != POINT_CHANNELS:
            raise ConfigError(
                f"observation {points_key!r} must have shape (N, {POINT_CHANNELS}); "
                f"got {point_shape}"
            )
        state_dim = 0
        for key in state_keys:
            shape = spaces[key].shape
            if shape is None or len(shape) != 1:
                raise ConfigError(f"observation {key!r} must be 1-D; got shape {shape}")
            state_dim += int(shape[0])
        point_widths = _check_widths("point_hidden", point_hidden)
        state_widths = _check_widths("state_hidden", state_hidden)
        super().__init__(observation_space, features_dim=point_widths[-1] + state_widths[-1])
        self.points_key = points_key
        self.state_keys = tuple(state_keys)
        self.point_mlp = _mlp((POINT_CHANNELS, *point_widths))
        self.state_mlp = _mlp((state_dim, *state_widths))

    def forward(self, observations: dict[str, torch.Tensor]) -> torch.Tensor:
        """Return features of shape (B, point_hidden[-1] + state_hidden[-1])."""
        points = observations[self.points_key]
        valid = points[..., 3:POINT_CHANNELS].sum(dim=-1) > 0.5
        cloud = masked_max_pool(self.point_mlp(points), valid)
        state = torch.cat([observations[key] for key in self.state_keys], dim=-1)
        return torch.cat([cloud, self.state_mlp(state)], dim=-1)
