"""The Mia hand driver over any byte transport: commands out, replies parsed, keep-alive.

Every 500 ms the driver sends ``@?AreYouPlugged?`` and re-sends the switches of the streams it
has turned on (Prensilia's driver does the same so that streams survive a hand restart,
``mia_hand_driver/src/cpp_driver.cpp`` checkConnection). The hand counts as connected while a
``<?`` answer came within ``connection_timeout_s``.

A link failure (the port unplugged: a write or read raises ``OSError``, which pyserial's
``SerialException`` is) is latched in :attr:`MiaSerialDriver.link_error` and logged once; the
hand then counts as disconnected, :meth:`~MiaSerialDriver.service` keeps running without
touching the port, and every later command raises :class:`HardwareError` saying that it was not
sent. A safety layer in front (:class:`~prosthesis_grasp.hardware.safety.SafeHand`) turns it
into its ``SERIAL_ERROR`` latch.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from prosthesis_grasp._checks import check_positive
from prosthesis_grasp.errors import ConfigError, HardwareError, ProtocolError
from prosthesis_grasp.hardware.interface import (
    BackgroundService,
    HandInterface,
    HandState,
    ServiceThread,
)
from prosthesis_grasp.hardware.serial_protocol import (
    REPLY_TERMINATOR,
    AnalogReply,
    Command,
    CurrentReply,
    ForceCommand,
    GraspCommand,
    KeepAliveCommand,
    LineFramer,
    PluggedReply,
    PositionCommand,
    PositionReply,
    Reply,
    SpeedCommand,
    SpeedReply,
    StreamCommand,
    encode_command,
    parse_reply,
)
from prosthesis_grasp.hardware.transport import Transport

__all__ = ["DriverConfig", "DriverStats", "MiaSerialDriver"]

logger = logging.getLogger(__name__)

#: Keep-alive period, s (docs/MIA_HAND.md; cpp_driver.cpp checkConnection sleeps 500 ms).
KEEPALIVE_PERIOD_S = 0.5


@dataclass(frozen=True)
class DriverConfig:
    """Driver timing.

    Attributes:
        keepalive_period_s: time between keep-alives, s (500 ms on the Mia hand).
        connection_timeout_s: the hand is disconnected when no keep-alive answer came for this
            long, s (three keep-alive periods by default).
    """

    keepalive_period_s: float = KEEPALIVE_PERIOD_S
    connection_timeout_s: float = 3 * KEEPALIVE_PERIOD_S

    def __post_init__(self) -> None:
        check_positive("keepalive_period_s", self.keepalive_period_s, unit="s")
        check_positive("connection_timeout_s", self.connection_timeout_s, unit="s")
        if self.connection_timeout_s < self.keepalive_period_s:
            raise ConfigError(
                f"connection_timeout_s must be >= keepalive_period_s "
                f"({self.keepalive_period_s} s); got {self.connection_timeout_s} s"
            )


@dataclass
class DriverStats:
    """Counters of what the driver saw: lines parsed, malformed lines (with the last error),
    overlong lines dropped, commands and keep-alives sent, commands not sent (link down)."""

    replies: int = 0
    malformed: int = 0
    overflows: int = 0
    commands_sent: int = 0
    keepalives_sent: int = 0
    unsent: int = 0
    last_error: str = ""


class MiaSerialDriver(BackgroundService, HandInterface):
    """Drive a Mia hand over a byte transport (a serial port, a pty, a loop).

    Args:
        transport: the byte link (:class:`~prosthesis_grasp.hardware.transport.SerialTransport`).
        config: timing.
        clock: monotonic time source, s (injectable for tests).
    """

    def __init__(
        self,
        transport: Transport,
        config: DriverConfig | None = None,
        *,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self._transport = transport
        self.config = config or DriverConfig()
        self._clock = clock
        self._framer = LineFramer(REPLY_TERMINATOR)
        self._state = HandState()
        self._lock = threading.Lock()
        self._streams: dict[str, bool] = {}
        self._last_keepalive = -np.inf
        self._last_plugged = -np.inf
        self._link_error: str | None = None
        self.port = str(getattr(transport, "port", type(transport).__name__))
        self.stats = DriverStats()

    @property
    def link_error(self) -> str | None:
        """Why the serial link failed (the first failure, latched), or ``None`` while it works."""
        return self._link_error

    def _link_failed(self, exc: OSError) -> None:
        if self._link_error is None:
            self._link_error = str(exc)
            logger.error(
                "serial link to the hand on %s failed: %s; nothing more is sent or read (check "
                "the cable and the hand's power, then open the port again)",
                self.port,
                exc,
            )
        with self._lock:
            self._state = replace(self._state, connected=False)

    # ------------------------------------------------------------------ commands

    def send(self, command: Command) -> None:
        """Encode and send one command.

        Raises:
            HardwareError: the link failed now or before (the command was not sent).
        """
        data = encode_command(command)
        if self._link_error is not None:
            self.stats.unsent += 1
            raise HardwareError(
                f"serial link to the hand on {self.port} is down ({self._link_error}); "
                f"{data.decode('ascii', 'replace').strip()!r} not sent"
            )
        try:
            self._transport.write(data)
        except OSError as exc:
            self.stats.unsent += 1
            self._link_failed(exc)
            raise
        self.stats.commands_sent += 1

    def set_motor_position(self, motor: str, position: int) -> None:
        """Command one motor to a position, motor units."""
        self.send(PositionCommand(motor, position))

    def set_motor_speed(self, motor: str, speed: int) -> None:
        """Command one motor to a signed speed, speed units."""
        self.send(SpeedCommand(motor, speed))

    def set_finger_force(self, motor: str, force: int) -> None:
        """Set one finger's force reference, 0-99."""
        self.send(ForceCommand(motor, force))

    def grasp(self, grasp: str, action: str = "close", percent: int = 100) -> None:
        """Run a preset grasp."""
        self.send(GraspCommand(grasp, action, percent))

    def set_stream(self, stream: str, on: bool) -> None:
        """Switch a stream; switched-on streams are re-sent with every keep-alive."""
        command = StreamCommand(stream, on)
        self.send(command)
        self._streams[stream] = on

    def keep_alive(self, now: float | None = None) -> None:
        """Send the keep-alive and re-send the active stream switches now."""
        now = self._clock() if now is None else now
        self.send(KeepAliveCommand())
        self.stats.keepalives_sent += 1
        for stream, on in self._streams.items():
            if on:
                self.send(StreamCommand(stream, True))
        self._last_keepalive = now

    # ------------------------------------------------------------------ replies

    def service(self, now: float | None = None) -> None:
        """Send the keep-alive when due, then read and parse every complete reply line; once
        the link has failed, do nothing (:attr:`link_error`)."""
        now = self._clock() if now is None else now
        if self._link_error is not None:
            return
        try:
            if now - self._last_keepalive >= self.config.keepalive_period_s:
                self.keep_alive(now)
            data = self._transport.read_available()
        except OSError as exc:
            self._link_failed(exc)
            return
        lines = self._framer.feed(data) if data else []
        self.stats.overflows = self._framer.overflows
        for line in lines:
            try:
                reply = parse_reply(line)
            except ProtocolError as exc:
                self.stats.malformed += 1
                self.stats.last_error = str(exc)
                continue
            self.stats.replies += 1
            self._apply(reply, now)
        connected = now - self._last_plugged <= self.config.connection_timeout_s
        if connected != self._state.connected:
            with self._lock:
                self._state = replace(self._state, connected=connected)

    def _apply(self, reply: Reply, now: float) -> None:
        with self._lock:
            s = self._state
            if isinstance(reply, PluggedReply):
                self._last_plugged = now
                self._state = replace(s, connected=True)
            elif isinstance(reply, PositionReply):
                self._state = replace(s, positions=np.array(reply.values(), float), time=now)
            elif isinstance(reply, SpeedReply):
                self._state = replace(s, speeds=np.array(reply.values(), float), time=now)
            elif isinstance(reply, CurrentReply):
                self._state = replace(s, currents=np.array(reply.values(), float), time=now)
            elif isinstance(reply, AnalogReply):
                strain = np.array(reply.normal_tangential(), float)
                self._state = replace(s, strain=strain, time=now)

    def state(self) -> HandState:
        """Return the latest readings."""
        with self._lock:
            return self._state

    # ------------------------------------------------------------------ lifetime

    def start(self, period_s: float = 0.002) -> MiaSerialDriver:
        """Service the driver in a background thread every ``period_s`` s; return self."""
        if self._thread is None:
            self._thread = ServiceThread(self.service, period_s, name="mia-driver").start()
        return self

    def close(self) -> None:
        """Stop the thread and close the transport."""
        self.stop()
        self._transport.close()
