"""Tests of the DBC message set, CanBridge and CanHandClient over python-can's virtual bus, the
serial driver over a pty, and a hardware-in-the-loop grasp through the real-time loop."""

from __future__ import annotations

import contextlib
import itertools
import time

import can
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from prosthesis_grasp.errors import ConfigError, ProtocolError
from prosthesis_grasp.hardware.can_bridge import (
    RECEIVE_BATCH,
    CanBridge,
    CanHandClient,
    decode_frame,
    encode_frame,
    load_database,
)
from prosthesis_grasp.hardware.driver import MiaSerialDriver
from prosthesis_grasp.hardware.realtime import RealtimeLoop, Tick
from prosthesis_grasp.hardware.safety import Fault
from prosthesis_grasp.hardware.sim_hand import (
    FirstOrderPlant,
    PlantConfig,
    PlantHand,
    SimulatedMiaFirmware,
)
from prosthesis_grasp.hardware.transport import SerialTransport, open_pty_pair

_channels = itertools.count()


@pytest.fixture
def buses():
    channel = f"test-{next(_channels)}"
    a = can.Bus(interface="virtual", channel=channel)
    b = can.Bus(interface="virtual", channel=channel)
    yield a, b
    a.shutdown()
    b.shutdown()


def _signal_values(message):
    return st.fixed_dictionaries(
        {
            s.name: st.integers(round(s.minimum / s.scale), round(s.maximum / s.scale)).map(
                lambda raw, s=s: raw * s.scale
            )
            for s in message.signals
        }
    )


messages = st.sampled_from(load_database().messages)


@settings(max_examples=200)
@given(messages.flatmap(lambda m: st.tuples(st.just(m), _signal_values(m))))
def test_every_dbc_message_round_trips(case):
    message, values = case
    frame_id, data = encode_frame(message.name, values)
    name, decoded = decode_frame(frame_id, data)
    assert name == message.name
    for key, value in values.items():
        assert decoded[key] == pytest.approx(value, abs=1e-9)


@settings(max_examples=300)
@given(st.integers(0, 0x7FF), st.binary(max_size=8))
def test_decoder_never_crashes_on_random_frames(frame_id, data):
    with contextlib.suppress(ProtocolError):
        decode_frame(frame_id, data)


def test_decoder_rejects_with_the_reason():
    with pytest.raises(ProtocolError, match="unknown CAN id 0x7FF; known ids are 0x010"):
        decode_frame(0x7FF, b"")
    with pytest.raises(
        ProtocolError, match=r"MIA_CMD_POSITION \(0x100\) must have 6 data bytes; got 2"
    ):
        decode_frame(0x100, b"\x00\x00")
    with pytest.raises(
        ProtocolError, match=r"MIA_CMD_POSITION.INDEX_POS must lie in \[-1.4, 1.4\] rad"
    ):
        decode_frame(0x100, bytes([0, 0, 0, 0, 0x10, 0x27]))  # index 10 rad
    with pytest.raises(ProtocolError, match="cannot encode MIA_MODE"):
        encode_frame("MIA_MODE", {"MODE": 7})


def _pump(bridge, client, clock, seconds, dt=0.01, each=None):
    for _ in range(round(seconds / dt)):
        clock.t += dt
        if each is not None:
            each()
        client.service()
        bridge.service()
        client.service()


class FakeClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def test_bridge_counts_malformed_frames_and_stop_wins(buses):
    bus_bridge, bus_client = buses
    clock = FakeClock()
    plant = FirstOrderPlant()
    bridge = CanBridge(bus_bridge, PlantHand(plant, clock=clock), clock=clock)
    client = CanHandClient(bus_client, clock=clock)
    for bad in (
        can.Message(arbitration_id=0x7FF, data=b"", is_extended_id=False),
        can.Message(arbitration_id=0x100, data=b"\x01", is_extended_id=False),
        can.Message(arbitration_id=0x102, data=bytes([9, 1, 0]), is_extended_id=False),
    ):
        bus_client.send(bad)
    _pump(bridge, client, clock, 0.3, each=lambda: client.set_positions_rad([0.5, 1.0, -1.0]))
    assert bridge.stats.malformed == 3
    assert bridge.stats.malformed_by_reason == {
        "unknown_id": 1,
        "wrong_length": 1,
        "out_of_range": 1,
    }
    assert client.bridge_counters["MALFORMED"] == 3 and client.faults & Fault.MALFORMED
    moving = plant.positions().copy()
    # A position command queued before the stop in the same cycle: the stop still wins.
    client.set_positions_rad([1.1, 1.39, -1.39])
    client.stop()
    _pump(bridge, client, clock, 0.3, each=lambda: client.set_positions_rad([1.1, 1.39, -1.39]))
    assert client.faults & Fault.STOPPED and bridge.safe.stats.rejected > 0
    assert plant.positions()[1] < moving[1] + 40  # coasted at most, never closed to 1.39 rad
    client.reset()
    _pump(bridge, client, clock, 0.6, each=lambda: client.set_positions_rad([1.1, 1.39, -1.3]))
    assert client.faults == Fault.NONE
    np.testing.assert_allclose(client.positions_rad, [1.1, 1.39, -1.3], atol=0.01)


