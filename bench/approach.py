"""The simulated user's approach: seed 004's rule against approach v2, in one run, same seeds.

Measures, for ``approach="seed004"`` and ``approach="v2"`` on the same objects and reset seeds:

- pushes and tips before the goal: the share of close-at-goal episodes in which the object has
  moved more than 2 cm or tilted more than 0.3 rad by the time the hand reaches its goal
  (target for v2 <= 3 %), with its Wilson 95 % interval;
- penetrations: the share of approaches whose open hand (its shells' points, moved along the
  planned path up to the goal) enters one of the object's collision pieces by more than 1 mm
  (target <= 2 %), checked kinematically on more approaches than the physics episodes;
- the success of those episodes (paired on the same seeds), for context;
- reset time once every (object, scale) scene and, for v2, its grasp candidates are cached
  (target < 5 ms), and the env step time, v2 against seed004 in the same process (target
  within 10 %);
- the grasp synthesis' time per (object, scale) with the dense path check
  (``GraspConfig.dense_path``) against without it, for v2's and v2_sweep's candidate sets,
  in the same process (``--synthesis N`` objects, one per category first).

The approaches are seed004, v2, v2_sweep and v2_dense (``--approach-list``).

Run: ``MUJOCO_GL=egl .venv/bin/python bench/approach.py [--episodes 2] [--approaches 5]``
(``--episodes`` / ``--approaches`` per object of the seen and unseen instance splits).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np

from prosthesis_grasp import make_env
from prosthesis_grasp.envs.approach import open_hand_points
from prosthesis_grasp.objects import Catalog
from prosthesis_grasp.policies.baselines import make_baseline
from prosthesis_grasp.training.evaluation import plan_seed
from prosthesis_grasp.training.report import markdown_table, wilson_interval
from prosthesis_grasp.trajectories.grasps import (
    GraspConfig,
    ObjectGeometry,
    path_clearance,
    synthesize_grasps,
)

#: An object that moved this far (m) or tilted this much (rad) before the goal was pushed.
_PUSH_DISTANCE, _PUSH_TILT = 0.02, 0.3
#: Deeper than this (m) inside a collision piece counts as a penetration.
_PENETRATION = 0.001
_APPROACHES = ("seed004", "v2", "v2_sweep", "v2_dense")


def _rate(hits: int, n: int) -> str:
    low, high = wilson_interval(hits, n)
    return f"{hits / n:.1%} ({low:.1%}-{high:.1%}, n={n})"


def _seed(name: str, k: int) -> int:
    """Protocol v2's reset seed of episode ``k`` on ``name`` (base seed 7)."""
    return plan_seed(7, name, k)


def physics(
    objects: list[str], episodes: int, approaches: tuple[str, ...] = _APPROACHES
) -> dict[str, dict[str, float]]:
    """Close-at-goal episodes per approach: pushes before the goal, successes, timings."""
    out: dict[str, dict[str, float]] = {}
    for approach in approaches:
        env = make_env("mia_grasp", approach=approach, objects=objects)
        u = env.unwrapped
        agent = make_baseline("close_at_goal", env)
        pushed = success = n = 0
        resets, steps = [], []
        for name in objects:
            for k in range(episodes):
                obs, _ = env.reset(seed=_seed(name, k), options={"object": name})
                start = time.perf_counter()
                env.reset(seed=_seed(name, k), options={"object": name})  # cached: timed
                resets.append(time.perf_counter() - start)
                body = u.scene.object_body
                rest = u.data.xpos[body].copy()
                t_goal = u.judge.t_goal
                early, done, t = False, False, 0.0
                while not done:
                    action, _ = agent.predict(obs, deterministic=True)
                    start = time.perf_counter()
                    obs, _, terminated, truncated, info = env.step(action)
                    steps.append(time.perf_counter() - start)
                    t += u.control_dt
                    if t <= t_goal + 1e-9:
                        moved = np.linalg.norm(u.data.xpos[body][:2] - rest[:2]) > _PUSH_DISTANCE
                        tilt = np.arccos(np.clip(u.data.xmat[body][8], -1.0, 1.0)) > _PUSH_TILT
                        early |= bool(moved or tilt)
                    done = terminated or truncated
                pushed += early
                success += bool(info.get("is_success", False))
                n += 1
        env.close()
        out[approach] = {
            "pushed": pushed,
            "success": success,
            "n": n,
            "reset_ms": 1e3 * float(np.median(resets)),
            "step_ms": 1e3 * float(np.median(steps)),
        }
    return out


