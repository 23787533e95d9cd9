"""Training rollouts and evaluation episodes on a Ray cluster.

Two things run on the cluster, each in Ray actors that hold one CPU:

- :class:`RayVecEnv`, a Stable-Baselines3 ``VecEnv`` whose envs live in ``workers`` actors (env
  ``i`` in actor ``i * workers // n_envs``); the learner, the warm start, VecNormalize and the
  checkpoints stay on the driver, so a Ray run is the local pipeline with its envs elsewhere.
  Each actor steps its envs with SB3's own ``DummyVecEnv``, so auto-reset, ``terminal_observation``
  and seeding are exactly those of a local run. Per-env episode logs (``monitor/<i>.monitor.csv``)
  are written by the driver from the ``info["episode"]`` the actors' Monitor wrappers fill in:
  a remote node's disk is not the run directory's.
- :func:`ray_episodes`, the evaluation's planned episodes as tasks of ``workers`` actors, each of
  which builds its env and agent once; the records come back with their plan index, so any
  sharding gives the records of a serial run.

Why SB3 actors and not RLlib: the shipped pipeline (behaviour-cloning warm start and DAgger with
the scripted baseline as labeller, the PointNet extractor, VecNormalize statistics saved beside
each checkpoint, resume) is SB3's; RLlib has its own learner, model catalog, normalisation
connectors and checkpoint format, so every stage would have to be rewritten and the two
pipelines' results could no longer be compared step for step.

:func:`ray_cluster` connects: ``local`` starts a Ray instance on this machine for the call,
``auto`` joins the cluster that ``ray start`` runs on this node, ``HOST:PORT`` a head node's
GCS and ``ray://HOST:PORT`` a Ray Client server. Every node needs this package installed (the
same version), as Ray's workers import it.
"""

from __future__ import annotations

import contextlib
import itertools
import logging
import os
import re
import socket
from collections.abc import Callable, Generator, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnv

from prosthesis_grasp._paths import CACHE_DIR_ENV, DATA_DIR_ENV
from prosthesis_grasp.errors import (
    ClusterError,
    ConfigError,
    MissingExtraError,
    ProsthesisGraspError,
)

__all__ = [
    "CPUS_PER_WORKER",
    "DEFAULT_READY_TIMEOUT_S",
    "FORWARDED_ENV_VARS",
    "RayVecEnv",
    "check_workers",
    "import_ray",
    "parse_ray_address",
    "ray_cluster",
    "ray_episodes",
]

logger = logging.getLogger(__name__)

#: CPUs each actor reserves: an env steps MuJoCo and renders its depth camera on one core.
CPUS_PER_WORKER = 1.0
#: s to wait for every actor to start (an autoscaling cluster may first have to add nodes).
DEFAULT_READY_TIMEOUT_S = 120.0
#: Environment variables the driver hands to every Ray worker when set: the GL back end of the
#: headless renderer and the package's data and cache folders.
FORWARDED_ENV_VARS = ("MUJOCO_GL", "PYOPENGL_PLATFORM", DATA_DIR_ENV, CACHE_DIR_ENV)
#: s allowed for a TCP connection to a ``HOST:PORT`` address before Ray is asked to join it
#: (Ray's own join waits far longer on an address nobody listens on).
_PROBE_TIMEOUT_S = 5.0

_ADDRESS = re.compile(
    r"^(?:(?P<client>ray://)?(?P<host>[A-Za-z0-9_.\-]+|\[[0-9A-Fa-f:]+\]):(?P<port>\d{1,5}))$"
)


def import_ray() -> ModuleType:
    """Return the ``ray`` module.

    Raises:
        MissingExtraError: Ray is not installed.
    """
    try:
        import ray
    except ImportError as exc:
        raise MissingExtraError(
            "running on a Ray cluster needs ray, which is not installed; install the optional "
            "extra 'ray': pip install 'prosthesis_grasp[ray]'"
        ) from exc
    return ray


