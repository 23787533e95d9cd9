"""Tests of the pre-flight checks (``bridge check``): the hand against the simulated firmware
over a pty, the code path a real port takes; a port that does not exist; a port with no hand;
the CAN interface."""

from __future__ import annotations

import itertools
import re
import threading
import time

import can
import numpy as np
import pytest

from prosthesis_grasp.errors import HardwareError, UnknownNameError
from prosthesis_grasp.hardware.bus import open_endpoint
from prosthesis_grasp.hardware.can_bridge import encode_frame
from prosthesis_grasp.hardware.check import PORT_HINT, check_can, check_hand
from prosthesis_grasp.hardware.serial_protocol import KeepAliveCommand, StreamCommand
from prosthesis_grasp.hardware.sim_hand import FirstOrderPlant, SimulatedMiaFirmware
from prosthesis_grasp.hardware.transmission import units_to_rad
from prosthesis_grasp.hardware.transport import SerialTransport, open_pty_pair

_channels = itertools.count()


def test_check_hand_pings_reads_the_streams_and_positions_and_moves_nothing():
    master, path = open_pty_pair()
    plant = FirstOrderPlant()
    plant.set_position_targets([60, 120, -80])
    plant.step(2.0)
    firmware = SimulatedMiaFirmware(plant, master).start()
    try:
        result = check_hand(path, timeout_s=3.0)
        deadline = time.monotonic() + 2.0
        while time.monotonic() < deadline and any(firmware.streams.values()):
            time.sleep(0.01)
        streams_after = dict(firmware.streams)
        commands = [c for _, c in list(firmware.log)]
    finally:
        firmware.close()
    assert result.ok and result.plugged and 0.0 < result.ping_s < 3.0
    assert result.streams == {"positions": True, "speeds": True, "analog": True, "currents": True}
    np.testing.assert_allclose(result.positions, [60, 120, -80], atol=1.0)
    assert np.all(np.isfinite(result.currents)) and np.all(np.isfinite(result.strain))
    # Only the keep-alive and stream switches went to the hand, and the streams are off again.
    assert all(isinstance(c, (KeepAliveCommand, StreamCommand)) for c in commands)
    assert sum(isinstance(c, KeepAliveCommand) for c in commands) == 1
    assert not any(streams_after.values())
    lines = result.lines()
    assert re.fullmatch(
        rf"hand on {re.escape(path)}: answers its keep-alive \(<\? after \d+\.\d ms\)", lines[0]
    )
    assert lines[1] == "  streams answering: positions, speeds, analog, currents"
    rad = units_to_rad(result.positions)
    assert lines[2] == (
        "  positions (thumb, mrl, index): "
        + ", ".join(f"{u:.0f}" for u in result.positions)
        + " motor units = "
        + ", ".join(f"{round(float(q), 3) + 0.0:.3f}" for q in rad)
        + " rad"
    )
    assert lines[3].startswith("  currents: ") and lines[4].startswith("  strain gauges normal")


def test_check_hand_reports_a_port_with_no_hand_answering():
    master, path = open_pty_pair()  # nobody serves the far end
    try:
        result = check_hand(path, timeout_s=0.2)
    finally:
        master.close()
    assert not result.ok and not result.plugged and np.isnan(result.ping_s)
    assert result.lines() == [
        f"hand on {path}: NO answer to the keep-alive within 0.2 s; {PORT_HINT}",
        "  streams silent: positions, speeds, analog, currents",
    ]


def test_check_hand_on_a_port_that_does_not_exist():
    with pytest.raises(
        HardwareError,
        match=re.escape(
            "serial port '/dev/ttyUSB_nothing_here' does not exist; check that the hand is "
            "plugged in and switched on, and the port's name (`ls /dev/ttyUSB* /dev/ttyACM*`; "
            "the user needs read and write access, e.g. the dialout group)"
        ),
    ):
        check_hand("/dev/ttyUSB_nothing_here")


def test_check_hand_on_a_port_that_cannot_be_opened(tmp_path):
    directory = tmp_path / "not_a_port"
    directory.mkdir()
    with pytest.raises(
        HardwareError, match=re.escape(f"cannot open serial port '{directory}'")
    ) as info:
        check_hand(str(directory))
    assert str(info.value).endswith(f"; {PORT_HINT}")


def test_check_hand_when_the_link_fails_during_the_check():
    master, path = open_pty_pair()
    port = SerialTransport(path)  # an open transport: the check uses it and leaves it open
    master.close()  # the far end is gone before the first byte
    try:
        with pytest.raises(
            HardwareError,
            match=re.escape(
                f"serial link to the hand on {path} failed during the check: write to "
                f"{path!r} failed: write failed: [Errno 5] Input/output error; {PORT_HINT}"
            ),
        ):
            check_hand(port, timeout_s=0.5)
    finally:
        port.close()


def test_check_can_opens_listens_and_counts_the_message_set():
    channel = f"check-{next(_channels)}"
    wire = can.Bus(interface="virtual", channel=channel)  # a bridge already on the bus
    frame_id, data = encode_frame(
        "BRIDGE_HEARTBEAT", {"COUNTER": 1, "HAND_CONNECTED": 1, "LATCHED": 0}
    )

    def send() -> None:
        wire.send(can.Message(arbitration_id=frame_id, data=data, is_extended_id=False))
        wire.send(can.Message(arbitration_id=0x210, data=b"\x00", is_extended_id=False))

    timer = threading.Timer(0.1, send)
    try:
        timer.start()
        result = check_can("virtual", channel, listen_s=0.4)
    finally:
        timer.join()
        wire.shutdown()
    assert result.ok and result.state == "ACTIVE"
    assert result.frames == {"BRIDGE_HEARTBEAT": 1} and result.malformed == 1
    assert result.lines() == [
        f"CAN virtual channel '{channel}': open (Virtual bus channel {channel}, bus state ACTIVE)",
        "  1 frames in 0.4 s: BRIDGE_HEARTBEAT 1",
        "  1 malformed frames (last: MIA_STATUS_FAULT (0x210) must have 8 data bytes; got 1)",
    ]


def test_check_can_uses_the_process_s_shared_handle(counting_virtual_bus):
    built = counting_virtual_bus
    channel = f"check-{next(_channels)}"
    bridge_end = open_endpoint("virtual", channel, "bridge")
    try:
        result = check_can("virtual", channel, listen_s=0.0)
        assert not bridge_end.shared.bus._is_shutdown  # the check released only its own use
    finally:
        bridge_end.shutdown()
    assert built == [channel] and result.ok
    assert result.lines()[1] == (
        "  no frames of the message set in 0 s (no bridge or controller is sending yet)"
    )


def test_check_can_with_an_unknown_interface():
    with pytest.raises(
        UnknownNameError, match=re.escape("unknown python-can interface 'nope'; python-can accepts")
    ):
        check_can("nope", "x")
