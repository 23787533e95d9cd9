"""Fault injection: a CAN bus that fails, a serial port that disappears, malformed frames and a
lost heartbeat each end in the bridge's latched safe state (checked on the plant), with their
fault bit and their class and exit code; one python-can handle per channel; the DBC as the
source of the code's enums, periods and ranges."""

from __future__ import annotations

import inspect
import itertools
import logging
import re
import time

import can
import numpy as np
import pytest
from can.interfaces.virtual import VirtualBus

from prosthesis_grasp.errors import HardwareError
from prosthesis_grasp.hardware.bus import SharedBus, dbc_can_filters, open_endpoint
from prosthesis_grasp.hardware.can_bridge import (
    ACTIONS,
    GRASPS,
    MODES,
    CanBridge,
    CanHandClient,
    decode_frame,
    encode_frame,
    load_database,
)
from prosthesis_grasp.hardware.driver import MiaSerialDriver
from prosthesis_grasp.hardware.faults import (
    SEVERITY,
    FaultClass,
    FaultCounts,
    classify,
    exit_code,
    report,
    summary_line,
)
from prosthesis_grasp.hardware.presets import GRASP_ACTIONS, open_pose_units
from prosthesis_grasp.hardware.safety import LATCHES, Fault, SafetyConfig
from prosthesis_grasp.hardware.sim_hand import FirstOrderPlant, PlantHand, SimulatedMiaFirmware
from prosthesis_grasp.hardware.transport import SerialTransport, open_pty_pair

_channels = itertools.count()


class FakeClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


class FailingBus(VirtualBus):
    """A real virtual bus whose send or receive raises ``can.CanOperationError`` on demand."""

    def __init__(self, channel: str) -> None:
        super().__init__(channel=channel)
        self.fail_send = False
        self.fail_recv = False

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        if self.fail_send:
            raise can.CanOperationError("transmit buffer full (injected)")
        super().send(msg, timeout)

    def _recv_internal(self, timeout):
        if self.fail_recv:
            raise can.CanOperationError("bus off (injected)")
        return super()._recv_internal(timeout)


def _channel() -> str:
    return f"faults-{next(_channels)}"


def _pump(bridge, client, clock, seconds, dt=0.01, each=None, heartbeat=True):
    for _ in range(round(seconds / dt)):
        clock.t += dt
        if each is not None:
            each()
        if heartbeat:
            client.service()
        bridge.service()
        if heartbeat:
            client.service()


def _wait(condition, timeout_s=3.0, each=None):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and not condition():
        if each is not None:
            each()
        time.sleep(0.005)
    return condition()


# ---------------------------------------------------------------------- one handle per channel


def test_bridge_and_client_in_one_process_use_one_bus_handle(counting_virtual_bus):
    built = counting_virtual_bus
    channel = _channel()
    plant = FirstOrderPlant()
    hand = PlantHand(plant)
    bridge_end = open_endpoint("virtual", channel, "bridge")
    client_end = open_endpoint("virtual", channel, "client")
    assert bridge_end.shared is client_end.shared
    bridge = CanBridge(bridge_end, hand).start()
    client = CanHandClient(client_end)
    try:

        def drive() -> None:
            client.service()
            client.set_positions_rad([0.0, 0.5, 0.0])
            hand.service()

        assert _wait(lambda: plant.positions()[1] >= 50.0, each=drive)
        assert _wait(lambda: np.isfinite(client.positions_rad[1]), each=client.service)
    finally:
        bridge.stop()
        bridge_end.shutdown()
        client_end.shutdown()
    assert built == [channel]  # one python-can handle carried both directions
    assert bridge.stats.accepted > 0 and client.stats.accepted > 0
    assert bridge_end.shared.bus._is_shutdown  # the last endpoint closed the handle


