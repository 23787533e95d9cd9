"""Tests of the offline learners (``training/offline.py``, ``policies/bc.py``,
``policies/act.py``): a CI-sized BC run (through the ``train`` command) and ACT run, each a
complete run directory whose policy loads through eval's loader and acts in the env; the fit
falls well below its loss at initialisation; ACT's temporal ensemble against a hand-computed
weighted mean; the same seed gives the same weights and actions; bad inputs and their
messages."""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch

from prosthesis_grasp.cli import main
from prosthesis_grasp.datasets import load_demonstrations, record_demonstrations
from prosthesis_grasp.errors import ConfigError, UnknownNameError
from prosthesis_grasp.objects import Catalog
from prosthesis_grasp.policies.act import TemporalEnsembler, chunk_targets, ensemble_weights
from prosthesis_grasp.policies.loading import LoadedPolicy, load_policy
from prosthesis_grasp.training.config import TrainConfig, load_config
from prosthesis_grasp.training.evaluation import evaluate
from prosthesis_grasp.training.offline import (
    OFFLINE_FILES,
    OfflineConfig,
    check_dataset,
    train_offline,
)
from prosthesis_grasp.training.train import train

pytest.importorskip("minari")

ENV_ID = "prosthesis_grasp/MiaGrasp-v3"
#: CI-sized networks: the shapes of the shipped ones, a fraction of their widths.
SMALL = {"point_hidden": [16, 32], "state_hidden": [16], "batch_size": 128}
BC_BLOCK = {"epochs": 25, "head_hidden": [64], "holdout": 0.0}
ACT_BLOCK = {
    "epochs": 25,
    "chunk": 4,
    "d_model": 32,
    "heads": 2,
    "layers": 1,
    "feedforward": 64,
    "dropout": 0.0,
    "holdout": 0.0,
}


