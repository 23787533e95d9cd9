"""The safety layer in front of any hand endpoint: clamping, slew limits, a watchdog, heartbeat
loss, link faults, and latched stop and cancel that always win.

:class:`SafeHand` wraps a :class:`~prosthesis_grasp.hardware.interface.HandInterface`. Position
targets are clamped to the motor limits and reached through a ramp no faster than the slew
limit, advanced in :meth:`SafeHand.service`. With no valid command for ``watchdog_timeout_s``
while streaming targets (or no heartbeat for ``heartbeat_timeout_s``) the hand holds or opens
and a fault is latched; a preset grasp, which the firmware completes by itself, disarms the
command watchdog until the next streamed target.
``stop`` (hold: every motor's speed set to 0, as Prensilia's driver pauses,
``mia_hand_driver/src/cpp_driver.cpp`` pause) and ``cancel`` (open) latch until :meth:`reset`;
while latched every motion command is refused and counted.

Link faults latch too: the CAN bridge reports a failed bus send or receive with
:meth:`SafeHand.trip` (``BUS_ERROR``); a hand endpoint whose link failed (a command or read on
the serial port raised ``OSError``, or the endpoint's :attr:`~HandInterface.link_error` is set)
trips ``SERIAL_ERROR``. Every trip logs its reason, keeps the first one in
:attr:`SafeHand.fault_reason` and sends the hand to its safe state (``SafetyConfig.safe_state``:
hold or open) through the link that still works; with the serial link gone nothing reaches the
hand, and the log says so.
"""

from __future__ import annotations

import enum
import logging
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import as_array, check_choice, check_positive
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hardware.interface import HandInterface, HandState
from prosthesis_grasp.hardware.presets import open_pose_units
from prosthesis_grasp.hardware.transmission import (
    MAX_SPEED_UNITS,
    MOTOR_NAMES,
    POSITION_LIMITS_UNITS,
    UNITS_PER_S_PER_SPEED,
    motor_index,
)

__all__ = ["LATCHES", "SAFE_STATES", "Fault", "SafeHand", "SafetyConfig", "SafetyStats"]

logger = logging.getLogger(__name__)

#: What a tripped fault does to the hand: ``hold`` (every motor's speed 0) or ``open``.
SAFE_STATES: tuple[str, ...] = ("hold", "open")


class Fault(enum.IntFlag):
    """Fault and latch bits, as sent in the CAN status frame (``mia_can.dbc``, ``FAULTS``)."""

    NONE = 0
    WATCHDOG = 1
    HEARTBEAT_LOST = 2
    HAND_LOST = 4
    STOPPED = 8
    CANCELLED = 16
    CLAMPED = 32
    MALFORMED = 64
    BUS_ERROR = 128
    SERIAL_ERROR = 256


#: The bits that refuse motion until a reset.
LATCHES = (
    Fault.WATCHDOG
    | Fault.HEARTBEAT_LOST
    | Fault.STOPPED
    | Fault.CANCELLED
    | Fault.BUS_ERROR
    | Fault.SERIAL_ERROR
)


def _default_limits() -> tuple[tuple[float, float], ...]:
    return tuple((float(lo), float(hi)) for lo, hi in POSITION_LIMITS_UNITS)


def _default_slew() -> tuple[float, ...]:
    # Full motor speed at speed 90, motor units/s (transmission.UNITS_PER_S_PER_SPEED).
    return tuple(float(v) for v in UNITS_PER_S_PER_SPEED * MAX_SPEED_UNITS)


