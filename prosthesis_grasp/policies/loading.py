"""Loading trained PPO and SAC policies (run directories, checkpoints, the shipped policy) for
inference.

A run directory of an offline learner (behaviour cloning, ACT: ``training/offline.py``) holds
``policy.pt`` in place of ``model.zip``; :func:`load_policy` loads it the same way, as a
:class:`LoadedPolicy` whose ``model`` is a ``policies.bc.OfflineModel`` (which normalises its
own inputs, so there is no ``vecnormalize.pkl``).

A policy carries its observation contract
(:class:`~prosthesis_grasp.envs.contract.ObservationContract`): the ``contract.json`` beside its
``model.zip`` (written by ``prosthesis-grasp train``), else the contract derived from the env
settings of its ``config.yaml`` and the env's defaults. :meth:`LoadedPolicy.predict` refuses an
observation that breaks it.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from prosthesis_grasp._paths import resource_dir
from prosthesis_grasp.errors import ConfigError, ModelError, ProsthesisGraspError

if TYPE_CHECKING:
    import gymnasium as gym

    from prosthesis_grasp.envs.contract import ObservationContract
    from prosthesis_grasp.training.config import TrainConfig

__all__ = [
    "CONTRACT_FILE",
    "MODEL_FILE",
    "NORM_FILE",
    "OFFLINE_MODEL_FILE",
    "SHIPPED_DIR",
    "LoadedPolicy",
    "PolicyNotFoundError",
    "contract_for_config",
    "load_policy",
    "shipped_policy_dir",
]

#: The shipped policy's folder inside the package.
SHIPPED_DIR = resource_dir("prosthesis_grasp.policies", "shipped")
#: File names inside a run directory (and the shipped folder).
MODEL_FILE = "model.zip"
NORM_FILE = "vecnormalize.pkl"
CONFIG_FILE = "config.yaml"
#: The policy's observation contract (``prosthesis_grasp.envs.contract.CONTRACT_FILE``; named
#: here too so that loading a policy's files does not import the envs).
CONTRACT_FILE = "contract.json"
#: An offline learner's network (``policies/bc.py``'s ``OFFLINE_MODEL_FILE``; named here too so
#: that finding a policy's files does not import torch).
OFFLINE_MODEL_FILE = "policy.pt"

logger = logging.getLogger(__name__)

_CHECKPOINT = re.compile(r"^(?P<prefix>.+)_(?P<steps>\d+)_steps\.zip$")
#: What to do about an observation of the wrong shape, in every such message.
_MAKE_ENV_HINT = (
    "build the env with policy.make_env(), which uses the env settings saved with the policy"
)
#: What to do about an observation that breaks the policy's contract, in every such message.
_MISMATCH_HINT = "the env differs from the one the policy was trained on; " + _MAKE_ENV_HINT


class PolicyNotFoundError(ProsthesisGraspError, FileNotFoundError):
    """No trained policy at the given place (or none shipped yet)."""


class LoadedPolicy:
    """A trained PPO or SAC model with its observation normalisation, used like an SB3 model.

    Attributes:
        model: the ``stable_baselines3.PPO`` (or ``SAC``) model (on CPU).
        normalizer: the ``VecNormalize`` statistics (``None`` if the run used none); only its
            observation statistics are applied.
        config_file: the run's ``config.yaml`` (``None`` when there is none).
        source: the model file.
        name: a short label: ``shipped``, the run folder's name, or the checkpoint's file name.

    Args:
        contract: the policy's observation contract (``None``: unknown, see :attr:`contract`).
    """

    def __init__(
        self,
        model: Any,
        normalizer: Any | None,
        config_file: Path | None,
        source: Path,
        name: str | None = None,
        contract: ObservationContract | None = None,
    ) -> None:
        self.model = model
        self.normalizer = normalizer
        self.config_file = config_file
        self.source = source
        if name is None:
            name = source.parent.name if source.name == MODEL_FILE else source.stem
        self.name = name
        self._config: TrainConfig | None = None
        self._contract = contract
        #: The shape and dtype of each observation key the model takes, checked at every
        #: predict() when the policy has no contract.
        self._obs_arrays: dict[str, tuple[tuple[int, ...], np.dtype[Any]]] = {
            key: (tuple(sub.shape), np.dtype(sub.dtype))
            for key, sub in model.observation_space.spaces.items()
        }

    @property
    def contract(self) -> ObservationContract:
        """The policy's observation contract: its ``contract.json``, else derived from its
        ``config.yaml`` (read at load).

        Raises:
            ConfigError: the policy has neither, so its observation is unknown.
        """
        if self._contract is None:
            raise ConfigError(
                f"policy {str(self.source)!r} has no {CONTRACT_FILE} beside it and no "
                f"{CONFIG_FILE} to derive one from, so its observation contract (observed and "
                "imagined points, motors, control rate) is unknown; load a run directory "
                "written by `prosthesis-grasp train`, or save the contract of the env it was "
                f"trained on beside it (env.unwrapped.contract.save(folder)); its model takes "
                f"{_space_shapes(self.observation_space)}"
            )
        return self._contract

    @property
    def has_contract(self) -> bool:
        """Whether the policy's observation contract is known."""
        return self._contract is not None

    @property
    def observation_space(self) -> Any:
        """The observation space the policy was trained on (a ``gymnasium.spaces.Dict``)."""
        return self.model.observation_space

    @property
    def config(self) -> TrainConfig:
        """The training config saved with the policy (read once).

        Raises:
            ConfigError: no ``config.yaml`` was saved with the policy, or it is not valid.
        """
        if self._config is None:
            if self.config_file is None:
                raise ConfigError(
                    f"policy {str(self.source)!r} has no {CONFIG_FILE} beside it (or in its run "
                    "directory), so the env it was trained for is unknown; load a run "
                    "directory written by `prosthesis-grasp train`, or build the env yourself "
                    f"with an observation of {_space_shapes(self.observation_space)}"
                )
            from prosthesis_grasp.training.config import load_config

            self._config = load_config(self.config_file)
        return self._config

    def make_env(self, **overrides: Any) -> gym.Env:
        """The env the policy was trained for: its saved env id and env settings, with
        ``overrides`` replacing them (``split``, ``emg``, ``autonomy``, ``camera``, ...).

        The training config's ``env_variants`` (settings used in some training workers only)
        are not applied: this is the nominal env.

        Raises:
            ConfigError: no config saved with the policy, or ``overrides`` that change the
                observation's shapes (``n_points``, ``n_imagined``).
        """
        import gymnasium as gym

        from prosthesis_grasp.envs import register_envs

        config = self.config
        register_envs()
        env = gym.make(config.env_id, **{**dict(config.env_kwargs), **overrides})
        try:
            self._check_space(env.observation_space, overrides)
        except ConfigError:
            env.close()
            raise
        return env

    def _check_space(self, space: Any, overrides: Mapping[str, Any]) -> None:
        expected = self.observation_space.spaces
        given = getattr(space, "spaces", {})
        for key, sub in expected.items():
            if key not in given or tuple(given[key].shape) != tuple(sub.shape):
                got = tuple(given[key].shape) if key in given else "no such key"
                raise ConfigError(
                    f"the env's observation {key!r} has shape {got}; policy {self.name!r} takes "
                    f"{tuple(sub.shape)}: the overrides {dict(overrides)!r} change what the "
                    "policy observes; leave out n_points, n_imagined and the like"
                )

    def check_observation(self, observation: Any) -> dict[str, Any]:
        """``observation`` restricted to the policy's keys, after checking it against the
        policy's contract (:meth:`ObservationContract.check
        <prosthesis_grasp.envs.contract.ObservationContract.check>`: keys, shapes, dtypes, the
        cloud's labels; one observation or a batch of them), or against the model's
        observation space (keys, shapes, dtypes) for a policy without a contract; extra keys
        (``depth``, ``rgb``) are left out.

        Raises:
            ObservationMismatchError: not a dict, a key missing, a shape or dtype other than the
                policy's, labels that are not the contract's.
        """
        from prosthesis_grasp.envs.contract import check_arrays

        taker = f"policy {self.name!r}"
        if self._contract is not None:
            return self._contract.check(
                observation, batch=None, extra=True, taker=taker, hint=_MISMATCH_HINT
            )
        return check_arrays(
            observation, self._obs_arrays, batch=None, extra=True, taker=taker, hint=_MISMATCH_HINT
        )

    def normalize(self, obs: Any) -> Any:
        """Return ``obs`` with the run's observation normalisation applied (a copy)."""
        if self.normalizer is None:
            return obs
        return self.normalizer.normalize_obs(obs)

    def predict(
        self,
        observation: Any,
        state: tuple[np.ndarray, ...] | None = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, tuple[np.ndarray, ...] | None]:
        """Return ``(action, state)`` for one observation (or a batch), as ``PPO.predict``
        does, with the run's normalisation applied to the observation first.

        Actions are in the env's normalised units ([-1, 1] motor velocity fractions).

        Raises:
            ObservationMismatchError: the observation breaks the policy's contract (see
                :meth:`check_observation`).
        """
        obs = self.normalize(self.check_observation(observation))
        action, next_state = self.model.predict(
            obs, state=state, episode_start=episode_start, deterministic=deterministic
        )
        return action, next_state