def test_a_frame_sent_by_one_endpoint_reaches_the_others_and_the_wire():
    channel = _channel()
    wire = can.Bus(interface="virtual", channel=channel)  # another node on the bus
    shared = SharedBus(can.Bus(interface="virtual", channel=channel))
    a, b, c = (shared.endpoint(name) for name in "abc")
    try:
        frame = can.Message(arbitration_id=0x20, data=b"\x07", is_extended_id=False)
        a.send(frame)
        for endpoint in (b, c):
            got = endpoint.recv(timeout=1.0)
            assert got is not None and (got.arbitration_id, bytes(got.data)) == (0x20, b"\x07")
        assert a.recv(timeout=0.05) is None  # not echoed to its sender
        on_wire = wire.recv(timeout=1.0)
        assert on_wire is not None and bytes(on_wire.data) == b"\x07"
        wire.send(can.Message(arbitration_id=0x10, data=b"\x00", is_extended_id=False))
        for endpoint in (a, b, c):  # the notifier hands a received frame to every endpoint
            got = endpoint.recv(timeout=1.0)
            assert got is not None and got.arbitration_id == 0x10
    finally:
        shared.shutdown()
        wire.shutdown()
    with pytest.raises(
        HardwareError, match=re.escape(f"the shared CAN bus Virtual bus channel {channel} is shut")
    ):
        shared.endpoint("late")


def test_shared_handle_filters_to_the_dbc_ids():
    ids = sorted(m.frame_id for m in load_database().messages)
    assert sorted(f["can_id"] for f in dbc_can_filters()) == ids
    assert all(f["can_mask"] == 0x7FF and f["extended"] is False for f in dbc_can_filters())
    channel = _channel()
    wire = can.Bus(interface="virtual", channel=channel)
    endpoint = open_endpoint("virtual", channel, "bridge")
    try:
        wire.send(can.Message(arbitration_id=0x7FF, data=b"", is_extended_id=False))
        wire.send(can.Message(arbitration_id=0x123, data=b"\x01", is_extended_id=False))
        wire.send(can.Message(arbitration_id=0x20, data=b"\x01", is_extended_id=False))
        got = endpoint.recv(timeout=1.0)
        assert got is not None and got.arbitration_id == 0x20  # the other two never arrive
        assert endpoint.recv(timeout=0.05) is None
    finally:
        endpoint.shutdown()
        wire.shutdown()


# ---------------------------------------------------------------------- the DBC as the source


def test_code_enums_periods_and_ranges_are_the_dbc_s():
    db = load_database()

    def table(message: str, signal: str) -> tuple[str, ...]:
        choices = db.get_message_by_name(message).get_signal_by_name(signal).choices
        return tuple(str(choices[k]).lower() for k in sorted(choices))

    assert MODES == table("MIA_MODE", "MODE") == ("stop", "cancel", "reset")
    assert table("MIA_CMD_GRASP", "GRASP") == GRASPS
    assert table("MIA_CMD_GRASP", "ACTION") == ACTIONS
    assert set(ACTIONS) == set(GRASP_ACTIONS)  # the serial side knows the same actions

    def period(message: str) -> float:
        return db.get_message_by_name(message).cycle_time / 1000.0

    bridge_defaults = inspect.signature(CanBridge).parameters
    client_defaults = inspect.signature(CanHandClient).parameters
    for status in (m.name for m in db.messages if m.name.startswith("MIA_STATUS_")):
        assert bridge_defaults["status_period_s"].default == pytest.approx(period(status))
    assert bridge_defaults["heartbeat_period_s"].default == pytest.approx(
        period("BRIDGE_HEARTBEAT")
    )
    assert client_defaults["heartbeat_period_s"].default == pytest.approx(
        period("CONTROLLER_HEARTBEAT")
    )
    assert client_defaults["bridge_timeout_s"].default == pytest.approx(
        3 * period("BRIDGE_HEARTBEAT")
    )
    bridge = CanBridge(None, PlantHand(FirstOrderPlant()))
    assert bridge.safe.config.heartbeat_timeout_s == pytest.approx(
        3 * period("CONTROLLER_HEARTBEAT")
    )
    assert "after 300 ms" in db.get_message_by_name("CONTROLLER_HEARTBEAT").comment
    # Sent on events, so without a cycle time.
    assert not db.get_message_by_name("MIA_MODE").cycle_time
    assert not db.get_message_by_name("MIA_CMD_GRASP").cycle_time

    # The bridge validates exactly each signal's DBC range: its ends pass, a step beyond fails.
    for message in db.messages:
        for sig in message.signals:
            base = {s.name: max(s.minimum, min(0.0, s.maximum)) for s in message.signals}
            for end in (sig.minimum, sig.maximum):
                frame_id, data = encode_frame(message.name, {**base, sig.name: end})
                assert decode_frame(frame_id, data)[1][sig.name] == pytest.approx(end)
            raw_max = (1 << (sig.length - (1 if sig.is_signed else 0))) - 1
            if sig.maximum / sig.scale < raw_max:  # the field can carry a value beyond it
                beyond = message.encode(
                    {**base, sig.name: sig.maximum + sig.scale}, strict=False, scaling=True
                )
                with pytest.raises(Exception, match=re.escape(f"{message.name}.{sig.name} must")):
                    decode_frame(message.frame_id, bytes(beyond))

    # What the client clips its commands to is the DBC's range.
    channel = _channel()
    shared = SharedBus(can.Bus(interface="virtual", channel=channel))
    client = CanHandClient(shared.endpoint("client"))
    probe = shared.endpoint("probe")
    try:
        for name, call, key in (
            ("MIA_CMD_POSITION", client.set_positions_rad, "POS"),
            ("MIA_CMD_VELOCITY", client.set_velocities_rad_s, "VEL"),
        ):
            msg = db.get_message_by_name(name)
            for sign, bound in ((1.0, "maximum"), (-1.0, "minimum")):
                call(sign * np.full(3, 99.0))
                got = probe.recv(timeout=1.0)
                _, values = decode_frame(got.arbitration_id, bytes(got.data))
                for motor in ("THUMB", "MRL", "INDEX"):
                    sig = msg.get_signal_by_name(f"{motor}_{key}")
                    assert values[sig.name] == pytest.approx(getattr(sig, bound))
    finally:
        shared.shutdown()


