"""Recording an agent's episodes as a Minari dataset, and reading one back.

:func:`record_demonstrations` runs the episodes of an evaluation plan (protocol v2,
:func:`~prosthesis_grasp.training.evaluation.make_plan`: the same episodes and reset seeds as
``prosthesis-grasp eval`` with the same split, objects, episode count and base seed) with a
scripted baseline or a policy, in one or more worker processes, and writes every step of
every episode, in plan order, as a `Minari <https://minari.farama.org>`_ dataset.
:func:`load_demonstrations` reads it back as numpy arrays per episode.

Why Minari. It is Farama's format for offline reinforcement learning, made for gymnasium
environments: an episode holds the observations (``T + 1``, from the reset on), actions,
rewards, terminations and truncations of its ``T`` steps, the observation and action spaces
(here the env's ``Dict`` of the fused cloud, proprioception and task vector) are serialised with
it, and the env's id and keyword arguments are its ``env_spec``. The storage is plain HDF5 (one
``main_data.hdf5`` beside a ``metadata.json``), so anyone reads it with ``minari`` or with
``h5py`` alone, without this library. LeRobot's dataset format, the other candidate, is built
around video frames (its images are encoded as video) and its package is not in this project's
package registry; a point cloud is not a frame.

Layout of an output folder ``DIR``: it is a Minari datasets root
(``MINARI_DATASETS_PATH=DIR``) holding one dataset, ``prosthesis_grasp/<agent>-<split>-v0``::

    DIR/prosthesis_grasp/<agent>-<split>-v0/data/metadata.json     dataset metadata (JSON)
    DIR/prosthesis_grasp/<agent>-<split>-v0/data/main_data.hdf5    the episodes
    DIR/prosthesis_grasp/namespace_metadata.json                   Minari's namespace file

In ``main_data.hdf5``, group ``episode_<i>`` (``i`` the plan index) holds
``observations/<key>`` (``T + 1`` rows: ``points`` ``(T + 1, n, 5)`` float32, ``proprio``,
``task``, and any other key of the env's observation space), ``actions`` ``(T, n_actions)``
float32 (what the env was given, in its action space's dtype), ``rewards`` ``(T,)`` float64,
``terminations`` and ``truncations`` ``(T,)`` bool, and as attributes Minari's ``id``,
``seed`` (the reset seed), ``options/object`` and ``total_steps``, then this library's
:data:`EPISODE_METADATA_KEYS` (outcome, object, category, scale, reset seed, plan index, ...).
Images are stored raw (Minari's JPEG encoding is off), so every array loads back bit for bit.
``metadata.json`` holds Minari's fields (the spaces, ``env_spec`` with the env id and keyword
arguments, ``algorithm_name`` the agent) and, under ``"prosthesis_grasp"``, the env id and
keyword arguments, the agent, the approach, the split, the plan (protocol version, objects,
episodes per object, base seed), the library version and the git commit when known.
"""

from __future__ import annotations

import inspect
import json
import logging
import math
import re
import shutil
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp.errors import (
    ConfigError,
    DataFormatError,
    MissingExtraError,
    UnknownNameError,
)

__all__ = [
    "DATASET_NAMESPACE",
    "EPISODE_METADATA_KEYS",
    "FORMAT_VERSION",
    "Demonstration",
    "Demonstrations",
    "EpisodeSpool",
    "RecordResult",
    "dataset_id_for",
    "import_minari",
    "load_demonstrations",
    "record_demonstrations",
]

logger = logging.getLogger(__name__)

