"""Tests of the MuJoCo-backed Mia plant, the bridge session and the ``bridge`` command."""

from __future__ import annotations

import argparse
import itertools
import time

import can
import numpy as np
import pytest

from prosthesis_grasp.errors import ConfigError, UnknownNameError
from prosthesis_grasp.hardware.can_bridge import CanBridge, CanHandClient
from prosthesis_grasp.hardware.driver import MiaSerialDriver
from prosthesis_grasp.hardware.mujoco_plant import MujocoHandPlant, MujocoPlantConfig
from prosthesis_grasp.hardware.presets import preset_units
from prosthesis_grasp.hardware.safety import Fault
from prosthesis_grasp.hardware.session import (
    BridgeSession,
    ScriptedGraspPolicy,
    SessionConfig,
    match_deliveries,
    resolve_policy_loader,
)
from prosthesis_grasp.hardware.sim_hand import FirstOrderPlant, SimulatedMiaFirmware
from prosthesis_grasp.hardware.transmission import (
    UNITS_PER_S_PER_SPEED,
    speed_units_to_rad_s,
    units_to_rad,
)
from prosthesis_grasp.hardware.transport import SerialTransport, open_pty_pair

_channels = itertools.count()


class FakeClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def _empty_plant() -> MujocoHandPlant:
    return MujocoHandPlant(MujocoPlantConfig(object_name=None, camera=None))


def test_plant_reaches_unit_targets_at_the_motor_speed_limits():
    plant = _empty_plant()
    target = np.array([100.0, 150.0, -120.0])
    plant.set_position_targets(target)
    plant.step(0.1)
    moved = plant.positions()
    # Speed-limited: at most the full motor speed (units/s) for 0.1 s, plus servo lag slack.
    assert np.all(np.abs(moved[:2]) <= UNITS_PER_S_PER_SPEED[:2] * 90 * 0.1 + 5.0)
    assert moved[1] > 40.0  # and it does move at that speed
    plant.step(1.0)
    np.testing.assert_allclose(plant.positions(), target, atol=4.0)
    assert np.all(np.abs(plant.speeds()) < 10.0)  # of 90: settled
    assert plant.positions()[2] < 0  # the index sign follows its set-point
    assert np.all(plant.strain_gauges() == 0.0)  # nothing to touch


def test_plant_velocity_mode_force_limit_and_determinism():
    a, b = _empty_plant(), _empty_plant()
    for plant in (a, b):
        plant.set_velocity_target("mrl", 45)
        plant.step(0.2)
    assert np.array_equal(a.positions(), b.positions())  # bit-identical
    assert a.time == pytest.approx(0.2)  # the whole step is simulated
    # Speed 45 of 90 on the MRL: 65.4167 * 45 / 1280 = 2.30 rad/s (published transmission), so
    # the set-point moves 0.46 rad in 0.2 s.
    mrl_rad_s = speed_units_to_rad_s([0.0, 45.0, 0.0], [0.0, 0.0, 0.0])[1]
    assert a.motor_setpoints_rad()[1] == pytest.approx(mrl_rad_s * 0.2, rel=1e-9)
    assert a.motor_setpoints_rad()[1] == pytest.approx(0.46, abs=0.001)
    # The joint follows the moving set-point behind it through the position servo.
    assert 0.0 < a.positions_rad()[1] < a.motor_setpoints_rad()[1]
    a.set_force_limit("index", 0.5)
    limits = a.model.actuator_forcerange
    assert limits[2, 1] == pytest.approx(0.875) and limits[3, 1] == pytest.approx(1.75)
    a.reset()
    assert np.all(a.model.actuator_forcerange[:, 1] == [3.5, 5.25, 1.75, 3.5])


def test_plant_config_errors():
    with pytest.raises(UnknownNameError, match="placement"):
        MujocoPlantConfig(placement="floating")
    with pytest.raises(ConfigError, match="a hand-over needs placement 'held'"):
        MujocoPlantConfig(handover_start_m=(0.1, 0.0, 0.0))
    with pytest.raises(ConfigError, match=r"grasp_height_m must lie in \[0, 0.5\]"):
        MujocoPlantConfig(grasp_height_m=2.0)
    with pytest.raises(ConfigError, match="or a loader named 'module:function'; got 'no_colon'"):
        resolve_policy_loader("no_colon")
    with pytest.raises(ConfigError, match="has no callable 'nothing'"):
        resolve_policy_loader("prosthesis_grasp.hardware.session:nothing")


