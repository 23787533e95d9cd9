"""Byte transports for the serial protocol: a pyserial port (or URL) and a pseudo-terminal pair.

A transport moves raw bytes; it neither frames nor parses. Reads never block: they return what
has arrived (possibly nothing), so one thread can service a driver at a fixed rate.
"""

from __future__ import annotations

import os
import select
import threading
import tty
from typing import Protocol, runtime_checkable

from prosthesis_grasp.errors import HardwareError

__all__ = ["PORT_HINT", "FdTransport", "SerialTransport", "Transport", "open_pty_pair"]

#: The Mia hand's serial baud rate (docs/MIA_HAND.md; serial_port.cpp: BAUD_115200).
MIA_BAUD_RATE = 115200
#: What to check when the hand's serial port cannot be used.
PORT_HINT = (
    "check that the hand is plugged in and switched on, and the port's name "
    "(`ls /dev/ttyUSB* /dev/ttyACM*`; the user needs read and write access, e.g. the dialout "
    "group)"
)


@runtime_checkable
class Transport(Protocol):
    """What a driver needs from a byte link."""

    def write(self, data: bytes) -> None:
        """Send all of ``data``."""

    def read_available(self) -> bytes:
        """Return the bytes received so far (``b""`` if none), without blocking."""

    def close(self) -> None:
        """Release the link; later calls raise :class:`HardwareError`."""


class SerialTransport:
    """A pyserial port: a device path (``/dev/ttyUSB0``, a pty slave) or a pyserial URL
    (``loop://``, ``socket://host:port``).

    Args:
        port: device path or pyserial URL.
        baudrate: bits per second (115200 for the Mia hand).

    Raises:
        HardwareError: the port does not exist or cannot be opened (the message says what to
            check).
    """

    def __init__(self, port: str, baudrate: int = MIA_BAUD_RATE) -> None:
        import serial  # pyserial; imported here so that importing the package stays light

        if "://" not in port and not os.path.exists(port):
            raise HardwareError(f"serial port {port!r} does not exist; {PORT_HINT}")
        try:
            self._serial = serial.serial_for_url(port, baudrate=baudrate, timeout=0)
        except (serial.SerialException, ValueError, OSError) as exc:
            raise HardwareError(f"cannot open serial port {port!r}: {exc}; {PORT_HINT}") from exc
        self.port = port
        self._lock = threading.Lock()

    def write(self, data: bytes) -> None:
        """Send all of ``data``.

        Raises:
            HardwareError: the port is closed or the write failed.
        """
        import serial

        with self._lock:
            try:
                self._serial.write(data)
            except (serial.SerialException, OSError, TypeError, AttributeError) as exc:
                raise HardwareError(f"write to {self.port!r} failed: {exc}") from exc

    def read_available(self) -> bytes:
        """Return the bytes waiting in the port's input buffer (non-blocking)."""
        import serial

        try:
            waiting = self._serial.in_waiting
            return bytes(self._serial.read(waiting)) if waiting else b""
        except (serial.SerialException, OSError, TypeError, AttributeError) as exc:
            raise HardwareError(f"read from {self.port!r} failed: {exc}") from exc

    def close(self) -> None:
        """Close the port (idempotent)."""
        self._serial.close()


class FdTransport:
    """A raw file descriptor (a pty master) as a transport; owns and closes the descriptor."""

    def __init__(self, fd: int, *, also_close: tuple[int, ...] = ()) -> None:
        self._fd = fd
        self._also_close = also_close
        os.set_blocking(fd, False)
        self._closed = False
        self._lock = threading.Lock()

    def write(self, data: bytes) -> None:
        """Send all of ``data``.

        Raises:
            HardwareError: the descriptor is closed or the write failed.
        """
        with self._lock:
            if self._closed:
                raise HardwareError(f"write to closed descriptor {self._fd}")
            view = memoryview(data)
            while view:
                try:
                    sent = os.write(self._fd, view)
                except BlockingIOError:
                    continue
                except OSError as exc:
                    raise HardwareError(f"write to descriptor {self._fd} failed: {exc}") from exc
                view = view[sent:]

    def wait_readable(self, timeout_s: float) -> bool:
        """Wait up to ``timeout_s`` seconds for input; return whether some is waiting (also
        ``False`` once closed)."""
        if self._closed:
            return False
        try:
            ready, _, _ = select.select([self._fd], [], [], max(0.0, timeout_s))
        except (OSError, ValueError):  # closed meanwhile by another thread
            return False
        return bool(ready)

    def read_available(self) -> bytes:
        """Return what has arrived (non-blocking; ``b""`` if nothing)."""
        if self._closed:
            raise HardwareError(f"read from closed descriptor {self._fd}")
        chunks = []
        while True:
            try:
                chunk = os.read(self._fd, 4096)
            except BlockingIOError:
                break
            except OSError as exc:  # EIO once the other side closed
                raise HardwareError(f"read from descriptor {self._fd} failed: {exc}") from exc
            if not chunk:
                break
            chunks.append(chunk)
        return b"".join(chunks)

    def close(self) -> None:
        """Close the descriptor (idempotent)."""
        if not self._closed:
            self._closed = True
            os.close(self._fd)
            for fd in self._also_close:
                os.close(fd)


def open_pty_pair() -> tuple[FdTransport, str]:
    """Open a pseudo-terminal; return the master side as a transport and the slave's path.

    The simulated hand serves the master; a driver opens the slave path with
    :class:`SerialTransport`, exactly as it would open ``/dev/ttyUSB0``. The slave is put in raw
    mode so that CR and LF pass unchanged.
    """
    master, slave = os.openpty()
    tty.setraw(slave)
    path = os.ttyname(slave)
    # The slave handle stays open with the master: with no slave open, reads on the master fail
    # with EIO until a driver opens the path.
    return FdTransport(master, also_close=(slave,)), path