#: Minari namespace of every recorded dataset (the env ids' namespace).
DATASET_NAMESPACE = "prosthesis_grasp"
#: Version of this library's part of the dataset (the ``"prosthesis_grasp"`` metadata and the
#: episode attributes); bumped when either changes meaning.
FORMAT_VERSION = 1
#: Per-episode attributes this library writes beside Minari's own (``id``, ``seed``,
#: ``options/object``, ``total_steps``).
EPISODE_METADATA_KEYS = (
    "plan_index",
    "seed_index",
    "episode",
    "k",
    "reset_seed",
    "object",
    "category",
    "scale",
    "outcome",
    "is_success",
    "time_to_grasp",
    "visible_fraction",
    "steps",
    "episode_return",
)
#: The spool folder inside ``DIR`` where workers leave finished episodes until they are
#: written into the dataset in plan order.
_SPOOL = ".record-spool"
#: Episodes written to the HDF5 file at a time: one opening of the file and one rewrite of
#: ``metadata.json`` per batch, a batch's arrays in memory (about 0.6 MB per 70-step episode
#: of the default observation).
_WRITE_BATCH = 32
_UNSAFE = re.compile(r"[^A-Za-z0-9_]+")


def import_minari() -> ModuleType:
    """Return the ``minari`` module (with its HDF5 storage).

    Raises:
        MissingExtraError: minari or h5py is not installed.
    """
    try:
        import h5py  # noqa: F401  (Minari's HDF5 storage needs it)
        import minari
    except ImportError as exc:
        raise MissingExtraError(
            "recording demonstrations needs minari with its HDF5 storage, which is not "
            "installed; install the optional extra 'datasets': "
            "pip install 'prosthesis_grasp[datasets]'"
        ) from exc
    return minari


def dataset_id_for(agent: str, split: str) -> str:
    """The Minari dataset id of ``agent``'s episodes on ``split``:
    ``prosthesis_grasp/<agent>-<split>-v0``, with characters other than letters, digits and
    ``_`` in the agent's name replaced by ``_``."""
    name = _UNSAFE.sub("_", agent).strip("_") or "agent"
    return f"{DATASET_NAMESPACE}/{name}-{split}-v0"


# ------------------------------------------------------------------------------ recording
def _spool_name(object_name: str, reset_seed: int) -> str:
    """The spool file of the episode of ``object_name`` reset with ``reset_seed``."""
    return f"{_UNSAFE.sub('_', object_name)}-{len(object_name)}-{int(reset_seed)}.npz"


@dataclass(frozen=True)
class EpisodeSpool:
    """A picklable env wrapper factory: each finished episode of the wrapped env is saved to
    ``directory`` (one ``.npz`` per episode, named by its object and reset seed), so that the
    episodes of worker processes reach the process that writes the dataset.

    Attributes:
        directory: where the episodes go (created on the first one).
    """

    directory: Path

    def __call__(self, env: gym.Env) -> gym.Env:
        """Wrap ``env``."""
        return _RecordingWrapper(env, Path(self.directory))

    def path(self, object_name: str, reset_seed: int) -> Path:
        """The file of the episode of ``object_name`` reset with ``reset_seed``."""
        return Path(self.directory) / _spool_name(object_name, reset_seed)


