"""Tests of the training configs' validation before a run starts, of a failed start leaving no
run directory, of the report tables, and of the evaluation's logging and progress bars."""

from __future__ import annotations

import io
import json
import logging
import math
import re
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from prosthesis_grasp.cli import main
from prosthesis_grasp.errors import ConfigError, UnknownNameError
from prosthesis_grasp.training import robustness, warmstart
from prosthesis_grasp.training import train as train_module
from prosthesis_grasp.training.config import TrainConfig, env_kwarg_names, load_config
from prosthesis_grasp.training.evaluation import EvalResult, evaluate, make_plan, run_episodes
from prosthesis_grasp.training.report import markdown_table, wilson_interval
from prosthesis_grasp.training.train import train

ENV_ID = "prosthesis_grasp/MiaGrasp-v3"
#: The env's keyword arguments, in the order the error message lists them.
ENV_KWARGS = (
    "hand, split, split_kind, objects, camera, render_size, control_hz, n_points, n_imagined, "
    "memory_frames, wrist_correction, action_noise, obs_noise, reward, success, sparse_reward, "
    "randomization, trajectory, approach, arm, emg, autonomy, preshape_limit, obs_images, "
    "render_mode, catalog, task, handover, observation, action, max_episode_steps, "
    "disable_env_checker"
)
#: A run of a few seconds: one env in this process, small clouds, one 32-step update.
TINY: dict[str, Any] = {
    "env_kwargs": {"n_points": 64, "n_imagined": 16},
    "n_envs": 1,
    "vec_env": "dummy",
    "n_steps": 32,
    "batch_size": 16,
    "n_epochs": 1,
    "checkpoint_freq": 32,
    "eval_episodes": 0,
    "net_arch_pi": [16],
    "net_arch_vf": [16],
    "point_hidden": [16],
    "state_hidden": [16],
}


def _config_file(tmp_path: Path, block: str) -> Path:
    """A config file of one block for the grasp env; ``block`` is YAML text, as a user writes
    it (so that ``3e-4`` is read by YAML 1.1 rules)."""
    path = tmp_path / "config.yaml"
    body = "".join(f"  {line}\n" for line in block.strip().splitlines())
    path.write_text(f"{ENV_ID}:\n{body}", encoding="utf-8")
    return path


def _train_cli(config: Path, out: Path, *extra: str) -> int:
    return main(["train", "--config", str(config), "--timesteps", "32", "--out", str(out), *extra])


