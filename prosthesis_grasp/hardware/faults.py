"""Fault classes of a bridge run, their exit codes and one summary line each.

``prosthesis-grasp bridge`` exits with the code of the most severe fault class of its run:

===============  ====  ======================================================================
class            code  what happened
===============  ====  ======================================================================
(none)           0     the run completed
RUN_FAILED       1     the run failed otherwise (overruns beyond the allowed fraction, ...)
(CLI error)      2     bad argument or unavailable device (the CLI's error exit)
BUS_ERROR        3     a CAN send or receive raised (adapter gone, bus off, driver error)
SERIAL_ERROR     4     the serial link failed (port gone, a write or read raised)
HAND_LOST        5     the hand stopped answering its keep-alive
WATCHDOG         6     the bridge's command watchdog tripped (no command in time)
HEARTBEAT_LOST   7     the controller's heartbeat stopped
MALFORMED        8     malformed CAN frames reached the bridge (counted and dropped)
INTERRUPTED      130   Ctrl-C (after the hand reached its safe state)
===============  ====  ======================================================================

Severity (:data:`SEVERITY`, most severe first: BUS_ERROR, SERIAL_ERROR, HAND_LOST, MALFORMED,
HEARTBEAT_LOST, WATCHDOG, INTERRUPTED, RUN_FAILED) puts causes before their consequences, so
that the exit code names what to fix first: a failed CAN link explains every CAN fault after
it, a failed serial link a lost hand; malformed frames are dropped, so a controller whose
heartbeats or commands are malformed loses its heartbeat or trips the watchdog; a lost
controller heartbeat (the controller gone) explains its missing commands. A Ctrl-C after any
of these still exits with the fault's code (the fault is news, the interruption is not);
``RUN_FAILED`` (overruns, anything else) is the catch-all, last.

:func:`classify` turns the safety layer's fault bits (and whether the run failed otherwise or
was interrupted) into classes, :func:`exit_code` picks the code, :func:`summary_line` says in
one line what happened, with counts, and what to check; :func:`report` does all three for a
:class:`~prosthesis_grasp.hardware.can_bridge.CanBridge` (and its client).
"""

from __future__ import annotations

import enum
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from prosthesis_grasp.hardware.safety import Fault

__all__ = [
    "SEVERITY",
    "FaultClass",
    "FaultCounts",
    "FaultReport",
    "classify",
    "exit_code",
    "report",
    "summary_line",
]


class FaultClass(enum.IntEnum):
    """A fault class of a bridge run; its value is the exit code."""

    RUN_FAILED = 1
    BUS_ERROR = 3
    SERIAL_ERROR = 4
    HAND_LOST = 5
    WATCHDOG = 6
    HEARTBEAT_LOST = 7
    MALFORMED = 8
    INTERRUPTED = 130


#: Fault classes, most severe first (the module docstring says why).
SEVERITY: tuple[FaultClass, ...] = (
    FaultClass.BUS_ERROR,
    FaultClass.SERIAL_ERROR,
    FaultClass.HAND_LOST,
    FaultClass.MALFORMED,
    FaultClass.HEARTBEAT_LOST,
    FaultClass.WATCHDOG,
    FaultClass.INTERRUPTED,
    FaultClass.RUN_FAILED,
)

#: The safety layer's fault bit of each class that has one.
_BITS: dict[FaultClass, Fault] = {
    FaultClass.BUS_ERROR: Fault.BUS_ERROR,
    FaultClass.SERIAL_ERROR: Fault.SERIAL_ERROR,
    FaultClass.HAND_LOST: Fault.HAND_LOST,
    FaultClass.WATCHDOG: Fault.WATCHDOG,
    FaultClass.HEARTBEAT_LOST: Fault.HEARTBEAT_LOST,
    FaultClass.MALFORMED: Fault.MALFORMED,
}


