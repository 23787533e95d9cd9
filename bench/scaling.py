"""Bench: env throughput on Ray actors against one process and SubprocVecEnv, in one run.

Every layout steps the training env (``mia_grasp``'s env id and settings, on six seen objects
whose scenes each env compiles before the timing: the steady state of a long run, not its first
visit to each object) with the same seeded random actions, auto-resetting as PPO's rollouts
do; the layouts take turns, round after round,
and each figure is the median over the rounds, so a load change on the machine falls on all of
them alike:

- ``single``: one env in this process (``DummyVecEnv``): the env step ``t_env`` every ratio uses;
- ``dummy xK``: K envs in this process (the same work as one Ray worker's K envs, without Ray);
- ``subproc xN``: SubprocVecEnv, one env per process;
- ``ray NxK``: :class:`~prosthesis_grasp.training.cluster.RayVecEnv`, N actors of K envs each.

Each env is wrapped in :class:`StepTimer`, which times ``env.step`` where the env runs (the
driver, a subprocess or a Ray actor), so that an env stepping slower in a worker than in the
driver shows apart from the layout's hand-off and lockstep wait.

Printed: env steps/s per layout; the env step timed inside the worker; scaling efficiency =
throughput / (envs' worth of single processes, capped at the cores) against the target >= 0.85
at 2 workers; per-step overhead =
(wall per vec step / envs per worker) - t_env, as a fraction of t_env, Ray against SubprocVecEnv
(target: Ray's <= SubprocVecEnv's + 10 % of an env step); the raw round trip of an empty Ray
actor call and of one observation's payload; the bytes of one observation; the driver's CPU per
actor call; and a projection to 64 workers built from those measured figures (from the
one-worker layouts, whose worker has a core to itself as on a cluster: a worker's vec step takes
K t_env + the round trip; the driver serves N workers one after the other, so a vec step takes at
least N times its CPU per actor call). The load average before and after is printed: the
figures only mean what they say on a quiet machine.

Run: ``MUJOCO_GL=egl .venv/bin/python bench/scaling.py [--steps 300] [--rounds 3] [--k 4]``
"""

from __future__ import annotations

import argparse
import os
import pickle
import time
from collections.abc import Callable
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

from prosthesis_grasp.training.cluster import RayVecEnv, ray_cluster
from prosthesis_grasp.training.config import load_config
from prosthesis_grasp.training.report import markdown_table
from prosthesis_grasp.training.vec import env_factories

TARGET_EFFICIENCY = 0.85  # issue: at 2 workers on 2 cores against 2 x the single process
TARGET_OVERHEAD = 0.10  # issue: Ray's per-step overhead, fraction of an env step, vs Subproc's
PROJECTED_WORKERS = (1, 2, 8, 16, 32, 64)
#: Seen objects of six categories the envs sample from, their scenes compiled before timing.
WARM_OBJECTS = ("can_01", "box_05", "mug_00", "bottle_01", "bowl_02", "cylinder_02")


