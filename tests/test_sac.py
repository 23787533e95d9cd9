"""Tests of SAC and its behaviour-cloning term (``training/sac.py``): a CI-sized SAC+BC run
through the ``train`` command that writes a complete run directory, which ``load_policy``
loads as a SAC model and which acts in the env; plain SAC resumed from its checkpoint and
replay buffer continues the step count; the BC term pulls the actor's deterministic actions
towards the demonstrations' (and without it they do not move as far); the replay buffer's
bytes per transition; bad inputs and their messages."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch
import yaml

from prosthesis_grasp.cli import main
from prosthesis_grasp.datasets import record_demonstrations
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.objects import Catalog
from prosthesis_grasp.policies.loading import LoadedPolicy, load_policy
from prosthesis_grasp.training import sac
from prosthesis_grasp.training.config import load_config
from prosthesis_grasp.training.train import RUN_FILES, train
from prosthesis_grasp.training.vec import make_vec_env

pytest.importorskip("minari")

#: CI-sized networks and buffer: the shapes of the shipped config, a fraction of its widths.
SMALL: dict[str, Any] = {
    "point_hidden": [16, 32],
    "state_hidden": [16],
    "batch_size": 32,
    "n_envs": 1,
    "vec_env": "dummy",
    "checkpoint_freq": 100,
}
SAC_BLOCK: dict[str, Any] = {
    "buffer_size": 2000,
    "learning_starts": 100,
    "train_freq": 4,
    "gradient_steps": 2,
    "ent_coef": "auto_0.1",
    "net_arch_pi": [32],
    "net_arch_qf": [32],
    "save_replay_buffer": True,
}
BC_BLOCK: dict[str, Any] = {"weight": 1.0, "final_weight": 0.5, "decay_steps": 40,
                            "batch_size": 16}  # fmt: skip


@pytest.fixture(scope="module")
def demos(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Two close_at_goal episodes on two seen objects (about 150 steps)."""
    objects = [o.name for o in Catalog.load().split("instance", "seen")[:2]]
    out = tmp_path_factory.mktemp("sac") / "demos"
    record_demonstrations(out, "close_at_goal", 2, objects=objects, workers=1, base_seed=3)
    return out


def _config(**changes: Any) -> Any:
    return load_config(
        "sac", overrides={**SMALL, "sac": SAC_BLOCK, "bc": BC_BLOCK, "eval_episodes": 0, **changes}
    )