def classify(
    faults: Fault, *, run_failed: bool = False, interrupted: bool = False
) -> list[FaultClass]:
    """The fault classes of a run, most severe first.

    Args:
        faults: the safety layer's fault bits seen in the run
            (:attr:`~prosthesis_grasp.hardware.safety.SafeHand.faults_seen`); the stop, cancel
            and clamp bits are commands and the safety layer at work, not faults.
        run_failed: the run failed for another reason (overruns, ...).
        interrupted: the run ended on Ctrl-C.
    """
    found = {cls for cls, bit in _BITS.items() if faults & bit}
    if run_failed:
        found.add(FaultClass.RUN_FAILED)
    if interrupted:
        found.add(FaultClass.INTERRUPTED)
    return [cls for cls in SEVERITY if cls in found]


def exit_code(classes: Iterable[FaultClass]) -> int:
    """The exit code of a run: 0 without fault classes, else the most severe one's."""
    found = set(classes)
    for cls in SEVERITY:
        if cls in found:
            return int(cls)
    return 0


@dataclass(frozen=True)
class FaultCounts:
    """What the summary lines quote: counts and settings of the run (zero or empty if unknown).

    Attributes:
        reasons: the first reason of each fault bit that tripped (the safety layer's
            ``reasons``).
        client_reason: why the controller's first bus operation failed.
        bus_errors: failed CAN operations (bridge and client).
        unsent: hand commands the failed serial link could not carry.
        watchdog_trips, heartbeat_trips: trips of the safety layer.
        watchdog_timeout_s, heartbeat_timeout_s: the bridge's timeouts, s.
        malformed_can: malformed CAN frames dropped by the bridge, with
            ``malformed_by_reason`` (unknown_id, wrong_length, out_of_range) and ``last_error``.
        malformed_serial: malformed reply lines dropped by the serial driver.
        port: the hand's serial port; channel: the CAN interface and channel.
        run_failure: why the run failed otherwise (overruns, ...).
        interruption: what happened at the Ctrl-C (cycles run, whether the stop was confirmed).
    """

    reasons: dict[Fault, str] = field(default_factory=dict)
    client_reason: str = ""
    bus_errors: int = 0
    unsent: int = 0
    watchdog_trips: int = 0
    heartbeat_trips: int = 0
    watchdog_timeout_s: float = 0.0
    heartbeat_timeout_s: float = 0.0
    malformed_can: int = 0
    malformed_by_reason: dict[str, int] = field(default_factory=dict)
    malformed_serial: int = 0
    last_error: str = ""
    port: str = ""
    channel: str = ""
    run_failure: str = ""
    interruption: str = ""


def _plural(n: int, word: str) -> str:
    return f"{n} {word}{'' if n == 1 else 's'}"


def summary_line(cls: FaultClass, counts: FaultCounts | None = None) -> str:
    """One line for a fault class: its exit code, what happened (with counts) and what to
    check."""
    c = counts or FaultCounts()
    head = f"{cls.name} (exit {int(cls)}): "
    if cls is FaultClass.BUS_ERROR:
        reason = c.reasons.get(Fault.BUS_ERROR) or c.client_reason
        where = f" `ip -details link show {c.channel}`," if c.channel else ""
        return head + (
            f"{reason or 'a CAN operation failed'}; {_plural(c.bus_errors, 'failed CAN operation')}"
            f"; the hand was sent to its safe state over the serial link; check the adapter's "
            f"connection, the cable and its 120 ohm termination, the bitrate and the bus state"
            f"{where} then run `prosthesis-grasp bridge check`"
        )
    if cls is FaultClass.SERIAL_ERROR:
        port = f" ({c.port})" if c.port else ""
        return head + (
            f"{c.reasons.get(Fault.SERIAL_ERROR) or 'the serial link failed'}; "
            f"{_plural(c.unsent, 'hand command')} not "
            f"sent, the safe state could not reach the hand; check the USB cable, the hand's "
            f"power and that the port{port} still exists, then run `prosthesis-grasp bridge check`"
        )
    if cls is FaultClass.HAND_LOST:
        return head + (
            "the hand stopped answering its keep-alive (@?AreYouPlugged?); check the hand's "
            "power and battery and the serial cable; `prosthesis-grasp bridge check` pings it"
        )
    if cls is FaultClass.WATCHDOG:
        timeout = f" for more than {c.watchdog_timeout_s:g} s" if c.watchdog_timeout_s else ""
        return head + (
            f"no command reached the bridge{timeout}, {_plural(c.watchdog_trips, 'trip')}; the "
            f"hand was sent to its safe state; check the controller loop's overruns and the "
            f"CAN bus load"
        )
    if cls is FaultClass.HEARTBEAT_LOST:
        timeout = f" for {c.heartbeat_timeout_s:g} s" if c.heartbeat_timeout_s else ""
        return head + (
            f"no controller heartbeat{timeout}, {_plural(c.heartbeat_trips, 'trip')}; the hand "
            f"was sent to its safe state; check that the controller runs and sends "
            f"CONTROLLER_HEARTBEAT on the same bus"
        )
    if cls is FaultClass.MALFORMED:
        reasons = ", ".join(f"{k} {v}" for k, v in sorted(c.malformed_by_reason.items()))
        last = f"; last: {c.last_error}" if c.last_error else ""
        serial = ""
        if c.malformed_serial:
            serial = f"; {_plural(c.malformed_serial, 'malformed serial line')}"
        return head + (
            f"{_plural(c.malformed_can, 'malformed CAN frame')} dropped"
            f"{f' ({reasons})' if reasons else ''}{serial}{last}; check that every node on the "
            f"bus uses mia_can.dbc and the same bitrate"
        )
    if cls is FaultClass.INTERRUPTED:
        return head + f"Ctrl-C{f': {c.interruption}' if c.interruption else ''}"
    return head + (c.run_failure or "the run failed")


