"""Tests of loading trained policies: SB3's predict signature, the env a policy was trained for,
observations of another shape, and files that are not what they should be."""

from __future__ import annotations

import inspect
import pickle
import re
import shutil
import zipfile
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml

import prosthesis_grasp
from prosthesis_grasp.cli import main as cli_main
from prosthesis_grasp.errors import ConfigError, ModelError, ObservationMismatchError
from prosthesis_grasp.policies.baselines import BASELINES, make_baseline
from prosthesis_grasp.policies.loading import (
    CONFIG_FILE,
    MODEL_FILE,
    NORM_FILE,
    LoadedPolicy,
    load_policy,
    shipped_policy_dir,
)

MAKE_ENV_HINT = (
    "build the env with policy.make_env(), which uses the env settings saved with the policy"
)
#: What every refused observation's message ends with.
MISMATCH_HINT = "the env differs from the one the policy was trained on; " + MAKE_ENV_HINT


@pytest.fixture(scope="module")
def shipped() -> LoadedPolicy:
    return load_policy()


@pytest.fixture(scope="module")
def shipped_env(shipped: LoadedPolicy) -> gym.Env:
    env = shipped.make_env(objects=["can_00"])
    yield env
    env.close()


def _run_dir(tmp_path: Path, *, norm: bool = True, config: dict | None = None) -> Path:
    """A run directory holding the shipped model, with or without its statistics and config."""
    source = shipped_policy_dir()
    run = tmp_path / "run"
    run.mkdir()
    shutil.copy(source / MODEL_FILE, run / MODEL_FILE)
    if norm:
        shutil.copy(source / NORM_FILE, run / NORM_FILE)
    if config is not None:
        (run / CONFIG_FILE).write_text(yaml.safe_dump(config), encoding="utf-8")
    return run


def _shipped_config() -> dict:
    return yaml.safe_load((shipped_policy_dir() / CONFIG_FILE).read_text(encoding="utf-8"))


# --------------------------------------------------------------------------- SB3's API
def test_predict_has_sb3s_signature() -> None:
    from stable_baselines3 import PPO

    def parameters(function: object) -> list[tuple[str, object]]:
        signature = inspect.signature(function)  # type: ignore[arg-type]
        return [(p.name, p.default) for p in list(signature.parameters.values())[1:]]

    assert parameters(LoadedPolicy.predict) == parameters(PPO.predict)
    assert parameters(LoadedPolicy.predict) == [
        ("observation", inspect.Parameter.empty),
        ("state", None),
        ("episode_start", None),
        ("deterministic", False),
    ]
    for baseline in BASELINES.values():
        assert parameters(baseline.predict) == parameters(PPO.predict), baseline


def test_predict_returns_action_and_state_like_sb3(
    shipped: LoadedPolicy, shipped_env: gym.Env
) -> None:
    obs, _ = shipped_env.reset(seed=0)
    action, state = shipped.predict(obs, deterministic=True)
    assert action.shape == (3,) and state is None
    assert shipped_env.action_space.contains(action)
    again, _ = shipped.predict(obs, None, None, True)
    np.testing.assert_array_equal(action, again)
    # The same as the SB3 model on the normalised observation.
    expected, _ = shipped.model.predict(shipped.normalize(obs), deterministic=True)
    np.testing.assert_array_equal(action, expected)
    # A batch of two observations gives two actions.
    batch = {key: np.stack([value, value]) for key, value in obs.items()}
    actions, _ = shipped.predict(batch, deterministic=True)
    np.testing.assert_allclose(actions, np.stack([action, action]), atol=1e-6)


def test_normalisation_is_loaded_with_vecnormalize_load(shipped: LoadedPolicy) -> None:
    from stable_baselines3.common.vec_env import VecNormalize

    assert isinstance(shipped.normalizer, VecNormalize)
    assert not shipped.normalizer.training and not shipped.normalizer.norm_reward
    assert shipped.normalizer.observation_space == shipped.observation_space


def test_baselines_take_sb3s_arguments(shipped_env: gym.Env) -> None:
    obs, _ = shipped_env.reset(seed=0)
    agent = make_baseline("close_at_goal", shipped_env)
    action, state = agent.predict(obs, None, None, True)
    assert action.shape == (3,) and state is None


