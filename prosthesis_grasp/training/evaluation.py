"""Evaluating a trained policy or a scripted baseline: protocol v2, summary figures, outputs.

:func:`evaluate` is one evaluation end to end: it chooses the agent and the env settings, builds
the evaluation plan (:func:`make_plan`), runs it in one or more worker processes
(:func:`run_plan`), summarises the episodes (:func:`summarize`) and writes the outputs
(:func:`write_eval_outputs`; the tables and plots come from
:mod:`~prosthesis_grasp.training.report`). :func:`compare` runs two agents on the same plan and
writes their paired comparison (:func:`compare_records`).

Protocol v2. An evaluation plan lists ``(object, k, reset seed)``: the same number of episodes
for every object of the split, episode ``k`` of object ``name`` reset with
``env.reset(seed=plan_seed(b, name, k), options={"object": name})``, where
``plan_seed(b, name, k)`` is the first word of
``numpy.random.SeedSequence([b, zlib.crc32(name), k]).generate_state(1)`` for base seed ``b``.
The seed depends on nothing else (not on the agent, the other objects, their order, the
number of episodes or the worker that runs the episode), so every agent evaluated with the same
base seed meets the same episodes: their outcomes are paired, and one episode can be replayed
alone from its record. A target of ``episodes`` per split is rounded up to a whole number per
object (300 on 27 objects: 12 each, 324). With ``seeds`` S the plan holds S groups of those
episodes (``k`` of group ``s`` is ``s * K .. (s + 1) * K - 1``), so a longer evaluation starts
with the episodes of a shorter one.
"""

from __future__ import annotations

import contextlib
import csv
import json
import logging
import math
import multiprocessing
import time
import zlib
from collections.abc import Callable, Generator, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray
from tqdm import tqdm

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp._registration import VERSIONS, latest_version, same_environment
from prosthesis_grasp.envs.rewards import OUTCOMES
from prosthesis_grasp.envs.visibility import VISIBILITY_BUCKETS, visibility_bucket
from prosthesis_grasp.errors import ConfigError, DataFormatError, UnknownNameError
from prosthesis_grasp.training.config import TrainConfig, load_config
from prosthesis_grasp.training.provenance import git_info
from prosthesis_grasp.training.vec import make_single_env

__all__ = [
    "BASELINE_CONFIG",
    "DEFAULT_EPISODES",
    "END_INFO_KEYS",
    "EVAL_FILES",
    "NOT_IN_VIEW",
    "OPTIONAL_END_INFO_KEYS",
    "OUTCOMES",
    "PROTOCOL_VERSION",
    "SPLITS",
    "VISIBILITY_BUCKETS",
    "Agent",
    "AgentSpec",
    "EpisodeRecord",
    "EvalResult",
    "PlannedEpisode",
    "ResolvedAgent",
    "compare",
    "compare_records",
    "evaluate",
    "load_records",
    "make_plan",
    "pair_records",
    "parse_agent_spec",
    "plan_objects_of",
    "plan_seed",
    "resolve_agent",
    "run_episodes",
    "run_plan",
    "summarize",
    "write_eval_outputs",
]

logger = logging.getLogger(__name__)

#: Keys the env's ``info`` must hold at the end of an episode.
END_INFO_KEYS = ("outcome", "is_success", "object", "category", "time_to_grasp")
#: Keys the env's last ``info`` may hold: an env that does not measure the object's visible
#: fraction (a stand-in, a plant without a scene camera model) leaves it out and its records
#: hold NaN, counted with :data:`NOT_IN_VIEW`.
OPTIONAL_END_INFO_KEYS = ("visible_fraction",)
#: The row of the visibility table (``summary["by_visibility"]``) for episodes whose visible
#: fraction is NaN: the object was not in the wrist camera's view before the grasp, or the
#: fraction was not measured (an older record, an env without it).
NOT_IN_VIEW = "not in view"
#: Object splits of the grasp env.
SPLITS = ("seen", "unseen")
#: Shipped config whose env settings the scripted baselines run with.
BASELINE_CONFIG = "mia_grasp"
#: Files :func:`write_eval_outputs` always writes (the learning curve only for a trained run).
EVAL_FILES = ("eval.json", "episodes.csv", "eval.md", "per_object.png")
#: Files :func:`compare` writes beside the two agents' evaluation folders.
COMPARE_FILES = ("compare.json", "compare.md")
#: Version of the evaluation protocol written into every ``eval.json``.
PROTOCOL_VERSION = 2
#: Default episodes per split: the Wilson interval of a rate near 90 % over 300 episodes is
#: 86.1-92.9 %, about +/- 3.4 points, so a claim of ">= 90 %" is resolved to a few points
#: (160 episodes give +/- 4.8).
DEFAULT_EPISODES = 300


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


# ------------------------------------------------------------------------------ the plan
def plan_seed(base_seed: int, name: str, k: int) -> int:
    """The reset seed of episode ``k`` of object ``name`` (see the module docstring)."""
    words = [int(base_seed), zlib.crc32(name.encode("utf-8")), int(k)]
    return int(np.random.SeedSequence(words).generate_state(1)[0])


@dataclass(frozen=True)
class PlannedEpisode:
    """One episode of an evaluation plan.

    Attributes:
        object: catalog name the env is reset with (``options={"object": object}``).
        k: the episode's index among those of its object (0 .. per object - 1).
        reset_seed: ``plan_seed(base_seed, object, k)``.
        seed_index: the group of ``k`` (``k // episodes per object and seed``).
        episode: the episode's index within its seed group, in plan order.
    """

    object: str
    k: int
    reset_seed: int
    seed_index: int
    episode: int


