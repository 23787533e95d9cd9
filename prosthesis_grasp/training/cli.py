"""The ``prosthesis-grasp train``, ``eval`` and ``robustness`` commands."""

from __future__ import annotations

import argparse
import contextlib
import logging
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

from prosthesis_grasp._logging import log_to_stderr
from prosthesis_grasp.errors import ConfigError, ProsthesisGraspError

__all__ = ["main", "parse_overrides", "register"]

#: Default evaluation worker processes: two, or one on a one-core machine. Each worker runs one
#: single-threaded env and renderer, so two fill this project's two-core machines and CI; more
#: by default would oversubscribe a shared machine and hold a copy of the catalog, MuJoCo and
#: torch per process (``--workers`` sets more on a larger one).
DEFAULT_WORKERS = min(2, os.cpu_count() or 1)

_ENV_OPTIONS = (
    "camera",
    "obs_noise",
    "action_noise",
    "emg",
    "autonomy",
    "split_kind",
    "approach",
    "arm",
    "task",
    "handover",
)


def parse_overrides(items: list[str] | None) -> dict[str, Any]:
    """Parse ``KEY=VALUE`` items (values read as YAML: ``n_envs=1``, ``env_kwargs={a: 1}``).

    Raises:
        ConfigError: an item has no ``=`` or its value is not valid YAML.
    """
    values: dict[str, Any] = {}
    for item in items or []:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"override {item!r} is not of the form KEY=VALUE (e.g. n_envs=1)")
        try:
            values[key.strip()] = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise ConfigError(f"override {item!r}: the value is not valid YAML ({exc})") from exc
    return values


def _log_progress(verbose: bool) -> contextlib.AbstractContextManager[None]:
    """With ``verbose``, show the library's ``INFO`` log (each episode, each stage of a run) on
    stderr, written above any progress bar."""
    return log_to_stderr(logging.INFO) if verbose else contextlib.nullcontext()


def _train(args: argparse.Namespace) -> int:
    from prosthesis_grasp.training.config import load_config
    from prosthesis_grasp.training.train import train

    overrides = parse_overrides(args.set)
    if args.n_envs is not None:
        overrides["n_envs"] = args.n_envs
    if args.vec_env is not None:
        if args.ray is not None:
            raise ConfigError(
                f"give --ray or --vec-env, not both; got --ray {args.ray} and --vec-env "
                f"{args.vec_env} (with --ray the envs are Ray actors)"
            )
        overrides["vec_env"] = args.vec_env
    if args.workers is not None and args.ray is None:
        raise ConfigError(
            f"--workers {args.workers} sets the Ray actors and needs --ray; a local run sets "
            "its envs with --n-envs and --vec-env"
        )
    config = load_config(args.config, env_id=args.env, overrides=overrides)
    if config.algo not in ("ppo", "sac"):
        return _train_offline(args, config)
    if args.dataset is not None and config.algo == "ppo":
        raise ConfigError(
            f"--dataset {args.dataset} is for SAC's behaviour-cloning term or an offline "
            f"learner (algo: sac, bc or act); config {args.config!r} trains PPO (algo: ppo)"
        )
    if args.timesteps is None:
        name = config.algo.upper()
        raise ConfigError(
            f"--timesteps (total env steps) is required to train {name} (algo: {config.algo})"
        )
    with _log_progress(args.verbose):
        result = train(
            config,
            args.timesteps,
            args.seed,
            args.out,
            resume=args.resume,
            # SB3's bar draws with rich whether or not stderr is a terminal; only on one.
            progress_bar=not args.no_progress_bar and sys.stderr.isatty(),
            eval_episodes=args.eval_episodes,
            argv=list(sys.argv),
            ray_address=args.ray,
            workers=args.workers,
            dataset=args.dataset,
        )
    print(
        f"trained {result.timesteps} steps in {result.wall_time_s:.1f} s; run directory "
        f"{result.run_dir}"
    )
    return 0


