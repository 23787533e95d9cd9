"""Training and evaluation on a real local Ray cluster (no mocks).

One Ray instance (``ray_cluster("local")``, the `--ray local` path) serves the module; the
training test runs the command line in a subprocess, which starts and stops its own.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
from stable_baselines3.common.vec_env import DummyVecEnv

from prosthesis_grasp._paths import CACHE_DIR_ENV, DATA_DIR_ENV
from prosthesis_grasp.errors import ClusterError, ConfigError, MissingExtraError
from prosthesis_grasp.training.cli import main as cli_main
from prosthesis_grasp.training.cluster import (
    RayVecEnv,
    import_ray,
    parse_ray_address,
    ray_cluster,
)
from prosthesis_grasp.training.config import load_config
from prosthesis_grasp.training.evaluation import evaluate
from prosthesis_grasp.training.train import RUN_FILES, train
from prosthesis_grasp.training.vec import env_factories

ENV_ID = load_config("mia_grasp").env_id
ENV_KWARGS = load_config("mia_grasp").env_kwargs


@pytest.fixture(scope="module")
def ray(tmp_path_factory: pytest.TempPathFactory) -> Iterator[ModuleType]:
    """A local Ray instance for the module, its workers pointed at the tests' user folders."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv(DATA_DIR_ENV, str(tmp_path_factory.mktemp("ray_user_data")))
        patch.setenv(CACHE_DIR_ENV, str(tmp_path_factory.getbasetemp() / "user_cache"))
        with ray_cluster("local") as module:
            yield module


def _assert_same_obs(a: dict[str, np.ndarray], b: dict[str, np.ndarray], what: str) -> None:
    assert a.keys() == b.keys(), what
    for key in a:
        np.testing.assert_allclose(a[key], b[key], rtol=0, atol=1e-6, err_msg=f"{what}: {key}")


def _assert_same_record(got: dict[str, object], want: dict[str, object]) -> None:
    """Equal records: every field equal, floats within 1e-9 (``None`` for NaN)."""
    assert got.keys() == want.keys()
    for key, value in want.items():
        if isinstance(value, float):
            assert got[key] == pytest.approx(value, rel=0, abs=1e-9), key
        else:
            assert got[key] == value, key


def _monitor_rows(folder: Path) -> dict[str, list[list[str]]]:
    """Each ``<i>.monitor.csv``'s rows without the wall-clock column ``t``."""
    rows = {}
    for path in sorted(folder.glob("*.monitor.csv")):
        lines = path.read_text().splitlines()
        header = lines[1].split(",")
        keep = [i for i, name in enumerate(header) if name != "t"]
        rows[path.name] = [[line.split(",")[i] for i in keep] for line in lines[1:]]
    return rows


# These come first: they need no cluster (ray_cluster uses a session already open).
def test_bad_ray_options_are_clear_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(ConfigError, match=r"Ray address 'localhost' is not one of: local"):
        parse_ray_address("localhost")
    assert parse_ray_address("ray://10.0.0.5:10001") == "ray://10.0.0.5:10001"
    assert parse_ray_address("head-node:6379") == "head-node:6379"
    train_args = ["train", "--timesteps", "10", "--out", str(tmp_path / "run")]
    cases = {
        ("--workers", "2"): "--workers 2 sets the Ray actors and needs --ray",
        ("--ray", "local", "--vec-env", "subproc"): "give --ray or --vec-env, not both",
        ("--ray", "local", "--n-envs", "2", "--workers", "3"): "3 Ray workers for 2 envs",
        ("--ray", "nowhere"): "Ray address 'nowhere' is not one of",
    }
    for extra, message in cases.items():
        assert cli_main([*train_args, *extra]) == 2
        assert message in capsys.readouterr().err
    assert not (tmp_path / "run").exists()


def test_an_address_nobody_listens_on_is_a_cluster_error() -> None:
    # Port 1 on this machine: nothing listens there, so the probe fails at once.
    answers = pytest.raises(ClusterError, match=r"no Ray cluster answers at 127\.0\.0\.1:1 ")
    with answers, ray_cluster("127.0.0.1:1"):
        pass


