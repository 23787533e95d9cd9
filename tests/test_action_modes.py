"""Action v2: motor position targets (``action="position"``) against velocities, in the
contract, the trigger gate and the env."""

from __future__ import annotations

import re

import numpy as np
import pytest

import prosthesis_grasp as pg
from prosthesis_grasp.envs import ObservationContract
from prosthesis_grasp.errors import ConfigError, UnknownNameError
from prosthesis_grasp.hands import get_hand
from prosthesis_grasp.policies.baselines import CloseAtGoalBaseline

SPEC = get_hand("mia_right")
OBJECT = "can_00"
SEED = 3


def test_the_contract_maps_position_actions_onto_the_motor_ranges() -> None:
    contract = ObservationContract.for_env(SPEC, 8, 4, 20.0, action="position")
    assert contract.action_mode == "motor_position_fraction"
    assert contract.to_dict()["action"] == {"mode": "motor_position_fraction", "size": 3}
    low = np.array([m.range[0] for m in SPEC.motors])
    high = np.array([m.range[1] for m in SPEC.motors])
    np.testing.assert_allclose(contract.positions([-1.0, -1.0, -1.0]), low)
    np.testing.assert_allclose(contract.positions([1.0, 1.0, 1.0]), high)
    np.testing.assert_allclose(
        contract.positions([0.0, 0.0, 2.0]), [high[0] / 2, high[1] / 2, high[2]]
    )
    with pytest.raises(ConfigError, match=re.escape("velocities() reads motor_velocity_fraction")):
        contract.velocities([0.0, 0.0, 0.0])
    velocity = ObservationContract.for_env(SPEC, 8, 4, 20.0)
    with pytest.raises(ConfigError, match=re.escape("positions() reads motor_position_fraction")):
        velocity.positions([0.0, 0.0, 0.0])
    assert ObservationContract.for_env_kwargs({"action": "position"}) == contract.__class__.for_env(
        SPEC, 512, 96, 20.0, action="position"
    )
    with pytest.raises(
        UnknownNameError, match=re.escape("no action 'torque'; actions are: position, velocity")
    ):
        ObservationContract.for_env(SPEC, 8, 4, 20.0, action="torque")


def test_position_targets_are_reached_at_the_datasheet_speeds() -> None:
    env = pg.make_env("mia_grasp", objects=[OBJECT], action="position")
    base = env.unwrapped
    try:
        env.reset(seed=SEED)
        speed = np.array([m.max_speed for m in SPEC.motors])  # 2.3, 4.6, 4.6 rad/s
        high = np.array([m.range[1] for m in SPEC.motors])
        for k in range(1, 12):
            env.step(np.array([1.0, 1.0, 1.0], dtype=np.float32))
            expected = np.minimum(k * base.control_dt * speed, high)
            np.testing.assert_allclose(base.motors.positions, expected, atol=1e-9)
        # A target in the middle: the motors come back to it and hold it.
        for _ in range(10):
            env.step(np.zeros(3, dtype=np.float32))
        np.testing.assert_allclose(
            base.motors.positions, [high[0] / 2, high[1] / 2, 0.0], atol=1e-9
        )
    finally:
        env.close()


def _episode(action: str) -> tuple[str, np.ndarray, np.ndarray]:
    env = pg.make_env("mia_grasp", objects=[OBJECT], action=action)
    base = env.unwrapped
    try:
        agent = CloseAtGoalBaseline(env)
        obs, _ = env.reset(seed=SEED)
        motors = []
        while True:
            act, _ = agent.predict(obs)
            obs, _, terminated, truncated, info = env.step(act)
            motors.append(base.motors.positions.copy())
            if terminated or truncated:
                object_pos = base.data.xpos[base.scene.object_body].copy()
                return str(info["outcome"]), np.array(motors), object_pos
    finally:
        env.close()


def test_a_scripted_grasp_drives_the_same_motion_in_both_action_modes() -> None:
    v_outcome, v_motors, v_object = _episode("velocity")
    p_outcome, p_motors, p_object = _episode("position")
    assert v_outcome == p_outcome == "success"
    assert v_motors.shape == p_motors.shape
    # The position action is float32: its targets round to about 1e-7 rad.
    np.testing.assert_allclose(p_motors, v_motors, atol=1e-5)
    np.testing.assert_allclose(p_object, v_object, atol=2e-3)


def test_bad_action_settings_are_refused() -> None:
    with pytest.raises(
        UnknownNameError, match=re.escape("no action 'torque'; actions are: position, velocity")
    ):
        pg.make_env("mia_grasp", objects=[OBJECT], action="torque")
