"""Tests of the observation contract: the env's observation is the contract's, the contract's
formulas and checks, its JSON file, the shipped policy's contract and a policy refusing an
observation that breaks it."""

from __future__ import annotations

import dataclasses
import json
import pickle
import re
import shutil
from pathlib import Path
from types import SimpleNamespace
from typing import Any, cast

import numpy as np
import pytest
import yaml

import prosthesis_grasp
from prosthesis_grasp.emg import TriggerState
from prosthesis_grasp.envs import MiaGraspEnv
from prosthesis_grasp.envs import contract as contract_module
from prosthesis_grasp.envs.contract import (
    CONTRACT_FILE,
    ObservationContract,
)
from prosthesis_grasp.envs.observation import ObservationBuilder
from prosthesis_grasp.errors import (
    ConfigError,
    DataFormatError,
    ModelError,
    ObservationMismatchError,
)
from prosthesis_grasp.hands import MotorModel, get_hand
from prosthesis_grasp.policies import loading
from prosthesis_grasp.policies.loading import (
    CONFIG_FILE,
    MODEL_FILE,
    NORM_FILE,
    LoadedPolicy,
    contract_for_config,
    load_policy,
    shipped_policy_dir,
)
from prosthesis_grasp.training.config import load_config
from prosthesis_grasp.training.train import RUN_FILES, write_contract

HINT = (
    "the env differs from the one the policy was trained on; build the env with "
    "policy.make_env(), which uses the env settings saved with the policy"
)
TAKES = "'points' (12, 5) float32, 'proprio' (6,) float32, 'task' (7,) float32"


@pytest.fixture(scope="module")
def small() -> ObservationContract:
    """8 observed + 4 imagined points on the Mia's motors at 50 Hz."""
    return ObservationContract.for_env(get_hand("mia_right"), 8, 4, 50.0)


@pytest.fixture(scope="module")
def shipped() -> LoadedPolicy:
    return load_policy()


def _obs(contract: ObservationContract) -> dict[str, np.ndarray]:
    points = np.zeros(contract.shapes["points"], np.float32)
    points[: contract.n_observed - 2, 3] = 1.0  # two padding rows at the end of the observed
    points[contract.n_observed :, 4] = 1.0
    return {
        "points": points,
        "proprio": np.zeros(contract.shapes["proprio"], np.float32),
        "task": contract.task(0.5, 1.0, TriggerState.ENGAGED),
    }


def _cloud(n_observed: int, n_imagined: int) -> np.ndarray:
    cloud = np.zeros((n_observed + n_imagined, 5), np.float32)
    cloud[:, 0] = np.arange(len(cloud))  # x = row number, to follow the picks
    cloud[:n_observed, 3] = 1.0
    cloud[n_observed:, 4] = 1.0
    return cloud


# --------------------------------------------------------------------------- the env's
def test_env_observation_is_the_contracts_observation_of_its_own_state() -> None:
    env = prosthesis_grasp.make_env(
        "mia_grasp", objects=["can_00"], n_points=64, n_imagined=16, control_hz=25.0
    )
    base = env.unwrapped
    assert isinstance(base, MiaGraspEnv)
    contract = base.contract
    assert (contract.n_observed, contract.n_imagined, contract.control_hz) == (64, 16, 25.0)
    assert contract.n_actions == 3 and contract.motor_names == ("thumb", "mrl", "index")
    for key, space in contract.space().spaces.items():
        assert env.observation_space[key] == space, key
    signed = np.array([low < 0.0 for low, _ in contract.motor_ranges])
    obs, _ = env.reset(seed=3)
    rng = np.random.default_rng(5)
    try:
        for _ in range(6):
            # A closing action: the index motor goes negative (its sign from the set-point).
            action = np.clip(rng.normal([0.5, 0.5, -0.8], 0.3), -1, 1).astype(np.float32)
            obs, _, terminated, _, _ = env.step(action)
            scene, data = base.scene, base.data
            assert data is not None
            joint_q = data.qpos[scene.motor_joint_qpos]
            sign = np.where(base.motors.positions < 0.0, -1.0, 1.0)
            positions = np.where(signed, sign * np.abs(joint_q), joint_q)
            # What the hand's encoders report: the motors' signed velocities (the index's
            # joint velocity is its flexion rate, the motor's velocity times its sign).
            velocities = np.where(signed, sign, 1.0) * data.qvel[scene.motor_joint_dof]
            rebuilt = contract.observation(
                obs["points"],
                positions,
                velocities,
                base.episode_time,
                base.goal_time,
                base.gate.state,
            )
            assert rebuilt.keys() == {"points", "proprio", "task"}
            for key, value in rebuilt.items():
                # The same float operations in the same order: bit-identical.
                np.testing.assert_array_equal(value, obs[key], err_msg=key)
                assert value.dtype == obs[key].dtype == np.float32
            contract.check({k: obs[k] for k in rebuilt})
            if terminated:
                break
        assert base.motors.positions[2] < 0.0  # the signed branch was taken
    finally:
        env.close()


