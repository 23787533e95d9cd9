"""End-to-end tests of training and evaluation on the real grasp env (prosthesis_grasp/MiaGrasp-v2).

One 2,000-step run in a subprocess (module fixture) feeds the run-directory, reload and
evaluation tests.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from prosthesis_grasp.errors import ConfigError, UnknownNameError
from prosthesis_grasp.policies import loading
from prosthesis_grasp.policies.baselines import make_baseline
from prosthesis_grasp.policies.loading import PolicyNotFoundError, load_policy
from prosthesis_grasp.training.cli import main as cli_main
from prosthesis_grasp.training.config import load_config
from prosthesis_grasp.training.evaluation import EVAL_FILES, evaluate, make_plan
from prosthesis_grasp.training.provenance import REPO_ROOT
from prosthesis_grasp.training.robustness import robustness_sweep
from prosthesis_grasp.training.train import RUN_FILES, build_model, train
from prosthesis_grasp.training.vec import make_single_env, make_vec_env

TIMESTEPS = 2000
# Small rollouts so that 2,000 steps hold several updates and two checkpoints.
SMALL = [
    "n_steps=250",
    "batch_size=125",
    "n_epochs=2",
    "checkpoint_freq=1000",
    "warm_start_steps=200",
    "warm_start_epochs=1",
    "warm_start_dagger_rounds=1",
    "warm_start_dagger_steps=100",
]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("train") / "run"
    command = [
        sys.executable,
        "-m",
        "prosthesis_grasp.training.cli",
        "train",
        "--config",
        "mia_grasp",
        "--timesteps",
        str(TIMESTEPS),
        "--seed",
        "3",
        "--n-envs",
        "2",
        "--vec-env",
        "subproc",
        "--out",
        str(out),
        "--eval-episodes",
        "1",
        *[arg for item in SMALL for arg in ("--set", item)],
    ]
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    # The timeout guards against a hung run only (a loaded 2-core machine took over 300 s).
    done = subprocess.run(command, capture_output=True, text=True, timeout=900, env=env)
    assert done.returncode == 0, done.stderr[-3000:]
    assert f"trained {TIMESTEPS} steps" in done.stdout
    return out


@pytest.mark.slow
def test_training_run_writes_complete_run_directory(run_dir: Path) -> None:
    for name in RUN_FILES:
        assert (run_dir / name).is_file(), name
    assert (run_dir / "vecnormalize.pkl").is_file()
    assert (run_dir / "learning_curve.png").stat().st_size > 0
    checkpoints = sorted(p.name for p in (run_dir / "checkpoints").iterdir())
    assert checkpoints == [
        "rl_model_0_steps.zip",  # the warm-started policy, before PPO
        "rl_model_1000_steps.zip",
        "rl_model_2000_steps.zip",
        "rl_model_vecnormalize_0_steps.pkl",
        "rl_model_vecnormalize_1000_steps.pkl",
        "rl_model_vecnormalize_2000_steps.pkl",
    ]
    assert list((run_dir / "tb").glob("PPO_*/events.out.tfevents.*"))
    monitors = sorted((run_dir / "monitor").glob("*.monitor.csv"))
    assert [p.name for p in monitors] == ["0.monitor.csv", "1.monitor.csv"]
    rows = sum(len(p.read_text().splitlines()) - 2 for p in monitors)
    assert rows >= 2  # 2,000 steps of ~100-step episodes end several episodes
    for name in EVAL_FILES:
        assert (run_dir / "eval" / "seen" / name).is_file(), name
    # The saved config re-runs the same thing, and the run records what ran.
    config = load_config(run_dir / "config.yaml")
    assert config == load_config(
        "mia_grasp",
        overrides={
            "n_steps": 250,
            "batch_size": 125,
            "n_epochs": 2,
            "checkpoint_freq": 1000,
            "warm_start_steps": 200,
            "warm_start_epochs": 1,
            "warm_start_dagger_rounds": 1,
            "warm_start_dagger_steps": 100,
        },
    )
    # The warm start ran first and left its figures.
    warm = json.loads((run_dir / "warm_start.json").read_text())
    # 200 demonstration steps, then one DAgger round of 100.
    assert warm["baseline"] == "close_at_goal" and warm["steps"] == 200 + 100
    assert [r["steps"] for r in warm["dagger_rounds"]] == [100]
    assert np.isfinite(warm["action_mse"]) and np.isfinite(warm["value_mse"])
    args = json.loads((run_dir / "args.json").read_text())
    assert (args["timesteps"], args["seed"], args["n_envs"], args["vec_env"]) == (
        TIMESTEPS,
        3,
        2,
        "subproc",
    )
    assert args["versions"]["stable_baselines3"]
    summary = json.loads((run_dir / "train.json").read_text())
    assert summary["timesteps"] == TIMESTEPS
    head = subprocess.run(
        ["git", "-C", str(REPO_ROOT), "rev-parse", "HEAD"], capture_output=True, text=True
    )
    assert json.loads((run_dir / "git.json").read_text())["commit"] == head.stdout.strip()


@pytest.mark.slow
def test_checkpoint_loads_with_its_statistics(run_dir: Path) -> None:
    final = load_policy(run_dir)
    again = load_policy(run_dir)
    # The 2,000-step checkpoint is written while the last rollout ends, before its update.
    checkpoint = load_policy(run_dir / "checkpoints" / "rl_model_2000_steps.zip")
    assert checkpoint.model.num_timesteps == final.model.num_timesteps == TIMESTEPS
    config = load_config(run_dir / "config.yaml")
    env = make_single_env(config.env_id, config.env_kwargs)
    obs, _ = env.reset(seed=11)
    env.close()
    np.testing.assert_array_equal(
        final.predict(obs, deterministic=True)[0], again.predict(obs, deterministic=True)[0]
    )
    for key in config.norm_obs_keys:
        np.testing.assert_array_equal(
            final.normalizer.obs_rms[key].var, checkpoint.normalizer.obs_rms[key].var
        )


@pytest.mark.slow
def test_saved_and_reloaded_policy_gives_identical_actions(tmp_path: Path) -> None:
    from stable_baselines3.common.vec_env import VecNormalize

    config = load_config(
        "mia_grasp",
        overrides={"n_envs": 1, "n_steps": 64, "batch_size": 32, "warm_start_baseline": None},
    )
    venv = VecNormalize(
        make_vec_env(config.env_id, config.env_kwargs, 1, "dummy"),
        norm_obs_keys=list(config.norm_obs_keys),
    )
    model = build_model(config, venv, seed=5, tensorboard_log=None)
    model.learn(64)  # one update: weights and normalisation statistics move off their init
    observations = []
    venv.reset()
    for _ in range(5):
        venv.step(np.zeros((1, 3), np.float32))
        observations.append({k: v[0] for k, v in venv.get_original_obs().items()})
    before = [model.predict(venv.normalize_obs(o), deterministic=True)[0] for o in observations]
    means = {key: venv.obs_rms[key].mean.copy() for key in config.norm_obs_keys}
    model.save(tmp_path / "model.zip")
    venv.save(str(tmp_path / "vecnormalize.pkl"))
    (tmp_path / "config.yaml").write_text(
        json.dumps({config.env_id: config.to_dict()}), encoding="utf-8"
    )
    venv.close()
    reloaded = load_policy(tmp_path)
    after = [reloaded.predict(o, deterministic=True)[0] for o in observations]
    for a, b in zip(before, after, strict=True):
        np.testing.assert_array_equal(a, b)
    # The saved observation statistics come back and are applied.
    for key in config.norm_obs_keys:
        np.testing.assert_array_equal(reloaded.normalizer.obs_rms[key].mean, means[key])
    raw = observations[0]
    normalised = reloaded.normalize(raw)
    assert not np.array_equal(normalised["task"], raw["task"])
    np.testing.assert_array_equal(normalised["points"], raw["points"])
    for p_before, p_after in zip(
        model.policy.state_dict().values(), reloaded.model.policy.state_dict().values(), strict=True
    ):
        assert torch.equal(p_before, p_after)


def test_vec_env_workers_take_their_variants() -> None:
    # Worker i adds variants[i % len(variants)] to the shared kwargs (training on the
    # deployment conditions beside the nominal env); the shared kwargs stay in every worker.
    venv = make_vec_env(
        "prosthesis_grasp/MiaGrasp-v2",
        {"n_points": 64, "n_imagined": 16},
        3,
        "dummy",
        variants=[{"obs_noise": 0.03}, {"emg": "simulated"}],
    )
    workers = [env.unwrapped for env in venv.envs]
    assert [(w.obs_noise, w.emg_mode) for w in workers] == [
        (0.03, None),
        (0.0, "simulated"),
        (0.03, None),
    ]
    assert all(w.perception_config.n_observed == 64 for w in workers)
    # The trigger's worker starts idle, the nominal one engaged.
    venv.reset()
    assert workers[1].gate.state.name == "IDLE"
    assert workers[0].gate.state.name == "ENGAGED"
    venv.close()


def test_dagger_rounds_label_the_policy_states_with_the_baseline() -> None:
    from stable_baselines3.common.vec_env import VecNormalize

    from prosthesis_grasp.training import warmstart
    from prosthesis_grasp.training.labellers import BaselineLabeller

    kwargs = {"n_points": 64, "n_imagined": 16}
    config = load_config("mia_grasp", overrides={"n_envs": 1, "env_kwargs": kwargs})
    # Observations left raw here, so that the visited states can be read.
    venv = VecNormalize(make_vec_env(config.env_id, kwargs, 1, "dummy"), norm_obs=False)
    venv.seed(0)
    labeller = BaselineLabeller(venv, "close_at_goal", config.env_id, kwargs)

    class KeepOpen:
        """An actor that never closes: DAgger's states come from it, its labels must not."""

        def predict(self, obs: dict, deterministic: bool = True) -> tuple[np.ndarray, None]:
            return -np.ones((1, 3), np.float32), None

    visited = warmstart._demonstrations(venv, labeller, 300, 0.99, actor=KeepOpen())
    # The open hand never grasps, but the baseline's labels close it at the goal (its thumb
    # motor at +1, the signed index at -1).
    assert visited["episodes"] >= 1 and visited["successes"] == 0
    assert np.any(visited["actions"][:, 0] == 1.0)
    # The states are the actor's: the thumb and index motors stay at their open end (-1
    # normalised), where the baseline's closing would take them towards +1. An open finger the
    # approach brushes against the object is pushed back by up to about 0.1 of its range.
    np.testing.assert_allclose(visited["obs"]["proprio"][:, :2], -1.0, atol=0.2)

    model = build_model(config, venv, seed=0, tensorboard_log=None)
    figures = warmstart.warm_start(
        model, venv, labeller, 60, 1, 32, 0.99, value_epochs=1, dagger_rounds=2, dagger_steps=40
    )
    assert figures["steps"] == 60 + 2 * 40
    assert [r["steps"] for r in figures["dagger_rounds"]] == [40, 40]
    assert np.isfinite(figures["action_mse"]) and np.isfinite(figures["value_mse"])
    with pytest.raises(ConfigError, match=r"got 1 rounds of 0 steps"):
        warmstart.warm_start(
            model, venv, labeller, 60, 1, 32, 0.99, dagger_rounds=1, dagger_steps=0
        )
    venv.close()


