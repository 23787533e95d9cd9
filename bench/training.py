"""Bench: the privileged teacher's env against the rendering env, and PPO's training throughput.

The teacher-student pipeline trains its teacher on the privileged observation
(``observation="privileged"``: the simulator's state, nothing rendered) because it is cheaper
to step than the camera observation (a depth render, the fused cloud and the object's view
each step). This bench steps both envs, one core, on the same seen objects (each env compiles
and warms every object's scenes before the timing) with the close-at-goal baseline (episodes of
grasps, lifts and holds, the work a teacher's rollouts do), restarting episodes as they end.
The two take turns, round after round, and each figure is the median over the rounds, so a load
change on the machine falls on both alike.

Printed: steps/s of each, and the teacher's against the rendering env's (target >= 3).

With ``--train-steps N`` (> 0), then: PPO trains the teacher config (``configs/teacher.yaml``,
its ``n_envs`` environments in subprocesses, one object per env as above) for N steps, and its
steps/s over the learning (``train.json``: rollouts and updates, not the set-up) is printed
against ``n_envs`` x the single privileged env's steps/s measured above (target >= 0.7: the
learner's updates and the processes' traffic cost at most 30 %).

Run: ``MUJOCO_GL=egl .venv/bin/python bench/training.py [--steps 400] [--rounds 5]
[--train-steps 8192]``
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np

import prosthesis_grasp as pg
from prosthesis_grasp.policies.baselines import CloseAtGoalBaseline

#: Seen objects of every shape family the rollouts meet.
OBJECTS = ("can_00", "ball_00", "box_00", "mug_00", "bottle_01", "bowl_00")
#: Observation kinds compared, the baseline first.
KINDS = ("camera", "privileged")
#: The teacher's speed-up the pipeline is sized for (issue target).
TARGET = 3.0
#: Training steps/s against n_envs x one env's: the share PPO's updates and IPC may take.
TRAIN_TARGET = 0.7


class _Stepper:
    """One env and its scripted agent, stepping on from where the last round stopped."""

    def __init__(self, kind: str, seed: int) -> None:
        self.env: Any = pg.make_env("mia_grasp", objects=list(OBJECTS), observation=kind)
        self.agent = CloseAtGoalBaseline(self.env)
        self.seed = seed
        self.obs, _ = self.env.reset(seed=self.seed)

    def warm(self) -> None:
        """Compile every object at every scale (the steady state of a long run)."""
        base = self.env.unwrapped
        for name in OBJECTS:
            for scale in base.randomization.scales:
                self.obs, _ = self.env.reset(
                    seed=self.seed, options={"object": name, "scale": scale}
                )
                for _ in range(3):
                    self.step()

    def step(self) -> None:
        action, _ = self.agent.predict(self.obs)
        self.obs, _, terminated, truncated, _ = self.env.step(action)
        if terminated or truncated:
            self.seed += 1
            self.obs, _ = self.env.reset(seed=self.seed)

    def steps_per_second(self, steps: int) -> float:
        start = time.perf_counter()
        for _ in range(steps):
            self.step()
        return steps / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=400, help="steps per env per round")
    parser.add_argument("--rounds", type=int, default=5, help="rounds (the envs take turns)")
    parser.add_argument(
        "--train-steps", type=int, default=0, help="PPO steps on the teacher config (0: none)"
    )
    args = parser.parse_args()
    load_before = os.getloadavg()[0]
    steppers = {kind: _Stepper(kind, seed=0) for kind in KINDS}
    for stepper in steppers.values():
        stepper.warm()
    rates: dict[str, list[float]] = {kind: [] for kind in KINDS}
    for _ in range(args.rounds):
        for kind, stepper in steppers.items():
            rates[kind].append(stepper.steps_per_second(args.steps))
    for stepper in steppers.values():
        stepper.env.close()
    medians = {kind: float(np.median(values)) for kind, values in rates.items()}
    print(f"objects: {', '.join(OBJECTS)}; {args.rounds} rounds of {args.steps} steps each")
    print("| env | steps/s (median) | rounds |")
    print("|---|---|---|")
    for kind in KINDS:
        spread = ", ".join(f"{r:.0f}" for r in rates[kind])
        print(f"| {kind} | {medians[kind]:.0f} | {spread} |")
    ratio = medians["privileged"] / medians["camera"]
    verdict = "met" if ratio >= TARGET else "not met"
    print(f"teacher / rendering env: {ratio:.2f}x (target >= {TARGET:.0f}x: {verdict})")
    if args.train_steps > 0:
        _training_throughput(args.train_steps, medians["privileged"])
    print(f"load average: {load_before:.2f} before, {os.getloadavg()[0]:.2f} after")


def _training_throughput(steps: int, single_env: float) -> None:
    from prosthesis_grasp.training.config import load_config
    from prosthesis_grasp.training.train import train

    config = load_config("teacher")
    config = config.replace(
        env_kwargs={**config.env_kwargs, "objects": list(OBJECTS)},
        eval_episodes=0,
        checkpoint_freq=10 * steps,
    )
    with tempfile.TemporaryDirectory() as folder:
        run = Path(folder) / "teacher"
        train(config, steps, seed=0, out=run)
        figures = json.loads((run / "train.json").read_text())
    rate = float(figures["steps_per_s_this_call"])
    ideal = config.n_envs * single_env
    ratio = rate / ideal
    verdict = "met" if ratio >= TRAIN_TARGET else "not met"
    print(
        f"PPO on the teacher config, {config.n_envs} {config.vec_env} envs, "
        f"{figures['timesteps']} steps: {rate:.0f} steps/s"
    )
    print(
        f"training / ({config.n_envs} x single env {single_env:.0f} steps/s): {ratio:.2f} "
        f"(target >= {TRAIN_TARGET}: {verdict})"
    )


if __name__ == "__main__":
    main()