def _space_shapes(space: Any) -> str:
    """``'points' (320, 5), 'proprio' (6,), ...`` for a Dict space."""
    spaces = getattr(space, "spaces", {})
    return ", ".join(f"{key!r} {tuple(sub.shape)}" for key, sub in spaces.items()) or str(space)


def shipped_policy_dir() -> Path:
    """Return the shipped policy's folder.

    Raises:
        PolicyNotFoundError: no policy has been shipped yet (no model in the folder).
    """
    if not (SHIPPED_DIR / MODEL_FILE).is_file():
        raise PolicyNotFoundError(
            f"no shipped policy: {SHIPPED_DIR / MODEL_FILE} does not exist (none has been "
            "trained and shipped yet); pass --policy RUN_DIR (a folder written by "
            "`prosthesis-grasp train`) or --baseline NAME"
        )
    return SHIPPED_DIR


def _resolve(path: Path) -> tuple[Path, Path, Path | None, Path]:
    """Return (model file, where its normalisation file belongs, config file or None, where
    its contract belongs)."""
    if path.is_dir():
        model = path / MODEL_FILE
        if not model.is_file() and (path / OFFLINE_MODEL_FILE).is_file():
            model = path / OFFLINE_MODEL_FILE  # an offline learner's run (training/offline.py)
        if not model.is_file():
            raise PolicyNotFoundError(
                f"no policy in {str(path)!r}: it holds no {MODEL_FILE}; give a run directory "
                "written by `prosthesis-grasp train`, or a checkpoint .zip inside its checkpoints/"
            )
        config = path / CONFIG_FILE
        return model, path / NORM_FILE, config if config.is_file() else None, path / CONTRACT_FILE
    if path.is_file() and path.suffix == ".zip":
        match = _CHECKPOINT.match(path.name)
        if match is not None:
            norm = path.with_name(f"{match['prefix']}_vecnormalize_{match['steps']}_steps.pkl")
            run = path.parent.parent
        else:
            norm = path.with_name(NORM_FILE)
            run = path.parent
        config = run / CONFIG_FILE
        return path, norm, config if config.is_file() else None, run / CONTRACT_FILE
    if path.is_file() and path.name == OFFLINE_MODEL_FILE:
        config = path.parent / CONFIG_FILE
        return (
            path,
            path.with_name(NORM_FILE),
            config if config.is_file() else None,
            (path.parent / CONTRACT_FILE),
        )
    raise PolicyNotFoundError(
        f"no policy at {str(path)!r}; give a run directory (holding {MODEL_FILE} or "
        f"{OFFLINE_MODEL_FILE}) or a model .zip"
    )