def test_warm_start_builds_its_baselines_like_the_training_envs() -> None:
    # With the wrist action the training envs take 6 values; the demonstrating baselines must
    # be built on such an env (a default one's baselines send 3).
    from stable_baselines3.common.vec_env import VecNormalize

    from prosthesis_grasp.training.labellers import BaselineLabeller
    from prosthesis_grasp.training.warmstart import warm_start

    kwargs = {"n_points": 64, "n_imagined": 16, "wrist_correction": True}
    config = load_config("mia_grasp", overrides={"n_envs": 1, "env_kwargs": kwargs})
    venv = VecNormalize(
        make_vec_env(config.env_id, config.env_kwargs, 1, "dummy"),
        norm_obs_keys=list(config.norm_obs_keys),
    )
    model = build_model(config, venv, seed=0, tensorboard_log=None)
    labeller = BaselineLabeller(venv, "close_at_goal", config.env_id, kwargs)
    figures = warm_start(model, venv, labeller, 60, 1, 32, 0.99)
    assert figures["steps"] == 60 and np.isfinite(figures["action_mse"])
    assert figures["labeller"] == "close_at_goal"
    with pytest.raises(ConfigError, match=r"probe env's actions have shape \(3,\), the training"):
        BaselineLabeller(venv, "close_at_goal", config.env_id, {})
    venv.close()


