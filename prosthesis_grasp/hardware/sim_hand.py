"""A simulated Mia hand: the :class:`HandPlant` protocol, a first-order motor plant, the serial
"firmware" that serves a plant over a transport (a pty), and an in-process hand endpoint.

A plant works in the firmware's units (motor units, speed units); the MuJoCo-backed plant
implements the same :class:`HandPlant` methods on the hand model. Motor names are ``thumb``,
``mrl``, ``index``; the index motor is signed (index joint -1.4 .. 1.4 rad).
"""

from __future__ import annotations

import collections
import threading
import time
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array, check_positive, check_range
from prosthesis_grasp.errors import ConfigError, ProtocolError
from prosthesis_grasp.hardware.interface import (
    BackgroundService,
    HandInterface,
    HandState,
    ServiceThread,
)
from prosthesis_grasp.hardware.presets import open_pose_units, preset_targets
from prosthesis_grasp.hardware.serial_protocol import (
    STREAM_CODES,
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
    SpeedCommand,
    SpeedReply,
    StreamCommand,
    encode_reply,
    parse_command,
)
from prosthesis_grasp.hardware.transmission import (
    JOINT_LIMITS_RAD,
    MAX_SPEED_UNITS,
    MOTOR_NAMES,
    POSITION_LIMITS_UNITS,
    UNITS_PER_S_PER_SPEED,
    motor_index,
    rad_to_units,
    units_to_rad,
)
from prosthesis_grasp.hardware.transport import Transport

__all__ = [
    "FirstOrderPlant",
    "HandPlant",
    "PlantConfig",
    "PlantHand",
    "SimulatedMiaFirmware",
    "preset_targets",
]


class HandPlant(ABC):
    """The physics behind a simulated Mia hand, in firmware units.

    Implement the abstract methods; the radian and vector helpers come with the base class.
    """

    motor_names: tuple[str, str, str] = MOTOR_NAMES

    @abstractmethod
    def reset(self) -> None:
        """Return to the open pose at rest."""

    @abstractmethod
    def set_position_target(self, motor: str, position: float, speed: float = 90.0) -> None:
        """Drive ``motor`` to ``position`` (motor units) at up to ``speed`` (speed units)."""

    @abstractmethod
    def set_velocity_target(self, motor: str, speed: float) -> None:
        """Run ``motor`` at a signed ``speed`` (speed units, |speed| <= 90)."""

    @abstractmethod
    def set_force_limit(self, motor: str, fraction: float) -> None:
        """Limit the finger's force to ``fraction`` (0..1) of its maximum."""

    @abstractmethod
    def step(self, dt: float) -> None:
        """Advance the plant by ``dt`` seconds."""

    @abstractmethod
    def positions(self) -> NDArray[np.float64]:
        """Motor positions, motor units, (thumb, mrl, index)."""

    @abstractmethod
    def speeds(self) -> NDArray[np.float64]:
        """Motor speeds, speed units."""

    @abstractmethod
    def currents(self) -> NDArray[np.float64]:
        """Motor currents, firmware units 0-1024."""

    @abstractmethod
    def strain_gauges(self) -> NDArray[np.float64]:
        """Raw strain gauges, ADC counts, shape (3, 2): (thumb, mrl, index) x (normal,
        tangential)."""

    def set_position_targets(self, units: ArrayLike, speed: float = 90.0) -> None:
        """Drive all motors to ``units`` (motor units, thumb, mrl, index)."""
        target = as_array("plant position targets", units, (3,))
        for name, value in zip(MOTOR_NAMES, target, strict=True):
            self.set_position_target(name, float(value), speed)

    def set_position_targets_rad(self, rad: ArrayLike, speed: float = 90.0) -> None:
        """Drive all joints to ``rad`` (rad, clamped to the joint ranges)."""
        q = np.clip(as_array("plant joint targets", rad, (3,)), *JOINT_LIMITS_RAD.T)
        self.set_position_targets(rad_to_units(q), speed)

    def positions_rad(self) -> NDArray[np.float64]:
        """Joint angles, rad."""
        return units_to_rad(self.positions())