def test_fault_bits_are_the_dbc_s_faults_description():
    db = load_database()
    comment = db.get_message_by_name("MIA_STATUS_FAULT").comment
    listed = re.search(r"Fault bits \(([^)]*)\)", comment).group(1)
    bits = {
        int(v): name.strip().upper().replace(" ", "_")
        for v, name in (item.strip().split(" ", 1) for item in listed.split(","))
    }
    names = {"MALFORMED_INPUT": "MALFORMED"}
    assert {v: names.get(n, n) for v, n in bits.items()} == {
        int(f): f.name for f in Fault if f != Fault.NONE
    }
    faults = db.get_message_by_name("MIA_STATUS_FAULT").get_signal_by_name("FAULTS")
    assert faults.maximum == sum(int(f) for f in Fault)
    latched = "Watchdog, heartbeat lost, stopped, cancelled, bus error and serial error latch"
    assert latched in comment
    assert LATCHES == (
        Fault.WATCHDOG
        | Fault.HEARTBEAT_LOST
        | Fault.STOPPED
        | Fault.CANCELLED
        | Fault.BUS_ERROR
        | Fault.SERIAL_ERROR
    )


# ---------------------------------------------------------------------- CAN bus errors


#: Slew limits slow enough that the MRL is far from its 1.3 rad (236 units) target when a
#: fault trips, motor units/s.
SLOW = (100.0, 100.0, 100.0)


def _closing_bridge(bus, clock, safe_state="hold", **limits):
    """A bridge over ``bus`` in front of a plant, with slow slew limits."""
    plant = FirstOrderPlant()
    hand = PlantHand(plant, clock=clock)
    safety = SafetyConfig(
        heartbeat_timeout_s=0.3, safe_state=safe_state, max_slew_units_per_s=SLOW, **limits
    )
    bridge = CanBridge(bus, hand, safety=safety, clock=clock)
    return plant, bridge


class AtLatch:
    """Call ``send`` each cycle; keep the plant's positions at the cycle the bridge latched."""

    def __init__(self, bridge, plant, send) -> None:
        self.bridge, self.plant, self.send = bridge, plant, send
        self.positions = None

    def __call__(self) -> None:
        self.send()
        if self.positions is None and self.bridge.safe.latched:
            self.positions = self.plant.positions().copy()


