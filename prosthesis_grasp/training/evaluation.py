"""Evaluating a trained policy or a scripted baseline: seeded episodes, summary figures, outputs.

:func:`evaluate` is one evaluation end to end: it chooses the agent and the env settings, runs
the episodes (:func:`run_episodes`), summarises them (:func:`summarize`) and writes the outputs
(:func:`write_eval_outputs`; the tables and plots come from
:mod:`~prosthesis_grasp.training.report`).

Seed ``k`` of an evaluation with base seed ``b`` resets episode ``i`` with the ``i``-th value of
``numpy.random.SeedSequence([b, k]).generate_state(episodes)``, so the same arguments replay the
same episodes bit for bit, and one episode can be replayed alone from its recorded reset seed.
"""

from __future__ import annotations

import csv
import json
import logging
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray
from tqdm import tqdm

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp.envs.rewards import OUTCOMES
from prosthesis_grasp.errors import ConfigError, DataFormatError
from prosthesis_grasp.training.config import TrainConfig, load_config
from prosthesis_grasp.training.provenance import git_info
from prosthesis_grasp.training.vec import make_single_env

__all__ = [
    "BASELINE_CONFIG",
    "END_INFO_KEYS",
    "EVAL_FILES",
    "OUTCOMES",
    "SPLITS",
    "Agent",
    "EpisodeRecord",
    "EvalResult",
    "episode_seeds",
    "evaluate",
    "run_episodes",
    "summarize",
    "write_eval_outputs",
]

logger = logging.getLogger(__name__)

#: Keys the env's ``info`` must hold at the end of an episode.
END_INFO_KEYS = ("outcome", "is_success", "object", "category", "time_to_grasp")
#: Object splits of the grasp env.
SPLITS = ("seen", "unseen")
#: Shipped config whose env settings the scripted baselines run with.
BASELINE_CONFIG = "mia_grasp"
#: Files :func:`write_eval_outputs` always writes (the learning curve only for a trained run).
EVAL_FILES = ("eval.json", "episodes.csv", "eval.md", "per_object.png")


class Agent(Protocol):
    """Anything with SB3's ``predict``: a loaded PPO policy or a scripted baseline."""

    def predict(
        self,
        observation: Any,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = False,
    ) -> tuple[NDArray[Any], Any]:
        """Return ``(action, state)`` for one observation (SB3's signature)."""
        ...


@dataclass(frozen=True)
class EpisodeRecord:
    """One evaluated episode.

    Attributes:
        seed_index: which evaluation seed (0 .. seeds - 1).
        episode: episode index within that seed.
        reset_seed: the seed passed to ``env.reset``.
        object: catalog name of the object.
        category: the object's category.
        outcome: one of :data:`OUTCOMES` (as the env reported it).
        is_success: whether the grasp succeeded.
        time_to_grasp: s from the episode start to a successful grasp (NaN if none).
        steps: control steps taken.
        episode_return: sum of rewards.
    """

    seed_index: int
    episode: int
    reset_seed: int
    object: str
    category: str
    outcome: str
    is_success: bool
    time_to_grasp: float
    steps: int
    episode_return: float

    def to_dict(self) -> dict[str, Any]:
        """Return the record as JSON-friendly values (NaN as ``None``)."""
        out = asdict(self)
        if not math.isfinite(out["time_to_grasp"]):
            out["time_to_grasp"] = None
        return out


@dataclass(frozen=True)
class EvalResult:
    """What :func:`evaluate` produced.

    Attributes:
        meta: what was evaluated and how (written at the top of ``eval.json``).
        records: every episode.
        summary: the figures (see :func:`summarize`).
        files: the written outputs.
    """

    meta: dict[str, Any]
    records: list[EpisodeRecord]
    summary: dict[str, Any]
    files: list[Path]


def episode_seeds(base_seed: int, seed_index: int, episodes: int) -> list[int]:
    """Return the reset seeds of ``episodes`` episodes of evaluation seed ``seed_index``."""
    state = np.random.SeedSequence([int(base_seed), int(seed_index)]).generate_state(episodes)
    return [int(s) for s in state]


