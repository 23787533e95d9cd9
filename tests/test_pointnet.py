"""Tests of the PointNet features extractor (shapes, masking, permutation invariance, errors)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch

from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.policies.pointnet import PointNetExtractor, masked_max_pool

N_POINTS = 40


def _space(n: int = N_POINTS, channels: int = 5) -> gym.spaces.Dict:
    return gym.spaces.Dict(
        {
            "points": gym.spaces.Box(-np.inf, np.inf, (n, channels), np.float32),
            "proprio": gym.spaces.Box(-1, 1, (6,), np.float32),
            "task": gym.spaces.Box(-np.inf, np.inf, (7,), np.float32),
        }
    )


def _obs(rng: np.random.Generator, batch: int, n_valid: int) -> dict[str, torch.Tensor]:
    points = np.zeros((batch, N_POINTS, 5), np.float32)
    points[:, :n_valid, :3] = rng.normal(0.0, 0.05, (batch, n_valid, 3))
    labels = rng.integers(0, 2, (batch, n_valid))
    points[:, :n_valid, 3] = labels == 0
    points[:, :n_valid, 4] = labels == 1
    return {
        "points": torch.as_tensor(points),
        "proprio": torch.as_tensor(rng.uniform(-1, 1, (batch, 6)).astype(np.float32)),
        "task": torch.as_tensor(rng.normal(size=(batch, 7)).astype(np.float32)),
    }


@pytest.fixture
def extractor() -> PointNetExtractor:
    torch.manual_seed(0)
    return PointNetExtractor(_space(), point_hidden=(16, 32), state_hidden=(8, 12))


def test_features_dim_and_shape(extractor: PointNetExtractor) -> None:
    obs = _obs(np.random.default_rng(0), batch=3, n_valid=30)
    with torch.no_grad():
        out = extractor(obs)
    assert extractor.features_dim == 32 + 12
    assert out.shape == (3, 44)
    default = PointNetExtractor(_space())
    # DexPoint's per-point MLP ends at 256; the state MLP at 64.
    assert default.features_dim == 256 + 64


def test_padding_points_are_ignored(extractor: PointNetExtractor) -> None:
    obs = _obs(np.random.default_rng(1), batch=2, n_valid=25)
    with torch.no_grad():
        before = extractor(obs)
        # Padding ([0, 0] label) with large coordinates would win a plain max-pool.
        obs["points"][:, 25:, :3] = 50.0
        after = extractor(obs)
    assert torch.equal(before, after)


def test_cloud_feature_is_permutation_invariant(extractor: PointNetExtractor) -> None:
    obs = _obs(np.random.default_rng(2), batch=2, n_valid=N_POINTS)
    perm = torch.as_tensor(np.random.default_rng(3).permutation(N_POINTS))
    shuffled = dict(obs, points=obs["points"][:, perm])
    with torch.no_grad():
        assert torch.allclose(extractor(obs), extractor(shuffled), atol=1e-6)


def test_state_inputs_change_features(extractor: PointNetExtractor) -> None:
    obs = _obs(np.random.default_rng(4), batch=1, n_valid=20)
    with torch.no_grad():
        base = extractor(obs)
        changed = extractor(dict(obs, proprio=obs["proprio"] * -1.0))
    # Cloud part identical, state part differs.
    assert torch.equal(base[:, :32], changed[:, :32])
    assert not torch.equal(base[:, 32:], changed[:, 32:])


def test_masked_max_pool_matches_numpy() -> None:
    rng = np.random.default_rng(5)
    features = rng.normal(size=(4, 10, 3)).astype(np.float32)
    valid = rng.random((4, 10)) > 0.4
    valid[3] = False  # an empty cloud
    pooled = masked_max_pool(torch.as_tensor(features), torch.as_tensor(valid)).numpy()
    for b in range(3):
        if valid[b].any():
            np.testing.assert_array_equal(pooled[b], features[b][valid[b]].max(axis=0))
    np.testing.assert_array_equal(pooled[3], np.zeros(3, np.float32))


def test_gradients_reach_both_branches(extractor: PointNetExtractor) -> None:
    obs = _obs(np.random.default_rng(6), batch=4, n_valid=30)
    extractor(obs).sum().backward()
    assert extractor.point_mlp[0].weight.grad is not None
    assert extractor.state_mlp[0].weight.grad is not None
    assert float(extractor.point_mlp[0].weight.grad.abs().sum()) > 0.0


def test_rejects_box_space() -> None:
    with pytest.raises(ConfigError, match=r"needs a Dict observation space.*got Box"):
        PointNetExtractor(gym.spaces.Box(-1, 1, (5,)))


def test_rejects_missing_key() -> None:
    space = gym.spaces.Dict({"points": gym.spaces.Box(-1, 1, (8, 5))})
    with pytest.raises(ConfigError, match=r"lacks key\(s\) \['proprio', 'task'\]"):
        PointNetExtractor(space)


def test_rejects_wrong_point_channels() -> None:
    with pytest.raises(ConfigError, match=r"'points' must have shape \(N, 5\); got \(40, 3\)"):
        PointNetExtractor(_space(channels=3))


def test_rejects_bad_widths() -> None:
    with pytest.raises(ConfigError, match=r"point_hidden must be a non-empty list .* got \[\]"):
        PointNetExtractor(_space(), point_hidden=())
    with pytest.raises(ConfigError, match=r"state_hidden .* got \[64, -1\]"):
        PointNetExtractor(_space(), state_hidden=(64, -1))