@dataclass(frozen=True)
class SafetyConfig:
    """Safety limits.

    Attributes:
        position_limits_units: (low, high) per motor, motor units (thumb, mrl, index); must lie
            inside the command ranges.
        max_slew_units_per_s: fastest target change per motor, motor units/s (default: the
            motors' full speed, 517 / 840 / 679 units/s).
        max_speed_units: largest speed command, speed units (<= 90).
        watchdog_timeout_s: no valid command for this long trips the watchdog, s (default 0.2 s:
            ten missed 50 Hz command periods).
        safe_state: what every tripped fault (watchdog, heartbeat loss, bus or serial error)
            does to the hand: ``hold`` (stop where it is) or ``open``.
        heartbeat_timeout_s: no heartbeat for this long is a heartbeat loss, s; ``None`` turns
            heartbeat supervision off (direct Python use).
    """

    position_limits_units: tuple[tuple[float, float], ...] = field(default_factory=_default_limits)
    max_slew_units_per_s: tuple[float, ...] = field(default_factory=_default_slew)
    max_speed_units: int = MAX_SPEED_UNITS
    watchdog_timeout_s: float = 0.2
    safe_state: str = "hold"
    heartbeat_timeout_s: float | None = None

    def __post_init__(self) -> None:
        limits = as_array("position_limits_units", self.position_limits_units, (3, 2))
        if np.any(limits[:, 0] > limits[:, 1]) or np.any(
            (limits < POSITION_LIMITS_UNITS[:, :1]) | (limits > POSITION_LIMITS_UNITS[:, 1:])
        ):
            raise ConfigError(
                f"position_limits_units must be ordered (low, high) inside the command ranges "
                f"{POSITION_LIMITS_UNITS.tolist()}; got {limits.tolist()}"
            )
        slew = as_array("max_slew_units_per_s", self.max_slew_units_per_s, (3,))
        if np.any(slew <= 0):
            raise ConfigError(f"max_slew_units_per_s must be positive; got {slew.tolist()}")
        if not 0 <= self.max_speed_units <= MAX_SPEED_UNITS:
            raise ConfigError(
                f"max_speed_units must lie in [0, {MAX_SPEED_UNITS}]; got {self.max_speed_units}"
            )
        check_positive("watchdog_timeout_s", self.watchdog_timeout_s, unit="s")
        check_choice("safe state", self.safe_state, SAFE_STATES)
        if self.heartbeat_timeout_s is not None:
            check_positive("heartbeat_timeout_s", self.heartbeat_timeout_s, unit="s")


@dataclass
class SafetyStats:
    """Counters: clamped values, refused commands (with the last reason), watchdog, heartbeat,
    bus and serial trips, and hand commands the failed link could not carry."""

    clamped: int = 0
    rejected: int = 0
    watchdog_trips: int = 0
    heartbeat_trips: int = 0
    bus_trips: int = 0
    serial_trips: int = 0
    unsent: int = 0
    last_rejection: str = ""