def test_bridge_detects_controller_heartbeat_loss(buses):
    bus_bridge, bus_client = buses
    clock = FakeClock()
    bridge = CanBridge(bus_bridge, PlantHand(FirstOrderPlant(), clock=clock), clock=clock)
    client = CanHandClient(bus_client, clock=clock)
    _pump(bridge, client, clock, 0.2, each=lambda: client.set_positions_rad([0.2, 0.2, 0.2]))
    assert bridge.safe.faults == Fault.NONE and client.bridge_alive()
    for _ in range(40):  # commands keep coming, heartbeats stop
        clock.t += 0.01
        client.set_positions_rad([0.2, 0.2, 0.2])
        bridge.service()
    assert bridge.safe.faults & Fault.HEARTBEAT_LOST
    assert not client.bridge_alive(clock.t + 1.0)


def test_a_paused_client_drains_the_backlog_without_sending(buses):
    """While the controller does not service its client the bridge goes on publishing status;
    ``drain`` reads the whole backlog (several receive batches) and sends nothing, and the next
    service finds none of it left."""
    bus_bridge, bus_client = buses
    clock = FakeClock()
    plant = FirstOrderPlant()
    bridge = CanBridge(bus_bridge, PlantHand(plant, clock=clock), clock=clock)
    client = CanHandClient(bus_client, clock=clock)
    _pump(bridge, client, clock, 0.1, each=lambda: client.set_positions_rad([0.3, 0.6, 0.6]))
    for _ in range(300):  # 3 s of status frames, the client idle
        clock.t += 0.01
        bridge.service()
    received, accepted = bridge.stats.received, client.stats.received
    read = client.drain()
    assert read > 2 * RECEIVE_BATCH and client.stats.received == accepted + read
    bridge.service()
    assert bridge.stats.received == received  # drain sent nothing (no heartbeat either)
    before = client.stats.received
    client.service()
    assert client.stats.received == before  # nothing left of the backlog
    np.testing.assert_allclose(client.positions_rad, plant.positions_rad(), atol=0.01)


def test_serial_driver_over_pty_reads_streams_and_keeps_alive():
    master, path = open_pty_pair()
    firmware = SimulatedMiaFirmware(FirstOrderPlant(), master).start()
    driver = MiaSerialDriver(SerialTransport(path)).start()
    try:
        for stream in ("positions", "speeds", "currents", "analog"):
            driver.set_stream(stream, True)
        driver.set_motor_position("mrl", 200)
        master.write(b"garbage line\n")  # the hand side injecting a malformed reply
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline and not (
            driver.state().connected and driver.state().positions[1] >= 195
        ):
            time.sleep(0.02)
        state = driver.state()
        assert state.connected and state.positions[1] >= 195
        assert np.all(np.isfinite(state.currents)) and np.all(np.isfinite(state.strain))
        assert driver.stats.malformed >= 1 and driver.stats.keepalives_sent >= 1
        assert firmware.malformed == 0 and firmware.commands >= 6
    finally:
        driver.close()
        firmware.close()


def test_firmware_counts_malformed_commands():
    master, path = open_pty_pair()
    firmware = SimulatedMiaFirmware(FirstOrderPlant(), master)
    port = SerialTransport(path)
    try:
        port.write(b"@9P+012840......*\r@1P+0100*\rjunk\r@2P+010040......*\r")
        for k in range(200):
            firmware.service(now=k * 0.001)
            if firmware.commands + firmware.malformed >= 4:
                break
            time.sleep(0.005)
        assert (firmware.malformed, firmware.commands) == (3, 1)
        assert firmware.last_error == "command must be 16 characters before '*'; got 4: 'junk'"
    finally:
        port.close()
        firmware.close()