def test_cli_learning_rate_that_is_not_a_number(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    config = _config_file(tmp_path, "learning_rate: fast")
    assert _train_cli(config, tmp_path / "run") == 2
    err = capsys.readouterr().err
    assert err == "prosthesis-grasp: error: learning_rate must be a number; got 'fast' (a str)\n"
    assert not (tmp_path / "run").exists()


def test_cli_config_without_its_env_id_block(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # A flat file of hyperparameters, as other tools write them: the message says where they go.
    config = tmp_path / "flat.yaml"
    config.write_text("learning_rate: 3e-4\nn_envs: 1\n")
    assert _train_cli(config, tmp_path / "run") == 2
    assert capsys.readouterr().err == (
        f"prosthesis-grasp: error: config {str(config)!r} has hyperparameters at the top level "
        "(learning_rate, n_envs); a config maps env ids to blocks (rl-baselines3-zoo style): "
        "put them under 'prosthesis_grasp/MiaGrasp-v3:'\n"
    )
    assert not (tmp_path / "run").exists()


def test_yaml_exponent_number_is_a_number(tmp_path: Path) -> None:
    # YAML 1.1 (PyYAML) reads 3e-4 as the string '3e-4': its float pattern needs a dot.
    assert yaml.safe_load("learning_rate: 3e-4") == {"learning_rate": "3e-4"}
    config = load_config(_config_file(tmp_path, "learning_rate: 3e-4\ntarget_kl: 1e-2"))
    assert isinstance(config.learning_rate, float)
    assert math.isclose(config.learning_rate, 3e-4, rel_tol=1e-12)
    assert config.target_kl is not None and math.isclose(config.target_kl, 1e-2, rel_tol=1e-12)
    # Integers are not read from text: 5e4 steps is a typo away from 5e-4.
    with pytest.raises(
        ConfigError, match=re.escape("checkpoint_freq must be an integer; got '5e4' (a str)")
    ):
        load_config(_config_file(tmp_path, "checkpoint_freq: 5e4"))


def test_negative_exponent_rate_is_refused_by_its_range() -> None:
    with pytest.raises(
        ConfigError, match=re.escape("learning_rate must be finite and positive; got -0.0001")
    ):
        load_config("mia_grasp", overrides={"learning_rate": "-1e-4"})


@pytest.mark.slow
def test_cli_trains_with_a_yaml_exponent_learning_rate(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    lines = [f"{key}: {json.dumps(value)}" for key, value in TINY.items()]  # JSON is YAML
    config = _config_file(tmp_path, "\n".join([*lines, "learning_rate: 3e-4"]))
    assert _train_cli(config, tmp_path / "run", "--no-progress-bar") == 0
    assert "trained 32 steps" in capsys.readouterr().out
    saved = load_config(tmp_path / "run" / "config.yaml")
    assert math.isclose(saved.learning_rate, 3e-4, rel_tol=1e-12)
    assert (tmp_path / "run" / "model.zip").is_file()


def test_cli_unknown_env_kwarg(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    config = _config_file(tmp_path, "env_kwargs: {n_point: 64}")
    assert _train_cli(config, tmp_path / "run") == 2
    err = capsys.readouterr().err
    assert err == (
        f"prosthesis-grasp: error: unknown env_kwargs key(s) ['n_point'] for {ENV_ID}; "
        f"accepted keys are: {ENV_KWARGS}\n"
    )
    assert not (tmp_path / "run").exists()


def test_env_kwargs_follow_the_constructor() -> None:
    names = env_kwarg_names(ENV_ID)
    assert names is not None and ", ".join(names) == ENV_KWARGS
    with pytest.raises(
        ConfigError,
        match=re.escape(f"unknown env_variants[1] key(s) ['emgg'] for {ENV_ID}; accepted keys"),
    ):
        TrainConfig(env_variants=({"obs_noise": 0.03}, {"emgg": "simulated"}))
    with pytest.raises(
        UnknownNameError,
        match=re.escape(
            "no env id 'prosthesis_grasp/Nope-v0'; env ids are: prosthesis_grasp/MiaGrasp-v1, "
            "prosthesis_grasp/MiaGrasp-v2, " + ENV_ID
        ),
    ):
        TrainConfig(env_id="prosthesis_grasp/Nope-v0")
    # An env of another package, not registered here, is checked when it is made.
    assert TrainConfig(env_id="other/Env-v0", env_kwargs={"anything": 1}).env_kwargs == {
        "anything": 1
    }


def test_cli_unknown_config_key(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["--set", "n_step=64"]
    assert _train_cli(_config_file(tmp_path, "n_envs: 1"), tmp_path / "run", *argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(
        "prosthesis-grasp: error: unknown config key(s) ['n_step']; accepted keys are: env_id, "
        "env_kwargs, env_variants, n_envs, vec_env,"
    )
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"n_envs": "2"}, "n_envs must be an integer; got '2' (a str)"),
        ({"n_envs": 2.0}, "n_envs must be an integer; got 2.0 (a float)"),
        ({"n_envs": True}, "n_envs must be an integer; got True (a bool)"),
        ({"normalize": 1}, "normalize must be true or false; got 1 (an int)"),
        ({"learning_rate": True}, "learning_rate must be a number; got True (a bool)"),
        ({"target_kl": "off"}, "target_kl must be a number or null; got 'off' (a str)"),
        ({"vec_env": 3}, "vec_env must be a string; got 3 (an int)"),
        (
            {"warm_start_baseline": ["close_at_goal"]},
            "warm_start_baseline must be a string or null; got ['close_at_goal'] (a list)",
        ),
        (
            {"net_arch_pi": [256, "128"]},
            "net_arch_pi must be a list of integers; got [256, '128'] (item 1 is a str '128')",
        ),
        ({"net_arch_pi": 256}, "net_arch_pi must be a list of integers; got 256 (an int)"),
        (
            {"env_kwargs": ["n_points", 64]},
            "env_kwargs must be a mapping with string keys; got ['n_points', 64] (a list)",
        ),
        (
            {"env_variants": [{"obs_noise": 0.03}, "emg"]},
            "env_variants must be a list of mappings; got [{'obs_noise': 0.03}, 'emg'] "
            "(item 1 is a str 'emg')",
        ),
        (
            {"norm_obs_keys": "task"},
            "norm_obs_keys must be a list of strings; got 'task' (a str)",
        ),
    ],
)
def test_wrong_types_name_the_key_the_value_and_the_type(
    changes: dict[str, Any], message: str
) -> None:
    with pytest.raises(ConfigError, match=f"^{re.escape(message)}$"):
        TrainConfig.from_dict(changes)


def test_every_wrong_type_is_reported_at_once() -> None:
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "n_steps must be an integer; got 'many' (a str); gamma must be a number; "
            "got 'high' (a str)"
        ),
    ):
        TrainConfig.from_dict({"n_steps": "many", "gamma": "high", "n_epochs": 3})