class SafeHand(HandInterface):
    """A hand endpoint behind the safety layer.

    Args:
        hand: the endpoint to protect (serial driver, simulated hand).
        config: the limits.
        clock: monotonic time source, s (injectable, so that watchdog tests are exact).
    """

    def __init__(
        self,
        hand: HandInterface,
        config: SafetyConfig | None = None,
        *,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.hand = hand
        self.config = config or SafetyConfig()
        self._clock = clock
        self._limits = np.array(self.config.position_limits_units, float)
        self._slew = np.array(self.config.max_slew_units_per_s, float)
        # Read here, not on the first motion command: the first read loads both Mia hand specs
        # (about 20 ms), which would land in the bridge thread's first cycle after a reset.
        self._open_pose = open_pose_units()
        self._desired = np.full(3, np.nan)  # ramp goal per motor (NaN: not in position mode)
        self._ramp = np.full(3, np.nan)  # current ramp value, motor units
        self._sent = np.full(3, np.nan)  # last integer target sent
        self._speed_mode = np.zeros(3, bool)
        self._speeds = np.zeros(3)
        self._faults = Fault.NONE
        self._seen = Fault.NONE
        self._was_connected = False
        #: Why the first latched fault since the last reset tripped ("" if none).
        self.fault_reason = ""
        #: The first reason of each fault that tripped since this hand was built.
        self.reasons: dict[Fault, str] = {}
        self._last_command: float | None = None
        self._last_heartbeat: float | None = None
        self._rearm_heartbeat = False
        self._last_service: float | None = None
        self.stats = SafetyStats()

    # ------------------------------------------------------------------ status

    @property
    def faults(self) -> Fault:
        """The fault and latch bits now set."""
        return self._faults

    @property
    def faults_seen(self) -> Fault:
        """Every fault bit set since this hand was built, reset or not (what a run's outcome is
        judged on); ``HAND_LOST`` counts only once the hand had answered."""
        return self._seen

    @property
    def latched(self) -> bool:
        """Whether motion commands are refused (stopped, cancelled, watchdog, heartbeat, bus or
        serial error)."""
        return bool(self._faults & LATCHES)

    def state(self) -> HandState:
        """The protected hand's readings."""
        return self.hand.state()

    @property
    def link_error(self) -> str | None:
        """The protected hand's link failure, if any."""
        return self.hand.link_error

    def note_malformed(self) -> None:
        """Record that a malformed frame or line reached this hand's controller."""
        self._set(Fault.MALFORMED)

    def _set(self, bits: Fault) -> None:
        self._faults |= bits
        self._seen |= bits

    def trip(self, fault: Fault, reason: str) -> None:
        """Latch a fault, log its reason and send the hand to its safe state.

        A fault already latched is not tripped again. The first reason since the last reset is
        kept in :attr:`fault_reason`.

        Args:
            fault: one latching bit (``WATCHDOG``, ``HEARTBEAT_LOST``, ``BUS_ERROR``,
                ``SERIAL_ERROR``).
            reason: what happened, for the log and :attr:`fault_reason`.
        """
        if self._faults & fault:
            return
        first = not self.latched
        self._set(fault)
        counter = {
            Fault.WATCHDOG: "watchdog_trips",
            Fault.HEARTBEAT_LOST: "heartbeat_trips",
            Fault.BUS_ERROR: "bus_trips",
            Fault.SERIAL_ERROR: "serial_trips",
        }.get(fault)
        if counter is not None:
            setattr(self.stats, counter, getattr(self.stats, counter) + 1)
        if first:
            self.fault_reason = reason
        self.reasons.setdefault(fault, reason)
        state = self.config.safe_state
        if self.hand.link_error is not None or fault == Fault.SERIAL_ERROR:
            logger.error(
                "%s fault: %s; safe state %r not sent: the hand's link is down (%s), nothing "
                "reaches the hand, which keeps its last command",
                fault.name,
                reason,
                state,
                self.hand.link_error or reason,
            )
            self._idle()
            return
        logger.error(
            "%s fault: %s; the hand goes to its safe state (%s)", fault.name, reason, state
        )
        if state == "open":
            self._open()
        else:
            self._hold()

    # ------------------------------------------------------------------ latches

    def stop(self) -> None:
        """Hold every motor where it is (speed 0) and refuse motion until :meth:`reset`."""
        self._set(Fault.STOPPED)
        self._hold()

    def cancel(self) -> None:
        """Open the hand (ramped) and refuse motion until :meth:`reset`."""
        self._set(Fault.CANCELLED)
        self._open()

    def reset(self, now: float | None = None) -> None:
        """Clear the latches and faults; the watchdog is re-armed by the next command and the
        heartbeat supervision by the next heartbeat or motion command, whichever comes first (a
        controller that resets and then pauses, say for a garbage collection, trips nothing
        while nothing moves). A link that is still down trips again at the next
        :meth:`service` (serial) or bus operation."""
        del now  # the re-arming times are the next command's and heartbeat's
        self._faults = Fault.NONE
        self.fault_reason = ""
        self._last_command = None
        self._last_heartbeat = None
        self._rearm_heartbeat = True

    def heartbeat(self, now: float | None = None) -> None:
        """Record a heartbeat from the controller (arms heartbeat supervision)."""
        self._last_heartbeat = self._clock() if now is None else now

    def _idle(self) -> None:
        """Stop every ramp and speed command here (nothing more is sent to the hand)."""
        self._desired[:] = np.nan
        self._ramp[:] = np.nan
        self._speed_mode[:] = True
        self._speeds[:] = 0.0

    def _hold(self) -> None:
        self._idle()
        for name in MOTOR_NAMES:
            self._to_hand(f"{name} speed 0", self.hand.set_motor_speed, name, 0)

    def _to_hand(self, what: str, call: Callable[..., None], *args: object) -> bool:
        """Pass one command to the hand; a link failure (``OSError``) trips ``SERIAL_ERROR``.
        Return whether the command was sent."""
        if self._faults & Fault.SERIAL_ERROR:
            self.stats.unsent += 1
            logger.debug("%s not sent: the hand's link is down", what)
            return False
        try:
            call(*args)
        except OSError as exc:
            self.stats.unsent += 1
            self.trip(Fault.SERIAL_ERROR, f"sending {what} to the hand failed: {exc}")
            return False
        return True

    def _open(self) -> None:
        self._start_ramps()
        self._desired[:] = self._open_pose
        self._speed_mode[:] = False

    # ------------------------------------------------------------------ commands

    def _accept(self, what: str, now: float) -> bool:
        if self.latched:
            self.stats.rejected += 1
            self.stats.last_rejection = f"{what} refused: latched faults {self._faults!r}"
            return False
        self._last_command = now
        if self._rearm_heartbeat and self._last_heartbeat is None:
            # After a reset the first motion command re-arms the heartbeat supervision.
            self._last_heartbeat = now
        self._rearm_heartbeat = False
        return True

    def _start_ramps(self) -> None:
        """Start each idle ramp at the measured position (the open pose if none yet)."""
        measured = self.hand.state().positions
        start = np.where(np.isfinite(measured), measured, self._open_pose)
        self._ramp = np.where(np.isfinite(self._ramp), self._ramp, start)

    def set_motor_position(self, motor: str, position: int) -> None:
        """Set a motor's position goal (clamped); the ramp reaches it at the slew limit."""
        i = motor_index(motor)
        now = self._clock()
        if not self._accept(f"{motor} position {position}", now):
            return
        value = float(position)
        clamped = float(np.clip(value, *self._limits[i]))
        if clamped != value:
            self.stats.clamped += 1
            self._set(Fault.CLAMPED)
        self._start_ramps()
        self._desired[i] = clamped
        self._speed_mode[i] = False

    def set_motor_speed(self, motor: str, speed: int) -> None:
        """Run a motor at a speed (clamped to ``max_speed_units``; zeroed at a limit)."""
        i = motor_index(motor)
        now = self._clock()
        if not self._accept(f"{motor} speed {speed}", now):
            return
        limit = self.config.max_speed_units
        clamped = int(np.clip(speed, -limit, limit))
        if clamped != speed:
            self.stats.clamped += 1
            self._set(Fault.CLAMPED)
        self._desired[i] = np.nan
        self._ramp[i] = np.nan
        self._sent[i] = np.nan
        self._speed_mode[i] = True
        self._speeds[i] = clamped
        limited = self._limited_speed(i, clamped)
        self._to_hand(f"{motor} speed {limited}", self.hand.set_motor_speed, motor, limited)

    def _limited_speed(self, i: int, speed: float) -> int:
        position = self.hand.state().positions[i]
        low, high = self._limits[i]
        if np.isfinite(position) and (
            (speed > 0 and position >= high) or (speed < 0 and position <= low)
        ):
            return 0
        return int(speed)

    def set_finger_force(self, motor: str, force: int) -> None:
        """Forward a force reference (0-99)."""
        if self._accept(f"{motor} force {force}", self._clock()):
            self._to_hand(f"{motor} force {force}", self.hand.set_finger_force, motor, force)

    def grasp(self, grasp: str, action: str = "close", percent: int = 100) -> None:
        """Forward a preset grasp to the hand's firmware (its presets stay inside the limits).

        A preset is one command that the firmware carries out to the end on its own, not a
        stream of set-points, so it disarms the command watchdog (the next streamed target arms
        it again); heartbeat supervision still guards the controller. Were the watchdog left
        armed, it would hold the hand ``watchdog_timeout_s`` after the command, before the
        slowest motor (the thumb, 0.5 s for a full closure) gets there.
        """
        if self._accept(f"grasp {grasp} {action}", self._clock()):
            self._last_command = None
            self._desired[:] = np.nan
            self._ramp[:] = np.nan
            self._sent[:] = np.nan
            self._speed_mode[:] = False
            self._speeds[:] = 0.0
            self._to_hand(f"grasp {grasp} {action}", self.hand.grasp, grasp, action, percent)

    def set_stream(self, stream: str, on: bool) -> None:
        """Forward a stream switch (allowed while latched)."""
        self._to_hand(f"{stream} stream {int(on)}", self.hand.set_stream, stream, on)

    # ------------------------------------------------------------------ periodic

    def service(self, now: float | None = None) -> None:
        """Service the hand, supervise the watchdog and heartbeat, advance the ramps."""
        now = self._clock() if now is None else now
        try:
            self.hand.service(now)
        except OSError as exc:
            self.trip(Fault.SERIAL_ERROR, f"servicing the hand failed: {exc}")
        self._supervise(now)
        dt = 0.0 if self._last_service is None else max(0.0, now - self._last_service)
        self._last_service = now
        self._advance_ramps(dt)
        self._guard_speeds()

    def _supervise(self, now: float) -> None:
        cfg = self.config
        if not self.hand.state().connected:
            self._faults |= Fault.HAND_LOST
            if self._was_connected:
                self._seen |= Fault.HAND_LOST
        else:
            self._faults &= ~Fault.HAND_LOST
            self._was_connected = True
        link_error = self.hand.link_error
        if link_error is not None and not self._faults & Fault.SERIAL_ERROR:
            self.trip(Fault.SERIAL_ERROR, f"the hand's link failed: {link_error}")
        if self.latched:
            return
        if self._last_command is not None and now - self._last_command > cfg.watchdog_timeout_s:
            self.trip(
                Fault.WATCHDOG,
                f"no valid command for {now - self._last_command:.3g} s "
                f"(watchdog {cfg.watchdog_timeout_s:g} s)",
            )
        elif (
            cfg.heartbeat_timeout_s is not None
            and self._last_heartbeat is not None
            and now - self._last_heartbeat > cfg.heartbeat_timeout_s
        ):
            self.trip(
                Fault.HEARTBEAT_LOST,
                f"no controller heartbeat for {now - self._last_heartbeat:.3g} s "
                f"(timeout {cfg.heartbeat_timeout_s:g} s)",
            )

    def _advance_ramps(self, dt: float) -> None:
        active = np.isfinite(self._desired) & ~self._speed_mode
        if not np.any(active):
            return
        step = self._slew * dt
        delta = np.clip(self._desired - self._ramp, -step, step)
        self._ramp = np.where(active, self._ramp + delta, self._ramp)
        target = np.clip(np.rint(self._ramp), self._limits[:, 0], self._limits[:, 1])
        for i in np.flatnonzero(active & (target != self._sent)):
            name, value = MOTOR_NAMES[i], int(target[i])
            if self._to_hand(f"{name} position {value}", self.hand.set_motor_position, name, value):
                self._sent[i] = target[i]

    def _guard_speeds(self) -> None:
        for i in np.flatnonzero(self._speed_mode & (self._speeds != 0)):
            if self._limited_speed(int(i), self._speeds[i]) == 0:
                self._speeds[i] = 0.0
                name = MOTOR_NAMES[i]
                self._to_hand(f"{name} speed 0", self.hand.set_motor_speed, name, 0)

    def ramp_targets(self) -> NDArray[np.float64]:
        """The position targets now being sent, motor units (NaN for motors not ramping)."""
        return np.where(np.isfinite(self._desired), self._sent, np.nan)

    def close(self) -> None:
        """Close the protected hand."""
        self.hand.close()