def penetrations(
    objects: list[str], approaches: int, names: tuple[str, ...] = _APPROACHES
) -> dict[str, tuple[int, int]]:
    """Planned approaches per approach whose open hand (pre-shaped for a precision grip) enters
    the object before the goal."""
    catalog = Catalog.load()
    out: dict[str, tuple[int, int]] = {}
    for approach in names:
        env = make_env("mia_grasp", approach=approach, objects=objects)
        u = env.unwrapped
        hits = n = 0
        points = None
        geometry: dict[tuple[str, float], ObjectGeometry] = {}
        for name in objects:
            for k in range(approaches):
                _, info = env.reset(seed=_seed(name, 1000 + k), options={"object": name})
                if points is None:
                    import mujoco

                    data = mujoco.MjData(u.model)
                    points = open_hand_points(u.model, data, u.scene, u.spec_hand)
                key = (name, float(info["scale"]))
                if key not in geometry:
                    spec = catalog.get(name).with_scale(key[1])
                    geometry[key] = ObjectGeometry.from_pieces(
                        spec.load_mesh(), spec.load_hulls(), spec.load_spheres(),
                        friction=0.4, com=spec.com,
                    )  # fmt: skip
                trajectory = u.trajectory
                hand = points
                if info.get("grip") == "precision":
                    # The hand pre-shapes to the grip as the reach starts: its own shells
                    # (the approach's pre-shaped hand, root frame; bench only).
                    hand = next(iter(u.approach._precision_hands.values()))[1].source
                clearance, _ = path_clearance(
                    trajectory, hand, geometry[key], until=float(trajectory.events["goal"])
                )
                hits += clearance < -_PENETRATION
                n += 1
        env.close()
        out[approach] = (hits, n)
    return out


