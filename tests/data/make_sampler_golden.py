"""Write ``sampler_golden.npz``: the v2 reach sampler's and the trajectory planner's output for
fixed inputs, as the code computed them before the reset speed-up (commit 39b32a1).

Run from a checkout of that commit (``git archive 39b32a1 | tar -x -C /tmp/old``):
``PYTHONPATH=/tmp/old python tests/data/make_sampler_golden.py tests/data/sampler_golden.npz``.
tests/test_trajectories_equivalence.py rebuilds the same inputs (:func:`inputs`) and compares.
"""

from __future__ import annotations

import dataclasses
import math
import sys

import numpy as np
import trimesh

from prosthesis_grasp.trajectories import TrajectoryConfig, plan_trajectory
from prosthesis_grasp.trajectories.grasps import (
    GraspCandidate,
    GraspConfig,
    GraspSet,
    ObjectGeometry,
    grasp_rotation,
    sample_grasp_trajectory,
)
from prosthesis_grasp.transforms import Pose, matrix_to_quat

V2_SEEDS = tuple(range(8))
PLAN_SEEDS = (0, 1, 2, 3)
ARRAYS = ("times", "positions", "quaternions", "velocities", "angular_velocities")


def inputs():
    """A box, hand points, hand-made candidates (not synthesised: the sampler alone), the v2
    configuration at 20 Hz, a tool frame and the sampler's settings (a 2 cm path margin)."""
    size = (0.06, 0.06, 0.12)
    mesh = trimesh.creation.box(extents=size)
    mesh.apply_translation([0.0, 0.0, size[2] / 2])
    obj = ObjectGeometry.from_pieces(
        mesh, [np.asarray(mesh.vertices)], [], friction=0.4, com=(0.0, 0.0, size[2] / 2)
    )
    # Hand-root points behind the tool frame and some 4-9 cm ahead of the root (the digits):
    # with a 2 cm path margin some paths pass too near the box and are resampled.
    grid = np.linspace(-0.03, 0.03, 7)
    points = np.array([(x, y, z) for x in grid for y in grid for z in (-0.1, -0.05, 0.04, 0.09)])
    candidates = []
    for k, (azimuth, elevation, roll) in enumerate(
        [(a * math.pi / 3, e, r) for a in range(6) for e in (0.0, 0.8) for r in (0.0, math.pi)]
    ):
        rotation = grasp_rotation(azimuth, elevation, roll)
        z = rotation[:, 2]
        goal = np.array([0.0, 0.0, 0.07]) - 0.04 * z  # 1 cm off the box's side or top edge
        candidates.append(
            GraspCandidate(
                pose=Pose(goal, matrix_to_quat(rotation)),
                azimuth=azimuth,
                elevation=elevation,
                roll=roll,
                aim_fraction=0.55,
                features={"object_clearance": 0.01, "table_clearance": 0.02},
                score=0.1 * ((7 * k) % 5),
            )
        )
    config = TrajectoryConfig(
        pregrasp_distance=(0.06, 0.08), max_start_polar=1.2, lift_height=0.15, control_rate=20.0
    )
    tool_frame = Pose((0.0, 0.01, 0.09), matrix_to_quat(grasp_rotation(0.2, 0.3, 0.1)))
    return obj, points, GraspSet.of(candidates), config, tool_frame, GraspConfig(path_margin=0.02)


def main(path: str) -> None:
    obj, points, grasps, config, frame, grasp = inputs()
    out: dict[str, np.ndarray] = {}
    for seed in V2_SEEDS:
        r = sample_grasp_trajectory(
            grasps, obj, points, config, seed, grasp=grasp, tool_frame=frame, table_height=-0.0005
        )
        for name in ARRAYS:
            out[f"v2_{seed}_{name}"] = np.asarray(getattr(r.trajectory, name))
        choice = grasps.candidates.index(r.candidate)
        out[f"v2_{seed}_facts"] = np.array(
            [choice, r.resamples, r.object_clearance, r.table_clearance]
        )
    start = Pose((0.3, -0.1, 0.35), matrix_to_quat(grasp_rotation(-0.3, 0.9, 0.4)))
    goal = Pose((0.02, 0.0, 0.06), matrix_to_quat(grasp_rotation(1.1, 0.2, -1.3)))
    for seed in PLAN_SEEDS:
        cfg = config if seed % 2 else dataclasses.replace(config, pregrasp_distance=None)
        t = plan_trajectory(start, goal, cfg, seed, tool_frame=frame, table_height=-0.0005)
        for name in ARRAYS:
            out[f"plan_{seed}_{name}"] = np.asarray(getattr(t, name))
    np.savez_compressed(path, **out)


if __name__ == "__main__":
    main(sys.argv[1])