def _assert_held(plant, at_latch) -> None:
    """Every motor at speed 0 where it was when the bridge latched, far from the target."""
    assert at_latch.positions is not None
    assert np.all(np.abs(plant.speeds()) < 1e-3)
    np.testing.assert_allclose(plant.positions(), at_latch.positions, atol=5.0)
    assert plant.positions()[1] < 150.0


@pytest.mark.parametrize("safe_state", ["hold", "open"])
def test_a_can_send_error_latches_bus_error_and_the_safe_state(safe_state, caplog):
    channel = _channel()
    bus = FailingBus(channel)
    other = can.Bus(interface="virtual", channel=channel)
    clock = FakeClock()
    plant, bridge = _closing_bridge(bus, clock, safe_state)
    client = CanHandClient(other, clock=clock)
    try:
        _pump(bridge, client, clock, 0.25, each=lambda: client.set_positions_rad([0.0, 1.3, 0.0]))
        assert 10.0 < plant.positions()[1] < 100.0 and bridge.faults == Fault.NONE
        bus.fail_send = True
        at_latch = AtLatch(bridge, plant, lambda: client.set_positions_rad([0.0, 1.3, 0.0]))
        with caplog.at_level(logging.ERROR, logger="prosthesis_grasp.hardware.safety"):
            _pump(bridge, client, clock, 0.5, each=at_latch)
    finally:
        bus.shutdown()
        other.shutdown()
    assert bridge.faults & Fault.BUS_ERROR and bridge.safe.latched
    expected = (
        f"CAN send of MIA_STATUS_POSITION failed on Virtual bus channel {channel}: "
        f"CanOperationError: transmit buffer full (injected)"
    )
    assert bridge.fault_reason == expected
    assert f"BUS_ERROR fault: {expected}; the hand goes to its safe state ({safe_state})" in (
        caplog.text
    )
    assert bridge.stats.bus_errors > 10 and bridge.safe.stats.bus_trips == 1
    assert bridge.safe.stats.rejected > 0  # the commands that kept coming were refused
    if safe_state == "hold":
        _assert_held(plant, at_latch)
    else:
        np.testing.assert_allclose(plant.positions(), open_pose_units(), atol=2.0)
    result = report(bridge, client=client, channel=channel)
    assert result.classes == (FaultClass.BUS_ERROR,) and result.exit_code == 3
    assert result.lines()[0].startswith(f"BUS_ERROR (exit 3): {expected}; ")


def test_a_can_receive_error_in_the_bridge_thread_opens_the_hand_and_the_thread_lives(caplog):
    channel = _channel()
    failing = FailingBus(channel)
    shared = SharedBus(failing)
    plant = FirstOrderPlant()
    hand = PlantHand(plant)
    safety = SafetyConfig(heartbeat_timeout_s=0.3, safe_state="open")
    bridge = CanBridge(shared.endpoint("bridge"), hand, safety=safety).start()
    client = CanHandClient(shared.endpoint("client"))
    try:

        def drive() -> None:
            client.service()
            client.set_positions_rad([1.0, 1.3, 1.0])

        assert _wait(lambda: plant.positions()[1] > 120.0, each=drive)
        with caplog.at_level(logging.ERROR):
            failing.fail_recv = True
            assert _wait(lambda: bridge.faults & Fault.BUS_ERROR, each=drive)
            assert _wait(lambda: np.allclose(plant.positions(), open_pose_units(), atol=2.0))
            thread = bridge._thread
            assert thread is not None and thread._thread.is_alive()  # not killed by the error
            assert _wait(lambda: client.stats.bus_errors >= 1, each=client.service)
    finally:
        bridge.stop()  # re-raises a thread's exception: there is none
        shared.shutdown()
    reason = "CAN receive failed on Virtual bus channel"
    assert bridge.fault_reason.startswith(reason)
    assert bridge.fault_reason.endswith("CanOperationError: bus off (injected)")
    assert "the hand goes to its safe state (open)" in caplog.text
    assert shared.errors >= 1 and client.stats.bus_errors >= 1
    assert report(bridge, client=client).exit_code == 3