# --------------------------------------------------------------------------- its env
def test_make_env_builds_the_env_the_policy_was_trained_for(
    shipped: LoadedPolicy, shipped_env: gym.Env
) -> None:
    kwargs = _shipped_config()["prosthesis_grasp/MiaGrasp-v1"]["env_kwargs"]
    base = shipped_env.unwrapped
    assert base.perception_config.n_observed == kwargs["n_points"] == 256
    assert base.perception_config.n_imagined == kwargs["n_imagined"] == 64
    assert base.object_names == ("can_00",)  # the override
    for key, space in shipped.observation_space.spaces.items():
        assert shipped_env.observation_space[key].shape == space.shape, key


def test_make_env_refuses_overrides_that_change_the_observation(shipped: LoadedPolicy) -> None:
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "the env's observation 'points' has shape (576, 5); policy 'shipped' takes (320, 5): "
            "the overrides {'objects': ['can_00'], 'n_points': 512} change what the policy "
            "observes; leave out n_points, n_imagined and the like"
        ),
    ):
        shipped.make_env(objects=["can_00"], n_points=512)


def test_make_env_without_a_config_is_a_clear_error(tmp_path: Path) -> None:
    run = _run_dir(tmp_path)
    policy = load_policy(run)
    with pytest.raises(
        ConfigError,
        match=re.escape(
            f"policy {str(run / MODEL_FILE)!r} has no config.yaml beside it (or in its run "
            "directory), so the env it was trained for is unknown; load a run directory written "
            "by `prosthesis-grasp train`, or build the env yourself with an observation of "
            "'points' (320, 5), 'proprio' (6,), 'task' (7,)"
        ),
    ):
        policy.make_env()


def test_observation_of_another_env_names_both_shapes(shipped: LoadedPolicy) -> None:
    """The README's example with load_policy() on make_env's defaults (512 + 96 points)."""
    env = prosthesis_grasp.make_env("mia_grasp", objects=["can_00"])
    obs, _ = env.reset(seed=0)
    env.close()
    with pytest.raises(
        ObservationMismatchError,
        match=re.escape(
            "observation 'points' has shape (608, 5); policy 'shipped' takes (320, 5) (or a "
            "batch (n, 320, 5)); " + MISMATCH_HINT
        ),
    ):
        shipped.predict(obs)


def test_observation_missing_keys_or_not_a_dict(
    shipped: LoadedPolicy, shipped_env: gym.Env
) -> None:
    obs, _ = shipped_env.reset(seed=0)
    with pytest.raises(
        ObservationMismatchError,
        match=re.escape(
            "observation lacks 'task'; policy 'shipped' takes 'points' (320, 5) float32, "
            "'proprio' (6,) float32, 'task' (7,) float32; " + MISMATCH_HINT
        ),
    ):
        shipped.predict({"points": obs["points"], "proprio": obs["proprio"]})
    with pytest.raises(
        ObservationMismatchError,
        match=re.escape(
            "policy 'shipped' takes a dict observation with keys points, proprio, task; got ndarray"
        ),
    ):
        shipped.predict(obs["points"])
    # Extra keys (the optional images) are left out.
    extra = {**obs, "depth": np.zeros((48, 64), np.float32)}
    np.testing.assert_array_equal(
        shipped.predict(extra, deterministic=True)[0], shipped.predict(obs, deterministic=True)[0]
    )


# --------------------------------------------------------------------------- bad files
def test_a_zip_that_is_not_an_sb3_model(tmp_path: Path) -> None:
    run = tmp_path / "run"
    run.mkdir()
    with zipfile.ZipFile(run / MODEL_FILE, "w") as archive:
        archive.writestr("notes.txt", "not a model")
    with pytest.raises(
        ModelError,
        match=re.escape(
            f"cannot load {str(run / MODEL_FILE)!r} as a stable-baselines3 PPO model "
            "(AssertionError: No data found in the saved file); expected a model .zip written "
            "by PPO.save (the model.zip or checkpoints/rl_model_<N>_steps.zip of "
            "`prosthesis-grasp train`)"
        ),
    ):
        load_policy(run)
    (run / MODEL_FILE).write_text("plain text", encoding="utf-8")
    with pytest.raises(ModelError, match=r"as a stable-baselines3 PPO model \(ValueError: "):
        load_policy(run)