class StepTimer(gym.Wrapper):
    """Times the wrapped env's ``step`` in the process that runs it."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.busy_s, self.steps = 0.0, 0

    def step(self, action: Any) -> Any:
        start = time.perf_counter()
        out = self.env.step(action)
        self.busy_s += time.perf_counter() - start
        self.steps += 1
        return out

    def take_step_time(self) -> tuple[float, int]:
        """Seconds spent in ``step`` and steps since the last call; both restart at 0."""
        taken = (self.busy_s, self.steps)
        self.busy_s, self.steps = 0.0, 0
        return taken


class Layout:
    """One vectorised env and how many envs each of its workers steps."""

    def __init__(self, name: str, venv: Any, workers: int, per_worker: int) -> None:
        self.name, self.venv, self.workers, self.per_worker = name, venv, workers, per_worker
        self.n_envs = workers * per_worker
        self.rng = np.random.default_rng(0)
        self.step_s: list[float] = []  # wall per vec step, one entry per round
        self.driver_cpu_s: list[float] = []  # driver CPU per vec step
        self.inside_s: list[float] = []  # env.step timed where the env runs, per env step
        # The first reset on each (object, scale) compiles its scene and reads its grasp
        # candidates (0.1-0.4 s), which a long run pays once per object, scale and env; warm
        # every scale the env draws from, so that the rounds time the steady state (a lockstep
        # vector otherwise waits for whichever env is compiling; warming one scale per object
        # left two thirds of the scenes to the rounds: 2 subprocesses measured 0.61-0.63 of two
        # single ones against 0.76-0.85 with every scale warm).
        (scales,) = {tuple(r.scales) for r in venv.get_attr("randomization")}
        for name in WARM_OBJECTS:
            for scale in scales:
                venv.env_method("reset", options={"object": name, "scale": scale})
        venv.seed(0)
        venv.reset()

    def run(self, steps: int) -> None:
        shape = (self.n_envs, *self.venv.action_space.shape)
        actions = self.rng.uniform(-1.0, 1.0, (steps, *shape)).astype(np.float32)
        for a in actions[:5]:  # warm: first renders, caches
            self.venv.step(a)
        self.venv.env_method("take_step_time")
        cpu, wall = time.process_time(), time.perf_counter()
        for a in actions:
            self.venv.step(a)
        self.step_s.append((time.perf_counter() - wall) / steps)
        self.driver_cpu_s.append((time.process_time() - cpu) / steps)
        taken = self.venv.env_method("take_step_time")
        self.inside_s.append(sum(b for b, _ in taken) / sum(n for _, n in taken))

    @property
    def vec_step_s(self) -> float:
        return float(np.median(self.step_s))

    @property
    def env_steps_per_s(self) -> float:
        return self.n_envs / self.vec_step_s

    def per_env_step_s(self) -> float:
        """Wall per vec step over the envs one worker steps in sequence."""
        return self.vec_step_s / self.per_worker


def _round_trip(ray: Any, payload: Any, repeats: int) -> float:
    """Median s of ``ray.get(actor.echo.remote(payload))`` on one idle actor."""

    @ray.remote(num_cpus=1)
    class Echo:
        def echo(self, value: Any) -> Any:
            return value

    actor = Echo.remote()
    ray.get(actor.echo.remote(None))
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        ray.get(actor.echo.remote(payload))
        times.append(time.perf_counter() - start)
    ray.kill(actor)
    return float(np.median(times))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=300, help="vec steps per layout per round")
    parser.add_argument("--rounds", type=int, default=3, help="rounds (figures: their median)")
    parser.add_argument("--k", type=int, default=4, help="envs per worker of the batched layouts")
    args = parser.parse_args()
    cores = os.cpu_count() or 1
    load_before = os.getloadavg()[0]
    config = load_config("mia_grasp")

    env_kwargs = {**config.env_kwargs, "objects": list(WARM_OBJECTS)}

    def factories(n: int) -> list[Callable[[], Any]]:
        def timed(make: Callable[[], Any]) -> Callable[[], Any]:
            return lambda: StepTimer(make())

        return [timed(make) for make in env_factories(config.env_id, env_kwargs, n, None)]

    import ray as ray_module

    # Every layout's actors stay up for the whole run, so that the layouts can take turns; they
    # reserve logical CPUs (Ray's bookkeeping, 1 per actor), more than the machine's cores. Only
    # one layout steps at a time, so at most 2 actors are busy at once.
    ray_module.init(num_cpus=4 + 2 * args.k, include_dashboard=False)
    with ray_cluster("local") as ray:
        print(f"machine: {cores} cores; Ray logical CPUs {ray.cluster_resources().get('CPU')}")
        k = args.k
        layouts = [
            Layout("single", DummyVecEnv(factories(1)), 1, 1),
            Layout(f"dummy x{k}", DummyVecEnv(factories(k)), 1, k),
            Layout("subproc x1", SubprocVecEnv(factories(1)), 1, 1),
            Layout("subproc x2", SubprocVecEnv(factories(2)), 2, 1),
            Layout("ray 1x1", RayVecEnv(factories(1), 1), 1, 1),
            Layout("ray 2x1", RayVecEnv(factories(2), 2), 2, 1),
            Layout(f"ray 1x{k}", RayVecEnv(factories(k), 1), 1, k),
            Layout(f"ray 2x{k}", RayVecEnv(factories(2 * k), 2), 2, k),
        ]
        obs = layouts[0].venv.reset()
        one = {key: value[0] for key, value in obs.items()}
        obs_bytes = sum(v.nbytes for v in one.values())
        pickled = len(pickle.dumps(one, protocol=5))
        for r in range(args.rounds):
            for layout in layouts:
                layout.run(args.steps)
            print(f"round {r + 1}/{args.rounds} done")
        rt_empty = _round_trip(ray, None, 300)
        rt_obs = _round_trip(ray, {key: np.stack([v] * k) for key, v in one.items()}, 300)
        for layout in layouts:
            layout.venv.close()

    load_after = os.getloadavg()[0]
    print(f"load average (1 min): {load_before:.2f} before, {load_after:.2f} after")
    if load_before > 0.5:
        print("  the machine was not quiet before the run: the figures carry that load")
    by = {layout.name: layout for layout in layouts}
    t_env = by["single"].vec_step_s
    t_env_k = by[f"dummy x{k}"].per_env_step_s()
    rows = []
    for layout in layouts:
        ideal = min(layout.workers, cores) / t_env
        baseline = t_env_k if layout.per_worker == k else t_env
        overhead = (layout.per_env_step_s() - baseline) / t_env
        rows.append(
            [
                layout.name,
                layout.n_envs,
                f"{layout.vec_step_s * 1e3:.2f}",
                f"{float(np.median(layout.inside_s)) * 1e3:.2f}",
                f"{layout.env_steps_per_s:.0f}",
                f"{layout.env_steps_per_s / ideal:.2f}",
                "" if layout.name in ("single", f"dummy x{k}") else f"{overhead:+.1%}",
                f"{float(np.median(layout.driver_cpu_s)) * 1e3:.2f}",
            ]
        )
    print()
    print(
        "\n".join(
            markdown_table(
                [
                    "layout",
                    "envs",
                    "ms / vec step",
                    "ms / env step inside the worker",
                    "env steps/s",
                    "efficiency",
                    "overhead / env step",
                    "driver CPU ms / vec step",
                ],
                rows,
            )
        )
    )
    print(
        f"\nenv step t_env (single process): {t_env * 1e3:.3f} ms; in {k}-env DummyVecEnv "
        f"{t_env_k * 1e3:.3f} ms per env"
    )
    shapes = ", ".join(f"{key} {v.shape} {v.dtype}" for key, v in one.items())
    print(f"one observation: {obs_bytes} bytes of arrays ({shapes}); pickled {pickled} bytes")
    print(
        f"Ray round trip of an empty actor call: {rt_empty * 1e3:.3f} ms; with {k} "
        f"observations: {rt_obs * 1e3:.3f} ms"
    )

    def overhead(name: str, base: float) -> float:
        return (by[name].per_env_step_s() - base) / t_env

    sub = overhead("subproc x1", t_env)
    print("\ntargets:")
    for ray_name, base in (("ray 1x1", t_env), (f"ray 1x{k}", t_env_k)):
        got = overhead(ray_name, base)
        ok = got - sub <= TARGET_OVERHEAD
        print(
            f"  per-step overhead {ray_name}: {got:+.1%} of an env step against SubprocVecEnv's "
            f"{sub:+.1%}: difference {got - sub:+.1%} (target <= {TARGET_OVERHEAD:.0%}): "
            f"{'met' if ok else 'NOT met'}"
        )
    for name in ("ray 2x1", f"ray 2x{k}", "subproc x2"):
        eff = by[name].env_steps_per_s / (min(2, cores) / t_env)
        print(
            f"  scaling efficiency {name}: {eff:.2f} of 2 x the single process "
            f"(target >= {TARGET_EFFICIENCY}): {'met' if eff >= TARGET_EFFICIENCY else 'NOT met'}"
        )

    # Projection: a worker's vec step = K t_env + the round trip; the driver serves N workers in
    # turn at its measured CPU per actor call, so a vec step lasts at least N times that.
    print(
        "\nprojection (from the one-worker figures above: each worker on its own core, the "
        "driver on its own core):"
    )
    proj_rows = []
    # From the one-worker layouts: a worker alone on its core, as on a cluster (the two-worker
    # layouts share this machine's two cores with the driver).
    for per_worker, layout_name in ((1, "ray 1x1"), (k, f"ray 1x{k}")):
        layout = by[layout_name]
        base = t_env if per_worker == 1 else t_env_k
        round_trip = layout.per_env_step_s() * per_worker - per_worker * base
        driver_per_call = float(np.median(layout.driver_cpu_s))
        for n in PROJECTED_WORKERS:
            vec_step = max(per_worker * base + max(round_trip, 0.0), n * driver_per_call)
            rate = n * per_worker / vec_step
            proj_rows.append(
                [
                    f"{n}x{per_worker}",
                    f"{rate:.0f}",
                    f"{rate / (n / t_env):.2f}",
                    "driver" if n * driver_per_call > per_worker * base + round_trip else "workers",
                    f"{n * per_worker * pickled / vec_step / 1e6:.1f}",
                ]
            )
    print(
        "\n".join(
            markdown_table(
                ["workers x envs", "env steps/s", "efficiency", "bound by", "driver receives MB/s"],
                proj_rows,
            )
        )
    )


if __name__ == "__main__":
    main()