def test_lists_are_read_as_tuples_and_numbers_as_floats() -> None:
    config = TrainConfig.from_dict({"net_arch_pi": [32, 32], "clip_obs": 5, "gamma": "9.9e-1"})
    assert config.net_arch_pi == (32, 32)
    assert isinstance(config.clip_obs, float) and math.isclose(config.clip_obs, 5.0)
    assert math.isclose(config.gamma, 0.99, rel_tol=1e-12)
    assert TrainConfig.from_dict(config.to_dict()) == config


def _tiny(**changes: Any) -> TrainConfig:
    return TrainConfig.from_dict({**TINY, **changes})


@pytest.mark.parametrize("nested", [False, True])
def test_env_that_cannot_be_built_leaves_no_run_directory(tmp_path: Path, nested: bool) -> None:
    out = tmp_path / "runs" / "a" / "run" if nested else tmp_path / "run"
    config = _tiny(env_kwargs={"n_points": 64, "n_imagined": 16, "camera": "nope"})
    with pytest.raises(UnknownNameError, match=re.escape("no camera preset 'nope'")):
        train(config, 32, seed=0, out=out)
    assert not out.exists()
    # The folders it would have created are gone too; the test's own folder stays.
    assert list(tmp_path.iterdir()) == []


def test_failed_start_in_an_empty_out_folder_leaves_it_empty(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def broken(*args: object, **kwargs: object) -> None:
        raise RuntimeError("no memory for the policy")

    monkeypatch.setattr(train_module, "build_model", broken)
    (tmp_path / "run").mkdir()
    with pytest.raises(RuntimeError, match="no memory for the policy"):
        train(_tiny(), 32, seed=0, out=tmp_path / "run")
    assert (tmp_path / "run").is_dir() and list((tmp_path / "run").iterdir()) == []


def test_interrupted_warm_start_leaves_no_run_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def interrupted(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(train_module, "_warm_start", interrupted)
    config = _tiny(warm_start_baseline="close_at_goal", warm_start_steps=16)
    with pytest.raises(KeyboardInterrupt):
        train(config, 32, seed=0, out=tmp_path / "run")
    assert not (tmp_path / "run").exists()


def test_out_that_is_a_file(tmp_path: Path) -> None:
    (tmp_path / "run").write_text("notes", encoding="utf-8")
    with pytest.raises(
        ConfigError,
        match=re.escape(f"run directory {str(tmp_path / 'run')!r} is a file; give a folder"),
    ):
        train(_tiny(), 32, seed=0, out=tmp_path / "run")
    assert (tmp_path / "run").read_text(encoding="utf-8") == "notes"


def test_markdown_table() -> None:
    lines = markdown_table(("name", "rate"), [("mug", "50.0 %"), ("can", 3)])
    assert lines == ["| name | rate |", "|---|---|", "| mug | 50.0 % |", "| can | 3 |"]
    with pytest.raises(
        ConfigError, match=re.escape("a table row must have 2 cells (name, rate); got 1: ['mug']")
    ):
        markdown_table(("name", "rate"), [("mug",)])


class _OneStepEnv:
    """A stand-in env whose episodes end after one step, with the grasp env's final info."""

    class _Space:
        def seed(self, seed: int) -> None:
            pass

    action_space = _Space()
    object = "mug_00"

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        self.object = (options or {}).get("object", "mug_00")
        return {}, {}

    def step(self, action: Any) -> tuple[dict[str, Any], float, bool, bool, dict[str, Any]]:
        info = {
            "outcome": "miss",
            "is_success": False,
            "object": self.object,
            "category": "mug",
            "time_to_grasp": None,
        }
        return {}, 0.5, True, False, info


class _Still:
    def predict(
        self,
        observation: Any,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, None]:
        return np.zeros(3), None


def test_episodes_are_logged_not_printed(
    caplog: pytest.LogCaptureFixture, capsys: pytest.CaptureFixture[str]
) -> None:
    with caplog.at_level(logging.INFO, logger="prosthesis_grasp.training.evaluation"):
        plan = make_plan(["mug_00"], episodes_per_object=2)
        records = run_episodes(_OneStepEnv(), _Still(), plan)
    assert [r.outcome for r in records] == ["miss", "miss"]
    messages = [r.getMessage() for r in caplog.records]
    assert messages == [
        f"seed 0 episode   {i} {'mug_00':24s} {'miss':16s} steps 1" for i in range(2)
    ]
    # Nothing on stdout, and no progress bar on stderr when it is not a terminal.
    assert capsys.readouterr() == ("", "")


def test_eval_verbose_logs_each_episode(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["eval", "--baseline", "close_at_goal", "--objects", "mug_00", "--episodes", "1"]
    argv += ["--workers", "1"]
    assert main([*argv, "--out", str(tmp_path), "--verbose"]) == 0
    captured = capsys.readouterr()
    assert "| close_at_goal | seen |" in captured.out
    assert re.search(r"^seed 0 episode   0 \S+ +\S+ +steps \d+$", captured.err, re.MULTILINE)
    assert main([*argv, "--out", str(tmp_path / "quiet")]) == 0
    assert capsys.readouterr().err == ""


def test_evaluation_env_overrides_follow_the_constructor(tmp_path: Path) -> None:
    with pytest.raises(
        ConfigError,
        match=re.escape(f"unknown env_kwargs key(s) ['objekt'] for {ENV_ID}; accepted keys are"),
    ):
        evaluate(tmp_path / "eval", baseline="random", env_overrides={"objekt": "mug_00"})
    assert not (tmp_path / "eval").exists()


class _Terminal(io.StringIO):
    """A stderr that says it is a terminal, so that ``tqdm(disable=None)`` draws."""

    def isatty(self) -> bool:
        return True


def test_progress_bars_on_a_terminal(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    run_episodes(
        _OneStepEnv(), _Still(), make_plan(["mug_00", "can_00"], episodes=2), description="eval mug"
    )
    assert "eval mug: 100%" in terminal.getvalue() and "2/2" in terminal.getvalue()

    demos = {"obs": {"task": np.zeros((10, 2))}, "actions": np.zeros((10, 3))}
    batches = warmstart._minibatches(demos, 2, 4, np.random.default_rng(0), "warm start: fit")
    assert len(list(batches)) == 6  # 2 epochs of 3 minibatches (4 + 4 + 2)
    assert "warm start: fit: 100%" in terminal.getvalue() and "6/6" in terminal.getvalue()

    def fake_evaluate(out: Path, **kwargs: Any) -> EvalResult:
        summary = {
            "success": {"mean": 0.5, "std": 0.0},
            "episodes": 1,
            "time_to_grasp": {"mean": None},
        }
        return EvalResult(meta={"policy": "p"}, records=[], summary=summary, files=[])

    monkeypatch.setattr(robustness, "evaluate", fake_evaluate)
    monkeypatch.setattr(robustness, "_plot", lambda *args: None)
    robustness.robustness_sweep(tmp_path, baseline="random", noise_levels=(0.1,), cameras=())
    assert "robustness: 100%" in terminal.getvalue() and "3/3" in terminal.getvalue()
    table = (tmp_path / "robustness.md").read_text(encoding="utf-8")
    assert "| action_noise=0.1 | 50.0 +/- 0.0 % | n/a |" in table


def test_wilson_interval() -> None:
    # Reference values of the Wilson score interval at z = 1.96 (Newcombe 1998, Stat. Med.
    # 17:857-872, Table I: 0/10 -> 0.0000-0.2775; 5/10 by the same formula 0.2366-0.7634).
    assert wilson_interval(0, 10) == pytest.approx((0.0, 0.2775), abs=1e-4)
    assert wilson_interval(5, 10) == pytest.approx((0.2366, 0.7634), abs=1e-4)
    low, high = wilson_interval(120, 160)
    assert low < 0.75 < high and high - low == pytest.approx(0.134, abs=2e-3)
    with pytest.raises(ConfigError, match=re.escape("got 11 of 10")):
        wilson_interval(11, 10)
    with pytest.raises(ConfigError, match=re.escape("got 0 of 0")):
        wilson_interval(0, 0)