@pytest.mark.slow
def test_evaluation_is_deterministic_and_writes_every_output(run_dir: Path, tmp_path: Path) -> None:
    from prosthesis_grasp.objects import Catalog

    two = [o.name for o in Catalog.load().split("instance", "unseen")[:2]]
    results = [
        evaluate(
            tmp_path / name,
            policy=run_dir,
            split="unseen",
            objects=two,
            episodes_per_object=1,
            seeds=2,
            base_seed=9,
        )
        for name in ("a", "b")
    ]
    for name in (*EVAL_FILES, "learning_curve.png"):
        assert (tmp_path / "a" / name).stat().st_size > 0, name
    # The same episodes and figures; only the provenance may differ (a commit in between).
    first, second = (json.loads((tmp_path / n / "eval.json").read_text()) for n in ("a", "b"))
    assert {k: v for k, v in first.items() if k != "git"} == {
        k: v for k, v in second.items() if k != "git"
    }
    assert (tmp_path / "a" / "episodes.csv").read_bytes() == (
        tmp_path / "b" / "episodes.csv"
    ).read_bytes()
    summary = results[0].summary
    assert summary["episodes"] == 4
    assert summary["success"]["mean"] == pytest.approx(np.mean(summary["success"]["per_seed"]))
    assert sum(summary["outcomes"].values()) == pytest.approx(1.0)
    assert sum(row["episodes"] for row in summary["per_object"].values()) == 4
    assert results[0].meta["env_kwargs"]["split"] == "unseen"
    # The plan's episodes, in its order; another base seed evaluates other episodes.
    plan = make_plan(two, 9, episodes_per_object=1, seeds=2)
    assert [(r.object, r.k, r.reset_seed, r.seed_index) for r in results[0].records] == [
        (p.object, p.k, p.reset_seed, p.seed_index) for p in plan
    ]
    other = make_plan(two, 10, episodes_per_object=1, seeds=2)
    assert [p.reset_seed for p in other] != [p.reset_seed for p in plan]