def _algorithm(model_file: Path) -> str:
    """``SAC`` when ``model_file`` is an SB3 zip whose saved policy class is SAC's (a run of
    ``algo: sac``, ``training/sac.py``), else ``PPO`` (whose loader reports any other file)."""
    import json
    import zipfile

    try:
        with zipfile.ZipFile(model_file) as archive:
            data = json.loads(archive.read("data"))
        module = str(data["policy_class"]["__module__"])
    except Exception:
        return "PPO"
    return "SAC" if module.startswith("stable_baselines3.sac.") else "PPO"


def _load_model(model_file: Path) -> Any:
    import stable_baselines3

    name = _algorithm(model_file)
    try:
        # A SAC run's model is training.sac's subclass; SB3's SAC loads it for inference (the
        # subclass adds only a training loss).
        return getattr(stable_baselines3, name).load(model_file, device="cpu")
    except Exception as exc:
        # SB3's loader fails in many ways on a file it did not write (AssertionError for a zip
        # without its "data" entry, ValueError for a non-zip, KeyError, pickle errors): each
        # means the same thing here.
        raise ModelError(
            f"cannot load {str(model_file)!r} as a stable-baselines3 {name} model "
            f"({type(exc).__name__}: {exc}); expected a model .zip written by PPO.save (the "
            f"{MODEL_FILE} or checkpoints/rl_model_<N>_steps.zip of `prosthesis-grasp train`)"
        ) from exc