def _end_info(info: Mapping[str, Any], reset_seed: int) -> dict[str, Any]:
    missing = [key for key in END_INFO_KEYS if key not in info]
    if missing:
        raise DataFormatError(
            f"the env's final info of the episode reset with seed {reset_seed} lacks "
            f"{missing}; an episode's last info must hold {list(END_INFO_KEYS)}"
        )
    ttg = info["time_to_grasp"]
    return {
        "object": str(info["object"]),
        "category": str(info["category"]),
        "outcome": str(info["outcome"]),
        "is_success": bool(info["is_success"]),
        "time_to_grasp": float("nan") if ttg is None else float(ttg),
    }


def run_episodes(
    env: Any,
    agent: Agent,
    episodes: int,
    seeds: int,
    base_seed: int = 0,
    *,
    max_steps: int = 10_000,
    on_episode: Callable[[EpisodeRecord], None] | None = None,
    description: str = "episodes",
) -> list[EpisodeRecord]:
    """Run ``episodes`` deterministic-policy episodes for each of ``seeds`` seeds.

    A progress bar counts the episodes on a terminal (none when stderr is not one); each
    episode is logged at ``INFO`` level.

    Args:
        env: a gymnasium env (its episodes must end, with :data:`END_INFO_KEYS` in the last info).
        agent: what acts (``predict(obs, deterministic=True)``).
        episodes: episodes per seed.
        seeds: number of evaluation seeds.
        base_seed: the evaluation's seed (see the module docstring).
        max_steps: an episode longer than this is an error.
        on_episode: called with each record as it is made.
        description: the progress bar's label.

    Raises:
        ConfigError: ``episodes``, ``seeds`` or ``max_steps`` is not a positive integer.
        DataFormatError: an episode's last info lacks a key, or an episode does not end.
    """
    for name, value in (("episodes", episodes), ("seeds", seeds), ("max_steps", max_steps)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ConfigError(f"{name} must be a positive integer; got {value!r}")
    records: list[EpisodeRecord] = []
    with tqdm(total=episodes * seeds, desc=description, unit="episode", disable=None) as bar:
        for seed_index in range(seeds):
            for episode, reset_seed in enumerate(episode_seeds(base_seed, seed_index, episodes)):
                obs, _ = env.reset(seed=reset_seed)
                env.action_space.seed(reset_seed)
                total, steps = 0.0, 0
                while True:
                    action, _ = agent.predict(obs, deterministic=True)
                    obs, reward, terminated, truncated, info = env.step(action)
                    total += float(reward)
                    steps += 1
                    if terminated or truncated:
                        break
                    if steps >= max_steps:
                        raise DataFormatError(
                            f"the episode reset with seed {reset_seed} did not end within "
                            f"{max_steps} steps"
                        )
                record = EpisodeRecord(
                    seed_index=seed_index,
                    episode=episode,
                    reset_seed=reset_seed,
                    steps=steps,
                    episode_return=total,
                    **_end_info(info, reset_seed),
                )
                records.append(record)
                logger.info(
                    "seed %d episode %3d %-24s %-16s steps %d",
                    record.seed_index,
                    record.episode,
                    record.object,
                    record.outcome,
                    record.steps,
                )
                bar.update(1)
                if on_episode is not None:
                    on_episode(record)
    return records


def _rate_table(records: Sequence[EpisodeRecord], key: str) -> dict[str, dict[str, Any]]:
    table: dict[str, dict[str, Any]] = {}
    for name in sorted({getattr(r, key) for r in records}):
        group = [r for r in records if getattr(r, key) == name]
        row: dict[str, Any] = {
            "episodes": len(group),
            "success_rate": float(np.mean([r.is_success for r in group])),
        }
        if key == "object":
            row["category"] = group[0].category
        table[name] = row
    return table


def _stats(values: Sequence[float]) -> dict[str, float | None]:
    if not values:
        return {"mean": None, "std": None, "median": None}
    array = np.asarray(values, dtype=float)
    return {
        "mean": float(array.mean()),
        "std": float(array.std()),
        "median": float(np.median(array)),
    }


def summarize(records: Sequence[EpisodeRecord]) -> dict[str, Any]:
    """Return the evaluation's figures.

    ``success`` holds each seed's success rate and their mean and standard deviation (over
    seeds, ``ddof=0``); ``outcomes`` the fraction of all episodes per outcome (every name of
    :data:`OUTCOMES`, then any other the env reported); ``time_to_grasp`` (s) statistics over
    successful episodes; ``per_object`` and ``per_category`` success rates.

    Raises:
        ConfigError: no records.
    """
    if not records:
        raise ConfigError("cannot summarise an evaluation of 0 episodes")
    seed_indices = sorted({r.seed_index for r in records})
    per_seed = [
        float(np.mean([r.is_success for r in records if r.seed_index == k])) for k in seed_indices
    ]
    reported = [r.outcome for r in records]
    names = list(OUTCOMES) + sorted(set(reported) - set(OUTCOMES))
    outcomes = {name: reported.count(name) / len(records) for name in names}
    times = [r.time_to_grasp for r in records if r.is_success and math.isfinite(r.time_to_grasp)]
    return {
        "episodes": len(records),
        "seeds": len(seed_indices),
        "success": {
            "per_seed": per_seed,
            "mean": float(np.mean(per_seed)),
            "std": float(np.std(per_seed)),
        },
        "outcomes": outcomes,
        "time_to_grasp": _stats(times),
        "episode_return": _stats([r.episode_return for r in records]),
        "episode_steps": _stats([float(r.steps) for r in records]),
        "per_object": _rate_table(records, "object"),
        "per_category": _rate_table(records, "category"),
    }


def _clean(value: Any) -> Any:
    """Replace NaN / infinity by ``None`` so that the JSON is standard."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, Mapping):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    return value


def write_eval_outputs(
    out: Path,
    meta: Mapping[str, Any],
    records: Sequence[EpisodeRecord],
    summary: Mapping[str, Any],
    *,
    monitor_dir: Path | None = None,
) -> list[Path]:
    """Write ``eval.json``, ``episodes.csv``, ``eval.md``, ``per_object.png`` into ``out``.

    With ``monitor_dir`` (a trained run's episode logs) also ``learning_curve.png``.

    Returns:
        the written paths.
    """
    from prosthesis_grasp.training.report import (
        markdown_report,
        plot_learning_curve,
        plot_per_object,
    )

    out.mkdir(parents=True, exist_ok=True)
    written = []
    report = {**meta, "summary": summary, "episodes": [r.to_dict() for r in records]}
    json_path = out / "eval.json"
    json_path.write_text(
        json.dumps(_clean(report), indent=2, allow_nan=False) + "\n", encoding="utf-8"
    )
    written.append(json_path)
    csv_path = out / "episodes.csv"
    names = [f.name for f in fields(EpisodeRecord)]
    with csv_path.open("w", encoding="utf-8", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=names)
        writer.writeheader()
        for record in records:
            writer.writerow({k: ("" if v is None else v) for k, v in record.to_dict().items()})
    written.append(csv_path)
    md_path = out / "eval.md"
    md_path.write_text(markdown_report(meta, summary), encoding="utf-8")
    written.append(md_path)
    title = f"{meta['policy']}: per-object success ({meta['split']})"
    written.append(plot_per_object(summary, out / "per_object.png", title))
    if monitor_dir is not None:
        written.append(plot_learning_curve(monitor_dir, out / "learning_curve.png"))
    return written


def _policy_config(config_file: Path | None, source: Path) -> TrainConfig:
    if config_file is None:
        raise ConfigError(
            f"policy {str(source)!r} has no config.yaml beside it (or in its run directory), "
            "so its env id and env settings are unknown; evaluate a run directory written by "
            "`prosthesis-grasp train`"
        )
    return load_config(config_file)


def evaluate(
    out: Path,
    *,
    policy: str | Path | None = None,
    baseline: str | None = None,
    split: str = "seen",
    episodes: int = 20,
    seeds: int = 3,
    base_seed: int = 0,
    env_overrides: Mapping[str, Any] | None = None,
    env_id: str | None = None,
) -> EvalResult:
    """Evaluate a trained policy, the shipped policy, or a scripted baseline; write the outputs.

    Each episode is logged at ``INFO`` level; a progress bar counts them on a terminal.

    Args:
        out: folder for ``eval.json``, ``episodes.csv``, ``eval.md`` and the plots.
        policy: a run directory or model ``.zip``; ``None`` with no ``baseline`` evaluates the
            shipped policy.
        baseline: a name in ``prosthesis_grasp.policies.baselines.BASELINES`` instead.
        split: ``seen`` or ``unseen`` objects.
        episodes: episodes per seed.
        seeds: evaluation seeds (success is reported as mean +/- std over them).
        base_seed: the evaluation's seed; the same arguments give the same results.
        env_overrides: env keyword arguments replacing the policy's (``camera``, ``obs_noise``,
            ``action_noise`` as fractions, ``emg``, ``autonomy``, ...).
        env_id: the env for a baseline (default: that of the shipped ``mia_grasp`` config);
            a policy always runs on its own run's env id.

    Raises:
        ConfigError: both a policy and a baseline given, or bad counts.
        UnknownNameError: unknown split or baseline.
        PolicyNotFoundError: no policy at ``policy`` (or none shipped yet).
    """
    from prosthesis_grasp.policies.baselines import make_baseline
    from prosthesis_grasp.policies.loading import load_policy

    check_choice("split", split, SPLITS)
    if policy is not None and baseline is not None:
        raise ConfigError(
            f"give a policy or a baseline, not both; got policy {str(policy)!r} and "
            f"baseline {baseline!r}"
        )
    if baseline is None:
        loaded = load_policy(policy)
        config = _policy_config(loaded.config_file, loaded.source)
        if env_id is not None and env_id != config.env_id:
            raise ConfigError(
                f"policy {loaded.name!r} was trained on {config.env_id!r}; got env id {env_id!r}"
            )
        # One intra-op thread (the config's): more threads spin against the renderer's.
        import torch

        torch.set_num_threads(config.torch_threads)
        name = "shipped" if policy is None else loaded.name
        kind, source = "ppo", str(loaded.source)
        monitor = loaded.source.parent / "monitor"
        monitor_dir = monitor if any(monitor.glob("*.monitor.csv")) else None
    else:
        config = load_config(BASELINE_CONFIG, env_id=None)
        if env_id is not None:
            config = config.replace(env_id=env_id)
        name, kind, source, monitor_dir = baseline, "baseline", baseline, None
    env_kwargs = {**config.env_kwargs, **dict(env_overrides or {}), "split": split}
    env = make_single_env(config.env_id, env_kwargs)
    try:
        agent = make_baseline(baseline, env) if baseline is not None else loaded
        logger.info("evaluating %s on %s objects (%s)", name, split, env_kwargs)
        start = time.perf_counter()
        records = run_episodes(
            env, agent, episodes, seeds, base_seed, description=f"eval {name} {split}"
        )
        wall = time.perf_counter() - start
    finally:
        env.close()
    summary = summarize(records)
    meta = {
        "policy": name,
        "kind": kind,
        "source": source,
        "env_id": config.env_id,
        "env_kwargs": env_kwargs,
        "split": split,
        "episodes_per_seed": episodes,
        "seeds": seeds,
        "base_seed": base_seed,
        "git": git_info(),
    }
    files = write_eval_outputs(Path(out), meta, records, summary, monitor_dir=monitor_dir)
    meta_with_time = {**meta, "wall_time_s": wall}
    return EvalResult(meta=meta_with_time, records=records, summary=summary, files=files)
