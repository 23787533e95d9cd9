"""Tune the v2 approach's grasp score on seen objects: physics episodes, then a logistic fit.

The score of a grasp candidate (:class:`~prosthesis_grasp.trajectories.grasps.GraspConfig`'s
``weights``) is a linear function of its geometric features whose weights are the log-odds of
success fitted on episodes of a scripted agent (close-at-goal by default) on the seen split
only, with candidates chosen without the score (every weight zero: the choice depends on the
start's bearing and Gumbel noise only), so that bad ones are tried too and the data do not
depend on the weights being fitted. Being geometric, the fitted weights apply unchanged to
unseen objects and categories. Run it again for another hand or another agent::

    python -m prosthesis_grasp.envs.grasp_tuning --episodes-per-object 12 --workers 2 --out DIR

It writes the episodes (``episodes.jsonl``) and the fit (``fit.json``: weights in the features'
units and the held-out log loss against the objects' own success rates) and prints the
weights to paste into ``FITTED_WEIGHTS``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import multiprocessing
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp.trajectories.grasps import SCORE_FEATURES, GraspConfig

__all__ = ["collect_episodes", "fit_score", "main"]


def _run_objects(args: tuple[list[str], int, int, float, str, bool]) -> list[dict[str, Any]]:
    """One worker: ``episodes`` episodes per object with nearly random candidate choice."""
    names, episodes, base_seed, temperature, agent_name, sweep = args
    import prosthesis_grasp as pg
    from prosthesis_grasp.envs.approach_v2 import GraspSynthesisApproach
    from prosthesis_grasp.policies.baselines import make_baseline

    approach = GraspSynthesisApproach(
        grasp=dataclasses.replace(
            GraspConfig.with_closing_sweep() if sweep else GraspConfig(),
            weights=(),
            choice_temperature=temperature,
        )
    )
    env = pg.make_env("mia_grasp", approach=approach, split="seen")
    agent = make_baseline(agent_name, env)
    rows = []
    for name in names:
        for k in range(episodes):
            seed = int(np.random.SeedSequence([base_seed, _stable(name), k]).generate_state(1)[0])
            obs, info = env.reset(seed=seed, options={"object": name})
            grasp = info["grasp"]
            done = False
            while not done:
                action, _ = agent.predict(obs, deterministic=True)
                obs, _, terminated, truncated, info = env.step(action)
                done = terminated or truncated
            rows.append(
                {
                    "object": name,
                    "k": k,
                    "seed": seed,
                    "outcome": info.get("outcome", "truncated"),
                    "success": bool(info.get("is_success", False)),
                    **{key: float(value) for key, value in grasp.items()},
                }
            )
    env.close()
    return rows


def _stable(name: str) -> int:
    import zlib

    return zlib.crc32(name.encode())


def collect_episodes(
    objects: Sequence[str],
    episodes_per_object: int,
    *,
    workers: int = 1,
    base_seed: int = 0,
    temperature: float = 1.0,
    agent: str = "close_at_goal",
    sweep: bool = False,
) -> list[dict[str, Any]]:
    """Run the episodes (sharded by object over ``workers`` processes) and return one row per
    episode: the object, its seed, the outcome and the chosen candidate's features (``sweep``:
    on :meth:`~prosthesis_grasp.trajectories.grasps.GraspConfig.with_closing_sweep`'s
    candidate set)."""
    shards = [list(objects[i::workers]) for i in range(workers)]
    jobs = [(s, episodes_per_object, base_seed, temperature, agent, sweep) for s in shards if s]
    if workers == 1:
        return [row for job in jobs for row in _run_objects(job)]
    with multiprocessing.get_context("spawn").Pool(len(jobs)) as pool:
        parts = pool.map(_run_objects, jobs)
    return sorted((r for p in parts for r in p), key=lambda r: (r["object"], r["k"]))


def _logistic_fit(
    x: NDArray[np.float64], y: NDArray[np.float64], l2: float
) -> tuple[NDArray[np.float64], float]:
    """L2-regularised logistic regression on standardised features (weights, intercept)."""
    from scipy.optimize import minimize

    def loss(theta: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
        w, b = theta[:-1], theta[-1]
        z = x @ w + b
        p = 1.0 / (1.0 + np.exp(-z))
        value = float(np.sum(np.logaddexp(0.0, z) - y * z) + 0.5 * l2 * w @ w)
        grad = np.append(x.T @ (p - y) + l2 * w, np.sum(p - y))
        return value, grad

    result = minimize(loss, np.zeros(x.shape[1] + 1), jac=True, method="L-BFGS-B")
    return result.x[:-1], float(result.x[-1])


def _log_loss(y: NDArray[np.float64], p: NDArray[np.float64]) -> float:
    p = np.clip(p, 1e-6, 1.0 - 1e-6)
    return float(-np.mean(y * np.log(p) + (1.0 - y) * np.log(1.0 - p)))


def fit_score(rows: Sequence[dict[str, Any]], *, l2: float = 1.0, folds: int = 4) -> dict[str, Any]:
    """Fit the score's weights to the episodes' successes.

    The fit has one intercept per object (fixed effects) beside the feature weights: the score
    ranks one object's candidates against each other, so what counts is how a feature moves
    the odds within an object, not that tall objects are easier than low ones. Cross-validated
    on held-out episodes (fold = episode index mod ``folds``) against the objects' intercepts
    alone.

    Returns:
        ``weights`` (per feature, in the feature's own units), the cross-validated log loss of
        the fit and of the objects-only model, and the counts.
    """
    x = np.array([[float(r[f]) for f in SCORE_FEATURES] for r in rows])
    y = np.array([float(r["success"]) for r in rows])
    mean, std = x.mean(axis=0), x.std(axis=0)
    std[std < 1e-9] = 1.0
    z = (x - mean) / std
    names = sorted({r["object"] for r in rows})
    index = {n: i for i, n in enumerate(names)}
    dummies = np.zeros((len(rows), len(names)))
    dummies[np.arange(len(rows)), [index[r["object"]] for r in rows]] = 1.0
    full = np.hstack([z, dummies])
    held = np.array([int(r["k"]) % folds for r in rows])
    p_fit, p_objects = np.full(len(y), np.nan), np.full(len(y), np.nan)
    for f in range(folds):
        test = held == f
        if not np.any(test) or np.all(test):
            continue
        w, b = _logistic_fit(full[~test], y[~test], l2)
        p_fit[test] = 1.0 / (1.0 + np.exp(-(full[test] @ w + b)))
        w0, b0 = _logistic_fit(dummies[~test], y[~test], l2)
        p_objects[test] = 1.0 / (1.0 + np.exp(-(dummies[test] @ w0 + b0)))
    w, _ = _logistic_fit(full, y, l2)
    weights = w[: len(SCORE_FEATURES)] / std
    scored = ~np.isnan(p_fit)
    return {
        "weights": {f: float(v) for f, v in zip(SCORE_FEATURES, weights, strict=True)},
        "episodes": len(rows),
        "objects": len(names),
        "success_rate": float(np.mean(y)),
        "cv_log_loss": _log_loss(y[scored], p_fit[scored]),
        "cv_log_loss_objects_only": _log_loss(y[scored], p_objects[scored]),
        "l2": l2,
    }


def main(argv: Sequence[str] | None = None) -> int:
    """The command line (see the module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes-per-object", type=int, default=12)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--temperature", type=float, default=1.0)
    parser.add_argument("--agent", default="close_at_goal")
    parser.add_argument(
        "--sweep",
        action="store_true",
        help="tune the v2_sweep candidate set (SWEEP_WEIGHTS) instead of v2's (FITTED_WEIGHTS)",
    )
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    from prosthesis_grasp.objects import Catalog

    seen = [o.name for o in Catalog.load().split("instance", "seen")]
    rows = collect_episodes(
        seen,
        args.episodes_per_object,
        workers=args.workers,
        base_seed=args.seed,
        temperature=args.temperature,
        agent=args.agent,
        sweep=args.sweep,
    )
    args.out.mkdir(parents=True, exist_ok=True)
    with (args.out / "episodes.jsonl").open("w") as f:
        for row in rows:
            f.write(json.dumps(row) + "\n")
    fit = fit_score(rows)
    (args.out / "fit.json").write_text(json.dumps(fit, indent=2) + "\n")
    print(
        f"{fit['episodes']} episodes on {fit['objects']} seen objects, success "
        f"{fit['success_rate']:.1%}; held-out log loss {fit['cv_log_loss']:.3f} against "
        f"{fit['cv_log_loss_objects_only']:.3f} for the objects' rates alone"
    )
    print("weights = {")
    for name, value in fit["weights"].items():
        print(f"    {name!r}: {value:.4g},")
    print("}")
    return 0 if math.isfinite(fit["cv_log_loss"]) else 1


if __name__ == "__main__":
    raise SystemExit(main())