def parse_ray_address(text: str) -> str:
    """Check a ``--ray`` address: ``local``, ``auto``, ``HOST:PORT`` or ``ray://HOST:PORT``.

    Raises:
        ConfigError: anything else (names the value and the accepted forms).
    """
    value = str(text).strip()
    if value in ("local", "auto"):
        return value
    match = _ADDRESS.match(value)
    if match is None or not 0 < int(match["port"]) < 65536:
        raise ConfigError(
            f"Ray address {text!r} is not one of: local (start Ray on this machine), auto (the "
            "cluster `ray start` runs on this node), HOST:PORT (a head node, e.g. "
            "10.0.0.5:6379), ray://HOST:PORT (a Ray Client server, e.g. ray://10.0.0.5:10001)"
        )
    return value


def _forwarded_env() -> dict[str, str]:
    return {name: os.environ[name] for name in FORWARDED_ENV_VARS if os.environ.get(name)}


def _probe(address: str) -> None:
    """Fail fast, with the address, when nothing listens at ``HOST:PORT``."""
    match = _ADDRESS.match(address)
    assert match is not None
    host, port = match["host"].strip("[]"), int(match["port"])
    try:
        with socket.create_connection((host, port), timeout=_PROBE_TIMEOUT_S):
            pass
    except OSError as exc:
        raise ClusterError(
            f"no Ray cluster answers at {address} ({exc}); start one there with "
            f"`ray start --head --port {port}` (or check the address and firewall), or give "
            "--ray local to run on this machine"
        ) from exc


@contextlib.contextmanager
def ray_cluster(address: str) -> Iterator[ModuleType]:
    """Connect this process to Ray for the ``with`` block; yield the ``ray`` module.

    A Ray session this process already holds (``ray.init`` called by the caller) is used as it
    is and left open; otherwise the connection made here is shut down at the end of the block
    (``local`` stops the instance it started). The workers get :data:`FORWARDED_ENV_VARS`.

    Raises:
        MissingExtraError: Ray is not installed.
        ConfigError: a malformed address (see :func:`parse_ray_address`).
        ClusterError: no cluster at the address.
    """
    address = parse_ray_address(address)
    ray = import_ray()
    if ray.is_initialized():
        yield ray
        return
    if address not in ("local", "auto"):
        _probe(address)
    runtime_env = {"env_vars": _forwarded_env()}
    try:
        if address == "local":
            ray.init(include_dashboard=False, runtime_env=runtime_env)
        else:
            ray.init(address=address, runtime_env=runtime_env)
    except ConnectionError as exc:
        raise ClusterError(
            f"cannot join the Ray cluster at {address!r}: {exc}; for `auto`, start one on this "
            "node with `ray start --head`, or give --ray local"
        ) from exc
    try:
        logger.info("Ray cluster %s: %s", address, ray.cluster_resources())
        yield ray
    finally:
        ray.shutdown()


def check_workers(workers: int, limit: int | None = None, what: str = "") -> int:
    """Check ``workers`` is a positive integer (and at most ``limit``, the number of ``what``)."""
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ConfigError(f"workers must be a positive integer; got {workers!r}")
    if limit is not None and workers > limit:
        raise ConfigError(
            f"{workers} Ray workers for {limit} {what}: give --workers {limit} or fewer"
        )
    return workers


def _start_actors(
    ray: ModuleType, cls: type, args: Sequence[tuple[Any, ...]], timeout_s: float
) -> list[Any]:
    """Start one ``cls`` actor per ``args`` entry; wait until every one is up.

    Raises:
        ClusterError: not all actors were up within ``timeout_s`` (the cluster lacks the CPUs,
            or building their envs took longer).
    """
    remote = ray.remote(num_cpus=CPUS_PER_WORKER)(cls)
    actors = [remote.remote(*a) for a in args]
    ready, pending = ray.wait(
        [a.ready.remote() for a in actors], num_returns=len(actors), timeout=timeout_s
    )
    if pending:
        for actor in actors:
            ray.kill(actor)
        total = ray.cluster_resources().get("CPU", 0.0)
        raise ClusterError(
            f"{len(pending)} of {len(actors)} Ray workers were not up within {timeout_s:g} s; "
            f"each needs {CPUS_PER_WORKER:g} CPU and the cluster has {total:g} CPUs in total: "
            "give fewer --workers, add nodes, or allow a longer start-up"
        )
    try:
        _get(ray, ready, "a Ray worker died while starting")  # its own error: a bad env id, ...
    except BaseException:
        for actor in actors:
            ray.kill(actor)
        raise
    return actors


