"""Tests of ``prosthesis-grasp record``: recorded episodes load back bit for bit (with the
library's loader, with ``minari.load_dataset`` and with plain ``h5py`` in a process that never
imports the library), the metadata, 1 against 2 worker processes, bad inputs, the refusal of a
non-empty output folder, a missing extra, and the command end to end."""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from prosthesis_grasp.cli import main
from prosthesis_grasp.datasets import (
    EPISODE_METADATA_KEYS,
    load_demonstrations,
    record_demonstrations,
)
from prosthesis_grasp.datasets import record as record_module
from prosthesis_grasp.datasets.record import import_minari
from prosthesis_grasp.errors import ConfigError, DataFormatError, MissingExtraError
from prosthesis_grasp.objects import Catalog
from prosthesis_grasp.policies.baselines import make_baseline
from prosthesis_grasp.training.evaluation import make_plan, plan_seed
from prosthesis_grasp.training.vec import make_single_env

pytest.importorskip("minari")

AGENT = "close_at_goal"
ENV_ID = "prosthesis_grasp/MiaGrasp-v3"
#: The shipped baseline config's env settings (``mia_grasp.yaml``), with the split.
ENV_KWARGS = {"split": "seen", "n_points": 256, "n_imagined": 64, "control_hz": 20.0}
DATASET_ID = f"prosthesis_grasp/{AGENT}-seen-v0"


def _objects(n: int) -> list[str]:
    return [o.name for o in Catalog.load().split("instance", "seen")[:n]]


def _reference(objects: list[str], base_seed: int) -> list[dict[str, Any]]:
    """The plan's episodes run directly on a fresh env: what a recording must hold."""
    env = make_single_env(ENV_ID, ENV_KWARGS)
    agent = make_baseline(AGENT, env)
    episodes = []
    try:
        for planned in make_plan(objects, base_seed, episodes=len(objects)):
            obs, info = env.reset(seed=planned.reset_seed, options={"object": planned.object})
            observations, actions, rewards, terms, truncs = [obs], [], [], [], []
            done = False
            while not done:
                action, _ = agent.predict(obs, deterministic=True)
                obs, reward, terminated, truncated, end = env.step(action)
                observations.append(obs)
                actions.append(np.asarray(action, dtype=np.float32))
                rewards.append(reward)
                terms.append(terminated)
                truncs.append(truncated)
                done = terminated or truncated
            episodes.append(
                {
                    "observations": {
                        k: np.stack([o[k] for o in observations]) for k in observations[0]
                    },
                    "actions": np.stack(actions),
                    "rewards": np.asarray(rewards, dtype=np.float64),
                    "terminations": np.asarray(terms, dtype=bool),
                    "truncations": np.asarray(truncs, dtype=bool),
                    "object": planned.object,
                    "reset_seed": planned.reset_seed,
                    "scale": float(info["scale"]),
                    "outcome": end["outcome"],
                }
            )
    finally:
        env.close()
    return episodes


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b)


def _arrays(episode: Any) -> dict[str, np.ndarray]:
    """An episode's arrays by name, from a reference dict, a Demonstration or EpisodeData."""
    get = episode.get if isinstance(episode, dict) else lambda key: getattr(episode, key)
    arrays = {f"observations/{k}": v for k, v in get("observations").items()}
    for key in ("actions", "rewards", "terminations", "truncations"):
        arrays[key] = get(key)
    return arrays


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[dict[str, Any]]]:
    """Two episodes of close_at_goal on two seen objects (one worker), and their reference."""
    objects = _objects(2)
    out = tmp_path_factory.mktemp("record") / "demos"
    record_demonstrations(out, AGENT, 2, objects=objects, workers=1, base_seed=3)
    return out, _reference(objects, 3)


# ------------------------------------------------------------------------------ round trip
def test_loader_gives_the_episodes_bit_for_bit(recorded: tuple[Path, list[Any]]) -> None:
    out, reference = recorded
    demos = load_demonstrations(out)
    assert demos.dataset_id == DATASET_ID
    assert len(demos) == len(reference) == 2
    for demo, ref in zip(demos.episodes, reference, strict=True):
        loaded, expected = _arrays(demo), _arrays(ref)
        assert sorted(loaded) == sorted(expected)
        for key, array in expected.items():
            assert _same(loaded[key], array), key
        assert loaded["observations/points"].shape[0] == demo.steps + 1
        assert demo.metadata["outcome"] == ref["outcome"]