def test_env_contract_counts_the_wrist_actions() -> None:
    contract = ObservationContract.for_env_kwargs({"wrist_correction": True})
    assert contract.n_actions == 6 and contract.action_space().shape == (6,)
    env = MiaGraspEnv(objects=["can_00"], wrist_correction=True)
    try:
        assert env.contract == contract
        assert env.action_space == contract.action_space()
    finally:
        env.close()
    # The env's defaults fill the rest.
    assert (contract.n_observed, contract.n_imagined, contract.control_hz) == (512, 96, 20.0)


def test_builder_refuses_a_contract_of_other_points(small: ObservationContract) -> None:
    motors = MotorModel(get_hand("mia_right"))
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "the observation contract (8 observed + 4 imagined points, motors thumb, mrl, "
            "index) is not the builder's (16 + 4, motors thumb, mrl, index)"
        ),
    ):
        ObservationBuilder(motors, 16, 4, 0.0, None, (64, 48), contract=small)
    assert ObservationBuilder(motors, 8, 4, 0.0, None, (64, 48), contract=small).contract is small


# --------------------------------------------------------------------------- formulas
def test_proprio_normalises_positions_and_velocities(small: ObservationContract) -> None:
    low = np.array([r[0] for r in small.motor_ranges])
    high = np.array([r[1] for r in small.motor_ranges])
    speed = np.array(small.motor_max_speeds)
    q = np.array([0.3, 1.0, -0.7])
    v = np.array([1.0, -9.0, 2.0])
    proprio = small.proprio(q, v)
    assert proprio.dtype == np.float32 and proprio.shape == (6,)
    # The index (signed range) at -0.7 rad: its motor velocity 2 rad/s flexes the finger back,
    # a flexion rate of -2 rad/s, as the env observes its joint.
    flexion = v * np.where((low < 0.0) & (q < 0.0), -1.0, 1.0)
    assert flexion[2] == -2.0
    expected = np.clip(
        np.concatenate([2.0 * (q - low) / (high - low) - 1.0, flexion / speed]), -1, 1
    )
    np.testing.assert_array_equal(proprio, expected.astype(np.float32))
    np.testing.assert_allclose(small.proprio(low, 0 * v)[:3], [-1, -1, -1])
    np.testing.assert_allclose(small.proprio(high, speed)[:6], [1, 1, 1, 1, 1, 1])
    assert small.proprio(q, v)[4] == -1.0  # -9 rad/s clipped
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "motor_positions_rad must hold 3 values (thumb, mrl, index); got shape (2,)"
        ),
    ):
        small.proprio([0.0, 0.0], v)
    with pytest.raises(
        ConfigError, match=re.escape("motor_velocities_rad_s must be finite; got [0.0, nan, 0.0]")
    ):
        small.proprio(q, [0.0, np.nan, 0.0])