def _positive(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ConfigError(f"{name} must be a positive integer; got {value!r}")
    return value


def _check_counts(episodes: int | None, episodes_per_object: int | None, seeds: int) -> None:
    if episodes is not None and episodes_per_object is not None:
        raise ConfigError(
            f"give episodes (a target per split) or episodes per object, not both; got "
            f"{episodes!r} and {episodes_per_object!r}"
        )
    if episodes is not None:
        _positive("episodes", episodes)
    if episodes_per_object is not None:
        _positive("episodes per object", episodes_per_object)
    _positive("seeds", seeds)


def make_plan(
    objects: Sequence[str],
    base_seed: int = 0,
    *,
    episodes: int | None = None,
    episodes_per_object: int | None = None,
    seeds: int = 1,
) -> list[PlannedEpisode]:
    """The evaluation plan over ``objects`` (see the module docstring).

    Give ``episodes`` (a target per seed, rounded up to a whole number per object) or
    ``episodes_per_object`` (per seed), not both; neither means :data:`DEFAULT_EPISODES`. The
    plan runs seed group by seed group, within one round by round (``k``), within one round in
    the order of ``objects``.

    Raises:
        ConfigError: no objects, a repeated object, both counts given, or a count that is not a
            positive integer.
    """
    _check_counts(episodes, episodes_per_object, seeds)
    names = [str(n) for n in objects]
    if not names:
        raise ConfigError("an evaluation plan needs at least one object; got none")
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ConfigError(f"an evaluation plan lists each object once; repeated: {repeated}")
    if episodes_per_object is None:
        target = DEFAULT_EPISODES if episodes is None else episodes
        per_object = -(-target // len(names))
    else:
        per_object = episodes_per_object
    plan = []
    for seed_index in range(seeds):
        episode = 0
        for j in range(per_object):
            k = seed_index * per_object + j
            for name in names:
                seed = plan_seed(base_seed, name, k)
                plan.append(PlannedEpisode(name, k, seed, seed_index, episode))
                episode += 1
    return plan


# ------------------------------------------------------------------------------ records
@dataclass(frozen=True)
class EpisodeRecord:
    """One evaluated episode.

    Attributes:
        seed_index: which seed group of the plan (0 .. seeds - 1).
        episode: episode index within that seed group, in plan order.
        k: the episode's index among those of its object in the plan.
        reset_seed: the seed passed to ``env.reset``.
        object: catalog name of the object (the plan's, which the env confirmed).
        category: the object's category.
        outcome: one of :data:`OUTCOMES` (as the env reported it).
        is_success: whether the grasp succeeded.
        time_to_grasp: s from the episode start to a successful grasp (NaN if none).
        steps: control steps taken.
        episode_return: sum of rewards.
        visible_fraction: how much of the object's projected area the wrist camera saw at its
            last looks before the grasp was triggered, in [0, 1]
            (:mod:`~prosthesis_grasp.envs.visibility`, the env's ``info["visible_fraction"]``);
            NaN when the object was not in view, or for a record of an env or a version that
            did not measure it (records saved before the field existed load with NaN).
    """

    seed_index: int
    episode: int
    k: int
    reset_seed: int
    object: str
    category: str
    outcome: str
    is_success: bool
    time_to_grasp: float
    steps: int
    episode_return: float
    visible_fraction: float = math.nan

    def __post_init__(self) -> None:
        value = float(self.visible_fraction)
        if not (math.isnan(value) or 0.0 <= value <= 1.0):
            raise DataFormatError(
                f"an episode's visible fraction must lie in [0, 1] or be NaN; got "
                f"{self.visible_fraction!r}"
            )
        object.__setattr__(self, "visible_fraction", value)

    def to_dict(self) -> dict[str, Any]:
        """Return the record as JSON-friendly values (NaN as ``None``)."""
        out = asdict(self)
        for key in ("time_to_grasp", "visible_fraction"):
            if not math.isfinite(out[key]):
                out[key] = None
        return out

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> EpisodeRecord:
        """The record of :meth:`to_dict`'s values (``None`` time to grasp or visible fraction
        as NaN; a record without ``visible_fraction``, saved before it existed, as NaN).

        Raises:
            DataFormatError: a field missing or of the wrong kind, or a visible fraction
                outside [0, 1].
        """
        names = [f.name for f in fields(cls) if f.name != "visible_fraction"]
        missing = [n for n in names if n not in values]
        if missing:
            raise DataFormatError(
                f"an episode record lacks {missing}; a record holds {names}; got {dict(values)}"
            )
        try:
            ttg = values["time_to_grasp"]
            visible = values.get("visible_fraction")
            return cls(
                seed_index=int(values["seed_index"]),
                episode=int(values["episode"]),
                k=int(values["k"]),
                reset_seed=int(values["reset_seed"]),
                object=str(values["object"]),
                category=str(values["category"]),
                outcome=str(values["outcome"]),
                is_success=bool(values["is_success"]),
                time_to_grasp=float("nan") if ttg is None else float(ttg),
                steps=int(values["steps"]),
                episode_return=float(values["episode_return"]),
                visible_fraction=math.nan if visible is None else float(visible),
            )
        except DataFormatError:
            raise
        except (TypeError, ValueError) as exc:
            raise DataFormatError(f"bad episode record {dict(values)}: {exc}") from exc


@dataclass(frozen=True)
class EvalResult:
    """What :func:`evaluate` produced.

    Attributes:
        meta: what was evaluated and how (written at the top of ``eval.json``).
        records: every episode, in plan order.
        summary: the figures (see :func:`summarize`).
        files: the written outputs.
    """

    meta: dict[str, Any]
    records: list[EpisodeRecord]
    summary: dict[str, Any]
    files: list[Path]


# ------------------------------------------------------------------------------ agents
@dataclass(frozen=True)
class AgentSpec:
    """An agent as a worker process can rebuild it: a scripted baseline or a PPO policy.

    Attributes:
        kind: ``baseline`` or ``ppo``.
        source: the baseline's name, or the policy's run directory or model ``.zip``
            (``None``: the shipped policy).
    """

    kind: str
    source: str | None = None

    def build(self, env: Any) -> Agent:
        """The agent for ``env`` (a baseline reads the env's hand; a policy is loaded)."""
        if self.kind == "baseline":
            from prosthesis_grasp.policies.baselines import make_baseline

            return make_baseline(str(self.source), env)
        from prosthesis_grasp.policies.loading import load_policy

        return load_policy(self.source)


def _agent_kwargs(spec: AgentSpec) -> dict[str, Any]:
    """The ``policy`` / ``baseline`` arguments of :func:`evaluate` for ``spec``."""
    if spec.kind == "baseline":
        return {"baseline": spec.source}
    return {"policy": spec.source}


def parse_agent_spec(text: str) -> AgentSpec:
    """Read an agent spec: ``shipped``, a baseline's name, or a run directory / model ``.zip``.

    Raises:
        UnknownNameError: none of these (lists what is accepted).
    """
    from prosthesis_grasp.policies.baselines import BASELINES

    if text == "shipped":
        return AgentSpec("ppo", None)
    if text in BASELINES:
        return AgentSpec("baseline", text)
    path = Path(text)
    if path.is_dir() or (path.suffix == ".zip" and path.is_file()):
        return AgentSpec("ppo", str(path))
    raise UnknownNameError(
        f"no agent {text!r}: an agent spec is 'shipped', a baseline "
        f"({', '.join(sorted(BASELINES))}), an existing run directory or model .zip, or (for "
        "--compare) a saved eval.json"
    )


# ------------------------------------------------------------------------------ episodes
def _end_info(info: Mapping[str, Any], reset_seed: int) -> dict[str, Any]:
    missing = [key for key in END_INFO_KEYS if key not in info]
    if missing:
        raise DataFormatError(
            f"the env's final info of the episode reset with seed {reset_seed} lacks "
            f"{missing}; an episode's last info must hold {list(END_INFO_KEYS)}"
        )
    ttg = info["time_to_grasp"]
    visible = info.get("visible_fraction")
    try:
        fraction = math.nan if visible is None else float(visible)
    except (TypeError, ValueError):
        fraction = -1.0  # refused below
    if not (math.isnan(fraction) or 0.0 <= fraction <= 1.0):
        raise DataFormatError(
            f"the env's final info of the episode reset with seed {reset_seed} has visible "
            f"fraction {visible!r}; it must lie in [0, 1] or be NaN / None (not in view)"
        )
    return {
        "object": str(info["object"]),
        "category": str(info["category"]),
        "outcome": str(info["outcome"]),
        "is_success": bool(info["is_success"]),
        "time_to_grasp": float("nan") if ttg is None else float(ttg),
        "visible_fraction": fraction,
    }


def _run_episode(env: Any, agent: Agent, planned: PlannedEpisode, max_steps: int) -> EpisodeRecord:
    """One deterministic-policy episode of the plan."""
    seed = planned.reset_seed
    obs, _ = env.reset(seed=seed, options={"object": planned.object})
    env.action_space.seed(seed)
    # An agent drawing from its own Generator (the random baseline) draws from the episode's
    # seed, so that its actions depend on the episode, not on the episodes its process ran.
    if isinstance(getattr(agent, "rng", None), np.random.Generator):
        agent.rng = np.random.default_rng(seed)  # type: ignore[attr-defined]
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
                f"the episode reset with seed {seed} did not end within {max_steps} steps"
            )
    end = _end_info(info, seed)
    if end["object"] != planned.object:
        raise DataFormatError(
            f"the episode reset with seed {seed} and object {planned.object!r} ran object "
            f"{end['object']!r}; the env must honour reset(options={{'object': name}})"
        )
    return EpisodeRecord(
        seed_index=planned.seed_index,
        episode=planned.episode,
        k=planned.k,
        reset_seed=seed,
        steps=steps,
        episode_return=total,
        **end,
    )


def _log_record(record: EpisodeRecord) -> None:
    logger.info(
        "seed %d episode %3d %-24s %-16s steps %d",
        record.seed_index,
        record.episode,
        record.object,
        record.outcome,
        record.steps,
    )


def run_episodes(
    env: Any,
    agent: Agent,
    plan: Sequence[PlannedEpisode],
    *,
    max_steps: int = 10_000,
    on_episode: Callable[[EpisodeRecord], None] | None = None,
    description: str = "episodes",
) -> list[EpisodeRecord]:
    """Run the plan's episodes in this process, in plan order, with the deterministic policy.

    A progress bar counts the episodes on a terminal (none when stderr is not one); each
    episode is logged at ``INFO`` level.

    Args:
        env: a gymnasium env (its episodes must end, with :data:`END_INFO_KEYS` in the last info,
            on the object ``reset(options={"object": name})`` names).
        agent: what acts (``predict(obs, deterministic=True)``).
        plan: the episodes (see :func:`make_plan`).
        max_steps: an episode longer than this is an error.
        on_episode: called with each record as it is made.
        description: the progress bar's label.

    Raises:
        ConfigError: an empty plan or ``max_steps`` not a positive integer.
        DataFormatError: an episode's last info lacks a key, names another object than the
            plan's, or an episode does not end.
    """
    _positive("max_steps", max_steps)
    if not plan:
        raise ConfigError("the evaluation plan holds no episodes")
    records: list[EpisodeRecord] = []
    with tqdm(total=len(plan), desc=description, unit="episode", disable=None) as bar:
        for planned in plan:
            record = _run_episode(env, agent, planned, max_steps)
            records.append(record)
            _log_record(record)
            bar.update(1)
            if on_episode is not None:
                on_episode(record)
    return records


#: State of an evaluation worker process: its settings, then (from its first episode) its env
#: and agent.
_WORKER: dict[str, Any] = {}


def _worker_start(
    spec: AgentSpec,
    env_id: str,
    env_kwargs: Mapping[str, Any],
    torch_threads: int,
    max_steps: int,
    wrap_env: Callable[[Any], Any] | None = None,
) -> None:
    """Initialise an evaluation worker; its env and agent are built on its first episode."""
    _WORKER.clear()
    _WORKER.update(
        spec=spec,
        env_id=env_id,
        env_kwargs=dict(env_kwargs),
        torch_threads=torch_threads,
        max_steps=max_steps,
        wrap_env=wrap_env,
    )


def _worker_episode(planned: PlannedEpisode) -> EpisodeRecord:
    """Run one planned episode in a worker process."""
    if "env" not in _WORKER:
        if _WORKER["spec"].kind == "ppo":
            # One intra-op thread each (the config's): more threads spin against the renderer's
            # and the other workers'.
            import torch

            torch.set_num_threads(_WORKER["torch_threads"])
        env = make_single_env(_WORKER["env_id"], _WORKER["env_kwargs"])
        if _WORKER["wrap_env"] is not None:
            env = _WORKER["wrap_env"](env)
        _WORKER["env"] = env
        _WORKER["agent"] = _WORKER["spec"].build(env)
    return _run_episode(_WORKER["env"], _WORKER["agent"], planned, _WORKER["max_steps"])


def run_plan(
    spec: AgentSpec,
    env_id: str,
    env_kwargs: Mapping[str, Any],
    plan: Sequence[PlannedEpisode],
    *,
    workers: int | None = 1,
    torch_threads: int = 1,
    max_steps: int = 10_000,
    description: str = "episodes",
    env: Any = None,
    agent: Agent | None = None,
    ray_address: str | None = None,
    wrap_env: Callable[[Any], Any] | None = None,
) -> list[EpisodeRecord]:
    """Run the plan with ``spec``'s agent on ``workers`` processes; return records in plan order.

    With one worker and no Ray the episodes run in this process. With more, each episode is a
    task of a pool of spawned processes (a forked MuJoCo GL context is not usable; the
    environment, ``MUJOCO_GL`` included, is inherited), each building its own env and agent on
    its first episode. With ``ray_address`` the workers are Ray actors on that cluster instead
    (see :func:`~prosthesis_grasp.training.cluster.ray_episodes`; ``workers`` ``None``: one per
    CPU of the cluster). Either way the records are
    put back into plan order, so the result equals a serial run's. A progress bar (on a
    terminal) advances as episodes finish; each is logged at ``INFO``. ``env`` (one local
    worker only) is an env built with these settings to run in, left open, and ``agent`` the
    agent ``spec`` builds, already built. ``wrap_env`` (local processes only, picklable for a
    pool) wraps each worker's env before its agent is built, e.g. to record every step
    (:mod:`prosthesis_grasp.datasets`).

    Raises:
        ConfigError: ``workers`` not a positive integer, an empty plan, a bad Ray address, or
            ``wrap_env`` with a Ray address.
        ClusterError: the Ray cluster cannot be reached or lost a worker.
        DataFormatError: see :func:`run_episodes`.
    """
    if workers is not None or ray_address is None:
        _positive("workers", workers)
    _positive("max_steps", max_steps)
    if not plan:
        raise ConfigError("the evaluation plan holds no episodes")
    if ray_address is not None and wrap_env is not None:
        raise ConfigError(
            f"an env wrapper runs in local worker processes only; got one with Ray address "
            f"{ray_address!r}"
        )
    if ray_address is not None:
        from prosthesis_grasp.training.cluster import ray_cluster, ray_episodes

        with ray_cluster(ray_address):
            finished = ray_episodes(
                spec,
                env_id,
                env_kwargs,
                plan,
                workers=workers,
                torch_threads=torch_threads,
                max_steps=max_steps,
            )
            return _collect(finished, len(plan), description)
    if workers == 1:
        if spec.kind == "ppo":
            import torch

            torch.set_num_threads(torch_threads)
        own = env is None
        run_env = make_single_env(env_id, env_kwargs) if env is None else env
        if wrap_env is not None:
            run_env = wrap_env(run_env)
        try:
            acting = spec.build(run_env) if agent is None else agent
            return run_episodes(run_env, acting, plan, max_steps=max_steps, description=description)
        finally:
            if own:
                run_env.close()
    assert workers is not None
    finished = _pool_episodes(
        spec, env_id, env_kwargs, plan, workers, torch_threads, max_steps, wrap_env
    )
    return _collect(finished, len(plan), description)


def _pool_episodes(
    spec: AgentSpec,
    env_id: str,
    env_kwargs: Mapping[str, Any],
    plan: Sequence[PlannedEpisode],
    workers: int,
    torch_threads: int,
    max_steps: int,
    wrap_env: Callable[[Any], Any] | None = None,
) -> Generator[tuple[int, EpisodeRecord], None, None]:
    """Yield ``(plan index, record)`` as a pool of spawned processes finishes the episodes; the
    pool's pending episodes are cancelled when the iterator is closed early."""
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(
        max_workers=min(workers, len(plan)),
        mp_context=context,
        initializer=_worker_start,
        initargs=(spec, env_id, dict(env_kwargs), torch_threads, max_steps, wrap_env),
    ) as pool:
        futures = {pool.submit(_worker_episode, planned): i for i, planned in enumerate(plan)}
        try:
            for future in as_completed(futures):
                yield futures[future], future.result()
        finally:
            for future in futures:
                future.cancel()


def _collect(
    finished: Generator[tuple[int, EpisodeRecord], None, None], n: int, description: str
) -> list[EpisodeRecord]:
    """Put the records ``finished`` yields (in any order) back into plan order, logging each and
    advancing a progress bar; the iterator is closed on an error (its workers stop)."""
    records: list[EpisodeRecord | None] = [None] * n
    with (
        contextlib.closing(finished),
        tqdm(total=n, desc=description, unit="episode", disable=None) as bar,
    ):
        for index, record in finished:
            records[index] = record
            _log_record(record)
            bar.update(1)
    missing = [i for i, r in enumerate(records) if r is None]
    if missing:
        raise DataFormatError(f"the workers returned no record of planned episodes {missing}")
    return [r for r in records if r is not None]


# ------------------------------------------------------------------------------ figures
def _rate_table(records: Sequence[EpisodeRecord], key: str) -> dict[str, dict[str, Any]]:
    from prosthesis_grasp.training.report import wilson_interval

    table: dict[str, dict[str, Any]] = {}
    for name in sorted({getattr(r, key) for r in records}):
        group = [r for r in records if getattr(r, key) == name]
        successes = sum(r.is_success for r in group)
        row: dict[str, Any] = {
            "episodes": len(group),
            "success_rate": successes / len(group),
            "wilson_95": list(wilson_interval(successes, len(group))),
        }
        if key == "object":
            row["category"] = group[0].category
        table[name] = row
    return table


def _visibility_table(records: Sequence[EpisodeRecord]) -> dict[str, dict[str, Any]]:
    """Success by the bin of the visible fraction (:data:`VISIBILITY_BUCKETS`), then the
    episodes without one (:data:`NOT_IN_VIEW`); an empty bin has rate and interval ``None``."""
    from prosthesis_grasp.training.report import wilson_interval

    groups: dict[str, list[EpisodeRecord]] = {label: [] for label, _, _ in VISIBILITY_BUCKETS}
    groups[NOT_IN_VIEW] = []
    for record in records:
        groups[visibility_bucket(record.visible_fraction) or NOT_IN_VIEW].append(record)
    bounds = {label: [low, high] for label, low, high in VISIBILITY_BUCKETS}
    table: dict[str, dict[str, Any]] = {}
    for label, group in groups.items():
        successes = sum(r.is_success for r in group)
        table[label] = {
            "bounds": bounds.get(label),
            "episodes": len(group),
            "successes": successes,
            "success_rate": successes / len(group) if group else None,
            "wilson_95": list(wilson_interval(successes, len(group))) if group else None,
        }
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

    ``success`` holds the pooled rate (``rate``, of ``successes``), its Wilson 95 % interval
    (``wilson_95``), the mean of the per-object rates with its bootstrap interval over objects
    (``object_mean``, ``object_mean_95``; see :mod:`~prosthesis_grasp.training.stats`), and
    each seed group's rate with their mean and standard deviation (``per_seed``, ``mean``,
    ``std``, ``ddof=0``); ``outcomes`` the fraction of all episodes per outcome (every name of
    :data:`OUTCOMES`, then any other the env reported); ``time_to_grasp`` (s) statistics over
    successful episodes; ``per_object`` and ``per_category`` success rates with their Wilson
    intervals; ``by_visibility`` the success rate with its Wilson interval per bin of the
    episodes' visible fraction (``0-25 %`` holds ``[0, 0.25)``, ``25-50 %`` ``[0.25, 0.5)``,
    ``50-75 %`` ``[0.5, 0.75)``, ``75-100 %`` ``[0.75, 1]``; :data:`VISIBILITY_BUCKETS`), then
    :data:`NOT_IN_VIEW` for those without one; ``visible_fraction`` its statistics over the
    episodes that have one.

    Raises:
        ConfigError: no records.
    """
    from prosthesis_grasp.training.report import wilson_interval
    from prosthesis_grasp.training.stats import bootstrap_object_mean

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
    successes = sum(r.is_success for r in records)
    object_mean, object_ci = bootstrap_object_mean(
        [r.object for r in records], [r.is_success for r in records]
    )
    return {
        "episodes": len(records),
        "seeds": len(seed_indices),
        "objects": len({r.object for r in records}),
        "success": {
            "successes": successes,
            "rate": successes / len(records),
            "wilson_95": list(wilson_interval(successes, len(records))),
            "object_mean": object_mean,
            "object_mean_95": list(object_ci),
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
        "visible_fraction": _stats(
            [r.visible_fraction for r in records if not math.isnan(r.visible_fraction)]
        ),
        "by_visibility": _visibility_table(records),
    }


def pair_records(
    records_a: Sequence[EpisodeRecord], records_b: Sequence[EpisodeRecord]
) -> list[tuple[EpisodeRecord, EpisodeRecord]]:
    """Pair two evaluations' records episode by episode (by object and ``k``, in A's order).

    Raises:
        ConfigError: the evaluations did not run the same plan: an episode of one that the
            other lacks, or the same episode reset with different seeds (named in the message).
    """
    if not records_a or not records_b:
        raise ConfigError(
            f"a paired comparison needs episodes of both agents; got {len(records_a)} and "
            f"{len(records_b)}"
        )
    by_key: dict[tuple[str, int], EpisodeRecord] = {}
    for record in records_b:
        by_key[(record.object, record.k)] = record
    keys_a = [(r.object, r.k) for r in records_a]
    for label, keys, others in (("A", keys_a, set(by_key)), ("B", list(by_key), set(keys_a))):
        extra = [key for key in keys if key not in others]
        if extra:
            name, k = extra[0]
            raise ConfigError(
                f"the evaluations are not paired: {label} ran episode k={k} of {name!r}, which "
                f"the other did not ({len(extra)} such episodes); evaluate both with the same "
                "plan (same split, objects, episode counts and base seed)"
            )
    if len(set(keys_a)) != len(keys_a) or len(by_key) != len(records_b):
        raise ConfigError("the evaluations are not paired: an episode (object, k) appears twice")
    pairs = []
    for record in records_a:
        other = by_key[(record.object, record.k)]
        if other.reset_seed != record.reset_seed:
            raise ConfigError(
                f"the evaluations are not paired: episode k={record.k} of {record.object!r} "
                f"was reset with seed {record.reset_seed} in A and {other.reset_seed} in B; "
                "evaluate both with the same base seed"
            )
        pairs.append((record, other))
    return pairs


def compare_records(records_a: Sequence[EpisodeRecord], records_b: Sequence[EpisodeRecord]) -> Any:
    """The paired comparison of two evaluations of the same plan (A minus B).

    Returns:
        a :class:`~prosthesis_grasp.training.stats.PairedComparison`.

    Raises:
        ConfigError: the records are not paired (see :func:`pair_records`).
    """
    from prosthesis_grasp.training.stats import paired_comparison

    pairs = pair_records(records_a, records_b)
    return paired_comparison(
        [a.object for a, _ in pairs],
        [a.is_success for a, _ in pairs],
        [b.is_success for _, b in pairs],
    )


def _clean(value: Any) -> Any:
    """Replace NaN / infinity by ``None`` so that the JSON is standard."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, Mapping):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    return value