def test_plant_refuses_a_hand_inside_the_table():
    # 2 cm lower than the default: the little finger's collision geoms enter the table top.
    with pytest.raises(ConfigError, match=r"the open hand reaches \d+\.\d mm into the table"):
        MujocoHandPlant(MujocoPlantConfig(object_name=None, camera=None, grasp_height_m=0.05))
    plant = _empty_plant()  # the default placement clears it
    assert plant.contact_forces().sum() == 0.0


def test_table_placement_stands_still_under_the_open_hand():
    plant = MujocoHandPlant(MujocoPlantConfig(placement="table", camera=None))
    start = plant.object_position()
    plant.step(0.5)
    assert np.linalg.norm(plant.object_position() - start) < 1e-3  # m: resting on the table
    assert plant.object_position()[2] == pytest.approx(0.75, abs=1e-3)  # on the table top
    assert plant.contact_forces().sum() == 0.0  # the open hand clears it


def test_firmware_caps_a_stalled_service_and_counts_the_dropped_time():
    clock = FakeClock()
    master, _path = open_pty_pair()
    plant = FirstOrderPlant()
    firmware = SimulatedMiaFirmware(plant, master, clock=clock, max_step_s=0.1)
    try:
        firmware.service()
        clock.t = 0.05
        firmware.service()
        assert plant.time == pytest.approx(0.05) and firmware.dropped_s == 0.0
        clock.t = 0.55  # the service thread stalled for 0.5 s
        firmware.service()
        assert plant.time == pytest.approx(0.15)
        assert firmware.dropped_s == pytest.approx(0.4)
    finally:
        firmware.close()
    with pytest.raises(ConfigError, match="max_step_s must be finite and positive"):
        SimulatedMiaFirmware(plant, master, max_step_s=0.0)


def test_delivery_matching_counts_a_superseded_probe_when_its_successor_lands():
    sent = np.array([0.00, 0.02, 0.04, 0.06, 0.08])
    values = np.array([100.0, 101.0, 102.0, 103.0, 104.0])
    # 101 never reaches the firmware: the bridge read 101 and 102 in one service, sent 102.
    log_t = np.array([0.003, 0.045, 0.047, 0.0605])
    log_v = np.array([100.0, 102.0, 999.0, 103.0])  # 999: not a probe (e.g. another motor)
    got = match_deliveries(sent, values, log_t, log_v)
    np.testing.assert_allclose(got[:4], [0.003, 0.045, 0.045, 0.0605])
    assert np.isnan(got[4])  # the last probe was never delivered
    # Values cycle through 5 levels: an entry belongs to the newest probe with its value.
    sent = 0.02 * np.arange(7)
    values = 50.0 + np.arange(7) % 5  # 50 51 52 53 54 50 51
    got = match_deliveries(sent, values, np.array([0.101, 0.125]), np.array([50.0, 51.0]))
    np.testing.assert_allclose(got, [0.101] * 6 + [0.125])  # 0.101 carries probe 5's 50
    assert np.all(np.isnan(match_deliveries(sent, values, np.zeros(0), np.zeros(0))))


def test_scripted_policy_latches_the_sighting_and_closes_at_the_goal():
    remaining = [0.5]
    policy = ScriptedGraspPolicy(np.zeros(3), 0.04, 3, time_to_goal=lambda: remaining[0])
    cloud = np.zeros((5, 5), np.float32)
    cloud[:, 0] = 0.5  # far
    cloud[:, 3] = 1.0
    assert np.all(policy(cloud, np.zeros(3)) == 0.0) and not policy.seen
    near = cloud.copy()
    near[:3, 0] = 0.01  # three observed points in reach
    assert policy.in_reach(near) and not policy.in_reach(cloud)
    assert np.all(policy(near, np.zeros(3)) == 0.0) and policy.seen  # seen, goal 0.5 s away
    remaining[0] = 0.0
    closed = policy(cloud, np.zeros(3))  # out of the camera's view now: still closes
    np.testing.assert_allclose(closed, units_to_rad(preset_units("cylindrical")))
    assert closed[1] > 1.0 and closed[2] < -1.0  # MRL flexed, index opposing the thumb
    policy.reset()
    assert np.all(policy(cloud, np.zeros(3)) == 0.0)


