"""``prosthesis-grasp demo``: the main job on its embedded defaults (``make demo``).

It runs the shipped policy with the EMG trigger (simulated user, ``autonomous`` mode) on seen
and unseen objects next to the scripted baselines, on the report's episodes (2 seeds x 80 per
row: the same as ``prosthesis-grasp eval --episodes 80 --seeds 2 --emg simulated``, so its
table reproduces the README's trigger rows), one evaluation per worker process (two: one per
core). It prints their table and writes everything into the output folder: ``REPORT.md`` (the
table), one evaluation folder per agent and split (JSON, CSV, markdown, per-object plot),
``episode.gif`` (scene camera beside the wrist depth image) with ``--video`` (default on) and
``mia_presets.png``. Without a shipped policy it says so and evaluates the baselines only.
"""

from __future__ import annotations

import argparse
import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

__all__ = ["register", "run_demo"]

#: EMG settings of the demo: the simulated user initiates with a co-contraction, the policy
#: closes by itself once engaged.
DEMO_ENV = {"emg": "simulated", "autonomy": "autonomous"}

#: Episodes per seed, and seeds, per split and agent: the report's (README) evaluation. At 40
#: episodes and one seed the standard error of a rate near 60 % was 8 points and the demo's
#: unseen rate fell 2 of them below the report's; 160 episodes give 4 points and the report's
#: exact figures. Measured: the 960 episodes took 12.1 min with two workers on two cores, while
#: a robustness sweep shared them.
DEMO_EPISODES = 80
DEMO_SEEDS = 2
#: Worker processes (this machine and CI have two cores); each builds its own env and renderer.
DEMO_WORKERS = 2


def _evaluate_row(out: Path, name: str, split: str, episodes: int, seeds: int) -> dict[str, Any]:
    """One (agent, split) evaluation of the demo, in a worker process; returns its summary."""
    from prosthesis_grasp.training.evaluation import evaluate

    kwargs: dict[str, Any] = {} if name == "shipped" else {"baseline": name}
    result = evaluate(
        out / name / split,
        split=split,
        episodes=episodes,
        seeds=seeds,
        env_overrides=DEMO_ENV,
        **kwargs,
    )
    return result.summary


def _row(name: str, split: str, s: dict[str, Any]) -> str:
    o = s["outcomes"]
    ttg = s["time_to_grasp"].get("median")
    return (
        f"| {name} | {split} | {s['episodes']} | "
        f"{100 * s['success']['mean']:.1f} +/- {100 * s['success']['std']:.1f} % | "
        f"{100 * o['miss']:.1f} % | {100 * o['push']:.1f} % | {100 * o['drop']:.1f} % | "
        f"{100 * o['table_collision']:.1f} % | {100 * o['early_close']:.1f} % | "
        f"{100 * o['timeout']:.1f} % | {'-' if ttg is None else f'{ttg:.2f}'} |"
    )


def _record_video(path: Path, agent_name: str, seed: int) -> Path:
    from prosthesis_grasp.envs.wrappers import RecordEpisode
    from prosthesis_grasp.policies.loading import load_policy
    from prosthesis_grasp.training.config import load_config
    from prosthesis_grasp.training.vec import make_single_env

    if agent_name == "shipped":
        agent: Any = load_policy()
        config = load_config(agent.config_file)
        env = make_single_env(config.env_id, {**config.env_kwargs, **DEMO_ENV})
    else:
        from prosthesis_grasp.envs import make_env
        from prosthesis_grasp.policies.baselines import make_baseline

        env = make_env("mia_grasp", **DEMO_ENV)
        agent = make_baseline(agent_name, env)
    recorder = RecordEpisode(env)
    obs, _ = recorder.reset(seed=seed)
    done = False
    while not done:
        action, _ = agent.predict(obs, deterministic=True)
        obs, _, terminated, truncated, info = recorder.step(action)
        done = terminated or truncated
    print(f"video: {agent_name} on {info['object']}: {info['outcome']}")
    saved = recorder.save(path)
    recorder.close()
    return saved


def run_demo(
    out: Path,
    *,
    episodes: int = DEMO_EPISODES,
    seeds: int = DEMO_SEEDS,
    video: bool = True,
    workers: int = DEMO_WORKERS,
) -> list[Path]:
    """Write the demo's outputs into ``out``; return the main files' paths.

    Raises:
        ConfigError: ``workers`` is not a positive integer.
    """
    from prosthesis_grasp.errors import ConfigError
    from prosthesis_grasp.hands import mia_right
    from prosthesis_grasp.hands.render import save_preset_grid
    from prosthesis_grasp.policies.loading import PolicyNotFoundError, shipped_policy_dir

    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ConfigError(f"workers must be a positive integer; got {workers!r}")
    out.mkdir(parents=True, exist_ok=True)
    written = [save_preset_grid(mia_right(), out / "mia_presets.png")]
    agents: list[str] = []
    try:
        shipped_policy_dir()
        agents.append("shipped")
    except PolicyNotFoundError as exc:
        print(f"note: {exc}\n      evaluating the scripted baselines only")
    agents += ["rule_based", "close_at_goal"]
    jobs = [(name, split) for name in agents for split in ("seen", "unseen")]
    # Spawned workers: each process imports MuJoCo and creates its renderer itself (a forked
    # GL context is not usable).
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=min(workers, len(jobs)), mp_context=context) as pool:
        futures = {
            job: pool.submit(_evaluate_row, out, job[0], job[1], episodes, seeds) for job in jobs
        }
        rows = []
        for name, split in jobs:
            rows.append(_row(name, split, futures[(name, split)].result()))
            print(rows[-1], flush=True)
    header = [
        "| agent | split | episodes | success | miss | push | drop | table | early close |"
        " timeout | time to grasp (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    table = "\n".join(header + rows)
    report = out / "REPORT.md"
    report.write_text(
        "# prosthesis-grasp demo\n\nEMG trigger: simulated user, autonomous mode. "
        f"{episodes} episodes x {seeds} seed(s) per row (success: mean +/- std over seeds); "
        f"command: `prosthesis-grasp demo --episodes {episodes} --seeds {seeds}`, the same "
        f"episodes as `prosthesis-grasp eval --split SPLIT --episodes {episodes} --seeds "
        f"{seeds} --emg simulated`.\n\n{table}\n"
    )
    print(f"\n{table}\n\nwrote {report}")
    written.append(report)
    if video:
        written.append(_record_video(out / "episode.gif", agents[0], seed=0))
    return written


def _handler(args: argparse.Namespace) -> int:
    run_demo(
        args.out,
        episodes=args.episodes,
        seeds=args.seeds,
        video=args.video,
        workers=args.workers,
    )
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``demo``."""
    parser = subparsers.add_parser("demo", help="run the main demo on its defaults")
    parser.add_argument("--out", type=Path, default=Path("runs/demo"), help="output folder")
    parser.add_argument(
        "--episodes", type=int, default=DEMO_EPISODES, help="episodes per seed and split"
    )
    parser.add_argument("--seeds", type=int, default=DEMO_SEEDS, help="evaluation seeds")
    parser.add_argument(
        "--workers", type=int, default=DEMO_WORKERS, help="evaluation worker processes"
    )
    parser.add_argument(
        "--video",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="record one episode as episode.gif",
    )
    parser.set_defaults(handler=_handler)