def test_task_phase_time_to_goal_and_one_hot(small: ObservationContract) -> None:
    np.testing.assert_allclose(small.task(0.5, 2.0, TriggerState.IDLE), [0.25, 1.5, 1, 0, 0, 0, 0])
    np.testing.assert_allclose(small.task(3.0, 2.0, "holding"), [1.0, 0.0, 0, 0, 0, 1, 0])
    np.testing.assert_allclose(small.task(0.4, 0.0, 4), [1.0, 0.0, 0, 0, 0, 0, 1])
    np.testing.assert_allclose(small.task(0.4, -1.0, "ENGAGED"), [1.0, 0.0, 0, 1, 0, 0, 0])
    assert small.task(0.1, 0.3, TriggerState.CLOSING).dtype == np.float32
    # A contract whose trigger order differs maps a TriggerState by its name.
    reordered = dataclasses.replace(small, trigger_states=tuple(reversed(small.trigger_states)))
    np.testing.assert_allclose(reordered.task(1.0, 1.0, TriggerState.IDLE)[2:], [0, 0, 0, 0, 1])
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "trigger state 'grasping' is unknown; accepted: idle, engaged, closing, holding, "
            "releasing (or a TriggerState)"
        ),
    ):
        small.task(0.0, 1.0, "grasping")
    with pytest.raises(ConfigError, match=re.escape("trigger state 7 is unknown; accepted: idle")):
        small.task(0.0, 1.0, 7)
    with pytest.raises(ConfigError, match=re.escape("goal_time_s must be finite; got inf")):
        small.task(0.0, float("inf"), "idle")


def test_velocities_of_an_action(small: ObservationContract) -> None:
    np.testing.assert_allclose(
        small.velocities([1.0, -0.5, 2.0]),
        [small.motor_max_speeds[0], -0.5 * small.motor_max_speeds[1], small.motor_max_speeds[2]],
    )
    assert small.control_dt == pytest.approx(0.02)
    with pytest.raises(
        ConfigError,
        match=re.escape("action must hold 3 values (the contract's actions); got shape (6,)"),
    ):
        small.velocities(np.zeros(6))


# --------------------------------------------------------------------------- fit_points
def test_fit_points_resamples_each_kind_in_order_and_pads_an_empty_view() -> None:
    contract = ObservationContract.for_env(get_hand("mia_right"), 5, 8, 20.0)
    cloud = _cloud(10, 4)
    fitted = contract.fit_points(cloud)
    assert fitted.shape == (13, 5) and fitted.dtype == np.float32
    np.testing.assert_array_equal(fitted[:5, 0], [0, 2, 4, 6, 8])  # every other observed row
    np.testing.assert_array_equal(fitted[5:, 0], [10, 10, 11, 11, 12, 12, 13, 13])  # repeated
    assert np.all(fitted[:5, 3] == 1.0) and np.all(fitted[5:, 4] == 1.0)
    blind = cloud.copy()
    blind[:10, 3] = 0.0  # the camera saw nothing
    padded = ObservationContract.for_env(get_hand("mia_right"), 6, 2, 20.0).fit_points(blind)
    assert np.all(padded[:6] == 0.0) and np.all(padded[6:, 4] == 1.0)
    # Kinds in any order in the input, observed first in the output.
    shuffled = cloud[np.random.default_rng(0).permutation(len(cloud))]
    again = contract.fit_points(shuffled)
    assert np.all(again[:5, 3] == 1.0) and np.all(again[5:, 4] == 1.0)
    # No imagined points in the contract: observed rows only.
    observed_only = ObservationContract.for_env(get_hand("mia_right"), 4, 0, 20.0)
    np.testing.assert_array_equal(observed_only.fit_points(cloud)[:, 0], [0, 2, 5, 7])
    contract.check({"points": fitted, "proprio": np.zeros(6, np.float32),
                    "task": contract.task(0, 1, "idle")})  # fmt: skip
    with pytest.raises(
        ConfigError, match=re.escape("a fused onehot cloud has shape (N, 5); got (4, 4)")
    ):
        contract.fit_points(np.zeros((4, 4), np.float32))


