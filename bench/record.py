"""The cost of recording demonstrations: the same episodes with and without it, one process.

Measures, on the same planned episodes of a scripted baseline (protocol v2, the seen split's
first ``--objects`` objects, ``--per-object`` episodes each), in one process on one core:

- steady state (the headline): one env whose scenes are compiled, the plan run by
  :func:`~prosthesis_grasp.training.evaluation.run_episodes` bare, against the same through
  the recording wrapper (a copy of every observation, action and reward, one ``.npz`` per
  episode) plus writing the Minari dataset from those files; each round runs both, in
  alternating order. The headline ratio (target <= 1.10) is 1 + the recorder's own time (the
  time spent in the recording wrapper less that in the env it wraps) plus the writing time,
  over the rest of the recorded run: on a shared machine the wall times of two runs scatter
  by more than the recording costs, so the ratio of the medians of the rounds and of the
  fastest runs are printed beside it as a check;
- end to end: ``record_demonstrations`` (env built, scenes compiled, episodes, dataset)
  against :func:`~prosthesis_grasp.training.evaluation.run_plan` without recording (env
  built, scenes compiled, episodes), each from scratch, once per round;
- the dataset's size per step.

Run: ``MUJOCO_GL=egl .venv/bin/python bench/record.py [--objects 4] [--per-object 5]
[--rounds 3] [--agent close_at_goal]``
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])

import gymnasium as gym

from prosthesis_grasp.datasets.record import (
    _SPOOL,
    EpisodeSpool,
    _dataset_info,
    _write_dataset,
    dataset_id_for,
    record_demonstrations,
)
from prosthesis_grasp.objects import Catalog
from prosthesis_grasp.training.evaluation import (
    make_plan,
    resolve_agent,
    run_episodes,
    run_plan,
)
from prosthesis_grasp.training.vec import make_single_env


def _timed(fn: Callable[[], object]) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def _size(folder: Path) -> int:
    return sum(p.stat().st_size for p in folder.rglob("*") if p.is_file())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--objects", type=int, default=4, help="seen objects of the plan")
    parser.add_argument("--per-object", type=int, default=5, help="episodes per object")
    parser.add_argument("--rounds", type=int, default=3, help="alternating rounds of each")
    parser.add_argument("--agent", default="close_at_goal", help="a scripted baseline")
    args = parser.parse_args()

    objects = [o.name for o in Catalog.load().split("instance", "seen")[: args.objects]]
    plan = make_plan(objects, 0, episodes_per_object=args.per_object)
    resolved = resolve_agent(baseline=args.agent)
    env_id = resolved.config.env_id
    env_kwargs = {**resolved.config.env_kwargs, "split": "seen"}
    work = Path(tempfile.mkdtemp(prefix="bench_record_"))
    print(
        f"recording overhead: {args.agent} on {len(plan)} episodes ({len(objects)} seen "
        f"objects x {args.per_object}), {args.rounds} rounds, one process"
    )
    try:
        env = make_single_env(env_id, env_kwargs)
        agent = resolved.spec.build(env)
        records = run_episodes(env, agent, plan)  # warm-up: every scene compiled
        steps = sum(r.steps for r in records)
        info = _dataset_info(env, resolved, env_kwargs, "seen", plan, 0)
        spaces = (env.observation_space, env.action_space, env.spec)
        dataset_id = dataset_id_for(resolved.name, "seen")
        bare: list[float] = []
        recorded: list[float] = []
        writing: list[float] = []
        own: list[float] = []

        def run_bare() -> None:
            bare.append(_timed(lambda: run_episodes(env, agent, plan)))

        def run_recorded(k: int) -> None:
            out = work / f"warm_{k}"
            spool = EpisodeSpool(out / _SPOOL)
            inner = _Clock(env)
            outer = _Clock(spool(inner))
            start = time.perf_counter()
            recs = run_episodes(outer, agent, plan)
            ran = time.perf_counter()
            _write_dataset(out, dataset_id, spool, plan, recs, spaces, info)
            shutil.rmtree(spool.directory)
            done = time.perf_counter()
            recorded.append(done - start)
            writing.append(done - ran)
            own.append(outer.seconds - inner.seconds)

        for k in range(args.rounds):
            # Alternate which goes first, so that a slow spell of a shared machine is shared.
            if k % 2 == 0:
                run_bare()
                run_recorded(k)
            else:
                run_recorded(k)
                run_bare()
        env.close()
        size = _size(work / "warm_0")
        _report("steady state (scenes compiled, one env)", steps, bare, recorded)
        cost = [o + w for o, w in zip(own, writing, strict=True)]
        shares = [c / (r - c) for c, r in zip(cost, recorded, strict=True)]
        print(
            f"  the recorder's own time (copies, one .npz per episode): median "
            f"{statistics.median(own):.3f} s ({statistics.median(own) / steps * 1e6:.0f} us/step); "
            f"writing the dataset: median {statistics.median(writing):.3f} s"
        )
        print(
            f"ratio recorded / bare from the recorder's and the writer's own time: "
            f"{1 + statistics.median(shares):.3f} (median of rounds; target <= 1.10)"
        )
        print(
            f"ratio recorded / bare (steady state): "
            f"{statistics.median(r / b for r, b in zip(recorded, bare, strict=True)):.3f} "
            f"median of rounds, {min(recorded) / min(bare):.3f} of the fastest runs "
            "(target <= 1.10)"
        )

        cold_bare: list[float] = []
        cold_rec: list[float] = []
        for k in range(args.rounds):
            order = ("bare", "recorded") if k % 2 == 0 else ("recorded", "bare")
            for which in order:
                if which == "bare":
                    cold_bare.append(
                        _timed(lambda: run_plan(resolved.spec, env_id, env_kwargs, plan, workers=1))
                    )
                else:
                    out = work / f"cold_{k}"
                    start = time.perf_counter()
                    _record_plan(out, args.agent, objects, args.per_object)
                    cold_rec.append(time.perf_counter() - start)
        _report("end to end (env built, scenes compiled)", steps, cold_bare, cold_rec)
        print(
            f"ratio recorded / bare (end to end): "
            f"{statistics.median(r / b for r, b in zip(cold_rec, cold_bare, strict=True)):.3f} "
            f"median of rounds, {min(cold_rec) / min(cold_bare):.3f} of the fastest runs"
        )
        print(
            f"dataset: {size / 1e6:.2f} MB for {steps} steps ({size / steps / 1e3:.1f} kB/step, "
            "uncompressed HDF5)"
        )
    finally:
        shutil.rmtree(work, ignore_errors=True)


class _Clock(gym.Wrapper):
    """Adds up the time spent in the wrapped env's ``reset`` and ``step``."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.seconds = 0.0

    def reset(self, **kwargs: Any) -> Any:
        start = time.perf_counter()
        out = self.env.reset(**kwargs)
        self.seconds += time.perf_counter() - start
        return out

    def step(self, action: Any) -> Any:
        start = time.perf_counter()
        out = self.env.step(action)
        self.seconds += time.perf_counter() - start
        return out


def _report(what: str, steps: int, bare: list[float], recorded: list[float]) -> None:
    for name, runs in (("bare", bare), ("recorded", recorded)):
        median = statistics.median(runs)
        print(
            f"{what}, {name}: median {median:.3f} s ({median / steps * 1e3:.3f} ms/step), "
            f"runs {', '.join(f'{x:.3f}' for x in runs)}"
        )


def _record_plan(out: Path, agent: str, objects: list[str], per_object: int) -> None:
    """``record_demonstrations`` of the plan with ``per_object`` episodes per object (its
    ``episodes`` target, rounded up per object, gives exactly that)."""
    record_demonstrations(out, agent, per_object * len(objects), objects=objects, workers=1)


if __name__ == "__main__":
    main()