@dataclass(frozen=True)
class PlantConfig:
    """Parameters of :class:`FirstOrderPlant`.

    Attributes:
        time_constant_s: first-order lag of each motor's speed behind its reference, s. The
            simulator's own value; 20 ms keeps full closures within 10 % of the speed-limited
            times (0.3 s MRL, 0.5 s thumb at speed 90, docs/MIA_HAND.md).
        position_gain: position loop gain, 1/s (speed reference = gain * position error,
            saturated at the commanded speed).
        contact_units: for each motor, the |position| (motor units) at which the finger meets
            the object, or None for no object in its way.
        max_force_n: largest finger force, N (seed 004 Table 4.1: grasp force 70 N).
        stiffness_n_per_unit: contact force per motor unit of position error past contact, N;
            the simulator's own value (70 N reached 50 units past contact).
        strain_counts_per_n: strain gauge counts per newton of normal force (simulator's own).
        tangential_ratio: tangential over normal strain reading (simulator's own).
        idle_current: current reading of a free, still motor, firmware units.
        stall_current: current added at the maximum force, firmware units (0-1024 scale).
        max_substep_s: longest integration sub-step, s.
    """

    time_constant_s: float = 0.02
    position_gain: float = 40.0
    contact_units: tuple[float | None, float | None, float | None] = (None, None, None)
    max_force_n: float = 70.0
    stiffness_n_per_unit: float = 1.4
    strain_counts_per_n: float = 50.0
    tangential_ratio: float = 0.1
    idle_current: float = 20.0
    stall_current: float = 900.0
    max_substep_s: float = 0.001

    def __post_init__(self) -> None:
        check_positive("time_constant_s", self.time_constant_s, unit="s")
        check_positive("position_gain", self.position_gain, unit="1/s")
        check_positive("max_force_n", self.max_force_n, unit="N")
        check_positive("stiffness_n_per_unit", self.stiffness_n_per_unit, unit="N")
        check_positive("strain_counts_per_n", self.strain_counts_per_n)
        check_range("tangential_ratio", self.tangential_ratio, 0.0, 1.0)
        check_range("idle_current", self.idle_current, 0.0, 1024.0)
        check_range("stall_current", self.stall_current, 0.0, 1024.0)
        check_positive("max_substep_s", self.max_substep_s, unit="s")
        if len(self.contact_units) != 3:
            raise ConfigError(
                f"contact_units must have 3 entries (thumb, mrl, index); got {self.contact_units}"
            )
        for name, contact, (_, high) in zip(
            MOTOR_NAMES, self.contact_units, POSITION_LIMITS_UNITS, strict=True
        ):
            if contact is not None:
                check_range(f"{name} contact", contact, 0.0, high, unit="motor units")


@dataclass
class _MotorMode:
    position: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    speed_limit: NDArray[np.float64] = field(default_factory=lambda: np.full(3, 90.0))
    velocity: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    velocity_mode: NDArray[np.bool_] = field(default_factory=lambda: np.zeros(3, bool))
    force_fraction: NDArray[np.float64] = field(default_factory=lambda: np.ones(3))