def test_hardware_in_the_loop_grasp_over_can_and_pty(buses):
    """Scripted policy + trigger in the 50 Hz loop -> CAN client -> virtual bus -> CanBridge ->
    serial driver -> pty -> simulated firmware -> plant with an object: the hand grasps it."""
    bus_bridge, bus_client = buses
    master, path = open_pty_pair()
    plant = FirstOrderPlant(PlantConfig(contact_units=(110, 140, 160)))
    firmware = SimulatedMiaFirmware(plant, master).start()
    driver = MiaSerialDriver(SerialTransport(path))
    bridge = CanBridge(bus_bridge, driver).start()
    client = CanHandClient(bus_client)
    closed = np.array([1.1, 1.39, -1.39])

    def camera(tick: Tick) -> dict:
        return {"tick": tick, "depth": np.full((16, 16), 0.5 - 0.004 * tick.index)}

    def perception(frame: dict) -> dict:
        return {"tick": frame["tick"], "distance": float(frame["depth"].min())}

    def policy(obs: dict) -> dict:
        return {**obs, "target": closed if obs["distance"] < 0.3 else np.zeros(3)}

    def trigger(act: dict) -> np.ndarray:
        return act["target"] if act["tick"].index >= 40 else np.zeros(3)

    def drive(target: np.ndarray) -> None:
        client.service()
        client.set_positions_rad(target)

    loop = RealtimeLoop(
        [
            ("camera", camera),
            ("perception", perception),
            ("policy", policy),
            ("trigger", trigger),
            ("driver", drive),
        ],
        rate_hz=50.0,
    )
    try:
        stats = loop.run(n_cycles=125)  # 2.5 s
    finally:
        bridge.stop()
        firmware.stop()
        driver.close()
        firmware.close()
    strain = client.state().strain
    assert stats.cycles == 125
    assert client.faults & ~Fault.CLAMPED == Fault.NONE
    np.testing.assert_allclose(plant.positions(), [110, 140, -160], atol=1.0)
    assert strain[0, 0] > 1000 and strain[1, 0] > 1000 and strain[2, 0] > 1000  # thumb + fingers
    assert stats.stages["driver"].count == 125 and stats.end_to_end.median < 0.02


def test_config_errors():
    with pytest.raises(ConfigError, match="status_period_s must be finite and positive"):
        CanBridge(None, PlantHand(FirstOrderPlant()), status_period_s=0)


def test_pty_wait_readable_wakes_on_input_and_times_out_without():
    master, path = open_pty_pair()
    port = SerialTransport(path)
    try:
        t0 = time.monotonic()
        assert master.wait_readable(0.05) is False
        assert time.monotonic() - t0 >= 0.04  # it did wait
        port.write(b"@1P+0100*\r")
        assert master.wait_readable(1.0) is True
        assert master.read_available() == b"@1P+0100*\r"
    finally:
        port.close()
        master.close()
    assert master.wait_readable(0.0) is False  # closed: no input, no error


@pytest.mark.parametrize("event_driven", [True, False])
def test_bridge_thread_forwards_in_both_service_modes(buses, event_driven):
    bus_bridge, bus_client = buses
    plant = FirstOrderPlant()
    hand = PlantHand(plant)
    bridge = CanBridge(bus_bridge, hand).start(event_driven=event_driven)
    client = CanHandClient(bus_client)
    try:
        deadline = time.monotonic() + 2.0
        client.service()
        client.set_positions_rad([0.0, 0.5, 0.0])
        while time.monotonic() < deadline and not np.isfinite(client.positions_rad[1]):
            client.service()
            time.sleep(0.005)
        while time.monotonic() < deadline and plant.positions()[1] < 50.0:
            client.service()
            client.set_positions_rad([0.0, 0.5, 0.0])
            hand.service()
            time.sleep(0.005)
    finally:
        bridge.stop()
    assert plant.positions()[1] >= 50.0  # 0.5 rad is 91 units: the target got through
    assert bridge.stats.accepted > 0 and bridge.stats.malformed == 0
    assert np.isfinite(client.positions_rad[1])  # status frames came back