def synthesis_times(objects: list[str], repeats: int = 2) -> list[list[str]]:
    """Per candidate set (v2's, v2_sweep's): the synthesis' time per (object, scale) with the
    dense path check and without it, alternated in this process (the object's voxel grids
    built first, as a cached object has them), median over ``repeats`` of each."""
    from prosthesis_grasp.envs.approach_v2 import GraspSynthesisApproach

    rows = []
    for label, config in (("v2", GraspConfig()), ("v2_sweep", GraspConfig.with_closing_sweep())):
        approach = GraspSynthesisApproach(grasp=config, name=label)
        # The approach's (object, scale) contexts as a reset hands them over (bench only).
        contexts = {}
        synthesis = approach._object

        def seen(ctx, synthesis=synthesis, contexts=contexts):
            contexts[ctx.key[0]] = ctx
            return synthesis(ctx)

        approach._object = seen  # type: ignore[method-assign]
        env = make_env("mia_grasp", approach=approach, objects=objects)
        sparse = dataclasses.replace(config, dense_path=False)
        dense = dataclasses.replace(config, dense_path=True)
        times: dict[bool, list[float]] = {False: [], True: []}
        for name in objects:
            env.reset(seed=0, options={"object": name})  # synthesises (or reads) it once
            # The approach's geometry of this (object, scale) and its hand (bench only).
            (geometry, _), *_ = [v for k, v in approach._objects.items() if k[0] == name]
            hand, _ = next(iter(approach._hands.values()))
            geometry.occupied(np.zeros((0, 3)))
            geometry.near(np.zeros((0, 3)), config.path_margin)
            table = contexts[name].table_height
            per: dict[bool, list[float]] = {False: [], True: []}
            for k in range(2 * repeats):
                flag = bool(k % 2) ^ bool((k // 2) % 2)  # F T T F F T ...: no order bias
                start = time.perf_counter()
                synthesize_grasps(
                    geometry, hand, dense if flag else sparse, table_height=table,
                    pregrasp_distance=0.08,
                )  # fmt: skip
                per[flag].append(time.perf_counter() - start)
            for flag in (False, True):
                times[flag].append(float(np.median(per[flag])))
        env.close()
        off, on = np.array(times[False]), np.array(times[True])
        rows.append(
            [
                label,
                str(len(objects)),
                f"{np.median(off):.2f}",
                f"{np.median(on):.2f}",
                f"{np.median(on / off):.2f} ({(on / off).min():.2f}-{(on / off).max():.2f})",
                f"{on.sum() / off.sum():.2f}",
            ]
        )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=2, help="physics episodes per object")
    parser.add_argument("--approaches", type=int, default=5, help="planned approaches per object")
    parser.add_argument(
        "--approach-list",
        default=",".join(_APPROACHES),
        help="comma-separated approaches (seed004 first: the ratios are against it and v2)",
    )
    parser.add_argument(
        "--synthesis",
        type=int,
        default=9,
        help="objects (one per category first) timed for the synthesis with and without the "
        "dense path check; 0: none",
    )
    parser.add_argument(
        "--synthesis-objects", default="", help="comma-separated objects instead of --synthesis"
    )
    parser.add_argument(
        "--synthesis-repeats", type=int, default=2, help="timed syntheses per object and case"
    )
    parser.add_argument(
        "--categories", default="", help="comma-separated categories only (default: all)"
    )
    parser.add_argument("--synthesis-only", action="store_true", help="only the synthesis' times")
    args = parser.parse_args()
    names = tuple(args.approach_list.split(","))
    catalog = Catalog.load()
    objects = [o.name for o in catalog.split("instance", "seen")] + [
        o.name for o in catalog.split("instance", "unseen")
    ]
    if args.categories:
        wanted = set(args.categories.split(","))
        objects = [n for n in objects if catalog.get(n).category in wanted]
    if args.synthesis > 0 or args.synthesis_objects:
        firsts: dict[str, str] = {}
        for o in catalog.split("instance", "seen"):
            firsts.setdefault(o.category, o.name)
        chosen = (list(firsts.values()) + [n for n in objects if n not in firsts.values()])[
            : args.synthesis
        ]
        if args.synthesis_objects:
            chosen = args.synthesis_objects.split(",")
        print(f"grasp synthesis per (object, scale), {len(chosen)} objects: {', '.join(chosen)}\n")
        print(
            "\n".join(
                markdown_table(
                    [
                        "candidate set",
                        "objects",
                        "without (s, median)",
                        "dense (s, median)",
                        "dense / without per object (median, range)",
                        "total dense / without",
                    ],
                    synthesis_times(chosen, args.synthesis_repeats),
                )
            )
            + "\n"
        )
        if args.synthesis_only:
            return
    figures = physics(objects, args.episodes, names)
    inside = penetrations(objects, args.approaches, names)
    rows = []
    for approach in names:
        f = figures[approach]
        hits, n = inside[approach]
        rows.append(
            [
                approach,
                _rate(int(f["pushed"]), int(f["n"])),
                _rate(hits, n),
                _rate(int(f["success"]), int(f["n"])),
                f"{f['reset_ms']:.2f}",
                f"{f['step_ms']:.2f}",
            ]
        )
    print(f"{len(objects)} objects (seen + unseen instance split), close-at-goal, same seeds\n")
    print(
        "\n".join(
            markdown_table(
                [
                    "approach",
                    "pushed or tipped before the goal",
                    "open hand inside the object before the goal",
                    "success",
                    "cached reset (ms)",
                    "step (ms)",
                ],
                rows,
            )
        )
    )
    for base, other in [("seed004", "v2"), *(("v2", n) for n in names if n.startswith("v2_"))]:
        if base in figures and other in figures:
            old, new = figures[base], figures[other]
            print(
                f"\n{other} / {base}: cached reset {new['reset_ms'] / old['reset_ms']:.2f}, "
                f"step {new['step_ms'] / old['step_ms']:.2f}"
            )


if __name__ == "__main__":
    main()
