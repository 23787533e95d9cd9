"""Speed of the grasp environment against the unavoidable work of a step, in one process.

Measures, single process, one core (torch not involved):

- env steps per second with the default observation, driven by a fixed zero action;
- the unavoidable work of one step measured in the same run on the same compiled scenes: the
  physics substeps (``mj_step`` x substeps) plus one bare depth render of the policy's size by
  the same backend, run in sequence as a step runs them on copies of states the timed steps
  visited (median), and, for reference, each part isolated and repeated at the same state (a
  best case); the ratio env step / unavoidable work (target <= 1.5);
- reset time once the object's scene is cached (target < 5 ms), and the first (compiling) reset;
  with ``--reset-approaches v2,v2_sweep,v2_dense`` the cached reset of each approach on
  ``--reset-objects`` too, their timed resets interleaved in rounds (a ratio to the first
  approach's, in the same process);
- the scripted baselines' success on the seen and unseen splits (``--episodes`` each).

Run: ``MUJOCO_GL=egl .venv/bin/python bench/env.py [--steps 2000] [--episodes 20]``
"""

from __future__ import annotations

import argparse
import copy
import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco
import numpy as np

from prosthesis_grasp.envs import MiaGraspEnv
from prosthesis_grasp.policies.baselines import make_baseline
from prosthesis_grasp.training.report import markdown_table


def _median_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


#: Every this many timed steps, the state is kept to time the unavoidable work on.
_STATE_EVERY = 20