# ---------------------------------------------------------------------- serial link errors


def test_a_serial_disconnect_latches_serial_error_and_says_nothing_reaches_the_hand(caplog):
    channel = _channel()
    master, path = open_pty_pair()
    plant = FirstOrderPlant()
    firmware = SimulatedMiaFirmware(plant, master).start()
    driver = MiaSerialDriver(SerialTransport(path))
    bridge_end = open_endpoint("virtual", channel, "bridge")
    client_end = open_endpoint("virtual", channel, "client")
    bridge = CanBridge(bridge_end, driver).start()
    client = CanHandClient(client_end)

    def drive() -> None:
        client.service()
        client.set_positions_rad([0.0, 1.0, 0.0])

    try:
        assert _wait(lambda: plant.positions()[1] > 60.0, each=drive)
        assert bridge.faults & LATCHES == Fault.NONE
        with caplog.at_level(logging.ERROR):
            firmware.close()  # the far end of the link is gone, as an unplugged USB cable
            assert _wait(lambda: client.faults & Fault.SERIAL_ERROR, each=drive)
        thread = bridge._thread
        assert thread is not None and thread._thread.is_alive()
        commands = firmware.commands
        assert _wait(lambda: not client.hand_connected, each=drive)  # heartbeat says so
    finally:
        bridge.stop()
        driver.close()
        bridge_end.shutdown()
        client_end.shutdown()
    assert firmware.commands == commands  # nothing reached the hand after the disconnect
    assert bridge.faults & Fault.SERIAL_ERROR and bridge.safe.latched
    assert driver.link_error is not None and "Input/output error" in driver.link_error
    assert bridge.fault_reason.endswith("Input/output error")
    assert (
        f"serial link to the hand on {path} failed: " in caplog.text
        and "nothing more is sent or read (check the cable and the hand's power" in caplog.text
    )
    assert (
        "safe state 'hold' not sent: the hand's link is down" in caplog.text
        and "nothing reaches the hand, which keeps its last command" in caplog.text
    )
    with pytest.raises(
        HardwareError,
        match=re.escape(f"serial link to the hand on {path} is down ("),
    ) as info:
        driver.set_motor_speed("mrl", 0)
    assert str(info.value).endswith("'@2S+....0050....*' not sent")
    result = report(bridge, client=client, channel=channel)
    assert result.classes[0] is FaultClass.SERIAL_ERROR and result.exit_code == 4
    assert result.lines()[0].startswith("SERIAL_ERROR (exit 4): ")
    assert f"that the port ({path}) still exists" in result.lines()[0]


def test_driver_keeps_servicing_after_its_link_failed():
    master, path = open_pty_pair()
    clock = FakeClock()
    driver = MiaSerialDriver(SerialTransport(path), clock=clock)
    driver.service()
    master.close()
    clock.t += 1.0
    driver.service()  # the keep-alive write fails: recorded, not raised
    assert driver.link_error is not None and not driver.state().connected
    clock.t += 1.0
    driver.service()  # and nothing is touched any more
    assert driver.stats.unsent == 1
    driver.close()


# ---------------------------------------------------------------------- malformed, heartbeat