def _train_offline(args: argparse.Namespace, config: Any) -> int:
    """``train`` of an offline learner (``algo: bc`` / ``act``, ``training/offline.py``)."""
    from prosthesis_grasp.training.offline import train_offline

    online = {
        "--timesteps": args.timesteps,
        "--resume": args.resume,
        "--ray": args.ray,
        "--workers": args.workers,
        "--n-envs": args.n_envs,
        "--vec-env": args.vec_env,
    }
    given = [f"{name} {value}" for name, value in online.items() if value is not None]
    if given:
        raise ConfigError(
            f"{', '.join(given)}: options of PPO's online training; config {args.config!r} "
            f"trains {config.algo} offline on a dataset for offline.epochs passes (give "
            "--dataset DIR, --seed, --out, --eval-episodes, --set)"
        )
    with _log_progress(args.verbose):
        result = train_offline(
            config,
            args.seed,
            args.out,
            dataset=args.dataset,
            eval_episodes=args.eval_episodes,
            argv=list(sys.argv),
        )
    figures = result.figures
    print(
        f"trained {figures['algo']} for {figures['epochs']} epochs on {figures['samples']} "
        f"samples in {figures['wall_time_s']:.1f} s (loss {figures['initial_loss']:.4g} -> "
        f"{figures['final_loss']:.4g}); run directory {result.run_dir}"
    )
    return 0


def _env_overrides(args: argparse.Namespace) -> dict[str, Any]:
    return {name: getattr(args, name) for name in _ENV_OPTIONS if getattr(args, name) is not None}


def _agent_options(args: argparse.Namespace) -> dict[str, Any]:
    """The agent and episodes ``eval`` and ``robustness`` share."""
    return {
        "policy": args.policy,
        "baseline": args.baseline,
        "split": args.split,
        "episodes": args.episodes,
        "seeds": args.seeds,
        "base_seed": args.seed,
    }


def _default_out(args: argparse.Namespace, command: str) -> Path:
    if args.out is not None:
        return args.out
    if args.baseline is not None:
        return Path("runs") / command / f"{args.baseline}_{args.split}"
    if args.policy is not None and Path(args.policy).is_dir():
        return Path(args.policy) / command / args.split
    return Path("runs") / command / f"shipped_{args.split}"


def _label(spec: str) -> str:
    """A short name of an agent spec for a folder: a saved evaluation's folder, a path's stem."""
    if spec.endswith(".json"):
        return Path(spec).parent.name or Path(spec).stem
    return Path(spec).stem if ("/" in spec or spec.endswith(".zip")) else spec


def _eval(args: argparse.Namespace) -> int:
    from prosthesis_grasp.training.evaluation import compare, evaluate

    options: dict[str, Any] = {
        "split": args.split,
        "episodes": args.episodes,
        "episodes_per_object": args.episodes_per_object,
        "seeds": args.seeds,
        "base_seed": args.seed,
        "env_overrides": _env_overrides(args),
        "env_id": args.env_id,
        "objects": args.objects,
        "workers": args.workers if args.workers is not None or args.ray else DEFAULT_WORKERS,
        "ray_address": args.ray,
    }
    if args.compare is not None:
        if args.policy is not None or args.baseline is not None:
            raise ConfigError(
                "give --compare A B or one agent (--policy / --baseline), not both; got "
                f"--compare {' '.join(args.compare)} and "
                + (f"--policy {args.policy}" if args.policy else f"--baseline {args.baseline}")
            )
        first, second = args.compare
        out = args.out or (
            Path("runs") / "eval" / "compare" / f"{_label(first)}_vs_{_label(second)}_{args.split}"
        )
        with _log_progress(args.verbose):
            compared = compare(out, first, second, **options)
        print((out / "compare.md").read_text(encoding="utf-8"))
        print("wrote " + ", ".join(str(p) for p in compared.files))
        return 0
    out = _default_out(args, "eval")
    with _log_progress(args.verbose):
        result = evaluate(out, policy=args.policy, baseline=args.baseline, **options)
    print((out / "eval.md").read_text(encoding="utf-8"))
    print("wrote " + ", ".join(str(p) for p in result.files))
    return 0