def test_auto_without_a_cluster_on_this_node_is_a_cluster_error(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    with (
        pytest.raises(
            ClusterError, match=r"cannot join the Ray cluster at 'auto'.*ray start --head"
        ),
        ray_cluster("auto"),
    ):
        pass


def test_without_ray_installed_the_error_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)
    with pytest.raises(MissingExtraError, match=r"pip install 'prosthesis_grasp\[ray\]'"):
        import_ray()
    with pytest.raises(MissingExtraError, match="optional extra 'ray'"):
        evaluate(Path("unused"), baseline="close_at_goal", ray_address="local")


@pytest.mark.slow
def test_ray_vec_env_steps_exactly_as_a_dummy_vec_env(ray: ModuleType, tmp_path: Path) -> None:
    # Three envs on two actors (blocks of 2 and 1), against the same factories in this process.
    ray_factories = env_factories(ENV_ID, ENV_KWARGS, 3, None)
    local_factories = env_factories(ENV_ID, ENV_KWARGS, 3, tmp_path / "local")
    remote = RayVecEnv(ray_factories, 2, episode_log_dir=tmp_path / "ray")
    local = DummyVecEnv(list(local_factories))
    try:
        assert [(b.start, b.stop) for b in remote.blocks] == [(0, 2), (2, 3)]
        assert remote.observation_space == local.observation_space
        assert remote.action_space == local.action_space
        remote.seed(11)
        local.seed(11)
        _assert_same_obs(remote.reset(), local.reset(), "reset")
        assert remote.reset_infos == local.reset_infos
        rng = np.random.default_rng(4)
        ended = 0
        for step in range(160):
            actions = rng.uniform(-1.0, 1.0, (3, *remote.action_space.shape)).astype(np.float32)
            obs_r, rew_r, done_r, infos_r = remote.step(actions)
            obs_l, rew_l, done_l, infos_l = local.step(actions)
            _assert_same_obs(obs_r, obs_l, f"step {step}")
            np.testing.assert_allclose(rew_r, rew_l, rtol=0, atol=1e-9)
            assert done_r.tolist() == done_l.tolist()
            for info_r, info_l in zip(infos_r, infos_l, strict=True):
                assert info_r.keys() == info_l.keys()
                assert info_r.get("outcome") == info_l.get("outcome")
                if "terminal_observation" in info_l:
                    _assert_same_obs(
                        info_r["terminal_observation"], info_l["terminal_observation"], "terminal"
                    )
            ended += int(done_l.sum())
        assert ended >= 2  # episodes ended, so auto-reset and the episode logs were exercised
        # Attribute access and methods reach the env an index names, whichever actor holds it.
        assert remote.get_attr("spec", [2])[0].id == ENV_ID
        remote.set_attr("marker", 7, [1, 2])
        assert remote.get_attr("marker", [1, 2]) == [7, 7]
        assert remote.env_method("get_wrapper_attr", "marker", indices=[2]) == [7]
        assert remote.env_is_wrapped(type(local.envs[0])) == [True, True, True]
    finally:
        remote.close()
        local.close()
    # The driver wrote each env's episode log as the env's own Monitor does locally.
    assert _monitor_rows(tmp_path / "ray") == _monitor_rows(tmp_path / "local")
    assert sum(len(rows) - 1 for rows in _monitor_rows(tmp_path / "ray").values()) == ended


@pytest.mark.slow
def test_a_ray_evaluation_equals_the_local_one_record_for_record(
    ray: ModuleType, tmp_path: Path
) -> None:
    options = {
        "baseline": "close_at_goal",
        "objects": ["mug_00", "box_05", "cylinder_02"],
        "episodes_per_object": 1,
        "seeds": 2,
        "base_seed": 5,
    }
    local = evaluate(tmp_path / "local", workers=1, **options)
    on_ray = evaluate(tmp_path / "ray", workers=2, ray_address="local", **options)
    # A sharding with more workers than CPUs, and one with a single actor, give the same too.
    single = evaluate(tmp_path / "single", workers=1, ray_address="local", **options)
    assert len(local.records) == 6
    for result in (on_ray, single):
        assert len(result.records) == len(local.records)
        for got, want in zip(result.records, local.records, strict=True):
            _assert_same_record(got.to_dict(), want.to_dict())
        assert (tmp_path / "local" / "episodes.csv").read_text() == (
            result.files[0].parent / "episodes.csv"
        ).read_text()
    assert on_ray.meta["ray"] == "local" and on_ray.meta["workers"] == 2


