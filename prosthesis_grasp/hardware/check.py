"""Checks run before anything moves (``prosthesis-grasp bridge check``): the hand on its serial
port and the CAN interface.

:func:`check_hand` pings the hand the way its driver keeps it alive (``@?AreYouPlugged?``, the
firmware answers ``<?``), switches its four reply streams on (positions, speeds, currents,
strain gauges; docs/MIA_HAND.md, "Serial protocol") until one line of each arrives, then off
again, and reports what came back: the firmware's answer and its round trip, the motor
positions, currents and strain gauges. It sends no motion command. The serial protocol offers
no version or status query beyond these replies.

:func:`check_can` opens the CAN interface (through the process's shared handle,
:func:`~prosthesis_grasp.hardware.bus.open_endpoint`, filtered to the DBC's ids), reads the
bus state where the interface reports one, listens for a moment and counts the frames of the
message set that other nodes send. It sends nothing.

Each returns a report with ``ok`` and ``lines()`` (what the CLI prints).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_positive
from prosthesis_grasp.errors import HardwareError, ProtocolError
from prosthesis_grasp.hardware.driver import MiaSerialDriver
from prosthesis_grasp.hardware.serial_protocol import STREAM_CODES
from prosthesis_grasp.hardware.transmission import units_to_rad
from prosthesis_grasp.hardware.transport import PORT_HINT, SerialTransport, Transport

__all__ = ["PORT_HINT", "CanCheck", "HandCheck", "check_can", "check_hand"]

logger = logging.getLogger(__name__)


def _nan3() -> NDArray[np.float64]:
    return np.full(3, np.nan)


@dataclass
class HandCheck:
    """What :func:`check_hand` found.

    Attributes:
        port: the port (or the transport's name).
        plugged: whether the firmware answered the keep-alive.
        ping_s: time from the keep-alive to its answer, s (NaN without one).
        streams: per stream (positions, speeds, currents, analog), whether a line arrived.
        positions: motor positions, motor units (thumb, mrl, index; NaN without a reading).
        speeds, currents: motor speeds (speed units) and currents (0-1024).
        strain: strain gauges, ADC counts, (thumb, mrl, index) x (normal, tangential).
        malformed: reply lines that did not parse; last_error: the last one's fault.
        timeout_s: how long the check waited.
    """

    port: str
    plugged: bool = False
    ping_s: float = float("nan")
    streams: dict[str, bool] = field(default_factory=lambda: dict.fromkeys(STREAM_CODES, False))
    positions: NDArray[np.float64] = field(default_factory=_nan3)
    speeds: NDArray[np.float64] = field(default_factory=_nan3)
    currents: NDArray[np.float64] = field(default_factory=_nan3)
    strain: NDArray[np.float64] = field(default_factory=lambda: np.full((3, 2), np.nan))
    malformed: int = 0
    last_error: str = ""
    timeout_s: float = 0.0

    @property
    def ok(self) -> bool:
        """Whether the hand answered the keep-alive and every stream."""
        return self.plugged and all(self.streams.values())

    def lines(self) -> list[str]:
        """The report, one line per finding."""
        out = []
        if self.plugged:
            out.append(
                f"hand on {self.port}: answers its keep-alive (<? after {self.ping_s * 1e3:.1f} ms)"
            )
        else:
            out.append(
                f"hand on {self.port}: NO answer to the keep-alive within {self.timeout_s:g} s; "
                f"{PORT_HINT}"
            )
        missing = [name for name, seen in self.streams.items() if not seen]
        got = [name for name, seen in self.streams.items() if seen]
        if got:
            out.append(f"  streams answering: {', '.join(got)}")
        if missing:
            out.append(f"  streams silent: {', '.join(missing)}")
        if np.all(np.isfinite(self.positions)):
            rad = units_to_rad(self.positions)
            out.append(
                "  positions (thumb, mrl, index): "
                + ", ".join(f"{u:.0f}" for u in self.positions)
                + " motor units = "
                + ", ".join(f"{round(float(q), 3) + 0.0:.3f}" for q in rad)
                + " rad"
            )
        if np.all(np.isfinite(self.currents)):
            out.append("  currents: " + ", ".join(f"{c:.0f}" for c in self.currents) + " / 1024")
        if np.all(np.isfinite(self.strain)):
            normal = ", ".join(f"{v:.0f}" for v in self.strain[:, 0])
            tangential = ", ".join(f"{v:.0f}" for v in self.strain[:, 1])
            out.append(f"  strain gauges normal {normal}, tangential {tangential} counts")
        if self.malformed:
            out.append(f"  {self.malformed} malformed reply lines (last: {self.last_error})")
        return out


def check_hand(
    port_or_transport: str | Transport,
    *,
    timeout_s: float = 2.0,
    clock: Callable[[], float] = time.monotonic,
    poll_s: float = 0.005,
) -> HandCheck:
    """Ping the hand, read its stream replies and positions; move nothing.

    Args:
        port_or_transport: the hand's serial port (``/dev/ttyUSB0``, a pyserial URL), opened
            and closed here, or an open transport (left open).
        timeout_s: how long to wait for the keep-alive answer and the streams, s.
        clock: monotonic time source, s.
        poll_s: time between reads of the port, s.

    Raises:
        HardwareError: the port does not exist or cannot be opened, or the link failed during
            the check (the message names the port and what to check).
    """
    check_positive("timeout_s", timeout_s, unit="s")
    transport: Transport
    if isinstance(port_or_transport, str):
        transport, owned = SerialTransport(port_or_transport), True
    else:
        transport, owned = port_or_transport, False
    driver = MiaSerialDriver(transport, clock=clock)
    result = HandCheck(port=driver.port, timeout_s=timeout_s)
    try:
        _probe(driver, result, timeout_s, clock, poll_s)
    except HardwareError as exc:
        if driver.link_error is None:
            raise
        raise HardwareError(
            f"serial link to the hand on {driver.port} failed during the check: "
            f"{driver.link_error}; {PORT_HINT}"
        ) from exc
    finally:
        if owned:
            transport.close()
    return result


def _probe(
    driver: MiaSerialDriver,
    result: HandCheck,
    timeout_s: float,
    clock: Callable[[], float],
    poll_s: float,
) -> None:
    start = clock()
    driver.keep_alive(start)  # also sets the driver's keep-alive time: no second ping
    for stream in STREAM_CODES:
        driver.set_stream(stream, True)
    deadline = start + timeout_s
    state = driver.state()
    while True:
        now = clock()
        driver.service(now)
        if driver.link_error is not None:
            raise HardwareError(f"the link failed: {driver.link_error}")
        state = driver.state()
        if state.connected and not result.plugged:
            result.plugged = True
            result.ping_s = now - start
        result.streams.update(
            positions=bool(np.all(np.isfinite(state.positions))),
            speeds=bool(np.all(np.isfinite(state.speeds))),
            currents=bool(np.all(np.isfinite(state.currents))),
            analog=bool(np.all(np.isfinite(state.strain))),
        )
        if result.ok or now >= deadline:
            break
        time.sleep(poll_s)
    try:
        for stream in STREAM_CODES:
            driver.set_stream(stream, False)
    except HardwareError as exc:
        logger.warning("could not switch the hand's streams off after the check: %s", exc)
    result.positions = state.positions.copy()
    result.speeds = state.speeds.copy()
    result.currents = state.currents.copy()
    result.strain = state.strain.copy()
    result.malformed = driver.stats.malformed
    result.last_error = driver.stats.last_error


@dataclass
class CanCheck:
    """What :func:`check_can` found.

    Attributes:
        interface, channel: what was opened.
        channel_info: python-can's description of the channel.
        state: the bus state (``ACTIVE``, ``PASSIVE``, ``ERROR``) where the interface reports
            one, else ``""``.
        listened_s: how long the check listened, s.
        frames: frames of the message set received from other nodes, by message name.
        malformed: received frames that did not decode; last_error: the last one's fault.
    """

    interface: str
    channel: str | None
    channel_info: str = ""
    state: str = ""
    listened_s: float = 0.0
    frames: dict[str, int] = field(default_factory=dict)
    malformed: int = 0
    last_error: str = ""

    @property
    def ok(self) -> bool:
        """Whether the interface opened and the bus is not in its error state."""
        return self.state != "ERROR"

    def lines(self) -> list[str]:
        """The report, one line per finding."""
        state = f", bus state {self.state}" if self.state else ""
        out = [f"CAN {self.interface} channel {self.channel!r}: open ({self.channel_info}{state})"]
        if self.state == "ERROR":
            out.append(
                "  the controller is bus-off or in its error state: check the cable, the 120 ohm "
                "termination at both ends and that every node uses the same bitrate"
            )
        total = sum(self.frames.values())
        if total:
            seen = ", ".join(f"{name} {n}" for name, n in sorted(self.frames.items()))
            out.append(f"  {total} frames in {self.listened_s:g} s: {seen}")
        else:
            out.append(
                f"  no frames of the message set in {self.listened_s:g} s (no bridge or "
                f"controller is sending yet)"
            )
        if self.malformed:
            out.append(f"  {self.malformed} malformed frames (last: {self.last_error})")
        return out


def check_can(interface: str, channel: str | None, *, listen_s: float = 0.3) -> CanCheck:
    """Open the CAN interface, read its state, listen ``listen_s`` seconds; send nothing.

    Raises:
        UnknownNameError: python-can has no such interface.
        HardwareError: the channel cannot be opened (the message says how to check).
    """
    import can

    from prosthesis_grasp.hardware.bus import open_endpoint
    from prosthesis_grasp.hardware.can_bridge import decode_frame

    check_positive("listen_s", listen_s, unit="s", allow_zero=True)
    endpoint = open_endpoint(interface, channel, "check")
    result = CanCheck(interface, channel, channel_info=endpoint.shared.channel_info)
    try:
        try:
            result.state = str(endpoint.shared.bus.state.name)
        except (NotImplementedError, AttributeError, can.CanError):
            result.state = ""
        start = time.monotonic()
        deadline = start + listen_s
        while (left := deadline - time.monotonic()) > 0.0:
            try:
                message = endpoint.recv(timeout=left)
            except (can.CanError, OSError) as exc:
                raise HardwareError(
                    f"CAN channel {channel!r} of interface {interface!r} failed while "
                    f"listening: {exc}; check the adapter, the cable and the bitrate"
                ) from exc
            if message is None:
                break
            try:
                name, _ = decode_frame(message.arbitration_id, bytes(message.data))
            except ProtocolError as exc:
                result.malformed += 1
                result.last_error = str(exc)
                continue
            result.frames[name] = result.frames.get(name, 0) + 1
        result.listened_s = listen_s
    finally:
        endpoint.shutdown()
    return result