def test_malformed_command_frames_drop_commands_and_the_watchdog_holds_the_hand():
    channel = _channel()
    clock = FakeClock()
    shared = SharedBus(can.Bus(interface="virtual", channel=channel))
    plant, bridge = _closing_bridge(shared.endpoint("bridge"), clock)
    client = CanHandClient(shared.endpoint("client"), clock=clock)
    rogue = shared.endpoint("rogue")  # a node that sends position frames of the wrong length
    try:
        _pump(bridge, client, clock, 0.25, each=lambda: client.set_positions_rad([0.0, 1.3, 0.0]))
        bad = can.Message(arbitration_id=0x100, data=b"\x01\x02", is_extended_id=False)
        at_latch = AtLatch(bridge, plant, lambda: rogue.send(bad))
        _pump(bridge, client, clock, 0.5, each=at_latch)
    finally:
        shared.shutdown()
    assert bridge.stats.malformed == 50
    assert bridge.stats.malformed_by_reason == {"wrong_length": 50}
    assert bridge.faults & Fault.MALFORMED and bridge.faults & Fault.WATCHDOG
    _assert_held(plant, at_latch)
    result = report(bridge, client=client)
    assert result.classes == (FaultClass.MALFORMED, FaultClass.WATCHDOG)
    assert result.exit_code == 8
    assert result.lines()[0] == (
        "MALFORMED (exit 8): 50 malformed CAN frames dropped (wrong_length 50); last: "
        "MIA_CMD_POSITION (0x100) must have 6 data bytes; got 2; check that every node on the "
        "bus uses mia_can.dbc and the same bitrate"
    )
    assert result.lines()[1] == (
        "WATCHDOG (exit 6): no command reached the bridge for more than 0.2 s, 1 trip; the "
        "hand was sent to its safe state; check the controller loop's overruns and the CAN bus "
        "load"
    )


@pytest.mark.parametrize("safe_state", ["hold", "open"])
def test_heartbeat_loss_latches_and_sends_the_hand_to_its_safe_state(safe_state):
    channel = _channel()
    clock = FakeClock()
    shared = SharedBus(can.Bus(interface="virtual", channel=channel))
    plant, bridge = _closing_bridge(
        shared.endpoint("bridge"), clock, safe_state, watchdog_timeout_s=10.0
    )
    client = CanHandClient(shared.endpoint("client"), clock=clock)
    try:
        _pump(bridge, client, clock, 0.25, each=lambda: client.set_positions_rad([0.0, 1.3, 0.0]))
        # Commands keep coming, heartbeats stop.
        at_latch = AtLatch(bridge, plant, lambda: client.set_positions_rad([0.0, 1.3, 0.0]))
        _pump(bridge, client, clock, 1.5, each=at_latch, heartbeat=False)
    finally:
        shared.shutdown()
    assert bridge.faults & Fault.HEARTBEAT_LOST and bridge.safe.latched
    assert re.fullmatch(
        r"no controller heartbeat for 0\.3\d* s \(timeout 0\.3 s\)", bridge.fault_reason
    )
    if safe_state == "hold":
        _assert_held(plant, at_latch)
    else:
        np.testing.assert_allclose(plant.positions(), open_pose_units(), atol=2.0)
    result = report(bridge, client=client)
    assert result.classes == (FaultClass.HEARTBEAT_LOST,) and result.exit_code == 7
    assert result.lines() == [
        "HEARTBEAT_LOST (exit 7): no controller heartbeat for 0.3 s, 1 trip; the hand was sent "
        "to its safe state; check that the controller runs and sends CONTROLLER_HEARTBEAT on "
        "the same bus"
    ]


# ---------------------------------------------------------------------- classes and exit codes


def test_fault_classes_have_the_brief_s_distinct_exit_codes():
    assert {c.name: int(c) for c in FaultClass} == {
        "RUN_FAILED": 1,
        "BUS_ERROR": 3,
        "SERIAL_ERROR": 4,
        "HAND_LOST": 5,
        "WATCHDOG": 6,
        "HEARTBEAT_LOST": 7,
        "MALFORMED": 8,
        "INTERRUPTED": 130,
    }
    assert sorted(SEVERITY) == sorted(FaultClass)


def test_classify_orders_causes_first_and_exit_code_takes_the_first():
    everything = Fault(sum(int(f) for f in Fault))
    classes = classify(everything, run_failed=True, interrupted=True)
    assert classes == list(SEVERITY)
    assert exit_code(classes) == 3
    # Commands and the safety layer at work are no faults.
    assert classify(Fault.STOPPED | Fault.CANCELLED | Fault.CLAMPED) == []
    assert exit_code([]) == 0
    assert exit_code(classify(Fault.HAND_LOST | Fault.SERIAL_ERROR)) == 4
    assert exit_code(classify(Fault.WATCHDOG | Fault.HEARTBEAT_LOST)) == 7
    assert exit_code(classify(Fault.WATCHDOG, interrupted=True)) == 6
    assert exit_code(classify(Fault.NONE, interrupted=True, run_failed=True)) == 130
    assert exit_code(classify(Fault.CLAMPED, run_failed=True)) == 1