# ------------------------------------------------------------------------------ runs
def test_sac_bc_run_through_the_train_command(
    demos: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = tmp_path / "sac"
    code = main(
        ["train", "--config", "sac", "--dataset", str(demos), "--timesteps", "300",
         "--out", str(run), "--eval-episodes", "1", "--seed", "2"]
        + [f"--set={k}={json.dumps(v)}" for k, v in
           {**SMALL, "sac": SAC_BLOCK, "bc": BC_BLOCK}.items()]
    )  # fmt: skip
    assert code == 0, capsys.readouterr().err
    assert "trained 300 steps" in capsys.readouterr().out
    for name in (*RUN_FILES, "vecnormalize.pkl"):
        assert (run / name).is_file(), name
    assert (run / "eval" / "seen" / "eval.json").is_file()
    assert (run / "monitor" / "0.monitor.csv").is_file()
    assert [p.name for p in sorted((run / "checkpoints").glob("rl_model_*_steps.zip"))] == [
        "rl_model_100_steps.zip", "rl_model_200_steps.zip", "rl_model_300_steps.zip"
    ]  # fmt: skip
    # One replay buffer on disk: the latest checkpoint's.
    buffers = [p.name for p in (run / "checkpoints").glob("rl_model_replay_buffer_*")]
    assert buffers == ["rl_model_replay_buffer_300_steps.pkl"]
    figures = json.loads((run / "train.json").read_text())
    assert figures["algo"] == "sac" and figures["timesteps"] == 300
    # (300 - 100 learning steps) / train_freq 4 rounds of 2 gradient steps.
    assert figures["gradient_steps"] == 100
    # The BC weight decayed linearly from 1.0 to its final 0.5 over 40 gradient steps.
    assert figures["bc_weight_last"] == 0.5
    args = json.loads((run / "args.json").read_text())
    dataset = args["sac"]["dataset"]
    assert dataset["episodes"] == 2 and dataset["id"] == "prosthesis_grasp/close_at_goal-seen-v0"
    # The demonstrations were written into the buffer (1 env: all of them).
    assert args["sac"]["prefilled_steps"] == dataset["steps"]
    assert figures["replay_buffer_transitions"] == dataset["steps"] + 300
    saved = load_config(run / "config.yaml")
    assert saved.algo == "sac" and saved.dataset == str(demos.resolve())
    # The BC loss is logged beside SAC's own losses.
    header = (run / "tb" / "progress.csv").read_text().splitlines()[0].split(",")
    assert {"train/bc_loss", "train/bc_weight", "train/critic_loss", "train/ent_coef"} <= set(
        header
    )
    loaded = load_policy(run)
    assert isinstance(loaded, LoadedPolicy) and loaded.has_contract
    assert type(loaded.model).__name__ == "SAC" and loaded.normalizer is not None
    env = loaded.make_env()
    try:
        obs, _ = env.reset(seed=0)
        action, _ = loaded.predict(obs, deterministic=True)
        assert action.shape == (3,) and np.all(np.abs(action) <= 1.0)
        env.step(action)
    finally:
        env.close()
    # A checkpoint loads the same way (its own normalisation statistics beside it).
    checkpoint = load_policy(run / "checkpoints" / "rl_model_200_steps.zip")
    assert checkpoint.model.num_timesteps == 200


def test_plain_sac_resumes_its_step_count_and_replay_buffer(tmp_path: Path) -> None:
    config = _config(bc={})
    first = train(config, 200, seed=1, out=tmp_path / "run")
    assert first.timesteps == 200
    args = json.loads((tmp_path / "run" / "args.json").read_text())
    assert args["sac"]["dataset"] is None and args["sac"]["prefilled_steps"] == 0
    assert json.loads((tmp_path / "run" / "train.json").read_text())["bc_weight_last"] == 0.0
    resumed = train(config, 300, seed=1, resume=tmp_path / "run")
    assert resumed.run_dir == tmp_path / "run" and resumed.timesteps == 300
    assert (tmp_path / "run" / "checkpoints" / "rl_model_300_steps.zip").is_file()
    again = json.loads((tmp_path / "run" / "args_resume.json").read_text())
    assert again["sac"]["replay_buffer_resumed"] is True
    figures = json.loads((tmp_path / "run" / "train.json").read_text())
    # The resumed buffer holds the first run's transitions: 299 in all, not 100. (SB3 calls
    # the checkpoint callback after an env step and before storing its transition and running
    # that step's updates, so the checkpoint at step 200 holds 199 transitions and the updates
    # of the rounds ending at steps 104 ... 196.)
    assert figures["replay_buffer_transitions"] == 199 + 100
    # Gradient steps continue too: 24 rounds of 2 up to the checkpoint, then 25 rounds (204 ...
    # 300) of 2.
    assert figures["gradient_steps"] == 48 + 50
    with pytest.raises(ConfigError, match="already holds 300 steps; give --timesteps above"):
        train(config, 300, seed=1, resume=tmp_path / "run")


# ------------------------------------------------------------------------------ the BC term
def _demo_mse(model: Any, demos: sac.Demonstrations) -> float:
    """The actor's deterministic actions against the demonstrations', over every step."""
    obs = model._vec_normalize_env.normalize_obs(demos.obs)
    with torch.no_grad():
        tensors = {k: torch.as_tensor(v) for k, v in obs.items()}
        actions = model.actor(tensors, deterministic=True).numpy()
    return float(np.mean((actions - demos.actions) ** 2))


def _fitted_mse(demos_dir: Path, weight: float, steps: int) -> tuple[float, float, Any]:
    """The actor's MSE to the demonstrations before and after ``steps`` gradient steps with
    BC weight ``weight`` (the same seed, buffer and minibatches otherwise)."""
    from stable_baselines3.common.logger import Logger
    from stable_baselines3.common.vec_env import VecNormalize

    # Adam at 1e-3 (the offline BC's rate, offline_bc.yaml) for a fit within CI's few steps.
    config = _config(
        bc={"weight": weight, "normalize_q": False, "batch_size": 64}, learning_rate=1e-3
    )
    venv = VecNormalize(
        make_vec_env(config.env_id, config.env_kwargs, 1), norm_obs_keys=["proprio", "task"],
        norm_reward=False,
    )  # fmt: skip
    try:
        model = sac.build_model(config, venv, 0, None)
        # A logger with no output: SB3's configure(None, ...) would make a folder in /tmp.
        model.set_logger(Logger(folder=None, output_formats=[]))
        demos = sac.load_demonstration_steps(config, demos_dir)
        model.attach_demonstrations(
            demos, sac.BcConfig.from_dict(config.bc), np.random.default_rng(0)
        )
        sac.prefill_replay_buffer(model.replay_buffer, demos)
        before = _demo_mse(model, demos)
        model.train(steps, config.batch_size)
        return before, _demo_mse(model, demos), model
    finally:
        venv.close()


def test_bc_term_pulls_the_actor_towards_the_demonstrations(demos: Path) -> None:
    before, with_bc, model = _fitted_mse(demos, 10.0, 80)
    assert model.logger.name_to_value["train/bc_weight"] == 10.0
    assert model.logger.name_to_value["train/bc_loss"] > 0.0
    plain_before, without_bc, _ = _fitted_mse(demos, 0.0, 80)
    # The same seed: the same initial actor.
    assert plain_before == pytest.approx(before)
    # The term fits the demonstrations: well below the start, and well below SAC alone
    # (measured: 0.187 at the start, 0.039 with the term, 0.254 without it).
    assert with_bc < 0.3 * before, (before, with_bc)
    assert with_bc < 0.5 * without_bc, (with_bc, without_bc)


def test_bc_weight_decays_linearly() -> None:
    bc = sac.BcConfig(weight=1.0, final_weight=0.2, decay_steps=4)
    assert [bc.weight_at(s) for s in range(6)] == pytest.approx([1.0, 0.8, 0.6, 0.4, 0.2, 0.2])
    assert sac.BcConfig(weight=0.3).weight_at(10**6) == 0.3


def test_transition_bytes_of_the_shipped_observation() -> None:
    config = load_config("sac")
    venv = make_vec_env(config.env_id, config.env_kwargs, 1)
    try:
        size = sac.transition_bytes(venv.observation_space, venv.action_space)
    finally:
        venv.close()
    # (320 x 5 + 6 + 7) float32 twice, 3 float32 actions, reward, done, timeout.
    assert size == 2 * (320 * 5 + 13) * 4 + 3 * 4 + 3 * 4 == 12928


# ------------------------------------------------------------------------------ bad inputs
@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"bc": {"weight": -1.0}},
         "bc.weight must be a finite number >= 0 (0: no behaviour-cloning term); got -1.0"),
        ({"bc": {"weight": 1.0, "final_weight": 0.1}},
         "bc.final_weight (0.1) differs from bc.weight (1.0) and needs bc.decay_steps >= 1 to "
         "decay over; got 0"),
        ({"bc": {"wieght": 1.0}},
         "unknown bc key(s) ['wieght']; accepted keys are: weight, final_weight, decay_steps, "
         "batch_size, normalize_q, prefill"),
        ({"bc": {"batch_size": "64"}}, "bc.batch_size must be an integer; got '64'"),
        ({"sac": {"ent_coef": "autox"}},
         "sac.ent_coef must be a positive number, 'auto' or 'auto_<initial value>' (e.g. "
         "'auto_0.1'); got 'autox'"),
        ({"sac": {"gradient_steps": 0}},
         "sac.gradient_steps must be a positive integer or -1 (as many as env steps); got 0"),
        ({"sac": {"tau": 1.5}}, "sac.tau must lie in (0, 1]; got 1.5"),
        ({"offline": {"epochs": 3}},
         "offline belongs to algo bc or act; got it with algo: sac (offline={'epochs': 3})"),
        ({"warm_start_baseline": "close_at_goal", "warm_start_steps": 100},
         "warm_start_baseline ('close_at_goal') is PPO's warm start; algo sac has none (SAC "
         "imitates a recorded dataset through its bc block and --dataset): set "
         "warm_start_baseline: null"),
    ],
)  # fmt: skip
def test_bad_sac_configs_are_config_errors(changes: dict[str, Any], message: str) -> None:
    with pytest.raises(ConfigError) as info:
        load_config("sac", overrides=changes)
    assert str(info.value) == message