def _write_json(path: Path, value: Any) -> Path:
    path.write_text(json.dumps(_clean(value), indent=2, allow_nan=False) + "\n", encoding="utf-8")
    return path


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
    written.append(_write_json(out / "eval.json", report))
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


def load_records(path: Path) -> tuple[dict[str, Any], list[EpisodeRecord]]:
    """Read an ``eval.json`` written by :func:`write_eval_outputs`: its meta and its records.

    Raises:
        DataFormatError: not such a file (unreadable, not JSON, no episodes, bad records).
    """
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise DataFormatError(f"cannot read the saved evaluation {str(path)!r}: {exc}") from exc
    if not isinstance(data, dict) or not isinstance(data.get("episodes"), list):
        raise DataFormatError(
            f"{str(path)!r} is not an eval.json of `prosthesis-grasp eval` (no 'episodes' list)"
        )
    if data.get("protocol", {}).get("version") != PROTOCOL_VERSION:
        raise DataFormatError(
            f"{str(path)!r} was not written with evaluation protocol v{PROTOCOL_VERSION} (its "
            f"'protocol' is {data.get('protocol')!r}); its episodes cannot be paired: "
            "evaluate the agent again"
        )
    meta = {k: v for k, v in data.items() if k not in ("episodes", "summary")}
    return meta, [EpisodeRecord.from_dict(row) for row in data["episodes"]]