class FirstOrderPlant(HandPlant):
    """Three motors with a first-order speed lag, speed limits from the transmissions, position
    limits, and an optional object that stops each finger at a contact position and loads it.

    Speeds: at speed 90 the thumb runs 517 units/s (2.3 rad/s), MRL 840 units/s (4.6 rad/s),
    index 679 units/s (:data:`~prosthesis_grasp.hardware.transmission.UNITS_PER_S_PER_SPEED`).
    Fully deterministic: the same commands and steps give bit-identical states.
    """

    def __init__(self, config: PlantConfig | None = None) -> None:
        self.config = config or PlantConfig()
        self._contact = np.array(
            [np.inf if c is None else c for c in self.config.contact_units], float
        )
        self.reset()

    def reset(self) -> None:
        """Open pose, at rest, position mode, full force."""
        self._pos = open_pose_units()
        self._vel = np.zeros(3)  # units/s
        self._force = np.zeros(3)  # N
        self._mode = _MotorMode()
        self._mode.position[:] = self._pos
        self.time = 0.0

    def set_position_target(self, motor: str, position: float, speed: float = 90.0) -> None:
        """Drive ``motor`` to ``position`` (motor units, clamped to its range) at up to ``speed``
        (speed units)."""
        i = motor_index(motor)
        low, high = POSITION_LIMITS_UNITS[i]
        self._mode.position[i] = np.clip(float(position), low, high)
        self._mode.speed_limit[i] = check_range("speed", abs(speed), 0.0, MAX_SPEED_UNITS)
        self._mode.velocity_mode[i] = False

    def set_velocity_target(self, motor: str, speed: float) -> None:
        """Run ``motor`` at ``speed`` (speed units, |speed| <= 90)."""
        i = motor_index(motor)
        self._mode.velocity[i] = check_range("speed", speed, -MAX_SPEED_UNITS, MAX_SPEED_UNITS)
        self._mode.velocity_mode[i] = True

    def set_force_limit(self, motor: str, fraction: float) -> None:
        """Limit ``motor``'s finger force to ``fraction`` (0..1) of ``max_force_n``."""
        i = motor_index(motor)
        self._mode.force_fraction[i] = check_range("force fraction", fraction, 0.0, 1.0)

    def step(self, dt: float) -> None:
        """Advance by ``dt`` s in sub-steps of at most ``max_substep_s``."""
        dt = check_positive("dt", dt, unit="s", allow_zero=True)
        if dt == 0.0:
            return
        n = int(np.ceil(dt / self.config.max_substep_s))
        h = dt / n
        cfg = self.config
        mode = self._mode
        vmax_pos = mode.speed_limit * UNITS_PER_S_PER_SPEED
        v_vel_mode = mode.velocity * UNITS_PER_S_PER_SPEED
        alpha = 1.0 - np.exp(-h / cfg.time_constant_s)
        low = np.maximum(POSITION_LIMITS_UNITS[:, 0], -self._contact)
        low[:2] = np.maximum(low[:2], 0.0)
        high = np.minimum(POSITION_LIMITS_UNITS[:, 1], self._contact)
        for _ in range(n):
            error = mode.position - self._pos
            v_pos_mode = np.clip(cfg.position_gain * error, -vmax_pos, vmax_pos)
            v_ref = np.where(mode.velocity_mode, v_vel_mode, v_pos_mode)
            self._vel += alpha * (v_ref - self._vel)
            self._pos += self._vel * h
            blocked = (self._pos >= high) | (self._pos <= low)
            self._pos = np.clip(self._pos, low, high)
            self._vel = np.where(blocked, 0.0, self._vel)
        self.time += dt
        self._update_force(low, high)

    def _update_force(self, low: NDArray[np.float64], high: NDArray[np.float64]) -> None:
        cfg = self.config
        mode = self._mode
        at_contact = np.isfinite(self._contact) & (
            (self._pos >= self._contact - 1e-9) | (self._pos <= -self._contact + 1e-9)
        )
        direction = np.sign(self._pos)
        # How far the motor is asked to go past the contact, motor units.
        past_pos = direction * mode.position - self._contact
        past_vel = direction * mode.velocity / MAX_SPEED_UNITS * cfg.max_force_n
        push = np.where(
            mode.velocity_mode, np.maximum(past_vel, 0.0), cfg.stiffness_n_per_unit * past_pos
        )
        limit = cfg.max_force_n * mode.force_fraction
        self._force = np.where(at_contact, np.clip(push, 0.0, limit), 0.0)

    def positions(self) -> NDArray[np.float64]:
        """Motor positions, motor units."""
        return self._pos.copy()

    def speeds(self) -> NDArray[np.float64]:
        """Motor speeds, speed units (units/s over the units/s of one speed unit)."""
        return self._vel / UNITS_PER_S_PER_SPEED

    def forces(self) -> NDArray[np.float64]:
        """Normal contact force of each finger, N."""
        return self._force.copy()

    def currents(self) -> NDArray[np.float64]:
        """Motor currents, 0-1024: idle plus a share of the stall current by force and speed."""
        cfg = self.config
        moving = np.abs(self.speeds()) / MAX_SPEED_UNITS
        load = self._force / cfg.max_force_n
        current = cfg.idle_current + cfg.stall_current * load + 0.1 * cfg.stall_current * moving
        return np.clip(current, 0.0, 1024.0)

    def strain_gauges(self) -> NDArray[np.float64]:
        """Strain gauge counts, (thumb, mrl, index) x (normal, tangential)."""
        normal = self._force * self.config.strain_counts_per_n
        return np.stack([normal, normal * self.config.tangential_ratio], axis=1)


def _int_values(values: NDArray[np.float64], limit: int) -> list[int]:
    return [int(v) for v in np.clip(np.rint(values), -limit, limit)]