def test_sac_blocks_belong_to_sac() -> None:
    with pytest.raises(ConfigError) as info:
        load_config("mia_grasp", overrides={"sac": {"tau": 0.01}, "bc": {"weight": 1.0}})
    assert str(info.value) == (
        "sac belongs to algo sac; bc belongs to algo sac; got them with algo: ppo "
        "(sac={'tau': 0.01}, bc={'weight': 1.0})"
    )


def test_dataset_of_another_observation_contract_is_refused(demos: Path, tmp_path: Path) -> None:
    kwargs = {"split": "seen", "n_points": 128, "n_imagined": 64, "control_hz": 20.0}
    config = _config(env_kwargs=kwargs)
    with pytest.raises(ConfigError) as info:
        train(config, 200, seed=0, out=tmp_path / "run", dataset=demos)
    text = str(info.value)
    assert text.startswith(
        f"dataset {str(next(demos.glob('**/data')))!r} does not match the "
        "config's env: the dataset's env prosthesis_grasp/MiaGrasp-v3 with "
    )
    assert "observes 'points' (320, 5)" in text and "observes 'points' (192, 5)" in text
    # Refused before anything stays behind.
    assert not (tmp_path / "run").exists()
    with pytest.raises(ConfigError) as info:
        train(_config(), 200, seed=0, out=tmp_path / "run", dataset=tmp_path / "nowhere")
    assert str(info.value) == (
        f"dataset {str((tmp_path / 'nowhere').resolve())!r} does not exist; record one with "
        "`prosthesis-grasp record --agent close_at_goal --episodes N --out DIR` and give that DIR"
    )
    assert not (tmp_path / "run").exists()


