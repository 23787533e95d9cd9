"""Evaluating a trained policy or a scripted baseline: seeded episodes, outcomes, summary figures.

Seed ``k`` of an evaluation with base seed ``b`` resets episode ``i`` with the ``i``-th value of
``numpy.random.SeedSequence([b, k]).generate_state(episodes)``, so the same arguments replay the
same episodes bit for bit, and one episode can be replayed alone from its recorded reset seed.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any, Protocol

import numpy as np

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp.errors import ConfigError, DataFormatError, UnknownNameError

__all__ = [
    "END_INFO_KEYS",
    "OUTCOMES",
    "Agent",
    "EpisodeRecord",
    "episode_seeds",
    "make_baseline",
    "run_episodes",
    "summarize",
]

#: The episode outcome taxonomy of the grasp env, in report order.
OUTCOMES = (
    "success",
    "miss",
    "drop",
    "push",
    "table_collision",
    "early_close",
    "timeout",
    "unstable",
    "cancelled",
)
#: Keys the env's ``info`` must hold at the end of an episode.
END_INFO_KEYS = ("outcome", "is_success", "object", "category", "time_to_grasp")


class Agent(Protocol):
    """Anything with SB3's ``predict``: a loaded PPO policy or a scripted baseline."""

    def predict(self, obs: Any, deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """Return ``(action, state)`` for one observation."""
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


def episode_seeds(base_seed: int, seed_index: int, episodes: int) -> list[int]:
    """Return the reset seeds of ``episodes`` episodes of evaluation seed ``seed_index``."""
    state = np.random.SeedSequence([int(base_seed), int(seed_index)]).generate_state(episodes)
    return [int(s) for s in state]


def make_baseline(name: str, env: Any) -> Agent:
    """Build the scripted baseline ``name`` for ``env`` (``policies.baselines.BASELINES``).

    Raises:
        UnknownNameError: no baseline of that name (lists those that exist), or the baselines
            module is not installed yet.
    """
    try:
        from prosthesis_grasp.policies.baselines import BASELINES
    except ModuleNotFoundError as exc:
        if exc.name != "prosthesis_grasp.policies.baselines":
            raise
        raise UnknownNameError(
            f"no baseline {name!r}: the scripted baselines module "
            "prosthesis_grasp.policies.baselines does not exist yet"
        ) from exc
    check_choice("baseline", name, BASELINES)
    return BASELINES[name](env)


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
) -> list[EpisodeRecord]:
    """Run ``episodes`` deterministic-policy episodes for each of ``seeds`` seeds.

    Args:
        env: a gymnasium env (its episodes must end, with :data:`END_INFO_KEYS` in the last info).
        agent: what acts (``predict(obs, deterministic=True)``).
        episodes: episodes per seed.
        seeds: number of evaluation seeds.
        base_seed: the evaluation's seed (see the module docstring).
        max_steps: an episode longer than this is an error.
        on_episode: called with each record as it is made (progress output).

    Raises:
        ConfigError: ``episodes``, ``seeds`` or ``max_steps`` is not a positive integer.
        DataFormatError: an episode's last info lacks a key, or an episode does not end.
    """
    for name, value in (("episodes", episodes), ("seeds", seeds), ("max_steps", max_steps)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ConfigError(f"{name} must be a positive integer; got {value!r}")
    records: list[EpisodeRecord] = []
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