@dataclass(frozen=True)
class FaultReport:
    """The fault classes of a run, their counts, the exit code and the summary lines."""

    classes: tuple[FaultClass, ...]
    counts: FaultCounts

    @property
    def exit_code(self) -> int:
        """The run's exit code (:func:`exit_code`)."""
        return exit_code(self.classes)

    @property
    def ok(self) -> bool:
        """Whether the run had no fault class."""
        return not self.classes

    def lines(self) -> list[str]:
        """One summary line per fault class, most severe first."""
        return [summary_line(cls, self.counts) for cls in self.classes]


def report(
    bridge: Any,
    *,
    client: Any = None,
    run_failure: str | None = None,
    interrupted: bool = False,
    interruption: str = "",
    channel: str = "",
) -> FaultReport:
    """The fault report of a bridge run.

    Args:
        bridge: the :class:`~prosthesis_grasp.hardware.can_bridge.CanBridge` (its safety
            layer's ``faults_seen``, counters and reason).
        client: the controller's :class:`~prosthesis_grasp.hardware.can_bridge.CanHandClient`,
            if it ran in this process (its bus errors count as ``BUS_ERROR``).
        run_failure: why the run failed otherwise (``None``: it did not).
        interrupted: the run ended on Ctrl-C; interruption: what happened then.
        channel: the CAN channel, for the bus line's hint.
    """
    safe = bridge.safe
    faults = safe.faults_seen | (safe.faults & ~Fault.HAND_LOST)
    client_reason = str(getattr(client, "fault_reason", "") or "") if client is not None else ""
    if client_reason:
        faults |= Fault.BUS_ERROR
    hand = safe.hand
    driver_stats = getattr(hand, "stats", None)
    counts = FaultCounts(
        reasons=dict(safe.reasons),
        client_reason=client_reason,
        bus_errors=bridge.stats.bus_errors + (client.stats.bus_errors if client else 0),
        unsent=safe.stats.unsent,
        watchdog_trips=safe.stats.watchdog_trips,
        heartbeat_trips=safe.stats.heartbeat_trips,
        watchdog_timeout_s=safe.config.watchdog_timeout_s,
        heartbeat_timeout_s=safe.config.heartbeat_timeout_s or 0.0,
        malformed_can=bridge.stats.malformed,
        malformed_by_reason=dict(bridge.stats.malformed_by_reason),
        malformed_serial=int(getattr(driver_stats, "malformed", 0) or 0),
        last_error=bridge.stats.last_error,
        port=str(getattr(hand, "port", "") or ""),
        channel=channel,
        run_failure=run_failure or "",
        interruption=interruption,
    )
    classes = classify(faults, run_failed=run_failure is not None, interrupted=interrupted)
    return FaultReport(tuple(classes), counts)