def test_scalar_labels_fit_and_check(small: ObservationContract) -> None:
    scalar = dataclasses.replace(small, label_mode="scalar")
    cloud = np.zeros((20, 4), np.float32)
    cloud[:, 0] = np.arange(20)
    cloud[:15, 3] = 1.0
    cloud[15:, 3] = -1.0
    fitted = scalar.fit_points(cloud)
    np.testing.assert_array_equal(fitted[:, 3], [1.0] * 8 + [-1.0] * 4)
    np.testing.assert_array_equal(fitted[8:, 0], [15, 16, 17, 18])
    obs = scalar.observation(cloud, np.zeros(3), np.zeros(3), 0.0, 1.0, "idle")
    fitted[9, 3] = 1.0
    with pytest.raises(
        ObservationMismatchError,
        match=re.escape(
            "observation 'points' row 9 has labels [1.0]; the observation contract takes scalar "
            "labels in column 3: +1 observed (rows 0-7), -1 imagined (rows 8-11), 0 padding"
        ),
    ):
        scalar.check({**obs, "points": fitted})


def test_observation_fits_a_cloud_of_another_length(small: ObservationContract) -> None:
    obs = small.observation(_cloud(30, 9), np.zeros(3), np.zeros(3), 0.2, 1.0, "engaged")
    assert obs["points"].shape == (12, 5)
    np.testing.assert_array_equal(obs["points"][:8, 0], np.floor(np.arange(8) * 30 / 8))
    np.testing.assert_allclose(obs["task"], [0.2, 0.8, 0, 1, 0, 0, 0], rtol=1e-6)


# --------------------------------------------------------------------------- check
def test_check_names_the_key_what_was_expected_and_what_came(small: ObservationContract) -> None:
    good = _obs(small)
    assert small.check(good).keys() == {"points", "proprio", "task"}
    cases = [
        (
            {k: v for k, v in good.items() if k != "task"},
            f"observation lacks 'task'; the observation contract takes {TAKES}",
        ),
        (
            {**good, "depth": np.zeros((48, 64), np.float32)},
            "observation has key(s) 'depth' that the observation contract does not take; it "
            f"takes {TAKES}",
        ),
        (
            {**good, "points": np.zeros((13, 5), np.float32)},
            "observation 'points' has shape (13, 5); the observation contract takes (12, 5)",
        ),
        (
            {**good, "proprio": good["proprio"].astype(np.float64)},
            "observation 'proprio' has dtype float64; the observation contract takes float32",
        ),
        (
            good["points"],
            "the observation contract takes a dict observation with keys points, proprio, "
            "task; got ndarray",
        ),
    ]
    for bad, message in cases:
        with pytest.raises(ObservationMismatchError, match=re.escape(message)):
            small.check(bad)
    both = {**good, "points": good["points"].copy()}
    both["points"][2, 3:] = [0.5, 0.5]
    with pytest.raises(
        ObservationMismatchError,
        match=re.escape(
            "observation 'points' row 2 has labels [0.5, 0.5]; the observation contract takes "
            "one-hot labels in columns 3-4: [1, 0] observed (rows 0-7), [0, 1] imagined "
            "(rows 8-11), [0, 0] padding"
        ),
    ) as caught:
        small.check(both)
    assert caught.value.key == "points" and caught.value.got == [0.5, 0.5]
    swapped = {**good, "points": good["points"].copy()}
    swapped["points"][9, 3:] = [1.0, 0.0]  # an observed label in the imagined rows
    with pytest.raises(ObservationMismatchError, match=re.escape("row 9 has labels [1.0, 0.0]")):
        small.check(swapped)
    # A batch: refused unless asked for, and a bad row named with its item.
    batch = {k: np.stack([v, v]) for k, v in good.items()}
    with pytest.raises(
        ObservationMismatchError,
        match=re.escape(
            "observation 'points' has shape (2, 12, 5); the observation contract takes (12, 5)"
        ),
    ):
        small.check(batch)
    small.check(batch, batch=True)
    batch["points"][1, 10, 3:] = [1.0, 1.0]
    with pytest.raises(
        ObservationMismatchError, match=re.escape("row 10 of batch item 1 has labels [1.0, 1.0]")
    ):
        small.check(batch, batch=None)