def _get(ray: ModuleType, refs: Any, died: str) -> Any:
    """``ray.get(refs)``; the library's own error raised on a worker is re-raised as it is (not
    inside Ray's wrapper, whose message is the remote traceback), a dead worker is a
    :class:`ClusterError` starting with ``died``."""
    try:
        return ray.get(refs)
    except ray.exceptions.RayActorError as exc:
        raise ClusterError(f"{died}: {exc}") from exc
    except ray.exceptions.RayTaskError as exc:
        if isinstance(exc.cause, ProsthesisGraspError):
            raise exc.cause from None
        raise


# ------------------------------------------------------------------------------ rollouts
class _EnvGroup:
    """A Ray actor's envs: SB3's ``DummyVecEnv`` of its factories, built by :meth:`ready` (an
    error raised in a method reaches the driver as its own class, one raised while the actor is
    created only as Ray's ``ActorDiedError``)."""

    def __init__(self, factories: Sequence[Callable[[], Any]]) -> None:
        self.factories = list(factories)
        self.venv: Any = None

    def ready(self) -> tuple[spaces.Space, spaces.Space, list[float], list[str]]:
        """Build the envs (once); return the spaces, and each env's Monitor start time and env
        id (the episode log's header)."""
        if self.venv is None:
            from stable_baselines3.common.vec_env import DummyVecEnv

            self.venv = DummyVecEnv(self.factories)
        starts = [float(t) for t in self.venv.get_attr("t_start")]
        ids = [str(env.spec.id) if env.spec is not None else "" for env in self.venv.envs]
        return self.venv.observation_space, self.venv.action_space, starts, ids

    def reset(
        self, seeds: list[int | None], options: list[dict[str, Any]]
    ) -> tuple[Any, list[dict[str, Any]]]:
        # DummyVecEnv resets each env with its pending seed and options (SB3's VecEnv.seed and
        # set_options store them in these lists, which the driver fills for the whole vector).
        self.venv._seeds = list(seeds)
        self.venv._options = list(options)
        obs = self.venv.reset()
        return obs, list(self.venv.reset_infos)

    def step(self, actions: np.ndarray) -> tuple[Any, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        return self.venv.step(actions)

    def get_attr(self, name: str, indices: list[int]) -> list[Any]:
        return self.venv.get_attr(name, indices)

    def set_attr(self, name: str, value: Any, indices: list[int]) -> None:
        self.venv.set_attr(name, value, indices)

    def env_method(
        self, name: str, args: tuple[Any, ...], kwargs: dict[str, Any], indices: list[int]
    ) -> list[Any]:
        return self.venv.env_method(name, *args, indices=indices, **kwargs)

    def env_is_wrapped(self, wrapper_class: type, indices: list[int]) -> list[bool]:
        return self.venv.env_is_wrapped(wrapper_class, indices)

    def get_images(self) -> list[Any]:
        return list(self.venv.get_images())

    def close(self) -> None:
        self.venv.close()


def _concat_obs(parts: Sequence[Any]) -> Any:
    if isinstance(parts[0], dict):
        return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
    return np.concatenate(parts)


@dataclass(frozen=True)
class _Block:
    """Which envs one actor holds: ``start .. stop - 1``."""

    start: int
    stop: int

    def local(self, indices: Sequence[int]) -> list[int]:
        return [i - self.start for i in indices if self.start <= i < self.stop]


class RayVecEnv(VecEnv):
    """An SB3 ``VecEnv`` whose envs run in Ray actors (see the module docstring); needs
    :func:`ray_cluster`.

    Args:
        factories: one picklable ``() -> env`` per env (``vec.EnvFactory``), each wrapped in
            SB3's Monitor without a file.
        workers: actors; the envs are split into that many contiguous blocks of equal size
            (within one).
        episode_log_dir: where the driver writes ``<i>.monitor.csv`` for env ``i`` (``None``:
            none).
        append: append to existing episode logs (resuming).
        ready_timeout_s: how long to wait for the actors to start.

    Raises:
        ConfigError: ``workers`` not in 1 .. ``len(factories)``.
        ClusterError: not connected to Ray, or the actors did not start in time.
    """

    def __init__(
        self,
        factories: Sequence[Callable[[], Any]],
        workers: int,
        *,
        episode_log_dir: Path | None = None,
        append: bool = False,
        ready_timeout_s: float = DEFAULT_READY_TIMEOUT_S,
    ) -> None:
        from stable_baselines3.common.monitor import ResultsWriter

        from prosthesis_grasp.training.vec import MONITOR_KEYWORDS

        ray = import_ray()
        if not ray.is_initialized():
            raise ClusterError(
                "not connected to Ray: build a RayVecEnv inside `with ray_cluster(address):`"
            )
        n_envs = len(factories)
        check_workers(workers, n_envs, "envs")
        bounds = np.linspace(0, n_envs, workers + 1).round().astype(int)
        self._ray = ray
        self.blocks = [_Block(int(a), int(b)) for a, b in itertools.pairwise(bounds)]
        self._pending: list[Any] | None = None
        self._closed = False
        self.actors = _start_actors(
            ray,
            _EnvGroup,
            [(list(factories[b.start : b.stop]),) for b in self.blocks],
            ready_timeout_s,
        )
        described = self._get([a.ready.remote() for a in self.actors])
        self._writers: list[Any] = []
        if episode_log_dir is not None:
            Path(episode_log_dir).mkdir(parents=True, exist_ok=True)
            starts = [t for d in described for t in d[2]]
            ids = [e for d in described for e in d[3]]
            self._writers = [
                ResultsWriter(
                    str(Path(episode_log_dir) / str(i)),
                    header={"t_start": starts[i], "env_id": ids[i]},
                    extra_keys=MONITOR_KEYWORDS,
                    override_existing=not append,
                )
                for i in range(n_envs)
            ]
        # VecEnv.__init__ reads render_mode through get_attr, which needs num_envs and the actors.
        self.num_envs = n_envs
        super().__init__(n_envs, described[0][0], described[0][1])

    def _get(self, refs: list[Any]) -> list[Any]:
        return list(_get(self._ray, refs, "a Ray env worker died"))

    def _by_block(self, indices: Any) -> list[tuple[int, list[int]]]:
        wanted = list(self._get_indices(indices))
        return [(k, b.local(wanted)) for k, b in enumerate(self.blocks) if b.local(wanted)]

    def _gather(self, method: str, *args: Any, indices: Any = None) -> list[Any]:
        """Call ``method(*args, local indices)`` on the actors holding ``indices``; flatten."""
        refs = [
            getattr(self.actors[k], method).remote(*args, local)
            for k, local in self._by_block(indices)
        ]
        return [value for part in self._get(refs) for value in part]

    def reset(self) -> Any:
        refs = [
            actor.reset.remote(self._seeds[b.start : b.stop], self._options[b.start : b.stop])
            for actor, b in zip(self.actors, self.blocks, strict=True)
        ]
        results = self._get(refs)
        self.reset_infos = [info for _, infos in results for info in infos]
        self._reset_seeds()
        self._reset_options()
        return _concat_obs([obs for obs, _ in results])

    def step_async(self, actions: np.ndarray) -> None:
        self._pending = [
            actor.step.remote(actions[b.start : b.stop])
            for actor, b in zip(self.actors, self.blocks, strict=True)
        ]

    def step_wait(self) -> Any:
        if self._pending is None:
            raise RuntimeError("step_wait() called without step_async()")
        results = self._get(self._pending)
        self._pending = None
        infos = [info for r in results for info in r[3]]
        for writer, info in zip(self._writers, infos, strict=False):
            if "episode" in info:
                writer.write_row(info["episode"])
        return (
            _concat_obs([r[0] for r in results]),
            np.concatenate([r[1] for r in results]),
            np.concatenate([r[2] for r in results]),
            infos,
        )

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        try:
            self._get([a.close.remote() for a in self.actors])
        except ClusterError as exc:
            # A worker that died has nothing left to close; the others are killed below.
            logger.warning("closing the Ray envs: %s", exc)
        finally:
            for actor in self.actors:
                self._ray.kill(actor)
            for writer in self._writers:
                writer.close()

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        return self._gather("get_attr", attr_name, indices=indices)

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        refs = [
            self.actors[k].set_attr.remote(attr_name, value, local)
            for k, local in self._by_block(indices)
        ]
        self._get(refs)

    def env_method(
        self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any
    ) -> list[Any]:
        return self._gather("env_method", method_name, method_args, method_kwargs, indices=indices)

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        return self._gather("env_is_wrapped", wrapper_class, indices=indices)

    def get_images(self) -> list[Any]:
        return [
            image
            for part in self._get([a.get_images.remote() for a in self.actors])
            for image in part
        ]


# ------------------------------------------------------------------------------ evaluation
class _EpisodeWorker:
    """A Ray actor running planned evaluation episodes with its own env and agent."""

    def __init__(
        self,
        spec: Any,
        env_id: str,
        env_kwargs: Mapping[str, Any],
        torch_threads: int,
        max_steps: int,
    ) -> None:
        from prosthesis_grasp.training import evaluation

        self._evaluation = evaluation
        evaluation._worker_start(spec, env_id, env_kwargs, torch_threads, max_steps)

    def ready(self) -> bool:
        return True

    def episode(self, index: int, planned: Any) -> tuple[int, Any]:
        return index, self._evaluation._worker_episode(planned)


def ray_episodes(
    spec: Any,
    env_id: str,
    env_kwargs: Mapping[str, Any],
    plan: Sequence[Any],
    *,
    workers: int | None,
    torch_threads: int,
    max_steps: int,
    ready_timeout_s: float = DEFAULT_READY_TIMEOUT_S,
) -> Generator[tuple[int, Any], None, None]:
    """Yield ``(plan index, record)`` of every planned episode, as Ray actors finish them.

    Each of ``min(workers, len(plan))`` actors (``workers`` ``None``: one per CPU of the
    cluster) builds its env and agent on its first episode and
    runs one episode at a time; the next planned episode goes to whichever actor is free. The
    actors are killed when the iterator ends or is closed. Needs :func:`ray_cluster`.

    Raises:
        ConfigError: ``workers`` not a positive integer.
        ClusterError: the actors did not start in time, or one died.
    """
    ray = import_ray()
    if not ray.is_initialized():
        raise ClusterError(
            "not connected to Ray: run the episodes inside `with ray_cluster(address):`"
        )
    if workers is None:
        workers = max(1, int(ray.cluster_resources().get("CPU", 1) // CPUS_PER_WORKER))
    check_workers(workers)
    n_actors = min(workers, len(plan))
    args = (spec, env_id, dict(env_kwargs), torch_threads, max_steps)
    actors = _start_actors(ray, _EpisodeWorker, [args] * n_actors, ready_timeout_s)
    todo = iter(enumerate(plan))
    running: dict[Any, Any] = {}
    try:
        for actor in actors:
            item = next(todo, None)
            if item is not None:
                running[actor.episode.remote(*item)] = actor
        while running:
            done, _ = ray.wait(list(running), num_returns=1)
            actor = running.pop(done[0])
            index, record = _get(ray, done[0], "a Ray evaluation worker died")
            item = next(todo, None)
            if item is not None:
                running[actor.episode.remote(*item)] = actor
            yield index, record
    finally:
        for actor in actors:
            ray.kill(actor)