def _robustness(args: argparse.Namespace) -> int:
    from prosthesis_grasp.training.robustness import robustness_sweep

    out = _default_out(args, "robustness")
    with _log_progress(args.verbose):
        robustness_sweep(
            out,
            **_agent_options(args),
            noise_levels=args.noise,
            cameras=args.cameras,
        )
    print((out / "robustness.md").read_text(encoding="utf-8"))
    print(f"wrote {out}")
    return 0


def _floats(text: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated fractions (e.g. 0,0.02,0.05,0.1); got {text!r}"
        ) from None


def _names(text: str) -> list[str]:
    return [v.strip() for v in text.split(",") if v.strip()]


def add_scenario_options(parser: argparse.ArgumentParser) -> None:
    """``--approach``, ``--task`` and ``--handover``: what the simulated user does, for every
    command that runs episodes of the env (``eval``, ``record``); each ``None`` when not given
    (the env's default)."""
    parser.add_argument(
        "--approach",
        default=None,
        help="the simulated user's approach: v2_grip (default: a precision grip on low "
        "and thin short objects), v2, v2_sweep, v2_dense or seed004",
    )
    parser.add_argument(
        "--task",
        default=None,
        help="grasp (default: the object on the table) or handover (a giver brings it)",
    )
    parser.add_argument(
        "--handover", default=None, help="with --task handover: static (default) or dynamic"
    )


def _add_ray_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--ray",
        default=None,
        metavar="ADDRESS",
        help="run on a Ray cluster: local (start Ray here), auto (the cluster `ray start` "
        "runs on this node), HOST:PORT or ray://HOST:PORT (needs the 'ray' extra)",
    )