@pytest.mark.slow
def test_robustness_sweep_writes_outputs(run_dir: Path, tmp_path: Path) -> None:
    results = robustness_sweep(
        tmp_path,
        policy=run_dir,
        episodes=1,
        seeds=1,
        noise_levels=(0.05,),
        cameras=("picoflexx",),
        objects=("can_01",),
    )
    assert list(results) == ["nominal", "obs_noise=0.05", "action_noise=0.05", "camera=picoflexx"]
    assert results["camera=picoflexx"].meta["env_kwargs"]["camera"] == "picoflexx"
    assert results["obs_noise=0.05"].meta["env_kwargs"]["obs_noise"] == 0.05
    for name in ("robustness.json", "robustness.csv", "robustness.md", "robustness.png"):
        assert (tmp_path / name).is_file(), name
    assert (tmp_path / "obs_noise_0.05" / "eval.json").is_file()
    rows = json.loads((tmp_path / "robustness.json").read_text())["conditions"]
    assert [row["condition"] for row in rows] == list(results)


@pytest.mark.slow
def test_resume_continues_from_checkpoint(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    config = load_config(
        "mia_grasp",
        overrides={
            "n_envs": 1,
            "vec_env": "dummy",
            "n_steps": 100,
            "batch_size": 50,
            "n_epochs": 1,
            "checkpoint_freq": 100,
            "eval_episodes": 0,
            "warm_start_baseline": None,
        },
    )
    first = train(config, 200, seed=1, out=tmp_path / "run")
    assert first.timesteps == 200
    # A resume that fails to start leaves the run directory as it was.
    before = {p: p.stat().st_mtime_ns for p in (tmp_path / "run").rglob("*") if p.is_file()}

    def broken(*args: object, **kwargs: object) -> None:
        raise RuntimeError("checkpoint unreadable")

    with monkeypatch.context() as patch:
        patch.setattr("stable_baselines3.PPO.load", broken)
        with pytest.raises(RuntimeError, match="checkpoint unreadable"):
            train(config, 300, seed=1, resume=tmp_path / "run")
    after = {p: p.stat().st_mtime_ns for p in (tmp_path / "run").rglob("*") if p.is_file()}
    assert after == before
    resumed = train(config, 300, seed=1, resume=tmp_path / "run")
    assert resumed.run_dir == tmp_path / "run"
    assert resumed.timesteps == 300
    assert (tmp_path / "run" / "checkpoints" / "rl_model_300_steps.zip").is_file()
    assert (tmp_path / "run" / "args_resume.json").is_file()
    with pytest.raises(ConfigError, match="already holds 300 steps; give --timesteps above"):
        train(config, 300, seed=1, resume=tmp_path / "run")
    with pytest.raises(ConfigError, match="differs from that of the run being resumed"):
        train(config.replace(n_epochs=2), 400, seed=1, resume=tmp_path / "run")
    with pytest.raises(ConfigError, match="exists and is not empty"):
        train(config, 200, seed=1, out=tmp_path / "run")


def test_resume_needs_a_checkpoint(tmp_path: Path) -> None:
    config = load_config("mia_grasp")
    with pytest.raises(PolicyNotFoundError, match=r"holds no checkpoints/rl_model_<N>_steps\.zip"):
        train(config, 100, seed=0, resume=tmp_path)


def test_no_shipped_policy_is_a_clear_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(loading, "SHIPPED_DIR", tmp_path / "shipped")
    with pytest.raises(
        PolicyNotFoundError,
        match=r"no shipped policy: .* \(none has been trained and shipped yet\)",
    ):
        load_policy(None)
    assert cli_main(["eval", "--episodes", "1", "--out", str(tmp_path / "out")]) == 2
    assert "error: no shipped policy" in capsys.readouterr().err


def test_policy_not_found(tmp_path: Path) -> None:
    with pytest.raises(PolicyNotFoundError, match=r"holds no model\.zip"):
        load_policy(tmp_path)


def test_policy_and_baseline_are_exclusive(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="give a policy or a baseline, not both"):
        evaluate(tmp_path, policy=tmp_path, baseline="random")


def test_unknown_split(tmp_path: Path) -> None:
    with pytest.raises(UnknownNameError, match="no split 'train'; splits are: seen, unseen"):
        evaluate(tmp_path, baseline="random", split="train")


def test_unknown_baseline() -> None:
    with pytest.raises(UnknownNameError, match="no baseline 'nope'"):
        make_baseline("nope", None)


def test_unknown_env_id() -> None:
    with pytest.raises(UnknownNameError, match="no env id 'prosthesis_grasp/Nope-v0'"):
        make_single_env("prosthesis_grasp/Nope-v0")


@pytest.mark.slow
def test_eval_command_prints_the_table(
    run_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["eval", "--policy", str(run_dir), "--split", "seen", "--objects", "mug_00"]
    argv += ["--episodes", "1", "--workers", "1"]
    assert cli_main([*argv, "--out", str(tmp_path), "--camera", "picoflexx"]) == 0
    out = capsys.readouterr().out
    assert "| policy | split | success (Wilson 95 %) | object mean (bootstrap 95 %) |" in out
    assert json.loads((tmp_path / "eval.json").read_text())["env_kwargs"]["camera"] == "picoflexx"