# ------------------------------------------------------------------------------ evaluations
def _policy_config(config_file: Path | None, source: Path) -> TrainConfig:
    if config_file is None:
        raise ConfigError(
            f"policy {str(source)!r} has no config.yaml beside it (or in its run directory), "
            "so its env id and env settings are unknown; evaluate a run directory written by "
            "`prosthesis-grasp train`"
        )
    return load_config(config_file)


@dataclass(frozen=True)
class ResolvedAgent:
    """An agent and the training config whose env settings its episodes run with.

    Attributes:
        spec: how a worker process rebuilds the agent.
        config: the policy's own training config, or the shipped :data:`BASELINE_CONFIG` for a
            baseline (with its env id replaced by the one asked for).
        name: the agent's label (``shipped``, the run's name, the baseline's name).
        kind: ``ppo`` or ``baseline``.
        source: the policy's model file, or the baseline's name.
        loaded: the loaded policy (``None`` for a baseline).
        monitor_dir: the trained run's episode logs, when it has them.
    """

    spec: AgentSpec
    config: TrainConfig
    name: str
    kind: str
    source: str
    loaded: Any = None
    monitor_dir: Path | None = None


def plan_objects_of(env: Any, split: str, objects: Sequence[str] | None = None) -> list[str]:
    """The objects of a plan on ``env``'s split: ``objects`` (a subset of the split's,
    checked), or all of the split's in the env's order.

    Raises:
        UnknownNameError: an object not in the split (lists the split's objects).
    """
    split_objects = [str(n) for n in env.unwrapped.object_names]
    for obj in objects or ():
        if str(obj) not in split_objects:
            raise UnknownNameError(
                f"no object {str(obj)!r} in the {split} split; its objects are: "
                f"{', '.join(split_objects)}"
            )
    return split_objects if objects is None else [str(n) for n in objects]


