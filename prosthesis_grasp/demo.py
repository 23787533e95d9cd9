"""``prosthesis-grasp demo``: the main job on its embedded defaults (``make demo``).

It runs the shipped policy with the EMG trigger (simulated user, ``autonomous`` mode) on seen
and unseen objects next to the rule-based baseline, prints their table, and writes everything
into the output folder: ``REPORT.md`` (the table), one evaluation folder per agent and split
(JSON, CSV, markdown, per-object plot), ``episode.gif`` (scene camera beside the wrist depth
image) with ``--video`` (default on) and ``mia_presets.png``. Without a shipped policy it says
so and evaluates the baselines only.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

__all__ = ["register", "run_demo"]

#: EMG settings of the demo: the simulated user initiates with a co-contraction, the policy
#: closes by itself once engaged.
DEMO_ENV = {"emg": "simulated", "autonomy": "autonomous"}

#: Episodes per split and agent: the standard error of a rate near 50 % is 8 points at 40
#: episodes (16 at 10), so the demo's rates are comparable with the README's table; 40 x 2
#: splits x 3 agents take a few minutes on two cores.
DEMO_EPISODES = 40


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
    out: Path, *, episodes: int = DEMO_EPISODES, seeds: int = 1, video: bool = True
) -> list[Path]:
    """Write the demo's outputs into ``out``; return the main files' paths."""
    from prosthesis_grasp.hands import mia_right
    from prosthesis_grasp.hands.render import save_preset_grid
    from prosthesis_grasp.policies.loading import PolicyNotFoundError, shipped_policy_dir
    from prosthesis_grasp.training.evaluation import evaluate

    out.mkdir(parents=True, exist_ok=True)
    written = [save_preset_grid(mia_right(), out / "mia_presets.png")]
    agents: list[tuple[str, dict[str, Any]]] = []
    try:
        shipped_policy_dir()
        agents.append(("shipped", {}))
    except PolicyNotFoundError as exc:
        print(f"note: {exc}\n      evaluating the scripted baselines only")
    agents += [
        ("rule_based", {"baseline": "rule_based"}),
        ("close_at_goal", {"baseline": "close_at_goal"}),
    ]
    rows = [
        "| agent | split | episodes | success | miss | push | drop | table | early close |"
        " timeout | time to grasp (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, kwargs in agents:
        for split in ("seen", "unseen"):
            result = evaluate(
                out / name / split,
                split=split,
                episodes=episodes,
                seeds=seeds,
                env_overrides=DEMO_ENV,
                **kwargs,
            )
            s = result.summary
            o = s["outcomes"]
            ttg = s["time_to_grasp"].get("median")
            rows.append(
                f"| {name} | {split} | {s['episodes']} | "
                f"{100 * s['success']['mean']:.0f} +/- {100 * s['success']['std']:.0f} % | "
                f"{100 * o['miss']:.0f} % | {100 * o['push']:.0f} % | {100 * o['drop']:.0f} % | "
                f"{100 * o['table_collision']:.0f} % | {100 * o['early_close']:.0f} % | "
                f"{100 * o['timeout']:.0f} % | {'-' if ttg is None else f'{ttg:.2f}'} |"
            )
            print(rows[-1], flush=True)
    table = "\n".join(rows)
    report = out / "REPORT.md"
    report.write_text(
        "# prosthesis-grasp demo\n\nEMG trigger: simulated user, autonomous mode. "
        f"{episodes} episodes x {seeds} seed(s) per row; command: `prosthesis-grasp demo "
        f"--episodes {episodes} --seeds {seeds}`.\n\n{table}\n"
    )
    print(f"\n{table}\n\nwrote {report}")
    written.append(report)
    if video:
        written.append(_record_video(out / "episode.gif", agents[0][0], seed=0))
    return written


def _handler(args: argparse.Namespace) -> int:
    run_demo(args.out, episodes=args.episodes, seeds=args.seeds, video=args.video)
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``demo``."""
    parser = subparsers.add_parser("demo", help="run the main demo on its defaults")
    parser.add_argument("--out", type=Path, default=Path("runs/demo"), help="output folder")
    parser.add_argument(
        "--episodes", type=int, default=DEMO_EPISODES, help="episodes per seed and split"
    )
    parser.add_argument("--seeds", type=int, default=1, help="evaluation seeds")
    parser.add_argument(
        "--video",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="record one episode as episode.gif",
    )
    parser.set_defaults(handler=_handler)
