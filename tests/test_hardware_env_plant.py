"""Tests of the env plant (the grasp env's episode behind the simulated firmware) and the
firmware's own timing."""

from __future__ import annotations

import numpy as np
import pytest

import prosthesis_grasp
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hardware.env_plant import EnvHandPlant
from prosthesis_grasp.hardware.presets import open_pose_units, preset_units
from prosthesis_grasp.hardware.sim_hand import FirstOrderPlant, SimulatedMiaFirmware
from prosthesis_grasp.hardware.transmission import UNITS_PER_S_PER_SPEED, units_to_rad
from prosthesis_grasp.hardware.transport import open_pty_pair


class FakeClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


@pytest.fixture(scope="module")
def plant():
    env = prosthesis_grasp.make_env("mia_grasp", objects=["cylinder_03"], n_points=64)
    yield EnvHandPlant(env)
    env.close()


def test_plant_refuses_what_is_not_the_grasp_env_and_reads_open_before_an_episode():
    with pytest.raises(ConfigError, match="EnvHandPlant needs a MiaGraspEnv"):
        EnvHandPlant(object())
    env = prosthesis_grasp.make_env("mia_grasp", objects=["cylinder_03"], n_points=64)
    try:
        fresh = EnvHandPlant(env)
        assert not fresh.ready and fresh.time == 0.0
        np.testing.assert_allclose(fresh.positions(), open_pose_units(), atol=0.5)
        assert np.all(fresh.speeds() == 0.0) and np.all(fresh.strain_gauges() == 0.0)
        fresh.step(0.5)  # nothing to step before an episode
        assert fresh.steps == 0
        with pytest.raises(ConfigError, match=r"snapshot\(\) before begin_episode\(\)"):
            fresh.snapshot()
    finally:
        env.close()


def test_plant_moves_the_motors_at_their_speed_limits_in_control_steps(plant):
    plant.begin_episode(seed=1)
    dt = plant.env.control_dt
    start = plant.positions()
    target = np.array([100.0, 150.0, -120.0])
    plant.set_position_targets(target)
    plant.step(0.5 * dt)
    assert plant.steps == 0  # half a control step: carried over
    plant.step(0.5 * dt + 1e-6)
    assert plant.steps == 1
    moved = plant.positions() - start
    # One 50 ms control step at full speed, plus the servos' lag as slack.
    assert np.all(np.abs(moved[:2]) <= UNITS_PER_S_PER_SPEED[:2] * 90 * dt + 5.0)
    assert moved[1] > 20.0  # and the MRL does move at that speed
    plant.step(1.0)
    np.testing.assert_allclose(plant.env.motors.positions, units_to_rad(target), atol=1e-6)
    np.testing.assert_allclose(plant.positions(), target, atol=6.0)  # the joints follow


def test_plant_action_velocity_mode_and_force_limit(plant):
    plant.begin_episode(seed=2)
    plant.set_position_targets(preset_units("cylindrical"), speed=45.0)
    action = plant.action()
    # Half speed commanded: no motor asks more than half its top speed.
    assert np.all(np.abs(action) <= 0.5 + 1e-12) and abs(action[1]) == pytest.approx(0.5)
    plant.set_velocity_target("mrl", -30.0)
    assert plant.action()[1] == pytest.approx(-30.0 / 90.0)
    plant.set_force_limit("mrl", 0.5)
    model = plant.env.model
    nominal = plant._nominal_force[id(model)]
    mrl_servos = plant._servo_motor == 1
    np.testing.assert_allclose(model.actuator_forcerange[mrl_servos], 0.5 * nominal[mrl_servos])
    plant.begin_episode(seed=2)  # a new episode restores the nominal forces
    np.testing.assert_allclose(plant.env.model.actuator_forcerange, nominal)
    with pytest.raises(ConfigError, match="force fraction must lie in"):
        plant.set_force_limit("mrl", 1.5)


def test_plant_episode_is_the_env_episode_and_is_deterministic(plant):
    """The same seed and the same commands at the same times give the same state; closing at the
    approach's goal grasps the cylinder and the env judges the episode."""

    def episode() -> tuple[dict, np.ndarray, np.ndarray]:
        plant.begin_episode(seed=5, options={"object": "cylinder_03"})
        closed = False
        peak = np.zeros((3, 2))
        while plant.outcome is None and plant.steps < 200:
            if not closed and plant.time >= plant.goal_time:
                plant.set_position_targets(preset_units("cylindrical"))
                closed = True
            plant.step(plant.env.control_dt)
            peak = np.maximum(peak, plant.strain_gauges())
        return dict(plant.outcome or {}), plant.positions(), peak

    first, positions, peak = episode()
    again, positions_again, _ = episode()
    assert first["outcome"] == again["outcome"] == "success"
    assert first["object"] == "cylinder_03"
    np.testing.assert_allclose(positions, positions_again, atol=1e-9)
    assert peak[0, 0] > 250 and max(peak[1, 0], peak[2, 0]) > 250  # thumb and another press
    model, data = plant.snapshot()
    assert model is plant.env.model
    np.testing.assert_allclose(data.qpos, plant.env.data.qpos)
    steps = plant.steps
    plant.step(1.0)  # the episode has ended: nothing moves
    assert plant.steps == steps


def test_firmware_caps_a_stalled_service_and_counts_the_dropped_time():
    clock = FakeClock()
    master, _path = open_pty_pair()
    fo = FirstOrderPlant()
    firmware = SimulatedMiaFirmware(fo, master, clock=clock, max_step_s=0.1)
    try:
        firmware.service()
        clock.t = 0.05
        firmware.service()
        assert fo.time == pytest.approx(0.05) and firmware.dropped_s == 0.0
        clock.t = 0.55  # the service thread stalled for 0.5 s
        firmware.service()
        assert fo.time == pytest.approx(0.15)
        assert firmware.dropped_s == pytest.approx(0.4)
    finally:
        firmware.close()
    with pytest.raises(ConfigError, match="max_step_s must be finite and positive"):
        SimulatedMiaFirmware(fo, master, max_step_s=0.0)