def test_contract_and_its_error_pickle(small: ObservationContract) -> None:
    """Both cross process boundaries (subprocess vec envs, the bridge's workers)."""
    again = pickle.loads(pickle.dumps(small))
    assert again == small
    np.testing.assert_array_equal(
        again.proprio([0.1] * 3, [0.2] * 3), small.proprio([0.1] * 3, [0.2] * 3)
    )
    error = pickle.loads(
        pickle.dumps(ObservationMismatchError("observation lacks 'task'", key="task"))
    )
    assert isinstance(error, ConfigError) and str(error) == "observation lacks 'task'"


def test_require_compatible_lists_each_difference(small: ObservationContract) -> None:
    small.require_compatible(dataclasses.replace(small), "the policy")
    other = dataclasses.replace(small, n_observed=256, n_imagined=64, control_hz=20.0)
    with pytest.raises(
        ObservationMismatchError,
        match=re.escape(
            "the policy takes another observation than the one built here: n_observed 256 "
            "(this one: 8); n_imagined 64 (this one: 4); control_hz 20.0 (this one: 50.0); "
            "build the observation with the policy's contract"
        ),
    ):
        small.require_compatible(other, "the policy")


def test_contract_refuses_bad_fields(small: ObservationContract) -> None:
    cases: list[tuple[dict[str, Any], str]] = [
        ({"n_imagined": -1}, "contract n_imagined must be an integer >= 0; got -1"),
        (
            {"n_observed": 0, "n_imagined": 0},
            "contract needs at least one point; got n_observed 0 and n_imagined 0",
        ),
        ({"label_mode": "rgb"}, "contract label_mode 'rgb' is unknown; accepted: onehot, scalar"),
        (
            {"motor_max_speeds": (1.0, 1.0)},
            "contract motor_names, motor_ranges and motor_max_speeds must name the same motors "
            "(at least one); got 3 names, 3 ranges and 2 speeds",
        ),
        (
            {"motor_ranges": ((0.0, 1.0), (1.0, 0.0), (0.0, 1.0))},
            "contract motor 'mrl' range must be finite with lower < upper (rad); got (1.0, 0.0)",
        ),
        (
            {"trigger_states": ("idle", "engaged")},
            "contract trigger_states must name each trigger state once; got ['idle', 'engaged']",
        ),
        ({"control_hz": 0.0}, "contract control_hz must be > 0 Hz; got 0.0"),
        ({"n_actions": 2}, "contract n_actions must be at least the 3 motors; got 2"),
        (
            {"version": 2},
            "contract format version 2 is not supported; this library reads version 1",
        ),
    ]
    for change, message in cases:
        with pytest.raises(ConfigError, match=re.escape(message)):
            dataclasses.replace(small, **change)


# --------------------------------------------------------------------------- JSON
def test_json_round_trip(small: ObservationContract, tmp_path: Path) -> None:
    assert ObservationContract.from_dict(small.to_dict()) == small
    assert ObservationContract.from_dict(json.loads(json.dumps(small.to_dict()))) == small
    written = small.save(tmp_path)
    assert written == tmp_path / CONTRACT_FILE
    loaded = ObservationContract.load(written)
    assert loaded == small
    # The normalisation constants survive the file exactly.
    q, v = np.array([0.1, 0.2, -0.3]), np.array([0.5, -1.0, 2.0])
    np.testing.assert_array_equal(loaded.proprio(q, v), small.proprio(q, v))
    scalar = dataclasses.replace(small, label_mode="scalar")
    assert ObservationContract.load(scalar.save(tmp_path / "scalar.json")) == scalar