def resolve_agent(
    *,
    policy: str | Path | None = None,
    baseline: str | None = None,
    env_id: str | None = None,
) -> ResolvedAgent:
    """The agent :func:`evaluate` runs for these arguments, with its config (a policy is loaded).

    A policy runs on ``env_id``, by default the latest version of the env it was trained on
    (:func:`~prosthesis_grasp._registration.latest_version`), so that a policy and a baseline
    evaluated with the defaults run by the same rules.

    Raises:
        ConfigError: both a policy and a baseline, a policy without its config, or an env id
            that is not a version of the policy's env.
        UnknownNameError: an unknown baseline.
        PolicyNotFoundError: no policy at ``policy`` (or none shipped yet).
    """
    from prosthesis_grasp.policies.baselines import BASELINES
    from prosthesis_grasp.policies.loading import load_policy

    if policy is not None and baseline is not None:
        raise ConfigError(
            f"give a policy or a baseline, not both; got policy {str(policy)!r} and "
            f"baseline {baseline!r}"
        )
    if baseline is not None:
        check_choice("baseline", baseline, BASELINES)
        config = load_config(BASELINE_CONFIG, env_id=None)
        if env_id is not None:
            config = config.replace(env_id=env_id)
        return ResolvedAgent(
            AgentSpec("baseline", baseline), config, baseline, "baseline", baseline
        )
    loaded = load_policy(policy)
    config = _policy_config(loaded.config_file, loaded.source)
    run_on = latest_version(config.env_id) if env_id is None else env_id
    if not same_environment(config.env_id, run_on):
        raise ConfigError(
            f"policy {loaded.name!r} was trained on {config.env_id!r}; got env id {env_id!r} "
            f"(a policy runs on any version of the env it was trained on: "
            f"{', '.join(VERSIONS) if config.env_id in VERSIONS else config.env_id})"
        )
    if run_on != config.env_id:
        logger.info(
            "policy %r was trained on %s and runs on %s (the versions differ in their reward only)",
            loaded.name,
            config.env_id,
            run_on,
        )
        config = config.replace(env_id=run_on)
    monitor = loaded.source.parent / "monitor"
    return ResolvedAgent(
        spec=AgentSpec("ppo", None if policy is None else str(policy)),
        config=config,
        name="shipped" if policy is None else loaded.name,
        kind="ppo",
        source=str(loaded.source),
        loaded=loaded,
        monitor_dir=monitor if any(monitor.glob("*.monitor.csv")) else None,
    )