def test_cli_needs_timesteps_for_sac_and_refuses_a_dataset_for_ppo(
    demos: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["train", "--config", "sac"]) == 2
    assert capsys.readouterr().err.strip() == (
        "prosthesis-grasp: error: --timesteps (total env steps) is required to train SAC "
        "(algo: sac)"
    )
    assert main(["train", "--config", "mia_grasp", "--dataset", str(demos),
                 "--timesteps", "9"]) == 2  # fmt: skip
    assert capsys.readouterr().err.strip() == (
        f"prosthesis-grasp: error: --dataset {demos} is for SAC's behaviour-cloning term or an "
        "offline learner (algo: sac, bc or act); config 'mia_grasp' trains PPO (algo: ppo)"
    )


def test_shipped_sac_config_reads_back() -> None:
    config = load_config("sac")
    assert config.algo == "sac" and config.dataset is None
    block = yaml.safe_load((Path(sac.__file__).parent / "configs" / "sac.yaml").read_text())
    values = next(iter(block.values()))
    assert sac.SacConfig.from_dict(values["sac"]).buffer_size == 100_000
    assert sac.BcConfig.from_dict(values["bc"]).weight == pytest.approx(0.4)
    assert re.fullmatch(r"auto(_[0-9.]+)?", str(values["sac"]["ent_coef"]))