def test_minari_load_dataset_gives_the_same_arrays(
    recorded: tuple[Path, list[Any]], monkeypatch: pytest.MonkeyPatch
) -> None:
    minari = import_minari()
    out, reference = recorded
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(out))
    assert DATASET_ID in minari.list_local_datasets()
    dataset = minari.load_dataset(DATASET_ID)
    assert dataset.total_episodes == 2
    assert dataset.total_steps == sum(len(r["rewards"]) for r in reference)
    assert dataset.env_spec.id == ENV_ID
    assert dataset.env_spec.kwargs == ENV_KWARGS
    for episode, ref in zip(dataset.iterate_episodes(), reference, strict=True):
        loaded = _arrays(episode)
        for key, array in _arrays(ref).items():
            assert _same(loaded[key], array), key
    seeds = [m["seed"] for m in dataset.storage.get_episode_metadata([0, 1])]
    assert seeds == [r["reset_seed"] for r in reference]


_H5PY_READER = """
import hashlib, json, sys
import h5py
root = sys.argv[1]
out = {}
with h5py.File(root + "/main_data.hdf5", "r") as f:
    for name in sorted(f):
        group, digests = f[name], {}
        def visit(path, item):
            if isinstance(item, h5py.Dataset):
                a = item[()]
                digest = hashlib.sha256(a.tobytes()).hexdigest()
                digests[path] = [str(a.dtype), list(a.shape), digest]
        group.visititems(visit)
        attrs = {k: (v.item() if hasattr(v, "item") else v) for k, v in group.attrs.items()}
        out[name] = {"arrays": digests, "attrs": {k: str(v) for k, v in attrs.items()}}
meta = json.load(open(root + "/metadata.json"))
out["_meta"] = meta["prosthesis_grasp"]
ours = ("prosthesis_grasp", "minari")
out["_imported"] = sorted(m for m in sys.modules if m.split(".")[0] in ours)
print(json.dumps(out))
"""


def test_plain_h5py_reads_it_without_the_library(recorded: tuple[Path, list[Any]]) -> None:
    out, reference = recorded
    data = out / DATASET_ID / "data"
    done = subprocess.run(
        [sys.executable, "-c", _H5PY_READER, str(data)],
        capture_output=True,
        text=True,
        check=True,
        cwd=str(data),
        timeout=60,
    )
    read = json.loads(done.stdout)
    assert read.pop("_imported") == []
    assert read.pop("_meta")["env_id"] == ENV_ID
    assert sorted(read) == ["episode_0", "episode_1"]
    for index, ref in enumerate(reference):
        group = read[f"episode_{index}"]
        expected = {
            key: [str(a.dtype), list(a.shape), hashlib.sha256(a.tobytes()).hexdigest()]
            for key, a in _arrays(ref).items()
        }
        assert group["arrays"] == expected
        assert group["attrs"]["object"] == ref["object"]
        assert group["attrs"]["reset_seed"] == str(ref["reset_seed"])


# ------------------------------------------------------------------------------ metadata
def test_metadata_names_the_env_agent_plan_and_episodes(
    recorded: tuple[Path, list[Any]],
) -> None:
    out, reference = recorded
    demos = load_demonstrations(out)
    info = demos.info
    assert info["env_id"] == ENV_ID
    assert info["env_kwargs"] == ENV_KWARGS
    assert info["agent"] == {"name": AGENT, "kind": "baseline", "source": AGENT}
    assert (info["approach"], info["split"], info["split_kind"]) == ("v2_grip", "seen", "instance")
    assert info["protocol"] == {
        "version": 2,
        "objects": _objects(2),
        "episodes_per_object": 1,
        "base_seed": 3,
    }
    assert info["library_version"] == "0.1.0"
    assert set(info["git"]) >= {"commit", "dirty"}
    assert info["observation_keys"] == ["points", "proprio", "task"]
    for index, (demo, ref) in enumerate(zip(demos.episodes, reference, strict=True)):
        meta = demo.metadata
        assert list(meta) == list(EPISODE_METADATA_KEYS)
        assert meta["plan_index"] == meta["episode"] == index
        assert (meta["object"], meta["k"], meta["seed_index"]) == (ref["object"], 0, 0)
        # The seeds of `eval --seed 3` on the same objects (protocol v2).
        assert meta["reset_seed"] == ref["reset_seed"] == plan_seed(3, ref["object"], 0)
        assert meta["scale"] == ref["scale"]
        assert meta["steps"] == demo.steps
        assert meta["episode_return"] == pytest.approx(float(ref["rewards"].sum()))
        assert meta["outcome"] == ref["outcome"]
        assert isinstance(meta["is_success"], bool)