class _RecordingWrapper(gym.Wrapper):
    """Keeps a copy of every observation, action, reward and episode end of the episode under
    way and saves the episode to its spool when it ends."""

    def __init__(self, env: gym.Env, directory: Path) -> None:
        super().__init__(env)
        self._directory = directory
        self._dtype = np.dtype(env.action_space.dtype or np.float32)
        self._episode: dict[str, Any] | None = None

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Any, dict[str, Any]]:
        obs, info = self.env.reset(seed=seed, options=options)
        if seed is None or not options or "object" not in options:
            raise ConfigError(
                "a recorded episode is reset with a seed and options={'object': name}, as a "
                f"planned episode is; got seed {seed!r} and options {options!r}"
            )
        self._episode = {
            "object": str(options["object"]),
            "reset_seed": int(seed),
            "scale": float(info.get("scale", math.nan)),
            "observations": [_copy_obs(obs)],
            "actions": [],
            "rewards": [],
            "terminations": [],
            "truncations": [],
        }
        return obs, info

    def step(self, action: Any) -> tuple[Any, Any, bool, bool, dict[str, Any]]:
        if self._episode is None:
            raise ConfigError("step() before reset(): a recorded episode starts with reset()")
        recorded = np.array(action, dtype=self._dtype, copy=True)
        obs, reward, terminated, truncated, info = self.env.step(action)
        episode = self._episode
        episode["observations"].append(_copy_obs(obs))
        episode["actions"].append(recorded)
        episode["rewards"].append(float(reward))
        episode["terminations"].append(bool(terminated))
        episode["truncations"].append(bool(truncated))
        if terminated or truncated:
            self._save(episode)
            self._episode = None
        return obs, reward, terminated, truncated, info

    def _save(self, episode: Mapping[str, Any]) -> None:
        self._directory.mkdir(parents=True, exist_ok=True)
        arrays: dict[str, Any] = {
            f"observations/{key}": np.stack([o[key] for o in episode["observations"]])
            for key in episode["observations"][0]
        }
        arrays["actions"] = np.stack(episode["actions"])
        arrays["rewards"] = np.asarray(episode["rewards"], dtype=np.float64)
        arrays["terminations"] = np.asarray(episode["terminations"], dtype=bool)
        arrays["truncations"] = np.asarray(episode["truncations"], dtype=bool)
        arrays["scale"] = np.float64(episode["scale"])
        path = self._directory / _spool_name(episode["object"], episode["reset_seed"])
        with path.open("wb") as handle:
            np.savez(handle, **arrays)


def _copy_obs(obs: Any) -> dict[str, NDArray[Any]]:
    """A copy of a dict observation (the env may reuse its buffers)."""
    if not isinstance(obs, Mapping):
        raise DataFormatError(
            f"a recorded observation is a dict of arrays (the env's Dict space); got "
            f"{type(obs).__name__}"
        )
    return {str(key): np.array(value, copy=True) for key, value in obs.items()}


@dataclass(frozen=True)
class RecordResult:
    """What :func:`record_demonstrations` wrote.

    Attributes:
        out: the datasets root (``MINARI_DATASETS_PATH``).
        dataset_id: the dataset's Minari id.
        data_path: the folder holding ``metadata.json`` and ``main_data.hdf5``.
        records: every episode's record, in plan order (as ``eval`` makes them).
        steps: steps over all episodes.
        wall_time_s: s spent running and writing.
    """

    out: Path
    dataset_id: str
    data_path: Path
    records: list[Any]
    steps: int
    wall_time_s: float