def evaluate(
    out: Path,
    *,
    policy: str | Path | None = None,
    baseline: str | None = None,
    split: str = "seen",
    episodes: int | None = None,
    episodes_per_object: int | None = None,
    seeds: int = 1,
    base_seed: int = 0,
    env_overrides: Mapping[str, Any] | None = None,
    env_id: str | None = None,
    objects: Sequence[str] | None = None,
    workers: int | None = 1,
    ray_address: str | None = None,
) -> EvalResult:
    """Evaluate a trained policy, the shipped policy, or a scripted baseline; write the outputs.

    The episodes are those of :func:`make_plan` over the split's objects (the same for every
    agent with the same arguments). Each episode is logged at ``INFO`` level; a progress bar
    counts them on a terminal.

    Args:
        out: folder for ``eval.json``, ``episodes.csv``, ``eval.md`` and the plots.
        policy: a run directory or model ``.zip``; ``None`` with no ``baseline`` evaluates the
            shipped policy.
        baseline: a name in ``prosthesis_grasp.policies.baselines.BASELINES`` instead.
        split: ``seen`` or ``unseen`` objects.
        episodes: target episodes per seed, rounded up to a whole number per object
            (default :data:`DEFAULT_EPISODES`).
        episodes_per_object: episodes per object and seed instead.
        seeds: seed groups of the plan.
        base_seed: the evaluation's seed; the same arguments give the same results.
        env_overrides: env keyword arguments replacing the policy's (``camera``, ``obs_noise``,
            ``action_noise`` as fractions, ``emg``, ``autonomy``, ...).
        env_id: the env for a baseline (default: that of the shipped ``mia_grasp`` config);
            a policy always runs on its own run's env id.
        objects: the plan's objects, a subset of the split's (default: all of them, in the
            env's order).
        workers: worker processes (1: this process), or Ray actors with ``ray_address``
            (``None``: as many as the cluster has CPUs; Ray only).
        ray_address: run the episodes on this Ray cluster (``local``, ``auto``, ``HOST:PORT``
            or ``ray://HOST:PORT``; see :mod:`~prosthesis_grasp.training.cluster`); the records
            are those of a local run.

    Raises:
        ConfigError: both a policy and a baseline given, or bad counts.
        UnknownNameError: unknown split or baseline, or an object not in the split.
        PolicyNotFoundError: no policy at ``policy`` (or none shipped yet).
        MissingExtraError: ``ray_address`` without Ray installed.
        ClusterError: the Ray cluster cannot be reached or lost a worker.
    """
    check_choice("split", split, SPLITS)
    if workers is None and ray_address is None:
        raise ConfigError("workers None (one per CPU of the cluster) needs a Ray address")
    if workers is not None:
        _positive("workers", workers)
    if ray_address is not None:
        from prosthesis_grasp.training.cluster import import_ray, parse_ray_address

        parse_ray_address(ray_address)
        import_ray()
    _check_counts(episodes, episodes_per_object, seeds)
    resolved = resolve_agent(policy=policy, baseline=baseline, env_id=env_id)
    spec, config, name = resolved.spec, resolved.config, resolved.name
    kind, source, loaded = resolved.kind, resolved.source, resolved.loaded
    env_kwargs = {**config.env_kwargs, **dict(env_overrides or {}), "split": split}
    env: Any = make_single_env(config.env_id, env_kwargs)
    try:
        plan = make_plan(
            plan_objects_of(env, split, objects),
            base_seed,
            episodes=episodes,
            episodes_per_object=episodes_per_object,
            seeds=seeds,
        )
        logger.info("evaluating %s on %d %s episodes (%s)", name, len(plan), split, env_kwargs)
        if ray_address is not None or (workers or 1) > 1:
            # The workers build their own envs; this one only listed the split's objects.
            env.close()
            env = None
        start = time.perf_counter()
        records = run_plan(
            spec,
            config.env_id,
            env_kwargs,
            plan,
            workers=workers,
            torch_threads=config.torch_threads,
            description=f"eval {name} {split}",
            ray_address=ray_address,
            env=env,
            agent=loaded if baseline is None and env is not None else None,
        )
        wall = time.perf_counter() - start
    finally:
        if env is not None:
            env.close()
    summary = summarize(records)
    plan_objects = list(dict.fromkeys(p.object for p in plan))
    meta = {
        "policy": name,
        "kind": kind,
        "source": source,
        "env_id": config.env_id,
        "env_kwargs": env_kwargs,
        "split": split,
        "protocol": {
            "version": PROTOCOL_VERSION,
            "objects": plan_objects,
            "episodes_per_object": len(plan) // len(plan_objects),
            "seeds": seeds,
            "base_seed": base_seed,
        },
        "episodes_per_seed": len(plan) // seeds,
        "seeds": seeds,
        "base_seed": base_seed,
        "git": git_info(),
    }
    files = write_eval_outputs(Path(out), meta, records, summary, monitor_dir=resolved.monitor_dir)
    meta_with_time = {**meta, "wall_time_s": wall, "workers": workers, "ray": ray_address}
    return EvalResult(meta=meta_with_time, records=records, summary=summary, files=files)