def _add_agent_options(
    parser: argparse.ArgumentParser,
    episodes: int | None,
    seeds: int,
    episodes_help: str,
) -> None:
    who = parser.add_mutually_exclusive_group()
    who.add_argument(
        "--policy",
        type=Path,
        default=None,
        help="run directory or model .zip (default: the shipped policy)",
    )
    who.add_argument(
        "--baseline", default=None, help="a scripted baseline (rule_based, close_at_goal, random)"
    )
    parser.add_argument("--split", default="seen", help="seen or unseen objects (default seen)")
    parser.add_argument("--episodes", type=int, default=episodes, help=episodes_help)
    parser.add_argument(
        "--seeds", type=int, default=seeds, help=f"seed groups of the plan (default {seeds})"
    )
    parser.add_argument("--seed", type=int, default=0, help="base seed of the evaluation")
    parser.add_argument("--out", type=Path, default=None, help="output folder")
    parser.add_argument("--verbose", action="store_true", help="log each episode on stderr")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``train``, ``eval`` and ``robustness``."""
    train = subparsers.add_parser(
        "train",
        help="train PPO or SAC (+BC) on fused point clouds, or BC / ACT on a recorded dataset",
    )
    train.add_argument(
        "--config",
        default="mia_grasp",
        help=(
            "YAML config path or shipped name (mia_grasp, teacher, teacher_bc, student, "
            "student_ppo, sac; "
            "offline_bc, offline_act)"
        ),
    )
    train.add_argument("--env", default=None, help="env id block of the config (if several)")
    train.add_argument(
        "--timesteps",
        type=int,
        default=None,
        help="total env steps (PPO, SAC; required there)",
    )
    train.add_argument(
        "--dataset",
        type=Path,
        default=None,
        help="recorded dataset (`record --out`) of an offline config (algo: bc or act) or of "
        "SAC's behaviour-cloning term (algo: sac)",
    )
    train.add_argument("--seed", type=int, default=0, help="seed of PPO / SAC, torch and the envs")
    train.add_argument("--n-envs", type=int, default=None, help="parallel envs (config default)")
    train.add_argument(
        "--vec-env", choices=("dummy", "subproc"), default=None, help="vectorised env kind"
    )
    train.add_argument("--out", type=Path, default=None, help="run directory (default runs/...)")
    _add_ray_option(train)
    train.add_argument(
        "--workers",
        type=int,
        default=None,
        help="with --ray: Ray actors holding the envs (default: the cluster's CPUs, at most "
        "n_envs)",
    )
    train.add_argument(
        "--resume", type=Path, default=None, help="run directory or checkpoint .zip to resume"
    )
    train.add_argument(
        "--eval-episodes",
        type=int,
        default=None,
        help="episodes of the final evaluation (config default; 0 skips it)",
    )
    train.add_argument(
        "--set", action="append", metavar="KEY=VALUE", help="override a config value (repeat)"
    )
    train.add_argument(
        "--no-progress-bar",
        action="store_true",
        help="hide the progress bar (shown on a terminal only)",
    )
    train.add_argument(
        "--verbose", action="store_true", help="log the warm start's and the run's stages"
    )
    train.set_defaults(handler=_train)

    evaluate = subparsers.add_parser(
        "eval", help="evaluate a policy or a baseline on seen / unseen objects"
    )
    _add_agent_options(
        evaluate,
        None,
        1,
        "target episodes per split and seed group, rounded up to a whole number per object "
        "(default 300, e.g. 12 on each of 27 objects: 324)",
    )
    evaluate.add_argument(
        "--episodes-per-object",
        type=int,
        default=None,
        help="episodes per object and seed group instead of --episodes",
    )
    evaluate.add_argument(
        "--objects",
        type=_names,
        default=None,
        help="comma-separated objects of the split to evaluate on (default: all of them)",
    )
    evaluate.add_argument(
        "--workers",
        type=int,
        default=None,
        help=f"worker processes running the episodes (default {DEFAULT_WORKERS}; with --ray, "
        "Ray actors, default the cluster's CPUs)",
    )
    _add_ray_option(evaluate)
    evaluate.add_argument(
        "--compare",
        nargs=2,
        metavar=("A", "B"),
        default=None,
        help="compare two agents on the same episodes: each 'shipped', a baseline, a run "
        "directory or model .zip, or a saved eval.json (its episodes reused)",
    )
    evaluate.add_argument("--env-id", default=None, help="env id for a baseline")
    evaluate.add_argument("--camera", default=None, help="camera preset (realsense_d415, ...)")
    evaluate.add_argument("--obs-noise", type=float, default=None, help="observation noise (0-1)")
    evaluate.add_argument("--action-noise", type=float, default=None, help="action noise (0-1)")
    evaluate.add_argument("--emg", default=None, help="EMG trigger (simulated)")
    evaluate.add_argument("--autonomy", default=None, help="autonomous or confirm")
    evaluate.add_argument("--split-kind", default=None, help="instance or category split")
    add_scenario_options(evaluate)
    evaluate.add_argument("--arm", default=None, help="rigid (default) or human (compliant)")
    evaluate.set_defaults(handler=_eval)

    sweep = subparsers.add_parser(
        "robustness", help="success against observation / action noise and camera preset"
    )
    # One seed group with a target of 60 episodes per condition: the per-object rounding gives
    # each object of the split one or more (81 on the 81 seen objects), so a sweep's six
    # conditions stay near 500 episodes.
    _add_agent_options(
        sweep,
        60,
        1,
        "target episodes per condition and seed group, rounded up to a whole number per "
        "object (default 60)",
    )
    sweep.add_argument(
        "--noise", type=_floats, default=[0.0, 0.02, 0.05, 0.1], help="noise fractions"
    )
    sweep.add_argument(
        "--cameras", type=_names, default=["realsense_d415", "picoflexx"], help="camera presets"
    )
    sweep.set_defaults(handler=_robustness)


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``train``, ``eval``, ``robustness`` alone: ``python -m prosthesis_grasp.training.cli``.

    Returns the exit code: 2 for a library error, with its message, as ``prosthesis-grasp`` does.
    """
    parser = argparse.ArgumentParser(prog="python -m prosthesis_grasp.training.cli")
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    register(subparsers)
    args = parser.parse_args(argv)
    try:
        return int(args.handler(args) or 0)
    except ProsthesisGraspError as exc:
        print(f"prosthesis-grasp: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