def test_every_fault_class_has_a_summary_line():
    counts = FaultCounts(
        reasons={Fault.BUS_ERROR: "CAN send failed on can0: bus off"},
        bus_errors=4,
        watchdog_timeout_s=0.2,
        watchdog_trips=2,
        port="/dev/ttyUSB0",
        channel="can0",
        run_failure="30 of 100 cycles overran",
        interruption="after 12 cycles; hand stopped",
    )
    lines = {cls: summary_line(cls, counts) for cls in FaultClass}
    assert lines[FaultClass.BUS_ERROR] == (
        "BUS_ERROR (exit 3): CAN send failed on can0: bus off; 4 failed CAN operations; the hand "
        "was sent to its safe state over the serial link; check the adapter's connection, the "
        "cable and its 120 ohm termination, the bitrate and the bus state "
        "`ip -details link show can0`, then run `prosthesis-grasp bridge check`"
    )
    assert lines[FaultClass.SERIAL_ERROR] == (
        "SERIAL_ERROR (exit 4): the serial link failed; 0 hand commands not sent, the safe "
        "state could not reach the hand; check the USB cable, the hand's power and that the "
        "port (/dev/ttyUSB0) still exists, then run `prosthesis-grasp bridge check`"
    )
    assert lines[FaultClass.HAND_LOST] == (
        "HAND_LOST (exit 5): the hand stopped answering its keep-alive (@?AreYouPlugged?); "
        "check the hand's power and battery and the serial cable; `prosthesis-grasp bridge "
        "check` pings it"
    )
    assert lines[FaultClass.WATCHDOG].startswith(
        "WATCHDOG (exit 6): no command reached the bridge for more than 0.2 s, 2 trips;"
    )
    assert lines[FaultClass.RUN_FAILED] == "RUN_FAILED (exit 1): 30 of 100 cycles overran"
    assert lines[FaultClass.INTERRUPTED] == (
        "INTERRUPTED (exit 130): Ctrl-C: after 12 cycles; hand stopped"
    )
    assert len(set(lines.values())) == len(FaultClass)


def test_hand_lost_counts_for_the_run_only_once_the_hand_had_answered():
    master, path = open_pty_pair()
    clock = FakeClock()
    driver = MiaSerialDriver(SerialTransport(path), clock=clock)
    bridge = CanBridge(None, driver, clock=clock)
    firmware = SimulatedMiaFirmware(FirstOrderPlant(), master, clock=clock)
    try:
        bridge.safe.service()  # not answered yet: the bit is set, the run has no fault
        assert bridge.faults & Fault.HAND_LOST and bridge.safe.faults_seen == Fault.NONE
        for _ in range(50):
            clock.t += 0.01
            firmware.service()
            time.sleep(0.001)
            bridge.safe.service()
        assert not bridge.faults & Fault.HAND_LOST
        for _ in range(200):  # the hand stops answering (firmware not serviced)
            clock.t += 0.01
            bridge.safe.service()
        assert bridge.safe.faults_seen & Fault.HAND_LOST
        assert classify(bridge.safe.faults_seen) == [FaultClass.HAND_LOST]
    finally:
        driver.close()
        firmware.close()


def test_a_send_error_of_the_shared_handle_reaches_the_sender_and_nothing_is_echoed():
    failing = FailingBus(_channel())
    shared = SharedBus(failing)
    sender, other = shared.endpoint("sender"), shared.endpoint("other")
    frame = can.Message(arbitration_id=0x20, data=b"\x01", is_extended_id=False)
    try:
        failing.fail_send = True
        with pytest.raises(can.CanOperationError, match=re.escape("transmit buffer full")):
            sender.send(frame)
        assert other.recv(timeout=0.05) is None  # a frame that never left is not echoed
        failing.fail_send = False
        sender.send(frame)
        assert other.recv(timeout=1.0) is not None
    finally:
        shared.shutdown()
    with pytest.raises(can.CanOperationError, match=re.escape("is shut down")):
        sender.send(frame)
