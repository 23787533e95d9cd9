"""Distilling a privileged teacher into the point-cloud student: the env's privileged observation
is the teacher env's own, the teacher labeller refuses a teacher of another observation or
action, and a CI-sized distillation writes a student whose actions match the teacher's on its
own labels, the same for the same seed."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import torch as th

from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.training.config import DEFAULT_ENV_ID, load_config
from prosthesis_grasp.training.labellers import TeacherLabeller
from prosthesis_grasp.training.train import train
from prosthesis_grasp.training.vec import make_single_env, make_vec_env

#: One object, approach v2 (its candidates are the cheaper to synthesise), one env in this
#: process.
OBJECTS = ["can_00"]
SMALL = {"n_envs": 1, "vec_env": "dummy", "checkpoint_freq": 10_000, "eval_episodes": 0}


@pytest.fixture(scope="module")
def teacher(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A privileged teacher that acts like close_at_goal: the teacher_bc config cut to a
    behaviour-cloning fit of 300 steps and one 64-step PPO update."""
    config = load_config("teacher_bc")
    config = config.replace(
        env_kwargs={**config.env_kwargs, "objects": OBJECTS, "approach": "v2"},
        n_steps=64,
        batch_size=64,
        n_epochs=1,
        net_arch_pi=[64],
        net_arch_vf=[16],
        warm_start_steps=300,
        warm_start_epochs=30,
        warm_start_dagger_rounds=0,
        **SMALL,
    )
    run = tmp_path_factory.mktemp("distill") / "teacher"
    train(config, 64, seed=0, out=run)
    return run


def _student(teacher: Path, **changes: object):
    config = load_config("student")
    return config.replace(
        env_kwargs={
            **config.env_kwargs,
            "objects": OBJECTS,
            "approach": "v2",
            "n_points": 64,
            "n_imagined": 16,
        },
        env_variants=[],
        n_steps=64,
        batch_size=64,
        n_epochs=1,
        net_arch_pi=[64],
        net_arch_vf=[16],
        point_hidden=[16, 32],
        state_hidden=[32],
        warm_start_teacher=str(teacher),
        warm_start_steps=240,
        warm_start_epochs=40,
        warm_start_dagger_rounds=1,
        warm_start_dagger_steps=80,
        **{**SMALL, **changes},
    )


def test_the_privileged_observation_is_the_privileged_envs_whatever_the_envs_own() -> None:
    kwargs = {"objects": OBJECTS, "approach": "v2", "action": "position"}
    camera = make_single_env(DEFAULT_ENV_ID, {**kwargs, "obs_noise": 0.05})
    state = make_single_env(DEFAULT_ENV_ID, {**kwargs, "observation": "privileged"})
    try:
        with pytest.raises(
            ConfigError, match=re.escape("privileged_observation() before reset(): call reset()")
        ):
            camera.unwrapped.privileged_observation()
        camera_obs, _ = camera.reset(seed=4)
        expected, _ = state.reset(seed=4)
        assert "points" in camera_obs and "privileged" not in camera_obs
        closing = np.ones(3, np.float32)
        start = camera.unwrapped.privileged_observation()["privileged"]
        for t in range(40):
            given = camera.unwrapped.privileged_observation()
            assert set(given) == {"privileged", "proprio", "task"}
            for key, value in expected.items():
                # The true state: the camera env's 5 % noise is not in it.
                np.testing.assert_allclose(given[key], value, atol=1e-6, err_msg=f"{key} at {t}")
            action = -closing if t < 20 else closing
            camera.step(action)
            expected, *_ = state.step(action)
        # The vector moves over the episode: the check compares changing values.
        assert not np.allclose(given["privileged"], start, atol=1e-3)
    finally:
        camera.close()
        state.close()


def test_the_teacher_labeller_refuses_a_teacher_of_another_observation_or_action(
    teacher: Path,
) -> None:
    from prosthesis_grasp.policies.loading import shipped_policy_dir

    venv = make_vec_env(DEFAULT_ENV_ID, {"objects": OBJECTS, "approach": "v2"}, 1, "dummy")
    try:
        with pytest.raises(
            ConfigError,
            match=re.escape(
                "was trained on observation='camera'; a teacher labels from the privileged "
                "state: train it with observation='privileged'"
            ),
        ):
            TeacherLabeller(shipped_policy_dir(), venv, {"action": "velocity"})
        with pytest.raises(
            ConfigError,
            match=re.escape(
                "was trained with action='position', the student's envs have "
                "action='velocity'; its labels would be actions of another kind: set the "
                "student's env_kwargs action: 'position'"
            ),
        ):
            TeacherLabeller(teacher, venv, {"action": "velocity"})
    finally:
        venv.close()


def test_a_config_names_one_labeller() -> None:
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "the warm start has one labeller: warm_start_baseline ('close_at_goal') or "
            "warm_start_teacher ('runs/teacher_bc'); set the other to null"
        ),
    ):
        load_config("student", overrides={"warm_start_baseline": "close_at_goal"})


@pytest.mark.slow
def test_a_small_distillation_matches_the_teacher_on_its_labels_and_repeats(
    teacher: Path, tmp_path: Path
) -> None:
    runs = [tmp_path / "a", tmp_path / "b"]
    for run in runs:
        train(_student(teacher), 64, seed=3, out=run)
    figures = [json.loads((run / "warm_start.json").read_text()) for run in runs]
    first = figures[0]
    assert first["teacher"] == str(teacher) and first["baseline"] is None
    assert first["steps"] == 240 + 80 and len(first["dagger_rounds"]) == 1
    # The stated error: over its own labels, the student's mean action is off the teacher's
    # by an MSE under 0.1 of the labels' variance (a student that learnt nothing but their
    # mean has 1). The teacher acts like close_at_goal: its labels span the open and the
    # closed hand.
    assert first["label_variance"] > 0.05, first
    ratio = first["dataset_action_mse"] / first["label_variance"]
    assert ratio < 0.1, (first["dataset_action_mse"], ratio)
    # The same seed, the same student: figures and weights.
    assert figures[0] == figures[1]
    from stable_baselines3 import PPO

    students = [
        PPO.load(run / "checkpoints" / "rl_model_0_steps.zip", device="cpu") for run in runs
    ]
    for (name, p), q in zip(
        students[0].policy.state_dict().items(),
        students[1].policy.state_dict().values(),
        strict=True,
    ):
        assert th.equal(p, q), name


def test_a_student_without_its_teacher_is_refused_before_anything_is_written(
    tmp_path: Path,
) -> None:
    from prosthesis_grasp.policies.loading import PolicyNotFoundError

    missing = tmp_path / "no_teacher"
    with pytest.raises(
        PolicyNotFoundError,
        match=re.escape(
            f"warm_start_teacher {str(missing)!r} does not exist (relative paths are from "
        ),
    ) as raised:
        train(_student(missing), 64, seed=0, out=tmp_path / "student")
    assert "--set warm_start_teacher=PATH" in str(raised.value)
    assert not (tmp_path / "student").exists()


def test_the_fits_threads_are_set_for_the_fit_and_restored() -> None:
    from prosthesis_grasp.training.warmstart import _torch_threads

    before = th.get_num_threads()
    with _torch_threads(before + 1):
        assert th.get_num_threads() == before + 1
    assert th.get_num_threads() == before
    with pytest.raises(RuntimeError, match="inside"), _torch_threads(before + 1):
        raise RuntimeError("inside")
    assert th.get_num_threads() == before
    with pytest.raises(
        ConfigError, match=re.escape("warm_start_threads must be a positive integer; got 0")
    ):
        load_config("student", overrides={"warm_start_threads": 0})