def test_bad_files_name_the_file_and_the_field(small: ObservationContract, tmp_path: Path) -> None:
    path = tmp_path / CONTRACT_FILE
    with pytest.raises(
        DataFormatError,
        match=re.escape(
            f"observation contract {str(path)!r} does not exist; a policy's contract is the "
            "contract.json beside its model.zip"
        ),
    ):
        ObservationContract.load(tmp_path)
    path.write_text("{not json", encoding="utf-8")
    with pytest.raises(
        DataFormatError, match=re.escape(f"observation contract {str(path)!r} is not valid JSON: ")
    ):
        ObservationContract.load(path)

    def edited(change) -> dict:
        data = small.to_dict()
        change(data)
        return data

    where = f"observation contract {str(path)!r}: "
    cases = [
        (lambda d: d["points"].pop("n_imagined"), "field 'points.n_imagined' is missing"),
        (
            lambda d: d["points"].update(n_observed="8"),
            "field 'points.n_observed' must be an integer; got '8'",
        ),
        (
            lambda d: d["motors"][1].update(range_rad=[0.0]),
            "field 'motors[1].range_rad' must be [lower, upper] in rad; got [0.0]",
        ),
        (lambda d: d.update(control_hz=True), "field 'control_hz' must be a number; got True"),
        (
            lambda d: d.update(format="other"),
            "field 'format' must be 'prosthesis_grasp.observation_contract'; got 'other'",
        ),
        (
            lambda d: d.update(version=2),
            "field 'version' is 2; this library reads version 1 (a newer prosthesis_grasp "
            "wrote the file)",
        ),
        (lambda d: d["points"].update(frame="world"), "field 'points.frame' must be 'hand'"),
        (
            lambda d: d["observation"]["points"].update(shape=[13, 5]),
            "field 'observation' disagrees with the other fields: it says",
        ),
        (lambda d: d.update(control_hz=-5), "contract control_hz must be > 0 Hz; got -5.0"),
    ]
    for change, message in cases:
        path.write_text(json.dumps(edited(change)), encoding="utf-8")
        with pytest.raises(DataFormatError, match=re.escape(where + message)):
            ObservationContract.load(path)
    path.write_text("[1, 2]", encoding="utf-8")
    with pytest.raises(DataFormatError, match=re.escape(where + "must be a JSON object; got list")):
        ObservationContract.load(path)


# --------------------------------------------------------------------------- the policy's
def test_shipped_contract_is_its_configs_and_fits_its_model(shipped: LoadedPolicy) -> None:
    from_file = ObservationContract.load(shipped_policy_dir() / CONTRACT_FILE)
    assert shipped.contract == from_file
    assert (from_file.n_observed, from_file.n_imagined, from_file.control_hz) == (256, 64, 20.0)
    assert from_file.label_mode == "onehot" and from_file.n_actions == 3
    config = load_config(shipped_policy_dir() / CONFIG_FILE)
    assert contract_for_config(config) == from_file
    kwargs = yaml.safe_load((shipped_policy_dir() / CONFIG_FILE).read_text())[config.env_id][
        "env_kwargs"
    ]
    assert (kwargs["n_points"], kwargs["n_imagined"], kwargs["control_hz"]) == (256, 64, 20.0)
    for key, space in from_file.space().spaces.items():
        model_space = shipped.observation_space[key]
        assert (model_space.shape, model_space.dtype) == (space.shape, space.dtype), key
    assert shipped.model.action_space.shape == from_file.action_space().shape
    # The env the policy makes has that contract.
    env = shipped.make_env(objects=["can_00"])
    try:
        assert cast(MiaGraspEnv, env.unwrapped).contract == from_file
    finally:
        env.close()


def _run_dir(tmp_path: Path, *, config: bool, contract: dict | None = None) -> Path:
    source = shipped_policy_dir()
    run = tmp_path / "run"
    run.mkdir()
    for name in (MODEL_FILE, NORM_FILE) + ((CONFIG_FILE,) if config else ()):
        shutil.copy(source / name, run / name)
    if contract is not None:
        (run / CONTRACT_FILE).write_text(json.dumps(contract), encoding="utf-8")
    return run


def test_a_policy_without_a_contract_file_derives_it_from_its_config(
    shipped: LoadedPolicy, tmp_path: Path
) -> None:
    run = _run_dir(tmp_path, config=True)
    assert load_policy(run).contract == shipped.contract
    # A checkpoint reads its run directory's contract.
    (run / "checkpoints").mkdir()
    shutil.copy(run / MODEL_FILE, run / "checkpoints" / "rl_model_5_steps.zip")
    shutil.copy(run / NORM_FILE, run / "checkpoints" / "rl_model_vecnormalize_5_steps.pkl")
    other = dataclasses.replace(shipped.contract, control_hz=25.0)
    other.save(run)
    assert load_policy(run / "checkpoints" / "rl_model_5_steps.zip").contract == other