@dataclass(frozen=True)
class CompareResult:
    """What :func:`compare` produced.

    Attributes:
        labels: the two agents' labels (A, B).
        metas: each agent's evaluation meta.
        summaries: each agent's summary (see :func:`summarize`).
        comparison: the paired comparison, A minus B
            (:class:`~prosthesis_grasp.training.stats.PairedComparison`).
        files: the written outputs.
    """

    labels: tuple[str, str]
    metas: tuple[dict[str, Any], dict[str, Any]]
    summaries: tuple[dict[str, Any], dict[str, Any]]
    comparison: Any
    files: list[Path]


def _is_saved(text: str) -> bool:
    return text.endswith(".json")


def _distinct_labels(
    a: str, b: str, meta_a: dict[str, Any], meta_b: dict[str, Any]
) -> tuple[str, str]:
    """The two agents' labels, told apart when they are the same agent (a baseline against
    itself under another approach, say): each followed by the env settings in which the two
    evaluations differ, ``close_at_goal (approach=v2_sweep)``; ``A``/``B`` suffixes when none
    do."""
    if a != b:
        return a, b
    kwargs_a = meta_a.get("env_kwargs") or {}
    kwargs_b = meta_b.get("env_kwargs") or {}
    keys = sorted(k for k in set(kwargs_a) | set(kwargs_b) if kwargs_a.get(k) != kwargs_b.get(k))
    if meta_a.get("env_id") != meta_b.get("env_id"):
        keys.insert(0, "env_id")
        kwargs_a = {**kwargs_a, "env_id": meta_a.get("env_id")}
        kwargs_b = {**kwargs_b, "env_id": meta_b.get("env_id")}
    if not keys:
        return f"{a} (A)", f"{b} (B)"

    def settings(kwargs: dict[str, Any]) -> str:
        return ", ".join(f"{k}={kwargs.get(k, 'default')}" for k in keys)

    return f"{a} ({settings(kwargs_a)})", f"{b} ({settings(kwargs_b)})"


