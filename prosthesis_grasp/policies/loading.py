"""Loading trained PPO policies (run directories, checkpoints, the shipped policy) for inference."""

from __future__ import annotations

import pickle
import re
from pathlib import Path
from typing import Any

import numpy as np

from prosthesis_grasp.errors import DataFormatError, ProsthesisGraspError

__all__ = [
    "MODEL_FILE",
    "NORM_FILE",
    "SHIPPED_DIR",
    "LoadedPolicy",
    "PolicyNotFoundError",
    "load_policy",
    "shipped_policy_dir",
]

#: The shipped policy's folder inside the package.
SHIPPED_DIR = Path(__file__).resolve().parent / "shipped"
#: File names inside a run directory (and the shipped folder).
MODEL_FILE = "model.zip"
NORM_FILE = "vecnormalize.pkl"
CONFIG_FILE = "config.yaml"

_CHECKPOINT = re.compile(r"^(?P<prefix>.+)_(?P<steps>\d+)_steps\.zip$")


class PolicyNotFoundError(ProsthesisGraspError, FileNotFoundError):
    """No trained policy at the given place (or none shipped yet)."""


class LoadedPolicy:
    """A trained PPO model with its observation normalisation, used like an SB3 model.

    Attributes:
        model: the ``stable_baselines3.PPO`` model (on CPU).
        normalizer: the ``VecNormalize`` statistics (``None`` if the run used none); only its
            observation statistics are applied.
        config_file: the run's ``config.yaml`` (``None`` when there is none).
        source: the model file.
    """

    def __init__(
        self, model: Any, normalizer: Any | None, config_file: Path | None, source: Path
    ) -> None:
        self.model = model
        self.normalizer = normalizer
        self.config_file = config_file
        self.source = source

    @property
    def name(self) -> str:
        """A short label: the run folder's name (or the checkpoint's file name)."""
        if self.source.name == MODEL_FILE:
            return self.source.parent.name
        return self.source.stem

    def normalize(self, obs: Any) -> Any:
        """Return ``obs`` with the run's observation normalisation applied (a copy)."""
        if self.normalizer is None:
            return obs
        return self.normalizer.normalize_obs(obs)

    def predict(
        self, obs: Any, deterministic: bool = True, state: Any = None, episode_start: Any = None
    ) -> tuple[np.ndarray, None]:
        """Return ``(action, None)`` for one observation (or a batch), like ``PPO.predict``.

        Actions are in the env's normalised units ([-1, 1] motor velocity fractions).
        """
        action, _ = self.model.predict(self.normalize(obs), deterministic=deterministic)
        return action, None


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


def _resolve(path: Path) -> tuple[Path, Path | None, Path | None]:
    """Return (model file, normalisation file or None, config file or None) for ``path``."""
    if path.is_dir():
        model = path / MODEL_FILE
        if not model.is_file():
            raise PolicyNotFoundError(
                f"no policy in {str(path)!r}: it holds no {MODEL_FILE}; give a run directory "
                "written by `prosthesis-grasp train`, or a checkpoint .zip inside its checkpoints/"
            )
        norm_file = path / NORM_FILE
        config = path / CONFIG_FILE
        return (
            model,
            norm_file if norm_file.is_file() else None,
            config if config.is_file() else None,
        )
    if path.is_file() and path.suffix == ".zip":
        norm: Path | None = None
        match = _CHECKPOINT.match(path.name)
        if match is not None:
            candidate = path.with_name(f"{match['prefix']}_vecnormalize_{match['steps']}_steps.pkl")
            norm = candidate if candidate.is_file() else None
        config = path.parent.parent / CONFIG_FILE
        return path, norm, config if config.is_file() else None
    raise PolicyNotFoundError(
        f"no policy at {str(path)!r}; give a run directory (holding {MODEL_FILE}) or a model .zip"
    )


def load_policy(path: str | Path | None = None) -> LoadedPolicy:
    """Load a policy from a run directory, a model / checkpoint ``.zip``, or the shipped one.

    A run directory's ``vecnormalize.pkl`` (a checkpoint's ``*_vecnormalize_<N>_steps.pkl``
    beside it) is loaded with it when present.

    Args:
        path: the run directory or model file; ``None`` loads the shipped policy.

    Raises:
        PolicyNotFoundError: nothing to load there (or nothing shipped yet).
        DataFormatError: the model or the normalisation file cannot be read.
    """
    from stable_baselines3 import PPO

    folder = shipped_policy_dir() if path is None else Path(path)
    model_file, norm_file, config_file = _resolve(folder)
    try:
        model = PPO.load(model_file, device="cpu")
    except (OSError, ValueError, KeyError, EOFError, RuntimeError) as exc:
        raise DataFormatError(f"cannot load PPO model {str(model_file)!r}: {exc}") from exc
    normalizer = None
    if norm_file is not None:
        try:
            with norm_file.open("rb") as handle:
                normalizer = pickle.load(handle)
        except (OSError, pickle.UnpicklingError, EOFError, AttributeError) as exc:
            raise DataFormatError(
                f"cannot read normalisation statistics {str(norm_file)!r}: {exc}"
            ) from exc
        normalizer.training = False
        normalizer.norm_reward = False
    return LoadedPolicy(model, normalizer, config_file, model_file)
