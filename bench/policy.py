"""Policy inference latency on one CPU core (torch threads 1): median and p99 per observation.

Measures, on the grasp env's observation spaces (608 points x 5 channels, proprio 6, task 7):
the PointNet extractor alone, the full PPO policy's ``predict`` (deterministic), the loaded
policy's ``predict`` with VecNormalize observation normalisation, and, as the baseline measured in
the same process, an SB3 MLP policy on proprio + task only. Prints ratios against that baseline.

    MUJOCO_GL=egl .venv/bin/python bench/policy.py [--repeats 2000] [--points 608]

Target: p99 under 5 ms for the loaded policy, a quarter of the 20 ms step of the 50 Hz bridge loop.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch


def _spaces(n_points: int) -> tuple[gym.spaces.Dict, gym.spaces.Box]:
    obs = gym.spaces.Dict(
        {
            "points": gym.spaces.Box(-np.inf, np.inf, (n_points, 5), np.float32),
            "proprio": gym.spaces.Box(-1, 1, (6,), np.float32),
            "task": gym.spaces.Box(-np.inf, np.inf, (7,), np.float32),
        }
    )
    return obs, gym.spaces.Box(-1, 1, (3,), np.float32)


class _SpaceEnv(gym.Env):
    """An env that only carries spaces (SB3 needs one to build a model); never stepped."""

    def __init__(self, observation_space: gym.Space, action_space: gym.Space) -> None:
        self.observation_space = observation_space
        self.action_space = action_space

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple:
        super().reset(seed=seed)
        return self.observation_space.sample(), {}

    def step(self, action: np.ndarray) -> tuple:
        return self.observation_space.sample(), 0.0, True, False, {}


def _time(fn: Callable[[], object], repeats: int) -> np.ndarray:
    for _ in range(min(50, repeats)):
        fn()
    out = np.empty(repeats)
    for i in range(repeats):
        start = time.perf_counter()
        fn()
        out[i] = time.perf_counter() - start
    return out * 1e3


def main() -> None:
    """Print median and p99 latency (ms) of each variant and the ratios to the MLP baseline."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=2000)
    parser.add_argument("--points", type=int, default=608)
    args = parser.parse_args()
    torch.set_num_threads(1)

    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from prosthesis_grasp.envs import CONTRACT_FILE, ObservationContract
    from prosthesis_grasp.hands import get_hand
    from prosthesis_grasp.policies.loading import load_policy
    from prosthesis_grasp.training.config import load_config
    from prosthesis_grasp.training.train import build_model

    obs_space, act_space = _spaces(args.points)
    config = load_config("mia_grasp", overrides={"n_envs": 1, "n_steps": 64, "batch_size": 64})
    n_imagined = int(config.env_kwargs.get("n_imagined", 64))
    n_observed = args.points - n_imagined
    rng = np.random.default_rng(0)
    # The contract's layout: observed rows ([1, 0]) first, then imagined ones ([0, 1]).
    labels = np.eye(2)[(np.arange(args.points) >= n_observed).astype(int)]
    obs = {
        "points": np.concatenate([rng.normal(0, 0.05, (args.points, 3)), labels], axis=1).astype(
            np.float32
        ),
        "proprio": rng.uniform(-1, 1, 6).astype(np.float32),
        "task": rng.normal(size=7).astype(np.float32),
    }
    venv = VecNormalize(
        DummyVecEnv([lambda: _SpaceEnv(obs_space, act_space)]),
        norm_obs_keys=list(config.norm_obs_keys),
    )
    model = build_model(config, venv, seed=0, tensorboard_log=None)
    with tempfile.TemporaryDirectory() as folder:
        model.save(Path(folder) / "model.zip")
        venv.save(str(Path(folder) / "vecnormalize.pkl"))
        import yaml

        (Path(folder) / "config.yaml").write_text(
            yaml.safe_dump({config.env_id: config.to_dict()}), encoding="utf-8"
        )
        # The observation contract of this model's cloud: the config's imagined points, the
        # rest observed (the config itself names the shipped 256 + 64).
        ObservationContract.for_env(
            get_hand("mia_right"),
            n_observed,
            n_imagined,
            float(config.env_kwargs.get("control_hz", 20.0)),
        ).save(Path(folder) / CONTRACT_FILE)
        loaded = load_policy(folder)

    state_space = gym.spaces.Dict({"proprio": obs_space["proprio"], "task": obs_space["task"]})
    mlp = PPO(
        "MultiInputPolicy",
        DummyVecEnv([lambda: _SpaceEnv(state_space, act_space)]),
        policy_kwargs={"net_arch": {"pi": [256, 128], "vf": [256, 128]}},
        device="cpu",
        n_steps=64,
        batch_size=64,
    )
    state_obs = {"proprio": obs["proprio"], "task": obs["task"]}
    extractor = model.policy.features_extractor
    tensors = {k: torch.as_tensor(v)[None] for k, v in obs.items()}

    def run_extractor() -> None:
        with torch.no_grad():
            extractor(tensors)

    variants = {
        "MLP policy on proprio+task (baseline)": lambda: mlp.predict(state_obs, deterministic=True),
        "PointNet extractor forward": run_extractor,
        "PPO PointNet policy predict": lambda: model.predict(obs, deterministic=True),
        "loaded policy predict (+VecNormalize)": lambda: loaded.predict(obs, deterministic=True),
    }
    params = sum(p.numel() for p in model.policy.parameters())
    print(f"points {args.points}, repeats {args.repeats}, torch threads 1, policy params {params}")
    print(f"{'variant':40s} {'median ms':>10s} {'p99 ms':>8s} {'x baseline (median)':>20s}")
    base = None
    for name, fn in variants.items():
        ms = _time(fn, args.repeats)
        median, p99 = float(np.median(ms)), float(np.percentile(ms, 99))
        base = median if base is None else base
        print(f"{name:40s} {median:10.3f} {p99:8.3f} {median / base:20.2f}")


if __name__ == "__main__":
    main()