def _check_positive(name: str, value: Any, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ConfigError(f"{name} must be a positive integer ({what}); got {value!r}")
    return value


def _parse_agent(text: str) -> Any:
    """The agent spec of ``--agent`` (see :func:`record_demonstrations`)."""
    from prosthesis_grasp.policies.baselines import BASELINES
    from prosthesis_grasp.training.evaluation import parse_agent_spec

    if text.endswith(".json"):
        # eval --compare's saved evaluations are not agents that can act.
        raise ConfigError(_agent_message(text, BASELINES))
    try:
        return parse_agent_spec(text)
    except UnknownNameError:
        raise ConfigError(_agent_message(text, BASELINES)) from None


def _agent_message(text: str, baselines: Mapping[str, Any]) -> str:
    return (
        f"no agent {text!r}: an agent is a scripted baseline ({', '.join(sorted(baselines))}), "
        "'shipped' (the shipped policy), or an existing policy run directory or model .zip"
    )


def _prepare_out(out: Path, overwrite: bool) -> None:
    """Refuse a non-empty ``out`` unless ``overwrite``, and then only one holding a recorded
    dataset (this library's namespace folder, perhaps a spool) and nothing else."""
    if out.exists() and not out.is_dir():
        raise ConfigError(f"output folder {str(out)!r} exists and is not a folder")
    if not out.exists() or not any(out.iterdir()):
        return
    if not overwrite:
        raise ConfigError(
            f"output folder {str(out)!r} is not empty; give an empty or new folder, or "
            "--overwrite (overwrite=True) to replace the dataset recorded there"
        )
    names = sorted(p.name for p in out.iterdir())
    foreign = [n for n in names if n not in (DATASET_NAMESPACE, _SPOOL)]
    if foreign:
        raise ConfigError(
            f"output folder {str(out)!r} holds {foreign}, which a recording did not write; "
            f"--overwrite replaces only a recorded dataset ({DATASET_NAMESPACE}/); remove them "
            "or choose another folder"
        )
    for name in names:
        shutil.rmtree(out / name)


def record_demonstrations(
    out: Path,
    agent: str,
    episodes: int,
    *,
    split: str = "seen",
    split_kind: str | None = None,
    approach: str | None = None,
    task: str | None = None,
    handover: str | None = None,
    objects: Sequence[str] | None = None,
    workers: int = 1,
    base_seed: int = 0,
    overwrite: bool = False,
) -> RecordResult:
    """Run the plan's episodes with ``agent`` and write them as a Minari dataset under ``out``.

    The plan is :func:`~prosthesis_grasp.training.evaluation.make_plan`'s over the split's
    objects (or ``objects``) with ``episodes`` as its target, rounded up to a whole number per
    object as ``eval`` does (3 on 81 objects: 81 episodes; give ``objects`` for fewer). The
    env is the agent's (a policy's own training config; the shipped ``mia_grasp`` config for a
    baseline) with ``split``, ``split_kind``, ``approach``, ``task`` and ``handover`` set. The
    episodes run in ``workers`` spawned processes (1: this one) and are written in plan order,
    so the dataset does not depend on ``workers``.

    Args:
        out: the datasets root to write (new or empty; see the module docstring's layout).
        agent: a scripted baseline's name (``close_at_goal``, ``rule_based``, ...),
            ``shipped``, or a policy's run directory or model ``.zip``.
        episodes: target episodes (see above).
        split: ``seen`` or ``unseen`` objects.
        split_kind: ``instance`` or ``category`` (default: the config's).
        approach: the simulated user's approach, a name in ``envs.approach.APPROACHES``
            (default: the config's).
        task: ``grasp`` or ``handover`` (default: the config's).
        handover: the handover's mode, ``static`` or ``dynamic`` (with ``task="handover"``).
        objects: the plan's objects, a subset of the split's.
        workers: worker processes.
        base_seed: the plan's base seed (``eval --seed``).
        overwrite: replace a dataset recorded in ``out`` before.

    Raises:
        ConfigError: a bad agent, episode count or worker count, or a non-empty ``out`` (see
            ``overwrite``).
        UnknownNameError: an unknown split, approach, split kind, or an object not in the split.
        MissingExtraError: minari is not installed (the extra ``datasets``).
        DataFormatError: an episode that did not end, or a worker's episode missing.
    """
    from prosthesis_grasp.training.evaluation import (
        SPLITS,
        make_plan,
        plan_objects_of,
        resolve_agent,
        run_plan,
    )
    from prosthesis_grasp.training.vec import make_single_env

    spec = _parse_agent(agent)
    _check_positive("episodes", episodes, "a target number of episodes, 1 or more")
    _check_positive("workers", workers, "worker processes, 1 or more")
    check_choice("split", split, SPLITS)
    import_minari()
    out = Path(out)
    _prepare_out(out, overwrite)
    resolved = resolve_agent(**_agent_arguments(spec))
    overrides = {
        "split_kind": split_kind,
        "approach": approach,
        "task": task,
        "handover": handover,
    }
    env_kwargs = {
        **resolved.config.env_kwargs,
        **{k: v for k, v in overrides.items() if v is not None},
        "split": split,
    }
    env: Any = make_single_env(resolved.config.env_id, env_kwargs)
    start = time.perf_counter()
    spool = EpisodeSpool(out / _SPOOL)
    try:
        plan = make_plan(plan_objects_of(env, split, objects), base_seed, episodes=episodes)
        _check_unique(plan)
        dataset_id = dataset_id_for(resolved.name, split)
        info = _dataset_info(env, resolved, env_kwargs, split, plan, base_seed)
        spaces = (env.observation_space, env.action_space, env.spec)
        logger.info("recording %s on %d %s episodes into %s", resolved.name, len(plan), split, out)
        if workers > 1:
            env.close()  # the workers build their own
            env = None
        records = run_plan(
            resolved.spec,
            resolved.config.env_id,
            env_kwargs,
            plan,
            workers=workers,
            torch_threads=resolved.config.torch_threads,
            description=f"record {resolved.name} {split}",
            env=env,
            agent=resolved.loaded if env is not None else None,
            wrap_env=spool,
        )
        data_path = _write_dataset(out, dataset_id, spool, plan, records, spaces, info)
    finally:
        if env is not None:
            env.close()
        shutil.rmtree(spool.directory, ignore_errors=True)
    return RecordResult(
        out=out,
        dataset_id=dataset_id,
        data_path=data_path,
        records=records,
        steps=sum(r.steps for r in records),
        wall_time_s=time.perf_counter() - start,
    )


def _agent_arguments(spec: Any) -> dict[str, Any]:
    if spec.kind == "baseline":
        return {"baseline": spec.source}
    return {"policy": spec.source}


def _check_unique(plan: Sequence[Any]) -> None:
    """Episodes are spooled by (object, reset seed): refuse a plan that repeats one."""
    keys = [(p.object, p.reset_seed) for p in plan]
    if len(set(keys)) != len(keys):
        repeated = sorted({k for k in keys if keys.count(k) > 1})
        raise ConfigError(f"the plan resets an object twice with the same seed: {repeated}")


def _dataset_info(
    env: Any,
    resolved: Any,
    env_kwargs: Mapping[str, Any],
    split: str,
    plan: Sequence[Any],
    base_seed: int,
) -> dict[str, Any]:
    """This library's dataset metadata (the ``"prosthesis_grasp"`` key of ``metadata.json``)."""
    from prosthesis_grasp import __version__
    from prosthesis_grasp.training.evaluation import PROTOCOL_VERSION
    from prosthesis_grasp.training.provenance import git_info

    base = env.unwrapped
    plan_objects = list(dict.fromkeys(p.object for p in plan))
    return {
        "format_version": FORMAT_VERSION,
        "env_id": resolved.config.env_id,
        "env_kwargs": dict(env_kwargs),
        "agent": {"name": resolved.name, "kind": resolved.kind, "source": resolved.source},
        "approach": str(base.approach.name),
        "split": split,
        "split_kind": env_kwargs.get("split_kind", _default_argument(base, "split_kind")),
        "protocol": {
            "version": PROTOCOL_VERSION,
            "objects": plan_objects,
            "episodes_per_object": len(plan) // len(plan_objects),
            "base_seed": base_seed,
        },
        "episodes": len(plan),
        "observation_keys": list(env.observation_space.spaces),
        "episode_metadata_keys": list(EPISODE_METADATA_KEYS),
        "library_version": __version__,
        "git": git_info(),
    }


def _default_argument(env: Any, name: str) -> Any:
    """The default of the env constructor's argument ``name`` (``None`` if it has none)."""
    parameter = inspect.signature(type(env).__init__).parameters.get(name)
    if parameter is None or parameter.default is inspect.Parameter.empty:
        return None
    return parameter.default


def _write_dataset(
    out: Path,
    dataset_id: str,
    spool: EpisodeSpool,
    plan: Sequence[Any],
    records: Sequence[Any],
    spaces: tuple[gym.Space, gym.Space, Any],
    info: Mapping[str, Any],
) -> Path:
    """Write the spooled episodes into a new Minari dataset, in plan order."""
    import_minari()
    from minari import __version__ as minari_version
    from minari.data_collector import EpisodeBuffer
    from minari.dataset.minari_storage import MinariStorage

    observation_space, action_space, env_spec = spaces
    data_path = out / dataset_id / "data"
    data_path.parent.mkdir(parents=True)
    _write_namespace(out)
    storage = MinariStorage.new(
        data_path,
        observation_space=observation_space,
        action_space=action_space,
        env_spec=env_spec,
        data_format="hdf5",
        jpeg_encoding=False,
    )
    storage.update_metadata(
        {
            "dataset_id": dataset_id,
            "minari_version": minari_version,
            "algorithm_name": str(info["agent"]["name"]),
            "author": {"prosthesis_grasp"},
            "description": (
                f"{info['agent']['name']} ({info['agent']['kind']}) on the {info['split']} "
                f"objects of {info['env_id']} with the {info['approach']} approach, "
                f"{len(plan)} episodes of evaluation protocol v{info['protocol']['version']} "
                f"(base seed {info['protocol']['base_seed']})"
            ),
            "requirements": [f"prosthesis_grasp=={info['library_version']}"],
            "prosthesis_grasp": dict(info),
        }
    )
    episode_metadata = []
    batch: list[Any] = []
    for index, (planned, record) in enumerate(zip(plan, records, strict=True)):
        arrays = _read_spooled(spool.path(planned.object, planned.reset_seed))
        observations = {
            key.removeprefix("observations/"): arrays[key]
            for key in arrays
            if key.startswith("observations/")
        }
        batch.append(
            EpisodeBuffer(
                id=index,
                seed=planned.reset_seed,
                options={"object": planned.object},
                observations=observations,
                actions=arrays["actions"],
                rewards=arrays["rewards"],
                terminations=arrays["terminations"],
                truncations=arrays["truncations"],
            )
        )
        episode_metadata.append(_episode_metadata(index, record, float(arrays["scale"])))
        if len(batch) == _WRITE_BATCH or index == len(plan) - 1:
            storage.update_episodes(batch)
            batch = []
    storage.update_episode_metadata(episode_metadata, range(len(plan)))
    return data_path


def _read_spooled(path: Path) -> dict[str, NDArray[Any]]:
    try:
        with np.load(path) as data:
            return {key: data[key] for key in data.files}
    except OSError as exc:
        raise DataFormatError(
            f"the recorded episode {path.name!r} is missing from the spool {str(path.parent)!r}: "
            f"{exc}"
        ) from exc


def _write_namespace(out: Path) -> None:
    """Minari's namespace file (what ``minari.create_namespace`` writes)."""
    namespace = out / DATASET_NAMESPACE
    namespace.mkdir(parents=True, exist_ok=True)
    text = json.dumps({"namespace": DATASET_NAMESPACE, "description": _NAMESPACE_TEXT})
    (namespace / "namespace_metadata.json").write_text(text, encoding="utf-8")


_NAMESPACE_TEXT = "Demonstrations recorded by prosthesis_grasp (`prosthesis-grasp record`)."


def _episode_metadata(index: int, record: Any, scale: float) -> dict[str, Any]:
    """An episode's attributes: its plan position and its evaluation record."""
    values = {"plan_index": index, "scale": scale, **record.to_dict()}
    for key in ("time_to_grasp", "visible_fraction"):
        if values[key] is None:
            values[key] = math.nan
    return {key: values[key] for key in EPISODE_METADATA_KEYS}


# ------------------------------------------------------------------------------ loading
@dataclass(frozen=True)
class Demonstration:
    """One recorded episode of ``T`` steps.

    Attributes:
        observations: each observation key's ``(T + 1, ...)`` array (the reset's, then each
            step's).
        actions: ``(T, n_actions)``, what the env was given.
        rewards: ``(T,)``.
        terminations: ``(T,)`` bool.
        truncations: ``(T,)`` bool.
        metadata: the episode's :data:`EPISODE_METADATA_KEYS` (outcome, object, scale, reset
            seed, plan index, ...).
    """

    observations: dict[str, NDArray[Any]]
    actions: NDArray[Any]
    rewards: NDArray[Any]
    terminations: NDArray[Any]
    truncations: NDArray[Any]
    metadata: dict[str, Any] = field(default_factory=dict)

    @property
    def steps(self) -> int:
        """``T``."""
        return len(self.rewards)


@dataclass(frozen=True)
class Demonstrations:
    """A recorded dataset (see :func:`load_demonstrations`).

    Attributes:
        data_path: the folder holding ``metadata.json`` and ``main_data.hdf5``.
        dataset_id: its Minari id.
        info: this library's metadata (env id and keyword arguments, agent, approach, split,
            plan, library version, git commit).
        episodes: every episode, in plan order.
    """

    data_path: Path
    dataset_id: str
    info: dict[str, Any]
    episodes: list[Demonstration]

    def __len__(self) -> int:
        return len(self.episodes)


def _find_data_path(path: Path) -> Path:
    """The data folder of the one dataset under ``path`` (a root, a dataset, a data folder)."""
    if (path / "metadata.json").is_file():
        return path
    if (path / "data" / "metadata.json").is_file():
        return path / "data"
    found = sorted(p.parent for p in path.glob("**/data/metadata.json"))
    if len(found) == 1:
        return found[0]
    if not found:
        raise DataFormatError(
            f"no recorded dataset under {str(path)!r}: no data/metadata.json there; give the "
            "folder `prosthesis-grasp record --out` wrote"
        )
    raise DataFormatError(
        f"{len(found)} datasets under {str(path)!r} ({', '.join(str(p) for p in found)}); "
        "give one of them"
    )


def load_demonstrations(path: str | Path) -> Demonstrations:
    """Read a dataset :func:`record_demonstrations` wrote, as numpy arrays per episode.

    Args:
        path: the ``--out`` folder (holding one dataset), a dataset's folder, or its ``data``
            folder.

    Raises:
        DataFormatError: no dataset there, several, or one this library did not record.
        MissingExtraError: minari is not installed (the extra ``datasets``).
    """
    import_minari()
    from minari import MinariDataset

    data_path = _find_data_path(Path(path))
    try:
        dataset = MinariDataset(data_path)
    except (OSError, ValueError, KeyError) as exc:
        raise DataFormatError(f"cannot read the dataset at {str(data_path)!r}: {exc}") from exc
    meta = dataset.storage.metadata
    info = meta.get(DATASET_NAMESPACE)
    if not isinstance(info, dict) or info.get("format_version") != FORMAT_VERSION:
        raise DataFormatError(
            f"the dataset at {str(data_path)!r} was not recorded by `prosthesis-grasp record` "
            f"(format version {FORMAT_VERSION}): its metadata has no {DATASET_NAMESPACE!r} "
            "entry of that version"
        )
    indices = list(range(dataset.total_episodes))
    metadatas = list(dataset.storage.get_episode_metadata(indices))
    episodes = [
        Demonstration(
            observations=dict(data.observations),
            actions=data.actions,
            rewards=data.rewards,
            terminations=data.terminations,
            truncations=data.truncations,
            metadata={key: _plain(values[key]) for key in EPISODE_METADATA_KEYS},
        )
        for data, values in zip(dataset.iterate_episodes(indices), metadatas, strict=True)
    ]
    return Demonstrations(data_path, str(meta["dataset_id"]), dict(info), episodes)


def _plain(value: Any) -> Any:
    """A numpy scalar of an HDF5 attribute as the Python value."""
    return value.item() if isinstance(value, np.generic) else value
