"""Benchmark of the trajectory sampler: trajectories per second, with same-process ratios.

Run: ``.venv/bin/python bench/trajectories.py [--n 200]``. The baseline is the pose part alone
(dome start, Eq. 5.2, mesh goal) on the same object, measured in this process, so the ratios
say what the Bezier path, timing and checks add, independent of the machine's speed.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from prosthesis_grasp.trajectories import (
    CameraView,
    TrajectoryConfig,
    goal_from_mesh,
    look_at_rotation,
    sample_start_positions,
    sample_trajectory,
)
from prosthesis_grasp.trajectories.cli import resolve_object_mesh
from prosthesis_grasp.trajectories.poses import object_center
from prosthesis_grasp.transforms import Pose


def rate(fn, n: int) -> float:
    """Calls per second of ``fn(i)`` over ``n`` calls (best of 3 runs)."""
    best = np.inf
    for _ in range(3):
        start = time.perf_counter()
        for i in range(n):
            fn(i)
        best = min(best, time.perf_counter() - start)
    return n / best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--n", type=int, default=200, help="calls per measurement")
    n = parser.parse_args().n
    config = TrajectoryConfig()
    camera = CameraView(Pose(quat=[0.0, 1.0, 0.0, 0.0]), 65.0, 40.0)  # looks along tool +z
    objects = {
        "cylinder (48 sections)": "cylinder:radius=0.033,height=0.12",
        "box": "box:x=0.06,y=0.09,z=0.2",
        "sphere (1280 faces)": "sphere:radius=0.04",
    }
    print(f"trajectory sampler, {n} calls per figure, best of 3")
    print(f"{'object':<24}{'case':<26}{'per s':>10}{'x baseline':>12}")
    for label, spec in objects.items():
        mesh = resolve_object_mesh(spec)
        center = object_center(mesh)
        rng = np.random.default_rng(0)

        def poses_only(_: int, mesh=mesh, center=center, rng=rng) -> None:
            p0 = sample_start_positions(center, config, rng)[0]
            r0 = look_at_rotation(p0, center)
            goal_from_mesh(mesh, p0, r0, offset=config.surface_offset, center=center)

        baseline = rate(poses_only, n)
        cases = {
            "poses only (baseline)": None,
            "minimum jerk": (config, None),
            "constant speed": (TrajectoryConfig(profile="constant"), None),
            "minimum jerk + FOV check": (config, camera),
        }
        for case, args in cases.items():
            if args is None:
                value = baseline
            else:
                cfg, cam = args
                gen = np.random.default_rng(1)
                value = rate(lambda _, c=cfg, m=mesh, k=cam, g=gen: sample_trajectory(
                    m, c, g, camera=k), n)  # fmt: skip
            print(f"{label:<24}{case:<26}{value:>10.0f}{value / baseline:>12.2f}")
    traj = sample_trajectory(resolve_object_mesh(objects["box"]), config, 0)
    times = np.random.default_rng(2).uniform(0.0, traj.duration, size=n)
    traj.sample(0.0)  # build the splines once
    single = rate(lambda i: traj.sample(times[i]), n)
    batch = rate(lambda _: traj.sample(times), max(1, n // 10)) * n
    print(f"Trajectory.sample: {single:.0f} single-time calls/s; {batch:.0f} times/s batched "
          f"({batch / single:.1f} x single)")  # fmt: skip


if __name__ == "__main__":
    main()
