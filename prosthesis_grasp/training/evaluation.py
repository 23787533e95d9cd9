"""One evaluation end to end: choose the agent and env settings, run the episodes, write outputs."""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.training.config import TrainConfig, load_config
from prosthesis_grasp.training.evaluate import (
    EpisodeRecord,
    make_baseline,
    run_episodes,
    summarize,
)
from prosthesis_grasp.training.provenance import git_info
from prosthesis_grasp.training.report import write_eval_outputs
from prosthesis_grasp.training.vec import make_single_env

__all__ = ["SPLITS", "EvalResult", "evaluate"]

#: Object splits of the grasp env.
SPLITS = ("seen", "unseen")
#: Shipped config whose env settings the scripted baselines run with.
BASELINE_CONFIG = "mia_grasp"


@dataclass(frozen=True)
class EvalResult:
    """What :func:`evaluate` produced.

    Attributes:
        meta: what was evaluated and how (written at the top of ``eval.json``).
        records: every episode.
        summary: the figures (see :func:`~prosthesis_grasp.training.evaluate.summarize`).
        files: the written outputs.
    """

    meta: dict[str, Any]
    records: list[EpisodeRecord]
    summary: dict[str, Any]
    files: list[Path]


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
    verbose: bool = False,
) -> EvalResult:
    """Evaluate a trained policy, the shipped policy, or a scripted baseline; write the outputs.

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
        verbose: print one line per episode.

    Raises:
        ConfigError: both a policy and a baseline given, or bad counts.
        UnknownNameError: unknown split or baseline.
        PolicyNotFoundError: no policy at ``policy`` (or none shipped yet).
    """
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
        progress = None
        if verbose:

            def progress(record: EpisodeRecord) -> None:
                print(
                    f"seed {record.seed_index} episode {record.episode:3d} "
                    f"{record.object:24s} {record.outcome:16s} steps {record.steps}",
                    flush=True,
                )

        start = time.perf_counter()
        records = run_episodes(env, agent, episodes, seeds, base_seed, on_episode=progress)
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
