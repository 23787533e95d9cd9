"""Bench: the warm start's imitation fit on one torch thread against all the cores.

The distillation's fits (``configs/student.yaml``: PointNet on 256 + 64 points, minibatches of
256, the imitation's own Adam) run while every env waits for its next action, so the cores the
envs' processes hold during the rollouts are free; ``warm_start_threads`` gives the fits that
many torch threads. This bench times the same fit steps on one thread and on ``--threads``
(default: every core), taking turns round after round on the same minibatch, and prints each
median and their ratio. The student's 48,000 labels make about 4,200 such steps (10 epochs per
fit, three fits).

Run: ``.venv/bin/python bench/warmstart.py [--steps 10] [--rounds 5] [--threads N]``
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces

from prosthesis_grasp.policies.pointnet import PointNetExtractor

#: The student config's cloud and network (configs/student.yaml).
N_POINTS, POINT_HIDDEN, STATE_HIDDEN, NET = 256 + 64, [64, 128], [64, 64], [256, 128]
BATCH = 256


def _model() -> Any:
    from stable_baselines3.common.policies import MultiInputActorCriticPolicy

    space = spaces.Dict(
        {
            "points": spaces.Box(-np.inf, np.inf, (N_POINTS, 5), np.float32),
            "proprio": spaces.Box(-1.0, 1.0, (6,), np.float32),
            "task": spaces.Box(-np.inf, np.inf, (7,), np.float32),
        }
    )
    policy = MultiInputActorCriticPolicy(
        space,
        spaces.Box(-1.0, 1.0, (3,), np.float32),
        lambda _: 1e-3,
        net_arch={"pi": NET, "vf": NET},
        features_extractor_class=PointNetExtractor,
        features_extractor_kwargs={"point_hidden": POINT_HIDDEN, "state_hidden": STATE_HIDDEN},
    )
    rng = np.random.default_rng(0)
    points = rng.normal(0.0, 0.05, (BATCH, N_POINTS, 5)).astype(np.float32)
    points[..., 3:] = 0.0
    points[:, :256, 3] = 1.0  # observed
    points[:, 256:, 4] = 1.0  # imagined
    obs = {
        "points": th.as_tensor(points),
        "proprio": th.as_tensor(rng.uniform(-1, 1, (BATCH, 6)).astype(np.float32)),
        "task": th.as_tensor(rng.uniform(-1, 1, (BATCH, 7)).astype(np.float32)),
    }
    target = th.as_tensor(rng.uniform(-1, 1, (BATCH, 3)).astype(np.float32))
    return policy, obs, target


def _time_steps(policy: Any, obs: dict[str, th.Tensor], target: th.Tensor, steps: int) -> float:
    optimizer = th.optim.Adam(policy.parameters(), lr=1e-3)
    start = time.perf_counter()
    for _ in range(steps):
        mean = policy.get_distribution(obs).distribution.mean
        loss = th.mean((mean - target) ** 2)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
    return (time.perf_counter() - start) / steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=10, help="fit steps per round and setting")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    policy, obs, target = _model()
    settings = (1, args.threads)
    times: dict[int, list[float]] = {n: [] for n in settings}
    th.set_num_threads(1)
    _time_steps(policy, obs, target, 2)  # warm-up
    for _ in range(args.rounds):
        for n in settings:
            th.set_num_threads(n)
            times[n].append(_time_steps(policy, obs, target, args.steps))
    print(f"fit step, minibatch {BATCH}, {N_POINTS} points ({args.rounds} rounds x {args.steps}):")
    print("| torch threads | s per step (median) |")
    print("|---|---|")
    for n in settings:
        print(f"| {n} | {statistics.median(times[n]):.3f} |")
    one, many = (statistics.median(times[n]) for n in settings)
    print(f"fit speed-up {args.threads} threads / 1 thread: {one / many:.2f}x")


if __name__ == "__main__":
    main()