# ------------------------------------------------------------------------------ workers
def test_two_workers_record_what_one_does(
    recorded: tuple[Path, list[Any]], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    one, _ = recorded
    two = tmp_path / "two"
    # Written one episode per batch here (32 in the fixture): the batching changes nothing.
    monkeypatch.setattr(record_module, "_WRITE_BATCH", 1)
    result = record_demonstrations(two, AGENT, 2, objects=_objects(2), workers=2, base_seed=3)
    assert [r.object for r in result.records] == _objects(2)
    a, b = load_demonstrations(one), load_demonstrations(two)
    assert a.info["protocol"] == b.info["protocol"]
    for x, y in zip(a.episodes, b.episodes, strict=True):
        assert x.metadata == pytest.approx(y.metadata, nan_ok=True)
        ax, ay = _arrays(x), _arrays(y)
        assert all(_same(ax[k], ay[k]) for k in ax)


# ------------------------------------------------------------------------------ bad inputs
@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (
            {"agent": "nope"},
            "no agent 'nope': an agent is a scripted baseline (close_at_goal, random, "
            "rule_based), 'shipped' (the shipped policy), or an existing policy run directory "
            "or model .zip",
        ),
        (
            {"agent": "runs/eval.json"},
            "no agent 'runs/eval.json': an agent is a scripted baseline",
        ),
        (
            {"episodes": 0},
            "episodes must be a positive integer (a target number of episodes, 1 or more); got 0",
        ),
        ({"episodes": -2}, "episodes must be a positive integer"),
        ({"episodes": True}, "got True"),
        (
            {"workers": 0},
            "workers must be a positive integer (worker processes, 1 or more); got 0",
        ),
    ],
)
def test_bad_arguments_are_config_errors(
    tmp_path: Path, kwargs: dict[str, Any], message: str
) -> None:
    arguments = {"agent": AGENT, "episodes": 1, **kwargs}
    with pytest.raises(ConfigError) as raised:
        record_demonstrations(tmp_path / "out", **arguments)
    assert message in str(raised.value)
    assert not (tmp_path / "out").exists()


def test_unknown_split_is_refused(tmp_path: Path) -> None:
    with pytest.raises(KeyError, match="'train'"):
        record_demonstrations(tmp_path / "out", AGENT, 1, split="train")


def test_a_non_empty_folder_is_refused_unless_overwrite(
    recorded: tuple[Path, list[Any]], tmp_path: Path
) -> None:
    out, _ = recorded
    copy = tmp_path / "copy"
    subprocess.run(["cp", "-r", str(out), str(copy)], check=True)
    with pytest.raises(ConfigError) as raised:
        record_demonstrations(copy, AGENT, 1, objects=_objects(1))
    assert str(raised.value) == (
        f"output folder {str(copy)!r} is not empty; give an empty or new folder, or "
        "--overwrite (overwrite=True) to replace the dataset recorded there"
    )
    # overwrite replaces a recorded dataset (here with one episode)...
    record_demonstrations(copy, AGENT, 1, objects=_objects(1), overwrite=True)
    assert len(load_demonstrations(copy)) == 1
    # ...but never deletes files a recording did not write.
    (copy / "notes.txt").write_text("mine")
    with pytest.raises(ConfigError, match=r"holds \['notes.txt'\], which a recording did not"):
        record_demonstrations(copy, AGENT, 1, objects=_objects(1), overwrite=True)
    assert (copy / "notes.txt").read_text() == "mine"


def test_without_minari_record_names_the_extra(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "minari", None)
    message = "install the optional extra 'datasets': pip install 'prosthesis_grasp[datasets]'"
    with pytest.raises(MissingExtraError, match=message.replace("[", r"\[").replace("]", r"\]")):
        record_demonstrations(tmp_path / "out", AGENT, 1)
    assert not (tmp_path / "out").exists()


def test_loading_a_folder_without_a_dataset_is_a_data_format_error(tmp_path: Path) -> None:
    with pytest.raises(DataFormatError, match="no recorded dataset under"):
        load_demonstrations(tmp_path)


# ------------------------------------------------------------------------------ command
def test_record_command_end_to_end(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cli"
    objects = ",".join(_objects(3)[1:])
    argv = ["record", "--agent", "rule_based", "--episodes", "2", "--objects", objects]
    code = main([*argv, "--out", str(out), "--workers", "1", "--seed", "5"])
    printed = capsys.readouterr().out
    assert code == 0
    assert "recorded 2 episodes" in printed
    assert "prosthesis_grasp/rule_based-seen-v0" in printed
    demos = load_demonstrations(out)
    assert [d.metadata["object"] for d in demos.episodes] == _objects(3)[1:]
    assert [d.metadata["reset_seed"] for d in demos.episodes] == [
        plan_seed(5, name, 0) for name in _objects(3)[1:]
    ]
    assert demos.info["agent"]["name"] == "rule_based"
    # A second run into the same folder is refused with exit code 2 and the path.
    assert main([*argv, "--out", str(out)]) == 2
    assert f"output folder {str(out)!r} is not empty" in capsys.readouterr().err


def test_record_command_bad_agent_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["record", "--agent", "nope", "--episodes", "1", "--out", str(tmp_path / "o")])
    assert code == 2
    assert "prosthesis-grasp: error: no agent 'nope'" in capsys.readouterr().err