def step_figures(steps: int) -> dict[str, float]:
    env = MiaGraspEnv(objects=["can_00"], randomization=None)
    env.reset(seed=0)
    zero = np.zeros(3, dtype=np.float32)
    # Env steps: restart episodes as they end, time the steps only. Some of the visited states
    # are kept (outside the timed region) with their scene's model and depth backend.
    step_times = []
    states = []
    while len(step_times) < steps:
        start = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(zero)
        step_times.append(time.perf_counter() - start)
        if len(step_times) % _STATE_EVERY == 0:
            states.append((env.model, copy.copy(env.data), env.pipeline.backend))
        if terminated or truncated:
            env.reset(seed=len(step_times))
    env_step = float(np.median(step_times))

    # Unavoidable work: the substeps and one bare depth render, on the states the timed steps
    # visited (their cost depends on the state: the render's on how much of the table and the
    # object the camera sees, 0.31-0.62 ms over an episode). Two ways, both reported:
    # - in sequence (the ratio's denominator): on a copy of each kept state, the substeps once
    #   and then one render, as a step runs them, so the render pays what it pays inside a step
    #   after the physics has moved the scene and used the caches;
    # - isolated: each part alone, repeated 3 times at the same state (median), a best case
    #   for both (warm caches, an unchanged scene); measured on this machine 0.47 ms against
    #   0.64 ms in sequence for the render, so a ratio against it overstates the overhead.
    substeps = max(1, round(env.control_dt / env.model.opt.timestep))

    def physics_of(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        for _ in range(substeps):
            mujoco.mj_step(model, data)

    sequence, sequence_physics, sequence_render = [], [], []
    isolated_physics, isolated_render = [], []
    for model, data, backend in states:
        work = copy.copy(data)
        start = time.perf_counter()
        physics_of(model, work)
        middle = time.perf_counter()
        backend.render(work)
        end = time.perf_counter()
        sequence.append(end - start)
        sequence_physics.append(middle - start)
        sequence_render.append(end - middle)
        copies = [copy.copy(data) for _ in range(3)]  # outside the timed calls
        isolated_physics.append(
            _median_time(lambda m=model, c=copies: physics_of(m, c.pop()), len(copies))
        )
        isolated_render.append(_median_time(lambda b=backend, d=data: b.render(d), 3))
    unavoidable = float(np.median(sequence))
    isolated = float(np.median(isolated_physics)) + float(np.median(isolated_render))

    # Reset: the first one compiles the scene, later ones reuse it.
    fresh = MiaGraspEnv(objects=["can_00"])
    start = time.perf_counter()
    fresh.reset(seed=0)
    first_reset = time.perf_counter() - start
    cached_reset = _median_time(lambda: fresh.reset(seed=1), 50)
    env.close()
    fresh.close()
    return {
        "env_step_ms": 1e3 * env_step,
        "steps_per_s": 1.0 / env_step,
        "states": len(states),
        "unavoidable_ms": 1e3 * unavoidable,
        "physics_ms": 1e3 * float(np.median(sequence_physics)),
        "render_ms": 1e3 * float(np.median(sequence_render)),
        "ratio": env_step / unavoidable,
        "isolated_physics_ms": 1e3 * float(np.median(isolated_physics)),
        "isolated_render_ms": 1e3 * float(np.median(isolated_render)),
        "isolated_ratio": env_step / isolated,
        "substeps": substeps,
        "first_reset_ms": 1e3 * first_reset,
        "cached_reset_ms": 1e3 * cached_reset,
    }


def cached_resets(
    approaches: list[str], objects: list[str], repeats: int = 50, rounds: int = 5
) -> dict[tuple[str, str], float]:
    """Median cached reset (s) per (approach, object) at scale 1: one env per approach, each
    object's first reset (compiling its scene, synthesising or reading its candidates)
    untimed, then ``rounds`` rounds of ``repeats / rounds`` resets per approach in turn, so
    that a load on the machine falls on every approach alike."""
    envs = {a: MiaGraspEnv(objects=objects, approach=a) for a in approaches}
    out = {}
    for name in objects:
        times: dict[str, list[float]] = {a: [] for a in approaches}
        for env in envs.values():
            env.reset(seed=0, options={"object": name, "scale": 1.0})
        for r in range(rounds):
            for a, env in envs.items():
                for k in range(repeats // rounds):
                    seed = 1 + r * repeats + k
                    start = time.perf_counter()
                    env.reset(seed=seed, options={"object": name, "scale": 1.0})
                    times[a].append(time.perf_counter() - start)
        for a in approaches:
            out[(a, name)] = float(np.median(times[a]))
    for env in envs.values():
        env.close()
    return out


def baseline_success(episodes: int) -> dict[tuple[str, str], tuple[float, dict[str, int]]]:
    results = {}
    for split in ("seen", "unseen"):
        env = MiaGraspEnv(split=split)
        for name in ("rule_based", "close_at_goal", "random"):
            agent = make_baseline(name, env)
            outcomes: dict[str, int] = {}
            for seed in range(episodes):
                obs, _ = env.reset(seed=seed)
                done = False
                info: dict = {}
                while not done:
                    action, _ = agent.predict(obs)
                    obs, _, terminated, truncated, info = env.step(action)
                    done = terminated or truncated
                outcomes[info["outcome"]] = outcomes.get(info["outcome"], 0) + 1
            results[(name, split)] = (outcomes.get("success", 0) / episodes, outcomes)
        env.close()
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument(
        "--reset-approaches",
        default="",
        help="comma-separated approaches whose cached resets are compared (e.g. v2,v2_sweep)",
    )
    parser.add_argument("--reset-objects", default="can_00,mug_00,bowl_00")
    parser.add_argument(
        "--steps-off", action="store_true", help="skip the step figures (resets only)"
    )
    args = parser.parse_args()
    if args.reset_approaches:
        approaches = args.reset_approaches.split(",")
        objects = args.reset_objects.split(",")
        resets = cached_resets(approaches, objects)
        rows = []
        for name in objects:
            first = resets[(approaches[0], name)]
            rows.append(
                [name]
                + [
                    f"{1e3 * resets[(a, name)]:.2f} ({resets[(a, name)] / first:.2f}x)"
                    for a in approaches
                ]
            )
        print(f"cached reset, median ms (x {approaches[0]}), interleaved rounds:")
        print("\n".join(markdown_table(["object", *approaches], rows)))
        if args.steps_off:
            return
    f = step_figures(args.steps)
    print(
        f"env step (default observation): {f['env_step_ms']:.3f} ms median "
        f"= {f['steps_per_s']:.0f} steps/s, single process"
    )
    print(
        f"unavoidable work, in sequence: {f['unavoidable_ms']:.3f} ms median over "
        f"{f['states']} visited states ({f['substeps']} physics substeps "
        f"{f['physics_ms']:.3f} ms, then one bare depth render {f['render_ms']:.3f} ms)"
    )
    print(f"ratio env step / unavoidable work: {f['ratio']:.2f} (target <= 1.5)")
    print(
        f"  against each part isolated and repeated at the same state (best case): physics "
        f"{f['isolated_physics_ms']:.3f} ms + render {f['isolated_render_ms']:.3f} ms, "
        f"ratio {f['isolated_ratio']:.2f}"
    )
    print(
        f"reset: first (compiles the scene) {f['first_reset_ms']:.1f} ms, cached "
        f"{f['cached_reset_ms']:.2f} ms median (target < 5 ms)"
    )
    if args.episodes > 0:
        print(f"\nbaselines, {args.episodes} seeded episodes per split:")
        rows = [
            (name, split, f"{100 * rate:.0f} %", outcomes)
            for (name, split), (rate, outcomes) in baseline_success(args.episodes).items()
        ]
        print("\n".join(markdown_table(("baseline", "split", "success", "outcomes"), rows)))


if __name__ == "__main__":
    main()
