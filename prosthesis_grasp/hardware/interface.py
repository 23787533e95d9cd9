"""The transport-agnostic hand interface: what every Mia hand endpoint offers (serial driver,
in-process simulated hand, CAN client), and the hand state it reports.

Motor values are the firmware's units (positions in motor units, speeds in speed units); the
``*_rad`` helpers convert through :mod:`prosthesis_grasp.hardware.transmission`.
"""

from __future__ import annotations

import threading
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array
from prosthesis_grasp.errors import HardwareError
from prosthesis_grasp.hardware.transmission import (
    JOINT_LIMITS_RAD,
    MAX_SPEED_UNITS,
    MOTOR_NAMES,
    POSITION_LIMITS_UNITS,
    rad_s_to_speed_units,
    rad_to_units,
    units_to_rad,
)

__all__ = ["BackgroundService", "HandInterface", "HandState", "ServiceThread"]


def _nan3() -> NDArray[np.float64]:
    return np.full(3, np.nan)


@dataclass(frozen=True)
class HandState:
    """The latest readings of a hand; NaN until a reading has arrived.

    Attributes:
        positions: motor positions, motor units, (thumb, mrl, index).
        speeds: motor speeds, speed units.
        currents: motor currents, firmware units (0-1024).
        strain: raw strain gauges, ADC counts, shape (3, 2): rows (thumb, mrl, index), columns
            (normal, tangential).
        time: clock time of the newest reading, s (NaN if none).
        connected: whether the hand answered its keep-alive recently.
    """

    positions: NDArray[np.float64] = field(default_factory=_nan3)
    speeds: NDArray[np.float64] = field(default_factory=_nan3)
    currents: NDArray[np.float64] = field(default_factory=_nan3)
    strain: NDArray[np.float64] = field(default_factory=lambda: np.full((3, 2), np.nan))
    time: float = float("nan")
    connected: bool = False

    @property
    def positions_rad(self) -> NDArray[np.float64]:
        """Joint angles, rad (NaN where the position is unknown)."""
        return units_to_rad(self.positions)


class HandInterface(ABC):
    """A Mia hand endpoint. Subclasses implement the unit-level primitives; the radian helpers
    and the vector forms are built on them."""

    @abstractmethod
    def set_motor_position(self, motor: str, position: int) -> None:
        """Command one motor to a position, motor units."""

    @abstractmethod
    def set_motor_speed(self, motor: str, speed: int) -> None:
        """Command one motor to a signed speed, speed units (|speed| <= 90)."""

    @abstractmethod
    def set_finger_force(self, motor: str, force: int) -> None:
        """Set one finger's force reference, firmware units 0-99."""

    @abstractmethod
    def grasp(self, grasp: str, action: str = "close", percent: int = 100) -> None:
        """Run a preset grasp (cylindrical, lateral, pinch, spherical, tridigital): ``close``,
        ``open`` or ``partial`` to ``percent``."""

    @abstractmethod
    def set_stream(self, stream: str, on: bool) -> None:
        """Switch a reply stream (positions, speeds, analog, currents) on or off."""

    @abstractmethod
    def service(self, now: float | None = None) -> None:
        """Do the periodic work (read replies, keep-alive, ...) at clock time ``now`` (s)."""

    @abstractmethod
    def state(self) -> HandState:
        """Return the latest readings."""

    @abstractmethod
    def close(self) -> None:
        """Release the endpoint."""

    @property
    def link_error(self) -> str | None:
        """Why the endpoint's link to the hand failed (a serial port gone, a write or read that
        raised), or ``None`` while it works. Endpoints without a link of their own never fail."""
        return None

    # ---------------------------------------------------------------- derived helpers

    def set_positions(self, units: ArrayLike) -> None:
        """Command all three motors, motor units (thumb, mrl, index), rounded and clamped to the
        command ranges."""
        target = as_array("motor position targets", units, (3,))
        target = np.clip(np.rint(target), POSITION_LIMITS_UNITS[:, 0], POSITION_LIMITS_UNITS[:, 1])
        for name, value in zip(MOTOR_NAMES, target, strict=True):
            self.set_motor_position(name, int(value))

    def set_positions_rad(self, rad: ArrayLike) -> None:
        """Command joint angles, rad (thumb flexion, MRL flexion, signed index), clamped to the
        joint ranges."""
        q = as_array("joint angle targets", rad, (3,))
        q = np.clip(q, JOINT_LIMITS_RAD[:, 0], JOINT_LIMITS_RAD[:, 1])
        self.set_positions(rad_to_units(q))

    def set_speeds(self, speed: ArrayLike) -> None:
        """Command all three motor speeds, speed units, rounded and clamped to +/-90."""
        spe = as_array("motor speed targets", speed, (3,))
        spe = np.clip(np.rint(spe), -MAX_SPEED_UNITS, MAX_SPEED_UNITS)
        for name, value in zip(MOTOR_NAMES, spe, strict=True):
            self.set_motor_speed(name, int(value))

    def set_velocities_rad_s(self, omega: ArrayLike) -> None:
        """Command joint speeds, rad/s, converted at the current positions (the index map is
        non-linear).

        Raises:
            HardwareError: no position reading yet, so the index speed cannot be converted.
        """
        positions = self.state().positions
        if not np.all(np.isfinite(positions)):
            raise HardwareError(
                "joint speed commands need a position reading first; switch the positions "
                "stream on and service the hand"
            )
        w = as_array("joint speed targets", omega, (3,))
        self.set_speeds(rad_s_to_speed_units(w, positions))


class ServiceThread:
    """Call ``target()`` every ``period_s`` seconds in a daemon thread until :meth:`stop`.

    An exception raised by the target stops the thread and is raised again by :meth:`stop`.
    Use as a context manager.
    """

    def __init__(self, target: Callable[[], None], period_s: float, name: str = "service") -> None:
        self._target = target
        self._period = period_s
        self._stop = threading.Event()
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)

    def _run(self) -> None:
        try:
            while not self._stop.is_set():
                self._target()
                self._stop.wait(self._period)
        except BaseException as exc:  # re-raised in stop()
            self._error = exc

    @property
    def error(self) -> BaseException | None:
        """The exception that ended the thread (raised again by :meth:`stop`), else ``None``."""
        return self._error

    def start(self) -> ServiceThread:
        """Start the thread; return self."""
        self._thread.start()
        return self

    def stop(self) -> None:
        """Stop and join the thread; re-raise the target's exception if it failed."""
        self._stop.set()
        self._thread.join(timeout=5.0)
        if self._error is not None:
            raise self._error

    def __enter__(self) -> ServiceThread:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()


class BackgroundService:
    """Owner of at most one :class:`ServiceThread` in ``self._thread``: the shared ``stop``.

    The driver, the simulated firmware and the CAN bridge each start their own thread (with
    their own target and period) and stop it the same way.
    """

    _thread: ServiceThread | None = None

    @property
    def failure(self) -> BaseException | None:
        """The exception that ended the background thread, else ``None`` (also when none runs)."""
        return None if self._thread is None else self._thread.error

    def stop(self) -> None:
        """Stop the background thread (if any)."""
        if self._thread is not None:
            thread, self._thread = self._thread, None
            thread.stop()