def _load_normalizer(norm_file: Path, model: Any) -> Any:
    """The VecNormalize statistics of ``norm_file`` (``VecNormalize.load``), attached to a
    stand-in vec env with the model's spaces (the statistics need no simulator)."""
    import gymnasium as gym
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    class _Spaces(gym.Env[Any, Any]):
        observation_space = model.observation_space
        action_space = model.action_space

    expected = (
        "expected the VecNormalize statistics that stable-baselines3's VecNormalize.save writes "
        f"(the {NORM_FILE} of `prosthesis-grasp train`)"
    )
    try:
        normalizer = VecNormalize.load(str(norm_file), DummyVecEnv([_Spaces]))
    except AttributeError as exc:
        # VecNormalize.load calls set_venv on whatever the file unpickles to.
        held = type(exc.obj).__name__ if exc.obj is not None else "other"
        raise ModelError(
            f"cannot load observation normalisation {str(norm_file)!r}: it holds a {held} "
            f"object; {expected}"
        ) from exc
    except AssertionError as exc:
        raise ModelError(
            f"observation normalisation {str(norm_file)!r} does not fit the model: its "
            f"observation shapes differ from the model's ({_space_shapes(model.observation_space)})"
            f"; give the statistics saved with this model"
        ) from exc
    except Exception as exc:
        raise ModelError(
            f"cannot load observation normalisation {str(norm_file)!r} "
            f"({type(exc).__name__}: {exc}); {expected}"
        ) from exc
    if not isinstance(normalizer, VecNormalize):
        raise ModelError(
            f"cannot load observation normalisation {str(norm_file)!r}: it holds a "
            f"{type(normalizer).__name__} object; {expected}"
        )
    normalizer.training = False
    normalizer.norm_reward = False
    return normalizer


def contract_for_config(config: TrainConfig) -> ObservationContract | None:
    """The observation contract of a training config's env: its ``env_kwargs`` over the env's
    defaults (``None`` for an env id other than the grasp env's, whose contract is unknown, and
    for the privileged observation, which no real hand provides: a teacher's runs only in
    simulation).

    Raises:
        UnknownNameError, ConfigError: env settings the contract refuses (an unknown hand).
    """
    from prosthesis_grasp._registration import VERSIONS
    from prosthesis_grasp.envs.contract import ObservationContract

    if config.env_id not in VERSIONS or config.env_kwargs.get("observation", "camera") != "camera":
        return None
    return ObservationContract.for_env_kwargs(config.env_kwargs)