@pytest.fixture(scope="module")
def demos(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Three close_at_goal episodes on three seen objects (about 200 steps)."""
    objects = [o.name for o in Catalog.load().split("instance", "seen")[:3]]
    out = tmp_path_factory.mktemp("offline") / "demos"
    record_demonstrations(out, "close_at_goal", 3, objects=objects, workers=1, base_seed=3)
    return out


def _config(name: str, block: dict[str, Any], **changes: Any) -> TrainConfig:
    return load_config(name, overrides={**SMALL, "offline": block, **changes})


def _acts_in_the_env(run: Path, tmp_path: Path) -> None:
    """The run loads through eval's loader and plays one protocol-v2 episode."""
    loaded = load_policy(run)
    assert isinstance(loaded, LoadedPolicy) and loaded.has_contract
    result = evaluate(
        tmp_path / "eval", policy=run, episodes=1, objects=["ball_00"], workers=1, base_seed=11
    )
    assert result.summary["episodes"] == 1
    assert (tmp_path / "eval" / "eval.json").is_file()


# ------------------------------------------------------------------------------ runs
def test_bc_run_through_the_train_command(
    demos: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = tmp_path / "bc"
    code = main(
        ["train", "--config", "offline_bc", "--dataset", str(demos), "--out", str(run),
         "--eval-episodes", "0", "--seed", "1"]
        + [f"--set={k}={json.dumps(v)}" for k, v in {**SMALL, "offline": BC_BLOCK}.items()]
    )  # fmt: skip
    assert code == 0, capsys.readouterr().err
    assert "trained bc for 25 epochs" in capsys.readouterr().out
    for name in OFFLINE_FILES:
        assert (run / name).is_file(), name
    figures = json.loads((run / "train.json").read_text())
    # The fit is real: on its own training data the loss falls far below its initial value
    # (to about a fifth in 25 epochs; a fit that learns nothing stays near 1).
    assert figures["final_over_initial"] < 0.3, figures
    args = json.loads((run / "args.json").read_text())
    assert args["seed"] == 1 and args["dataset"]["episodes"] == 3
    assert args["dataset"]["id"] == "prosthesis_grasp/close_at_goal-seen-v0"
    saved = load_config(run / "config.yaml")
    assert saved.algo == "bc" and Path(str(saved.dataset)).is_absolute()
    log = (run / "training_log.csv").read_text().splitlines()
    assert log[0] == "epoch,train_loss,validation_loss,elapsed_s" and len(log) == 26
    _acts_in_the_env(run, tmp_path)


def test_act_run_fits_and_acts(demos: Path, tmp_path: Path) -> None:
    result = train_offline(
        _config("offline_act", ACT_BLOCK), 0, tmp_path / "act", dataset=demos, eval_episodes=0
    )
    for name in OFFLINE_FILES:
        assert (result.run_dir / name).is_file(), name
    assert result.figures["algo"] == "act" and result.figures["loss"] == "l1"
    assert result.figures["final_over_initial"] < 0.4, result.figures
    _acts_in_the_env(result.run_dir, tmp_path)


def test_holdout_gives_a_validation_loss(demos: Path, tmp_path: Path) -> None:
    block = {**BC_BLOCK, "epochs": 1, "holdout": 0.34, "loss": "nll"}
    result = train_offline(_config("offline_bc", block), 0, tmp_path / "r", dataset=demos,
                           eval_episodes=0)  # fmt: skip
    assert result.figures["validation_samples"] > 0
    assert result.figures["validation_loss"] is not None


# ------------------------------------------------------------------------------ ensembling
def test_temporal_ensemble_is_the_hand_computed_weighted_mean() -> None:
    m, k = 0.5, 3
    ensembler = TemporalEnsembler(k, m)
    chunks = [np.arange(6, dtype=float).reshape(3, 2) + 10 * s for s in range(4)]
    actions = [ensembler.step(c) for c in chunks]
    np.testing.assert_allclose(actions[0], chunks[0][0])
    w = np.exp(-m * np.arange(3))
    # Step 2: the predictions of steps 0, 1 and 2 (oldest first, weight exp(-m i)).
    expected = (w[0] * chunks[0][2] + w[1] * chunks[1][1] + w[2] * chunks[2][0]) / w.sum()
    np.testing.assert_allclose(actions[2], expected)
    # Step 3: step 0's chunk no longer covers it.
    expected = (w[0] * chunks[1][2] + w[1] * chunks[2][1] + w[2] * chunks[3][0]) / w.sum()
    np.testing.assert_allclose(actions[3], expected)
    np.testing.assert_allclose(ensemble_weights(2, 0.0), [1.0, 1.0])
    ensembler.reset()
    np.testing.assert_allclose(ensembler.step(chunks[3]), chunks[3][0])


def test_chunk_targets_are_masked_past_the_episode_end() -> None:
    actions = np.arange(6, dtype=np.float32).reshape(3, 2)
    chunks, mask = chunk_targets(actions, 2)
    np.testing.assert_array_equal(chunks[1], actions[1:3])
    np.testing.assert_array_equal(chunks[2], [actions[2], [0.0, 0.0]])
    np.testing.assert_array_equal(mask, [[True, True], [True, True], [True, False]])


def test_act_policy_resets_its_ensemble_when_a_new_episode_starts(
    demos: Path, tmp_path: Path
) -> None:
    block = {**ACT_BLOCK, "epochs": 1}
    run = train_offline(_config("offline_act", block), 0, tmp_path / "a", dataset=demos,
                        eval_episodes=0).run_dir  # fmt: skip
    policy = load_policy(run)
    episode = load_demonstrations(demos).episodes[0]
    obs = [{k: v[t] for k, v in episode.observations.items()} for t in range(3)]
    first = [policy.predict(o, deterministic=True)[0] for o in obs]
    # The approach phase falls back to 0: a new episode, the same actions as from a fresh start.
    again = [policy.predict(o, deterministic=True)[0] for o in obs]
    np.testing.assert_array_equal(np.stack(first), np.stack(again))
    with pytest.raises(ConfigError, match="one observation at a time"):
        policy.predict({k: v[:2] for k, v in episode.observations.items()})


# ------------------------------------------------------------------------------ determinism
def test_the_same_seed_gives_the_same_weights_and_actions(demos: Path, tmp_path: Path) -> None:
    config = _config("offline_bc", {**BC_BLOCK, "epochs": 2})
    runs = [
        train_offline(config, 5, tmp_path / name, dataset=demos, eval_episodes=0).run_dir
        for name in ("a", "b")
    ]
    other = train_offline(config, 6, tmp_path / "c", dataset=demos, eval_episodes=0).run_dir
    weights = [torch.load(r / "policy.pt", weights_only=True)["state_dict"] for r in runs]
    assert weights[0].keys() == weights[1].keys()
    assert all(torch.equal(weights[0][k], weights[1][k]) for k in weights[0])
    third = torch.load(other / "policy.pt", weights_only=True)["state_dict"]
    assert not all(torch.equal(weights[0][k], third[k]) for k in weights[0])
    episode = load_demonstrations(demos).episodes[0]
    obs = {k: v[:5] for k, v in episode.observations.items()}
    actions = [load_policy(r).predict(obs, deterministic=True)[0] for r in runs]
    np.testing.assert_array_equal(actions[0], actions[1])


# ------------------------------------------------------------------------------ bad inputs
def test_missing_dataset_is_refused(tmp_path: Path) -> None:
    config = _config("offline_bc", BC_BLOCK)
    with pytest.raises(ConfigError) as info:
        train_offline(config, 0, tmp_path / "r", dataset=tmp_path / "nowhere")
    assert str(info.value) == (
        f"dataset {str(tmp_path / 'nowhere')!r} does not exist; record one with "
        "`prosthesis-grasp record --agent close_at_goal --episodes N --out DIR` and give that DIR"
    )
    with pytest.raises(ConfigError) as info:
        train_offline(config, 0, tmp_path / "r")
    assert str(info.value) == (
        "algo bc trains on a recorded dataset and none was given: pass --dataset DIR (the "
        "folder `prosthesis-grasp record --out` wrote) or set dataset: in the config"
    )
    assert not (tmp_path / "r").exists()


def test_dataset_of_another_env_is_refused(demos: Path) -> None:
    recorded = load_demonstrations(demos)
    where = f"dataset {str(recorded.data_path)!r}"
    other = dataclasses.replace(recorded, info={**recorded.info, "env_id": "other/Env-v0"})
    with pytest.raises(ConfigError) as info:
        check_dataset(_config("offline_bc", BC_BLOCK), other)
    assert str(info.value) == (
        f"{where} was recorded on env 'other/Env-v0'; the config trains for env {ENV_ID!r}: "
        "record the dataset on the config's env or choose the config of the dataset's env"
    )
    kwargs = {"split": "seen", "n_points": 128, "n_imagined": 64, "control_hz": 20.0}
    with pytest.raises(ConfigError) as info:
        check_dataset(_config("offline_bc", BC_BLOCK, env_kwargs=kwargs), recorded)
    message = str(info.value)
    assert message.startswith(
        f"{where} does not match the config's env: the dataset's env {ENV_ID}"
    )
    assert "observes 'points' (320, 5), 'proprio' (6,), 'task' (7,), 'action' (3,)" in message
    assert "observes 'points' (192, 5), 'proprio' (6,), 'task' (7,), 'action' (3,)" in message


def test_bad_offline_blocks_are_config_errors() -> None:
    cases = {
        "chunk": "unknown offline key(s) ['chunk'] for algo bc; accepted keys are: epochs, "
        "weight_decay, holdout, successes_only, loss, head_hidden",
        "epochs": "offline.epochs must be an integer; got '3'",
        "loss": "offline.loss of bc must be one of mse, nll; got 'l1'",
        "holdout": "offline.holdout must lie in [0.0, 0.5]; got 0.9",
    }
    blocks = {"chunk": {"chunk": 3}, "epochs": {"epochs": "3"}, "loss": {"loss": "l1"},
              "holdout": {"holdout": 0.9}}  # fmt: skip
    for name, message in cases.items():
        with pytest.raises(ConfigError) as info:
            load_config("offline_bc", overrides={"offline": blocks[name]})
        assert str(info.value) == message, name
    with pytest.raises(ConfigError, match=re.escape("heads (3) must divide offline.d_model")):
        OfflineConfig.from_dict("act", {"heads": 3})
    with pytest.raises(ConfigError) as info:
        load_config("mia_grasp", overrides={"dataset": "demos"})
    assert str(info.value) == (
        "dataset belongs to algo sac, bc or act; got it with algo: ppo (dataset='demos')"
    )
    with pytest.raises(UnknownNameError, match="algo"):
        load_config("offline_bc", overrides={"algo": "td3"})


def test_ppo_entry_points_refuse_offline_configs(demos: Path, tmp_path: Path) -> None:
    message = "train() runs PPO and SAC; the config's algo is 'bc'"
    with pytest.raises(ConfigError, match=re.escape(message)):
        train(_config("offline_bc", BC_BLOCK), 100, 0, tmp_path / "r")
    code = main(["train", "--config", "offline_bc", "--dataset", str(demos), "--timesteps", "9"])
    assert code == 2
    code = main(["train", "--config", "mia_grasp", "--dataset", str(demos), "--timesteps", "9"])
    assert code == 2