def compare(
    out: Path,
    agent_a: str,
    agent_b: str,
    **options: Any,
) -> CompareResult:
    """Evaluate two agents on the same plan (or read their saved records) and compare them.

    Each agent spec is ``shipped``, a baseline's name, a run directory or model ``.zip``
    (evaluated into ``out/<label>/`` with :func:`evaluate` and ``options``), or a saved
    ``eval.json`` of protocol v2 (its records reused). ``out/compare.json`` holds both
    summaries and the comparison, ``out/compare.md`` the paired table.

    Raises:
        UnknownNameError: an agent spec that is none of these.
        ConfigError: the two evaluations are not paired (see :func:`pair_records`), or bad
            options (see :func:`evaluate`).
        DataFormatError: a saved evaluation that cannot be read.
    """
    from prosthesis_grasp.training.report import compare_markdown

    out = Path(out)
    specs = {}
    for text in (agent_a, agent_b):
        if _is_saved(text):
            if not Path(text).is_file():
                raise UnknownNameError(
                    f"no saved evaluation {text!r}: the file does not exist; give an eval.json "
                    "written by `prosthesis-grasp eval`"
                )
        else:
            specs[text] = parse_agent_spec(text)
    saved = {text: load_records(Path(text)) for text in (agent_a, agent_b) if _is_saved(text)}
    if saved:
        # The agent to run follows the saved evaluation's plan, so that the two are paired.
        protocol = next(iter(saved.values()))[0]["protocol"]
        options = {
            **{k: v for k, v in options.items() if k not in ("episodes", "episodes_per_object")},
            "split": next(iter(saved.values()))[0]["split"],
            "objects": protocol["objects"],
            "episodes_per_object": protocol["episodes_per_object"] // protocol["seeds"],
            "seeds": protocol["seeds"],
            "base_seed": protocol["base_seed"],
        }
    labels: list[str] = []
    metas: list[dict[str, Any]] = []
    records: list[list[EpisodeRecord]] = []
    files: list[Path] = []
    for slot, text in (("a", agent_a), ("b", agent_b)):
        if text in saved:
            meta, recs = saved[text]
            logger.info("compare: %s's %d saved episodes from %s", meta["policy"], len(recs), text)
        else:
            spec = specs[text]
            label = "shipped" if spec.source is None else Path(spec.source).stem
            folder = out / (label if label not in labels else f"{label}_{slot}")
            result = evaluate(folder, **_agent_kwargs(spec), **options)
            meta, recs = result.meta, result.records
            files += result.files
        labels.append(str(meta["policy"]))
        metas.append(meta)
        records.append(recs)
    comparison = compare_records(records[0], records[1])
    summaries = (summarize(records[0]), summarize(records[1]))
    setting_keys = ("env_id", "split")
    for key in setting_keys:
        if metas[0].get(key) != metas[1].get(key):
            logger.warning(
                "compare: the agents ran with different %s (%r, %r)",
                key,
                metas[0].get(key),
                metas[1].get(key),
            )
    out.mkdir(parents=True, exist_ok=True)
    pair = _distinct_labels(labels[0], labels[1], metas[0], metas[1])
    report = {
        "protocol": metas[0].get("protocol"),
        "agents": [
            {"label": label, **{k: m.get(k) for k in ("kind", "source", "env_id", "env_kwargs")}}
            for label, m in zip(pair, metas, strict=True)
        ],
        "split": metas[0].get("split"),
        "summaries": {"A": summaries[0], "B": summaries[1]},
        "comparison": comparison.to_dict(),
        "git": git_info(),
    }
    files.append(_write_json(out / "compare.json", report))
    md = out / "compare.md"
    md.write_text(
        compare_markdown(pair, str(metas[0].get("split")), summaries, comparison), encoding="utf-8"
    )
    files.append(md)
    return CompareResult(
        labels=pair,
        metas=(metas[0], metas[1]),
        summaries=summaries,
        comparison=comparison,
        files=files,
    )