@pytest.mark.slow
def test_hardware_in_the_loop_mujoco_grasp_over_can_and_pty():
    """CAN client -> virtual bus -> CanBridge -> serial driver -> pty -> firmware -> MuJoCo: the
    cylindrical preset closes on a catalog cylinder held in the grasp; thumb and fingers press."""
    channel = f"mujoco-{next(_channels)}"
    bus_bridge = can.Bus(interface="virtual", channel=channel)
    bus_client = can.Bus(interface="virtual", channel=channel)
    plant = MujocoHandPlant(MujocoPlantConfig(object_name="cylinder_03", placement="held"))
    master, path = open_pty_pair()
    firmware = SimulatedMiaFirmware(plant, master).start()
    driver = MiaSerialDriver(SerialTransport(path))
    bridge = CanBridge(bus_bridge, driver).start()
    client = CanHandClient(bus_client)
    try:
        deadline = time.monotonic() + 1.0
        while time.monotonic() < deadline:
            client.service()
            time.sleep(0.02)
        client.grasp("cylindrical", "close")
        deadline = time.monotonic() + 2.0
        while time.monotonic() < deadline:
            client.service()
            time.sleep(0.02)
        forces = plant.contact_forces()[:, 0]
        strain = client.state().strain[:, 0]
        currents = client.state().currents
        setpoints = plant.motor_setpoints_rad()
        faults = bridge.safe.faults
    finally:
        bridge.stop()
        firmware.stop()
        driver.close()
        firmware.close()
        bus_bridge.shutdown()
        bus_client.shutdown()
    assert forces[0] > 5.0 and max(forces[1], forces[2]) > 5.0  # N: thumb + another group
    assert strain[0] > 250 and max(strain[1], strain[2]) > 250  # the same, read over CAN
    assert currents[1] > 100  # the loaded MRL servo draws current
    assert plant.time > 2.5 and firmware.malformed == 0 and bridge.stats.malformed == 0
    # The preset ran to its end: no watchdog hold 0.2 s into the closure, and the motors reached
    # the hand spec's cylindrical pose (the fingers stop on the object; the set-points do not).
    assert faults == Fault.NONE and bridge.safe.stats.watchdog_trips == 0
    np.testing.assert_allclose(setpoints, units_to_rad(preset_units("cylindrical")), atol=1e-6)


@pytest.mark.slow
def test_bridge_session_hands_over_sees_and_grasps_the_object():
    """The full loop at 50 Hz: the object is handed over into the camera's view, the scripted
    policy sees it in reach, closes at the hand-over's end, and thumb and fingers press (read
    back over CAN)."""
    # A 1 s watchdog: a loop stalled by other jobs on the machine must not hold the hand.
    config = SessionConfig(seed=3, watchdog_timeout_s=1.0, heartbeat_timeout_s=1.0)
    with BridgeSession(config) as session:
        stats = session.run(4.0)
        strain = session.client.state().strain[:, 0]
        trips = session.bridge.safe.stats.watchdog_trips
        commands, malformed = session.firmware.commands, session.firmware.malformed
    goal = session.plant.config.handover_delay_s + session.plant.config.handover_duration_s
    assert stats.cycles >= 100 and malformed == 0 and trips == 0 and commands >= 150
    assert session.in_reach_at is not None and session.grasp_closed_at is not None
    assert session.in_reach_at < session.grasp_closed_at  # seen first (loop time) ...
    assert session.grasp_closed_plant_s >= goal  # ... closed after the hand-over (plant time)
    assert strain[0] > 250 and max(strain[1], strain[2]) > 250


@pytest.mark.slow
def test_bridge_command_runs_the_rule_based_baseline(capsys):
    """The CLI with the rule-based baseline (through the env-observation adapter): it closes at
    the hand-over's end and thumb and fingers press."""
    from prosthesis_grasp.hardware.cli import register

    parser = argparse.ArgumentParser()
    register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(
        [
            "bridge",
            "--can",
            "virtual",
            "--duration",
            "4",
            "--policy",
            "rule_based",
            "--watchdog",
            "1",
            "--heartbeat-timeout",
            "1",
            # Any overrun fraction: the test is about the grasp, on a machine shared with others.
            "--max-overruns",
            "1",
        ]
    )
    assert args.handler(args) == 0
    out = capsys.readouterr().out
    assert "idle -> engaged (initiate)" in out and "engaged -> holding (grasp_closed)" in out
    assert "grasp closed at None" not in out and "0 malformed; firmware" in out