def _policy_contract(
    model_file: Path, contract_file: Path, config_file: Path | None, model: Any
) -> ObservationContract | None:
    """The policy's contract (its file, else derived from its config), checked against the
    model's observation space; ``None`` when neither is there."""
    from prosthesis_grasp.envs.contract import ObservationContract
    from prosthesis_grasp.training.config import load_config

    if contract_file.is_file():
        contract: ObservationContract | None = ObservationContract.load(contract_file)
        origin = repr(str(contract_file))
    elif config_file is not None:
        contract = contract_for_config(load_config(config_file))
        origin = f"the env settings of {str(config_file)!r}"
        if contract is None:
            return None
        logger.info("policy %s has no %s; its contract is derived from %s", model_file,
                    CONTRACT_FILE, origin)  # fmt: skip
    else:
        return None
    assert contract is not None
    space = model.observation_space
    given = {key: (tuple(sub.shape), np.dtype(sub.dtype)) for key, sub in space.spaces.items()}
    wanted = {key: (contract.shapes[key], contract.dtypes[key]) for key in contract.shapes}
    if given != wanted:

        def text(arrays: dict[str, tuple[tuple[int, ...], np.dtype[Any]]]) -> str:
            return ", ".join(f"{k!r} {shape} {dtype}" for k, (shape, dtype) in arrays.items())

        raise ModelError(
            f"policy {str(model_file)!r} does not fit its observation contract ({origin}): the "
            f"model takes {text(given)}, the contract gives {text(wanted)}; give the "
            f"{CONTRACT_FILE} (or {CONFIG_FILE}) saved with this model"
        )
    return contract


def _trained_unnormalised(config_file: Path | None) -> bool:
    """Whether the config saved with a policy says its run used no VecNormalize."""
    if config_file is None:
        return False
    from prosthesis_grasp.training.config import load_config

    return not load_config(config_file).normalize


def load_policy(path: str | Path | None = None, *, normalize: bool | None = None) -> LoadedPolicy:
    """Load a policy from a run directory, a model / checkpoint ``.zip``, or the shipped one
    (or an offline learner's run directory or ``policy.pt``: see the module docstring).

    A run directory's ``vecnormalize.pkl`` (a checkpoint's ``*_vecnormalize_<N>_steps.pkl``
    beside it) is loaded with ``VecNormalize.load``: a policy trained on normalised
    observations gives very different actions on raw ones, so a missing file is an error
    unless the run's config says it was not normalised (``normalize: false``).

    Args:
        path: the run directory or model file; ``None`` loads the shipped policy.
        normalize: ``None`` follows the files (above); ``True`` requires the statistics;
            ``False`` runs the policy on raw observations, the statistics not loaded.

    The policy's observation contract is its ``contract.json``, else the one derived from its
    ``config.yaml`` (:func:`contract_for_config`); either must fit the model's observation
    space.

    Raises:
        PolicyNotFoundError: nothing to load there (or nothing shipped yet).
        ModelError: the model is not an SB3 PPO model, the normalisation file does not hold
            VecNormalize statistics of its shapes, or it is missing (see above); the contract
            does not fit the model.
        DataFormatError: a ``contract.json`` that cannot be read (names the file and field).
    """
    folder = shipped_policy_dir() if path is None else Path(path)
    model_file, norm_file, config_file, contract_file = _resolve(folder)
    if model_file.name == OFFLINE_MODEL_FILE:
        # An offline learner (BC, ACT): its network normalises its own state inputs.
        from prosthesis_grasp.policies.bc import load_offline_model

        offline = load_offline_model(model_file)
        contract = _policy_contract(model_file, contract_file, config_file, offline)
        run_name = folder.name if folder.is_dir() else model_file.parent.name
        return LoadedPolicy(offline, None, config_file, model_file, run_name, contract)
    model = _load_model(model_file)
    contract = _policy_contract(model_file, contract_file, config_file, model)
    normalizer = None
    if normalize is not False:
        if norm_file.is_file():
            normalizer = _load_normalizer(norm_file, model)
        elif normalize or not _trained_unnormalised(config_file):
            if normalize:
                why = "normalize=True was given"
            elif config_file is not None:
                why = f"its {CONFIG_FILE} says the run was normalised (normalize: true)"
            else:
                why = f"there is no {CONFIG_FILE} saying the run was not normalised"
            raise ModelError(
                f"policy {str(model_file)!r} has no observation normalisation: "
                f"{str(norm_file)!r} does not exist and {why}; a policy trained with VecNormalize "
                "acts very differently on raw observations. Put the run's statistics there, or "
                "pass normalize=False to run it on raw observations"
            )
    name = "shipped" if path is None else None
    return LoadedPolicy(model, normalizer, config_file, model_file, name, contract)