def test_a_policy_with_neither_has_no_contract_but_checks_its_space(
    shipped: LoadedPolicy, tmp_path: Path
) -> None:
    run = _run_dir(tmp_path, config=False)
    policy = load_policy(run)
    assert not policy.has_contract
    with pytest.raises(
        ConfigError,
        match=re.escape(
            f"policy {str(run / MODEL_FILE)!r} has no contract.json beside it and no config.yaml "
            "to derive one from, so its observation contract (observed and imagined points, "
            "motors, control rate) is unknown;"
        ),
    ):
        _ = policy.contract
    obs = _obs(shipped.contract)
    policy.predict(obs, deterministic=True)
    with pytest.raises(
        ObservationMismatchError,
        match=re.escape(
            f"observation 'task' has dtype float64; policy 'run' takes float32; {HINT}"
        ),
    ):
        policy.predict({**obs, "task": obs["task"].astype(np.float64)})


def test_a_contract_that_does_not_fit_the_model_is_refused(
    shipped: LoadedPolicy, tmp_path: Path
) -> None:
    wrong = dataclasses.replace(shipped.contract, n_imagined=96)
    run = _run_dir(tmp_path, config=True, contract=wrong.to_dict())
    with pytest.raises(
        ModelError,
        match=re.escape(
            f"policy {str(run / MODEL_FILE)!r} does not fit its observation contract "
            f"({str(run / CONTRACT_FILE)!r}): the model takes 'points' (320, 5) float32, "
            "'proprio' (6,) float32, 'task' (7,) float32, the contract gives 'points' (352, 5) "
            "float32, 'proprio' (6,) float32, 'task' (7,) float32; give the contract.json (or "
            "config.yaml) saved with this model"
        ),
    ):
        load_policy(run)
    broken = shipped.contract.to_dict()
    del broken["motors"]
    (run / CONTRACT_FILE).write_text(json.dumps(broken), encoding="utf-8")
    with pytest.raises(
        DataFormatError,
        match=re.escape(
            f"observation contract {str(run / CONTRACT_FILE)!r}: field 'motors' is missing"
        ),
    ):
        load_policy(run)


def test_policy_refuses_an_observation_that_breaks_its_contract(shipped: LoadedPolicy) -> None:
    obs = _obs(shipped.contract)
    action, _ = shipped.predict(obs, deterministic=True)
    assert action.shape == (3,)
    bad = {**obs, "points": obs["points"].copy()}
    bad["points"][300, 3:] = [0.0, 2.0]
    with pytest.raises(
        ObservationMismatchError,
        match=re.escape(
            "observation 'points' row 300 has labels [0.0, 2.0]; policy 'shipped' takes one-hot "
            "labels in columns 3-4: [1, 0] observed (rows 0-255), [0, 1] imagined (rows "
            f"256-319), [0, 0] padding; {HINT}"
        ),
    ):
        shipped.predict(bad)
    with pytest.raises(
        ObservationMismatchError,
        match=re.escape("observation 'proprio' has dtype float64; policy 'shipped' takes float32"),
    ):
        shipped.check_observation({**obs, "proprio": obs["proprio"].astype(np.float64)})


# --------------------------------------------------------------------------- training
def test_a_run_directory_gets_its_contract(tmp_path: Path) -> None:
    assert CONTRACT_FILE in RUN_FILES and loading.CONTRACT_FILE == contract_module.CONTRACT_FILE
    config = load_config("mia_grasp")
    written = write_contract(tmp_path, config)
    assert written == tmp_path / CONTRACT_FILE
    assert ObservationContract.load(written) == contract_for_config(config)
    assert ObservationContract.load(written) == ObservationContract.for_env_kwargs(
        config.env_kwargs
    )
    # Another env's contract is unknown: none is written.
    other: Any = SimpleNamespace(env_id="CartPole-v1", env_kwargs={})
    assert contract_for_config(other) is None
    assert write_contract(tmp_path / "none", other) is None
    assert not (tmp_path / "none").exists()