def test_an_actor_that_dies_is_a_cluster_error(ray: ModuleType) -> None:
    venv = RayVecEnv(env_factories(ENV_ID, ENV_KWARGS, 1, None), 1)
    try:
        venv.reset()
        ray.kill(venv.actors[0])
        with pytest.raises(ClusterError, match="a Ray env worker died"):
            venv.step(np.zeros((1, *venv.action_space.shape), dtype=np.float32))
    finally:
        venv.close()  # the dead actor is skipped (logged), not an error


def test_workers_the_cluster_cannot_hold_time_out_with_the_cluster_s_cpus(
    ray: ModuleType,
) -> None:
    cpus = int(ray.cluster_resources()["CPU"])
    factories = env_factories(ENV_ID, ENV_KWARGS, cpus + 1, None)
    with pytest.raises(
        ClusterError,
        # At least the one the cluster has no CPU for (more if the others' envs build slowly).
        match=rf"\d of {cpus + 1} Ray workers were not up within 3 s; each needs 1 CPU and the "
        rf"cluster has {cpus} CPUs in total",
    ):
        RayVecEnv(factories, cpus + 1, ready_timeout_s=3.0)


def test_an_env_that_fails_to_build_on_a_worker_raises_its_own_error(ray: ModuleType) -> None:
    factories = env_factories(ENV_ID, {**ENV_KWARGS, "n_points": -3}, 1, None)
    # The env's own error, as a local build raises it (not Ray's wrapper of it).
    with pytest.raises(ConfigError) as raised:
        RayVecEnv(factories, 1)
    assert str(raised.value) == "observed point count must be an integer >= 1; got -3"


def test_more_workers_than_envs_is_refused(ray: ModuleType) -> None:
    with pytest.raises(ConfigError, match="3 Ray workers for 2 envs: give --workers 2 or fewer"):
        RayVecEnv(env_factories(ENV_ID, ENV_KWARGS, 2, None), 3)


@pytest.mark.slow
def test_training_on_ray_workers_writes_a_complete_run_directory(tmp_path: Path) -> None:
    out = tmp_path / "run"
    small = [
        "n_steps=100",
        "batch_size=100",
        "n_epochs=1",
        "checkpoint_freq=200",
        "warm_start_steps=100",
        "warm_start_epochs=1",
        "warm_start_dagger_rounds=1",
        "warm_start_dagger_steps=50",
    ]
    command = [
        sys.executable,
        "-m",
        "prosthesis_grasp.training.cli",
        "train",
        "--timesteps",
        "400",
        "--seed",
        "2",
        "--n-envs",
        "2",
        "--ray",
        "local",
        "--workers",
        "2",
        "--out",
        str(out),
        "--eval-episodes",
        "2",
        *[arg for item in small for arg in ("--set", item)],
    ]
    done = subprocess.run(command, capture_output=True, text=True, timeout=900, env=os.environ)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "trained 400 steps" in done.stdout
    for name in RUN_FILES:
        assert (out / name).is_file(), name
    assert (out / "warm_start.json").is_file()
    assert sorted(p.name for p in (out / "checkpoints").glob("*.zip")) == [
        "rl_model_0_steps.zip",
        "rl_model_200_steps.zip",
        "rl_model_400_steps.zip",
    ]
    monitors = sorted(p.name for p in (out / "monitor").glob("*.monitor.csv"))
    assert monitors == ["0.monitor.csv", "1.monitor.csv"]
    assert (out / "eval" / "seen" / "eval.json").is_file()
    args = json.loads((out / "args.json").read_text())
    assert args["vec_env"] == "ray"
    assert args["ray"] == {"address": "local", "workers": 2}
    # The config is that of a local run: the backend is not part of it, so a run started on Ray
    # resumes here with the same config.
    config = load_config(out / "config.yaml")
    assert config.vec_env == load_config("mia_grasp").vec_env
    resumed = train(config, 500, seed=2, resume=out, eval_episodes=0)
    assert resumed.timesteps == 600  # one more rollout of 2 envs x 100 steps