def test_eval_cli_on_a_zip_that_is_not_an_sb3_model_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bogus = tmp_path / "bogus.zip"
    with zipfile.ZipFile(bogus, "w") as archive:
        archive.writestr("notes.txt", "not a model")
    code = cli_main(["eval", "--policy", str(bogus), "--episodes", "1", "--out", str(tmp_path)])
    assert code == 2
    err = capsys.readouterr().err
    assert f"error: cannot load {str(bogus)!r} as a stable-baselines3 PPO model" in err


def test_normalisation_file_holding_a_dict(tmp_path: Path) -> None:
    run = _run_dir(tmp_path, norm=False)
    with (run / NORM_FILE).open("wb") as handle:
        pickle.dump({"obs_rms": None}, handle)
    with pytest.raises(
        ModelError,
        match=re.escape(
            f"cannot load observation normalisation {str(run / NORM_FILE)!r}: it holds a dict "
            "object; expected the VecNormalize statistics that stable-baselines3's "
            "VecNormalize.save writes (the vecnormalize.pkl of `prosthesis-grasp train`)"
        ),
    ):
        load_policy(run)


def test_normalisation_file_of_other_shapes(tmp_path: Path) -> None:
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    class Other(gym.Env):
        observation_space = gym.spaces.Dict(
            {
                "points": gym.spaces.Box(-np.inf, np.inf, (10, 5), np.float32),
                "proprio": gym.spaces.Box(-1.0, 1.0, (6,), np.float32),
                "task": gym.spaces.Box(-np.inf, np.inf, (7,), np.float32),
            }
        )
        action_space = gym.spaces.Box(-1.0, 1.0, (3,), np.float32)

    run = _run_dir(tmp_path, norm=False)
    VecNormalize(DummyVecEnv([Other]), norm_obs_keys=["proprio", "task"]).save(str(run / NORM_FILE))
    with pytest.raises(
        ModelError,
        match=re.escape(
            f"observation normalisation {str(run / NORM_FILE)!r} does not fit the model: its "
            "observation shapes differ from the model's ('points' (320, 5), 'proprio' (6,), "
            "'task' (7,)); give the statistics saved with this model"
        ),
    ):
        load_policy(run)


def test_missing_normalisation_is_refused_unless_the_run_had_none(tmp_path: Path) -> None:
    config = _shipped_config()
    run = _run_dir(tmp_path, norm=False, config=config)
    with pytest.raises(
        ModelError,
        match=re.escape(
            f"policy {str(run / MODEL_FILE)!r} has no observation normalisation: "
            f"{str(run / NORM_FILE)!r} does not exist and its config.yaml says the run was "
            "normalised (normalize: true); a policy trained with VecNormalize acts very "
            "differently on raw observations. Put the run's statistics there, or pass "
            "normalize=False to run it on raw observations"
        ),
    ):
        load_policy(run)
    (run / CONFIG_FILE).unlink()
    with pytest.raises(
        ModelError,
        match=re.escape(
            "does not exist and there is no config.yaml saying the run was not normalised;"
        ),
    ):
        load_policy(run)
    # Explicitly unnormalised: loads, and acts on raw observations.
    assert load_policy(run, normalize=False).normalizer is None
    # A run whose config says it was not normalised loads without the file.
    config["prosthesis_grasp/MiaGrasp-v1"]["normalize"] = False
    (run / CONFIG_FILE).write_text(yaml.safe_dump(config), encoding="utf-8")
    assert load_policy(run).normalizer is None
    with pytest.raises(ModelError, match=re.escape("does not exist and normalize=True was given")):
        load_policy(run, normalize=True)


def test_normalize_false_ignores_the_statistics(tmp_path: Path) -> None:
    run = _run_dir(tmp_path, config=_shipped_config())
    assert load_policy(run).normalizer is not None
    assert load_policy(run, normalize=False).normalizer is None
