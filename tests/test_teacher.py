"""The privileged teacher's config: a short PPO run on the privileged env completes, writes its
run directory (without an observation contract: no real hand provides the state), loads and
evaluates; a PointNet on an observation without a cloud is refused."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.policies.loading import load_policy
from prosthesis_grasp.training.config import load_config
from prosthesis_grasp.training.evaluation import evaluate
from prosthesis_grasp.training.train import train

#: The shipped teacher config cut to a run of seconds: one env in this process, one object, one
#: 64-step update, a small network.
TINY = {
    "n_envs": 1,
    "vec_env": "dummy",
    "n_steps": 64,
    "batch_size": 32,
    "n_epochs": 1,
    "checkpoint_freq": 64,
    "eval_episodes": 0,
    "net_arch_pi": [16],
    "net_arch_vf": [16],
}


def _config(**changes: object):
    config = load_config("teacher")
    kwargs = {**config.env_kwargs, "objects": ["can_00"], "approach": "v2"}
    return config.replace(env_kwargs=kwargs, **{**TINY, **changes})


def test_a_short_teacher_run_writes_a_run_that_loads_and_evaluates(tmp_path: Path) -> None:
    run = tmp_path / "teacher"
    train(_config(), 64, seed=0, out=run)
    for name in ("config.yaml", "args.json", "git.json", "model.zip", "train.json"):
        assert (run / name).is_file(), name
    assert not (run / "contract.json").exists()
    loaded = load_policy(run)
    space = loaded.model.observation_space
    assert set(space.spaces) == {"privileged", "proprio", "task"}
    result = evaluate(tmp_path / "eval", policy=run, episodes=2, workers=1, objects=["can_00"])
    assert len(result.records) == 2
    assert all(np.isnan(r.visible_fraction) for r in result.records)  # nothing rendered


def test_pointnet_on_the_privileged_observation_is_refused() -> None:
    with pytest.raises(
        ConfigError,
        match=re.escape("extractor 'pointnet' reads the fused cloud, which observation="),
    ):
        _config(extractor="pointnet")
