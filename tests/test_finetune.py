"""Fine-tuning stages: a run starts from another run's checkpoint (weights and statistics, a
shared extractor copied to both of separate ones), the critic warm-up holds the actor for the
updates it covers, frozen statistics stay put, and bad combinations are refused."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import torch as th
from stable_baselines3 import PPO

from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.policies.loading import load_policy
from prosthesis_grasp.training.config import load_config
from prosthesis_grasp.training.finetune import CRITIC_PREFIXES
from prosthesis_grasp.training.train import train

#: The point-cloud config cut to seconds: one env in this process, one object, a small cloud
#: and network, a 64-step rollout.
TINY = {
    "n_envs": 1,
    "vec_env": "dummy",
    "env_variants": [],
    "n_steps": 64,
    "batch_size": 32,
    "n_epochs": 2,
    "learning_rate": 1e-3,
    "checkpoint_freq": 64,
    "eval_episodes": 0,
    "net_arch_pi": [16],
    "net_arch_vf": [16],
    "point_hidden": [8, 16],
    "state_hidden": [8],
    "warm_start_baseline": None,
}


def _config(**changes: object):
    config = load_config("mia_grasp")
    kwargs = {
        **config.env_kwargs,
        "objects": ["can_00"],
        "approach": "v2",
        "n_points": 32,
        "n_imagined": 16,
    }
    return config.replace(env_kwargs=kwargs, **{**TINY, **changes})


@pytest.fixture(scope="module")
def source(tmp_path_factory: pytest.TempPathFactory) -> Path:
    run = tmp_path_factory.mktemp("finetune") / "source"
    train(_config(), 128, seed=1, out=run)
    return run


def _actor(state: dict[str, th.Tensor]) -> dict[str, th.Tensor]:
    return {k: v for k, v in state.items() if not k.startswith(CRITIC_PREFIXES)}


def _critic(state: dict[str, th.Tensor]) -> dict[str, th.Tensor]:
    return {k: v for k, v in state.items() if k.startswith(CRITIC_PREFIXES)}


@pytest.mark.slow
def test_a_run_starts_from_a_checkpoint_and_its_critic_warmup_holds_the_actor(
    source: Path, tmp_path: Path
) -> None:
    run = tmp_path / "next"
    config = _config(
        init_from=str(source),
        share_extractor=False,
        critic_warmup_steps=100,
        freeze_normalization=True,
    )
    train(config, 192, seed=2, out=run)
    start = load_policy(source)
    given = start.model.policy.state_dict()
    at = {
        steps: PPO.load(run / "checkpoints" / f"rl_model_{steps}_steps.zip", device="cpu")
        for steps in (0, 128)
    }
    first = at[0].policy.state_dict()
    # Checkpoint 0 is the source: its shared extractor in both of the run's own extractors.
    for name, value in first.items():
        shared = re.sub(r"^(pi|vf)_features_extractor\.", "features_extractor.", name)
        assert th.equal(value, given[shared]), name
    assert any(k.startswith("vf_features_extractor.") for k in first)
    # The first update (the rollout ending at step 64 < 100) trained the critic alone; the
    # checkpoint at step 128 is written before the second update.
    after_one = at[128].policy.state_dict()
    assert all(th.equal(v, after_one[k]) for k, v in _actor(first).items())
    assert not all(th.equal(v, after_one[k]) for k, v in _critic(first).items())
    final = load_policy(run).model.policy.state_dict()
    assert not all(th.equal(v, final[k]) for k, v in _actor(after_one).items())
    # Frozen statistics: the source's, through the whole run.
    for key, rms in start.normalizer.obs_rms.items():
        end = load_policy(run).normalizer.obs_rms[key]
        assert th.equal(th.as_tensor(end.mean), th.as_tensor(rms.mean)), key
        assert end.count == rms.count


def test_init_from_refuses_another_network(source: Path, tmp_path: Path) -> None:
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "init_from: the checkpoint's 'mlp_extractor.policy_net.0.weight' has shape"
        ),
    ):
        train(_config(init_from=str(source), net_arch_pi=[32]), 64, seed=0, out=tmp_path / "r")
    assert not (tmp_path / "r").exists()  # a run that never started leaves nothing


def test_init_from_and_a_warm_start_are_refused_together() -> None:
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "init_from ('runs/x') starts from a trained policy, a warm start fits a new one "
            "('close_at_goal'): set one of them to null"
        ),
    ):
        _config(init_from="runs/x", warm_start_baseline="close_at_goal", warm_start_steps=64)