class SimulatedMiaFirmware(BackgroundService):
    """Serve a :class:`HandPlant` over a transport with the Mia serial protocol.

    Each :meth:`service` call steps the plant to the current time, executes every complete
    command line, answers keep-alives and, every ``stream_period_s``, sends one line per active
    stream. Malformed command lines are counted in :attr:`malformed` and ignored.

    Args:
        plant: the physics.
        transport: the hand's side of the link (a pty master).
        stream_period_s: time between stream lines, s (100 Hz by default; the simulator's
            choice, the real hand's rate is not published).
        clock: monotonic time source, s.
        max_step_s: longest plant step one :meth:`service` takes, s: after a longer stall of
            the service thread the rest is not simulated but added to :attr:`dropped_s` (real
            time went on while the physics could not keep up; no burst of catch-up steps).
    """

    def __init__(
        self,
        plant: HandPlant,
        transport: Transport,
        *,
        stream_period_s: float = 0.01,
        clock: Callable[[], float] = time.monotonic,
        max_step_s: float = 0.1,
    ) -> None:
        self.plant = plant
        self._max_step = check_positive("max_step_s", max_step_s, unit="s")
        #: Real time not simulated because a service stall exceeded ``max_step_s``, s.
        self.dropped_s = 0.0
        self._transport = transport
        self._period = check_positive("stream_period_s", stream_period_s, unit="s")
        self._clock = clock
        self._framer = LineFramer(b"\r")
        self.streams = dict.fromkeys(STREAM_CODES, False)
        self.malformed = 0
        self.commands = 0
        self.last_error = ""
        #: (clock time, command) of the latest commands, newest last.
        self.log: collections.deque[tuple[float, Command]] = collections.deque(maxlen=4096)
        self._last_step: float | None = None
        self._next_stream = -np.inf
        self._lock = threading.Lock()

    def service(self, now: float | None = None) -> None:
        """Step the plant, execute commands, send due stream lines."""
        with self._lock:
            given = now is not None
            now = self._clock() if now is None else now
            if self._last_step is not None and now > self._last_step:
                dt = now - self._last_step
                if dt > self._max_step:
                    self.dropped_s += dt - self._max_step
                    dt = self._max_step
                self.plant.step(dt)
            self._last_step = now if self._last_step is None else max(now, self._last_step)
            data = self._transport.read_available()
            # Logged at the read (after the plant's catch-up), never before the bytes came.
            received = self._clock() if data and not given else now
            for line in self._framer.feed(data) if data else []:
                try:
                    command = parse_command(line)
                except ProtocolError as exc:
                    self.malformed += 1
                    self.last_error = str(exc)
                    continue
                self.commands += 1
                self.log.append((received, command))
                self._execute(command)
            if now >= self._next_stream:
                self._next_stream = now + self._period
                self._stream()

    def log_since(self, since: int) -> tuple[list[tuple[float, Command]], dict[str, Any]]:
        """The log's entries from the ``since``-th command executed (0: the first; those the
        log no longer holds are left out) and the counters ``commands``, ``malformed``,
        ``dropped_s`` and ``last_error``, read together."""
        with self._lock:
            log = list(self.log)
            counters: dict[str, Any] = {
                "commands": self.commands,
                "malformed": self.malformed,
                "dropped_s": self.dropped_s,
                "last_error": self.last_error,
            }
        first = counters["commands"] - len(log)  # the index of log[0] among every command
        return log[max(0, since - first) :], counters

    def _execute(self, command: Command) -> None:
        plant = self.plant
        if isinstance(command, KeepAliveCommand):
            self._transport.write(encode_reply(PluggedReply()))
        elif isinstance(command, PositionCommand):
            plant.set_position_target(command.motor, command.position)
        elif isinstance(command, SpeedCommand):
            plant.set_velocity_target(command.motor, command.speed)
        elif isinstance(command, ForceCommand):
            plant.set_force_limit(command.motor, command.force / 99.0)
        elif isinstance(command, GraspCommand):
            targets = preset_targets(command.grasp, command.action, command.percent)
            plant.set_position_targets(targets)
        elif isinstance(command, StreamCommand):
            self.streams[command.stream] = command.on

    def _stream(self) -> None:
        plant = self.plant
        out = []
        if self.streams["positions"]:
            out.append(encode_reply(PositionReply(*_int_values(plant.positions(), 255))))
        if self.streams["speeds"]:
            out.append(encode_reply(SpeedReply(*_int_values(plant.speeds(), 99))))
        if self.streams["currents"]:
            out.append(encode_reply(CurrentReply(*_int_values(plant.currents(), 1024))))
        if self.streams["analog"]:
            sg = plant.strain_gauges()
            values = _int_values(sg[[1, 2, 2, 0, 0, 1], [0, 1, 0, 0, 1, 1]], 9999)
            out.append(encode_reply(AnalogReply(*values)))
        if out:
            self._transport.write(b"".join(out))

    def start(self, period_s: float = 0.001, *, block_s: float = 0.005) -> SimulatedMiaFirmware:
        """Serve in a background thread; return self.

        With a transport that can wait for input (``wait_readable``, as
        :class:`~prosthesis_grasp.hardware.transport.FdTransport`) and ``block_s > 0``, the
        thread sleeps until a command arrives, the next stream line is due, or ``block_s``
        passes, whichever is first (the plant catches up on the elapsed time at each
        service); otherwise it polls every ``period_s`` s.
        """
        if self._thread is None:
            wait = getattr(self._transport, "wait_readable", None)
            if wait is not None and block_s > 0.0:

                def serve() -> None:
                    due = self._next_stream - self._clock()
                    timeout = min(block_s, due)
                    if timeout > 0.0:
                        wait(timeout)
                    self.service()

                thread = ServiceThread(serve, 0.0, name="mia-firmware")
            else:
                thread = ServiceThread(self.service, period_s, name="mia-firmware")
            self._thread = thread.start()
        return self

    def close(self) -> None:
        """Stop and close the transport (closed also when the thread had failed, whose error
        is then raised)."""
        try:
            self.stop()
        finally:
            self._transport.close()


class PlantHand(HandInterface):
    """A :class:`HandPlant` as an in-process hand endpoint (no serial link): commands go straight
    to the plant, :meth:`service` steps it to the clock's time. Streams switch which readings
    :meth:`state` reports, as on the real hand."""

    def __init__(self, plant: HandPlant, *, clock: Callable[[], float] = time.monotonic) -> None:
        self.plant = plant
        self._clock = clock
        self._last: float | None = None
        self.streams = dict.fromkeys(STREAM_CODES, False)
        self._lock = threading.Lock()

    def set_motor_position(self, motor: str, position: int) -> None:
        """Command one motor to a position, motor units."""
        PositionCommand(motor, position)  # validates like the wire format
        with self._lock:
            self.plant.set_position_target(motor, position)

    def set_motor_speed(self, motor: str, speed: int) -> None:
        """Command one motor to a signed speed, speed units."""
        SpeedCommand(motor, speed)
        with self._lock:
            self.plant.set_velocity_target(motor, speed)

    def set_finger_force(self, motor: str, force: int) -> None:
        """Set a finger's force reference, 0-99."""
        ForceCommand(motor, force)
        with self._lock:
            self.plant.set_force_limit(motor, force / 99.0)

    def grasp(self, grasp: str, action: str = "close", percent: int = 100) -> None:
        """Run a preset grasp."""
        GraspCommand(grasp, action, percent)
        with self._lock:
            self.plant.set_position_targets(preset_targets(grasp, action, percent))

    def set_stream(self, stream: str, on: bool) -> None:
        """Switch which readings :meth:`state` reports."""
        StreamCommand(stream, on)
        self.streams[stream] = on

    def service(self, now: float | None = None) -> None:
        """Step the plant to ``now`` (s)."""
        now = self._clock() if now is None else now
        with self._lock:
            if self._last is not None and now > self._last:
                self.plant.step(now - self._last)
            self._last = now if self._last is None else max(now, self._last)

    def state(self) -> HandState:
        """Return the plant's readings for the streams that are on (NaN for the others)."""
        with self._lock:
            plant = self.plant
            nan = np.full(3, np.nan)
            return HandState(
                positions=np.rint(plant.positions()) if self.streams["positions"] else nan,
                speeds=np.rint(plant.speeds()) if self.streams["speeds"] else nan.copy(),
                currents=np.rint(plant.currents()) if self.streams["currents"] else nan.copy(),
                strain=np.rint(plant.strain_gauges())
                if self.streams["analog"]
                else np.full((3, 2), np.nan),
                time=float("nan") if self._last is None else self._last,
                connected=True,
            )

    def close(self) -> None:
        """Nothing to release."""
