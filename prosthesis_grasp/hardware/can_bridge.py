"""CAN side of the hand: the project's message set (``mia_can.dbc``), :class:`CanBridge` between a
CAN bus and a hand, and :class:`CanHandClient`, the API an embedded controller drives it with.

Any python-can bus works (socketcan, pcan, kvaser, slcan, virtual): pass the ``can.BusABC``, or
an endpoint of one shared handle (:mod:`prosthesis_grasp.hardware.bus`) when the bridge and the
client run in one process. Frames are encoded and decoded with cantools. The bridge validates
every frame (known id, exact length, every signal in range), counts and drops the rest, and puts
a :class:`~prosthesis_grasp.hardware.safety.SafeHand` between the bus and the hand.

The DBC is the source of truth: the MODE, GRASP and ACTION enumerations are its value tables,
the periods its ``GenMsgCycleTime`` attributes, the ranges the client clips to and the bridge
validates are its signal ranges.

A bus send or receive that raises (``can.CanError``, ``OSError``) does not stop the bridge: it
latches ``BUS_ERROR`` in the safety layer (the hand goes to its safe state over the serial
link), logs the reason (kept in :attr:`CanBridge.fault_reason`), counts the error and keeps
servicing the hand.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array, check_choice, check_positive
from prosthesis_grasp.errors import HardwareError, ProtocolError
from prosthesis_grasp.hardware.interface import (
    BackgroundService,
    HandInterface,
    HandState,
    ServiceThread,
)
from prosthesis_grasp.hardware.safety import Fault, SafeHand, SafetyConfig
from prosthesis_grasp.hardware.serial_protocol import STREAM_CODES
from prosthesis_grasp.hardware.transmission import rad_to_units, speed_units_to_rad_s

__all__ = [
    "ACTIONS",
    "BRIDGE_HEARTBEAT_PERIOD_S",
    "BRIDGE_TIMEOUT_S",
    "CONTROLLER_HEARTBEAT_PERIOD_S",
    "GRASPS",
    "HEARTBEAT_TIMEOUT_PERIODS",
    "HEARTBEAT_TIMEOUT_S",
    "MODES",
    "RECEIVE_BATCH",
    "STATUS_PERIOD_S",
    "BridgeStats",
    "CanBridge",
    "CanHandClient",
    "cycle_time_s",
    "decode_frame",
    "encode_frame",
    "load_database",
    "signal_ranges",
    "value_table",
]

logger = logging.getLogger(__name__)

_SATURATE = 65535
#: Missed heartbeats after which either side counts the other as lost (``mia_can.dbc`` comment).
HEARTBEAT_TIMEOUT_PERIODS = 3


@lru_cache(maxsize=1)
def load_database() -> Any:
    """Return the cantools database of ``mia_can.dbc`` (loaded once, strictly)."""
    import cantools

    text = resources.files("prosthesis_grasp.hardware").joinpath("mia_can.dbc").read_text()
    return cantools.database.load_string(text, database_format="dbc", strict=True)


def value_table(message: str, signal: str) -> tuple[str, ...]:
    """The names of a signal's VAL_ table in ``mia_can.dbc``, lower case, in value order (the
    raw value of a name is its index).

    Raises:
        ProtocolError: the table is missing or its values are not 0, 1, 2, ...
    """
    choices = load_database().get_message_by_name(message).get_signal_by_name(signal).choices
    if not choices or sorted(int(k) for k in choices) != list(range(len(choices))):
        raise ProtocolError(
            f"{message}.{signal} needs a VAL_ table numbered 0, 1, 2, ... in mia_can.dbc; "
            f"got {dict(choices or {})}"
        )
    return tuple(str(choices[k]).lower() for k in sorted(choices))


def cycle_time_s(message: str) -> float:
    """A message's period from its ``GenMsgCycleTime`` attribute in ``mia_can.dbc``, s.

    Raises:
        ProtocolError: the message has no cycle time (it is sent on events).
    """
    cycle = load_database().get_message_by_name(message).cycle_time
    if not cycle:
        raise ProtocolError(f"{message} has no GenMsgCycleTime in mia_can.dbc (sent on events)")
    return float(cycle) / 1000.0


def signal_ranges(message: str, signals: tuple[str, ...]) -> tuple[NDArray[np.float64], ...]:
    """``(minimum, maximum)`` arrays of the named signals of a message, physical units."""
    msg = load_database().get_message_by_name(message)
    sig = [msg.get_signal_by_name(name) for name in signals]
    return np.array([s.minimum for s in sig], float), np.array([s.maximum for s in sig], float)


#: Enumerations of the DBC's MODE, GRASP and ACTION signals (``mia_can.dbc`` VAL_ tables).
MODES: tuple[str, ...] = value_table("MIA_MODE", "MODE")
GRASPS: tuple[str, ...] = value_table("MIA_CMD_GRASP", "GRASP")
ACTIONS: tuple[str, ...] = value_table("MIA_CMD_GRASP", "ACTION")
#: The bridge's status frame period, s (``GenMsgCycleTime`` of the status frames).
STATUS_PERIOD_S = cycle_time_s("MIA_STATUS_POSITION")
#: The bridge's heartbeat period, s.
BRIDGE_HEARTBEAT_PERIOD_S = cycle_time_s("BRIDGE_HEARTBEAT")
#: The controller's heartbeat period, s.
CONTROLLER_HEARTBEAT_PERIOD_S = cycle_time_s("CONTROLLER_HEARTBEAT")
#: The bridge's controller-heartbeat timeout, s (three missed heartbeats).
HEARTBEAT_TIMEOUT_S = HEARTBEAT_TIMEOUT_PERIODS * CONTROLLER_HEARTBEAT_PERIOD_S
#: The client counts the bridge as lost after this long without its heartbeat, s.
BRIDGE_TIMEOUT_S = HEARTBEAT_TIMEOUT_PERIODS * BRIDGE_HEARTBEAT_PERIOD_S
#: Most frames one service call of the bridge or the client reads (frames): a backlog is read
#: over several calls, so that no call holds its caller for long (about 30 us a frame on the
#: virtual bus: 8 ms a batch).
RECEIVE_BATCH = 256
_MOTORS = ("THUMB", "MRL", "INDEX")


def _bus_name(bus: Any) -> str:
    return str(getattr(bus, "channel_info", None) or type(bus).__name__)


def encode_frame(name: str, signals: dict[str, float]) -> tuple[int, bytes]:
    """Return ``(arbitration id, data)`` of a message from its physical signal values.

    Raises:
        UnknownNameError: no message of that name.
        ProtocolError: a signal is missing or out of its range.
    """
    import cantools

    db = load_database()
    check_choice("CAN message", name, [m.name for m in db.messages])
    message = db.get_message_by_name(name)
    try:
        data = message.encode(signals, strict=True)
    except (cantools.database.EncodeError, KeyError, ValueError) as exc:
        raise ProtocolError(f"cannot encode {name} from {signals}: {exc}") from exc
    return message.frame_id, bytes(data)


def decode_frame(arbitration_id: int, data: bytes) -> tuple[str, dict[str, float]]:
    """Return ``(message name, physical signal values)`` of a frame, checked strictly.

    Raises:
        ProtocolError: unknown id, wrong length, or a signal outside its DBC range.
    """
    import cantools

    db = load_database()
    try:
        message = db.get_message_by_frame_id(arbitration_id)
    except KeyError as exc:
        known = ", ".join(f"0x{m.frame_id:03X}" for m in db.messages)
        raise ProtocolError(f"unknown CAN id 0x{arbitration_id:X}; known ids are {known}") from exc
    if len(data) != message.length:
        raise ProtocolError(
            f"{message.name} (0x{arbitration_id:03X}) must have {message.length} data bytes; "
            f"got {len(data)}"
        )
    try:
        values = message.decode(bytes(data), decode_choices=False, scaling=True)
    except (cantools.database.DecodeError, ValueError) as exc:
        raise ProtocolError(f"cannot decode {message.name}: {exc}") from exc
    for sig in message.signals:
        value = float(values[sig.name])
        # Half a resolution step of tolerance: ranges are physical, raw values integers.
        tol = 0.5 * abs(sig.scale)
        if not (sig.minimum - tol <= value <= sig.maximum + tol):
            raise ProtocolError(
                f"{message.name}.{sig.name} must lie in [{sig.minimum:g}, {sig.maximum:g}] "
                f"{sig.unit or ''}; got {value:g}".rstrip()
            )
    return message.name, {k: float(v) for k, v in values.items()}


@dataclass
class BridgeStats:
    """Frame counters of a bridge or client: received, accepted, malformed (by reason, with the
    last message), sent, and commands refused by the hand."""

    received: int = 0
    accepted: int = 0
    malformed: int = 0
    sent: int = 0
    refused: int = 0
    bus_errors: int = 0
    last_error: str = ""
    malformed_by_reason: dict[str, int] = field(default_factory=dict)


def _reason(message: str) -> str:
    if message.startswith("unknown CAN id"):
        return "unknown_id"
    if "data bytes" in message or "Wrong data size" in message:
        return "wrong_length"
    return "out_of_range"


class _CanNode:
    """What the bridge and the client share: sending one frame of the message set on their bus,
    a failed send reported to the node's ``_bus_failed``."""

    bus: Any
    stats: Any

    def _bus_failed(self, operation: str, exc: Exception) -> None:
        raise NotImplementedError

    def _send(self, name: str, signals: dict[str, float]) -> None:
        import can

        arbitration_id, data = encode_frame(name, signals)
        message = can.Message(arbitration_id=arbitration_id, data=data, is_extended_id=False)
        try:
            self.bus.send(message)
        except (can.CanError, OSError) as exc:
            self._bus_failed(f"send of {name}", exc)
            return
        self.stats.sent += 1


class CanBridge(_CanNode, BackgroundService):
    """Forward between a CAN bus and a hand, behind the safety layer.

    Args:
        bus: a python-can bus.
        hand: the hand endpoint (e.g. a :class:`~prosthesis_grasp.hardware.driver.MiaSerialDriver`).
        safety: limits and the safe state; heartbeat supervision is on by default
            (:data:`HEARTBEAT_TIMEOUT_S`, 300 ms).
        status_period_s: time between status frame sets, s (the DBC's status cycle time, 20 ms).
        heartbeat_period_s: time between bridge heartbeats, s (the DBC's, 100 ms).
        clock: monotonic time source, s.
    """

    def __init__(
        self,
        bus: Any,
        hand: HandInterface,
        *,
        safety: SafetyConfig | None = None,
        status_period_s: float = STATUS_PERIOD_S,
        heartbeat_period_s: float = BRIDGE_HEARTBEAT_PERIOD_S,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.bus = bus
        self.safe = SafeHand(
            hand, safety or SafetyConfig(heartbeat_timeout_s=HEARTBEAT_TIMEOUT_S), clock=clock
        )
        self._status_period = check_positive("status_period_s", status_period_s, unit="s")
        self._heartbeat_period = check_positive("heartbeat_period_s", heartbeat_period_s, unit="s")
        self._clock = clock
        self._next_status = -np.inf
        self._next_heartbeat = -np.inf
        self._counter = 0
        self.stats = BridgeStats()
        for stream in STREAM_CODES:
            self.safe.set_stream(stream, True)

    @property
    def faults(self) -> Fault:
        """The safety layer's fault and latch bits now set."""
        return self.safe.faults

    @property
    def fault_reason(self) -> str:
        """Why the first latched fault since the last reset tripped ("" if none)."""
        return self.safe.fault_reason

    def _bus_failed(self, operation: str, exc: Exception) -> None:
        self.stats.bus_errors += 1
        self.stats.last_error = f"CAN {operation} failed: {exc}"
        if self.safe.faults & Fault.BUS_ERROR:
            logger.debug("CAN %s failed again on %s: %s", operation, _bus_name(self.bus), exc)
            return
        self.safe.trip(
            Fault.BUS_ERROR,
            f"CAN {operation} failed on {_bus_name(self.bus)}: {type(exc).__name__}: {exc}",
        )

    def _recv(self, timeout: float) -> Any:
        import can

        try:
            return self.bus.recv(timeout=timeout)
        except (can.CanError, OSError) as exc:
            self._bus_failed("receive", exc)
            if timeout > 0.0:  # a bus that keeps failing must not spin the thread
                time.sleep(timeout)
            return None

    def _receive_all(
        self, limit: int = RECEIVE_BATCH, first: Any = None
    ) -> list[tuple[str, dict[str, float]]]:
        frames = []
        for k in range(limit):
            message = first if k == 0 and first is not None else self._recv(0.0)
            if message is None:
                break
            self.stats.received += 1
            try:
                if message.is_extended_id or message.is_remote_frame or message.is_error_frame:
                    raise ProtocolError(
                        f"unknown CAN id 0x{message.arbitration_id:X} (extended, remote or error "
                        f"frame); the message set uses standard data frames"
                    )
                frames.append(decode_frame(message.arbitration_id, bytes(message.data)))
            except ProtocolError as exc:
                self.stats.malformed += 1
                self.stats.last_error = str(exc)
                reason = _reason(str(exc))
                self.stats.malformed_by_reason[reason] = (
                    self.stats.malformed_by_reason.get(reason, 0) + 1
                )
                self.safe.note_malformed()
        return frames

    def service(self, now: float | None = None, *, block_s: float = 0.0) -> None:
        """Read and execute every waiting frame (MODE frames first), service the safe hand,
        send status and heartbeat frames when due.

        Args:
            now: the time (clock, s; default: read after any wait).
            block_s: wait up to this long for the first frame, s (0: do not wait), but no
                later than the next status frame is due.
        """
        first = None
        if block_s > 0.0:
            due = min(self._next_status, self._next_heartbeat) - self._clock()
            wait = min(block_s, due)
            if wait > 0.0:
                first = self._recv(wait)
        now = self._clock() if now is None else now
        frames = self._receive_all(first=first)
        # Stop, cancel and reset first: they win over motion commands of the same cycle.
        frames.sort(key=lambda f: f[0] != "MIA_MODE")
        refused_before = self.safe.stats.rejected
        for name, values in frames:
            self.stats.accepted += 1
            self._execute(name, values, now)
        self.stats.refused += self.safe.stats.rejected - refused_before
        self.safe.service(now)
        if now >= self._next_status:
            self._next_status = now + self._status_period
            self._publish_status()
        if now >= self._next_heartbeat:
            self._next_heartbeat = now + self._heartbeat_period
            self._send(
                "BRIDGE_HEARTBEAT",
                {
                    "COUNTER": self._counter,
                    "HAND_CONNECTED": int(self.safe.state().connected),
                    "LATCHED": int(self.safe.latched),
                },
            )

    def _execute(self, name: str, v: dict[str, float], now: float) -> None:
        safe = self.safe
        if name == "MIA_MODE":
            mode = MODES[int(v["MODE"])]
            if mode == "stop":
                safe.stop()
            elif mode == "cancel":
                safe.cancel()
            else:
                safe.reset(now)
        elif name == "CONTROLLER_HEARTBEAT":
            safe.heartbeat(now)
        elif name == "MIA_CMD_POSITION":
            safe.set_positions_rad([v["THUMB_POS"], v["MRL_POS"], v["INDEX_POS"]])
        elif name == "MIA_CMD_VELOCITY":
            try:
                safe.set_velocities_rad_s([v["THUMB_VEL"], v["MRL_VEL"], v["INDEX_VEL"]])
            except HardwareError as exc:
                self.stats.refused += 1
                self.stats.last_error = str(exc)
        elif name == "MIA_CMD_GRASP":
            action = ACTIONS[int(v["ACTION"])]
            percent = int(v["PERCENT"]) if action == "partial" else 100
            safe.grasp(GRASPS[int(v["GRASP"])], action, percent)
        else:  # a status frame from another bridge on the bus: not for us
            return

    def _publish_status(self) -> None:
        state = self.safe.state()
        self._counter = (self._counter + 1) % 256
        if np.all(np.isfinite(state.positions)):
            position = dict(self._clipped("MIA_STATUS_POSITION", "POS", state.positions_rad))
            self._send("MIA_STATUS_POSITION", {**position, "COUNTER": self._counter})
            if np.all(np.isfinite(state.speeds)):
                w = speed_units_to_rad_s(state.speeds, state.positions)
                self._send("MIA_STATUS_SPEED", self._clipped("MIA_STATUS_SPEED", "VEL", w))
        if np.all(np.isfinite(state.currents)):
            c = np.abs(state.currents)
            self._send("MIA_STATUS_CURRENT", self._clipped("MIA_STATUS_CURRENT", "CUR", c))
        if np.all(np.isfinite(state.strain)):
            for col, key in ((0, "NORMAL"), (1, "TANGENTIAL")):
                name = f"MIA_STATUS_FORCE_{key}"
                self._send(name, self._clipped(name, key, state.strain[:, col]))
        self._send(
            "MIA_STATUS_FAULT",
            {
                "FAULTS": int(self.safe.faults),
                "MALFORMED": min(self.stats.malformed, _SATURATE),
                "CLAMPED": min(self.safe.stats.clamped, _SATURATE),
                "REJECTED": min(self.safe.stats.rejected, _SATURATE),
            },
        )

    @staticmethod
    def _clipped(message: str, key: str, values: NDArray[np.float64]) -> dict[str, float]:
        """The three motors' signals of a status frame, clipped to their DBC ranges."""
        names = tuple(f"{motor}_{key}" for motor in _MOTORS)
        low, high = signal_ranges(message, names)
        clipped = np.clip(np.asarray(values, float), low, high)
        return {name: float(v) for name, v in zip(names, clipped, strict=True)}

    def start(self, period_s: float = 0.002, *, event_driven: bool = True) -> CanBridge:
        """Service the bridge in a background thread; return self.

        Event-driven (default), the thread blocks in the bus's ``recv`` and wakes as soon as
        a frame arrives (else after ``period_s``, or when a status frame is due): a command is
        forwarded without waiting for a polling tick, and an idle bridge costs no CPU time.
        Otherwise it polls every ``period_s`` s.
        """
        if self._thread is None:
            if event_driven:
                thread = ServiceThread(
                    lambda: self.service(block_s=period_s), 0.0, name="can-bridge"
                )
            else:
                thread = ServiceThread(self.service, period_s, name="can-bridge")
            self._thread = thread.start()
        return self


class CanHandClient(_CanNode):
    """The controller's side: send targets, grasps, stop/cancel/reset and heartbeats; read the
    bridge's status frames.

    Args:
        bus: a python-can bus on the same network as the bridge (or an endpoint of a shared
            handle, :mod:`prosthesis_grasp.hardware.bus`).
        heartbeat_period_s: time between heartbeats sent by :meth:`service`, s (the DBC's
            cycle time of CONTROLLER_HEARTBEAT, 100 ms).
        bridge_timeout_s: the bridge counts as lost after this long without its heartbeat, s
            (three of the DBC's bridge heartbeat periods, 300 ms).
        clock: monotonic time source, s.

    A bus send or receive that raises (``can.CanError``, ``OSError``) is counted in
    ``stats.bus_errors``; the first one since the client was built is logged and kept in
    :attr:`fault_reason` (the controller's commands stop reaching the bridge, whose watchdog and
    heartbeat supervision then put the hand in its safe state).
    """

    def __init__(
        self,
        bus: Any,
        *,
        heartbeat_period_s: float = CONTROLLER_HEARTBEAT_PERIOD_S,
        bridge_timeout_s: float = BRIDGE_TIMEOUT_S,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.bus = bus
        self._heartbeat_period = check_positive("heartbeat_period_s", heartbeat_period_s, unit="s")
        self._bridge_timeout = check_positive("bridge_timeout_s", bridge_timeout_s, unit="s")
        self._clock = clock
        self._next_heartbeat = -np.inf
        self._counter = 0
        self._last_bridge: float | None = None
        self._state = HandState()
        self._positions_rad = np.full(3, np.nan)
        self.faults = Fault.NONE
        self.bridge_counters: dict[str, int] = {}
        self.hand_connected = False
        self.stats = BridgeStats()
        #: Why the client's first bus operation failed ("" while none has).
        self.fault_reason = ""

    def _bus_failed(self, operation: str, exc: Exception) -> None:
        self.stats.bus_errors += 1
        self.stats.last_error = f"CAN {operation} failed: {exc}"
        if not self.fault_reason:
            self.fault_reason = (
                f"CAN {operation} failed on {_bus_name(self.bus)}: {type(exc).__name__}: {exc}"
            )
            logger.error("controller: %s", self.fault_reason)

    def set_positions_rad(self, rad: ArrayLike) -> None:
        """Send joint angle targets, rad (thumb, mrl, index), clipped to the frame's ranges."""
        q = as_array("joint angle targets", rad, (3,))
        name = "MIA_CMD_POSITION"
        self._send(name, CanBridge._clipped(name, "POS", q))

    def set_velocities_rad_s(self, omega: ArrayLike) -> None:
        """Send joint speed targets, rad/s, clipped to the frame's ranges."""
        w = as_array("joint speed targets", omega, (3,))
        name = "MIA_CMD_VELOCITY"
        self._send(name, CanBridge._clipped(name, "VEL", w))

    def grasp(self, grasp: str, action: str = "close", percent: int = 100) -> None:
        """Send a preset grasp command."""
        check_choice("grasp", grasp, GRASPS)
        check_choice("grasp action", action, ACTIONS)
        self._send(
            "MIA_CMD_GRASP",
            {"GRASP": GRASPS.index(grasp), "ACTION": ACTIONS.index(action), "PERCENT": percent},
        )

    def stop(self) -> None:
        """Hold the hand and latch it (until :meth:`reset`)."""
        self._send("MIA_MODE", {"MODE": MODES.index("stop")})

    def cancel(self) -> None:
        """Open the hand and latch it (until :meth:`reset`)."""
        self._send("MIA_MODE", {"MODE": MODES.index("cancel")})

    def reset(self) -> None:
        """Clear the bridge's latches and faults."""
        self._send("MIA_MODE", {"MODE": MODES.index("reset")})

    def heartbeat(self) -> None:
        """Send one heartbeat now."""
        self._counter = (self._counter + 1) % 256
        self._send("CONTROLLER_HEARTBEAT", {"COUNTER": self._counter})

    def service(self, now: float | None = None) -> None:
        """Send the heartbeat when due and read the waiting status frames (at most
        :data:`RECEIVE_BATCH`)."""
        now = self._clock() if now is None else now
        if now >= self._next_heartbeat:
            self._next_heartbeat = now + self._heartbeat_period
            self.heartbeat()
        self._read(now)

    def drain(self, now: float | None = None) -> int:
        """Read every waiting status frame, in batches of :data:`RECEIVE_BATCH`, without
        sending; return how many were read. A controller that paused (the bridge went on
        publishing) catches up with this before its loop resumes, so that its first cycles do
        not decode the backlog (a 10 s pause leaves about 3000 frames, 100 ms of decoding)."""
        now = self._clock() if now is None else now
        total = 0
        while True:
            read = self._read(now)
            total += read
            if read < RECEIVE_BATCH:
                return total

    def _read(self, now: float) -> int:
        """Read and apply up to :data:`RECEIVE_BATCH` waiting frames; return how many were
        read (a receive error ends the batch)."""
        import can

        for k in range(RECEIVE_BATCH):
            try:
                message = self.bus.recv(timeout=0.0)
            except (can.CanError, OSError) as exc:
                self._bus_failed("receive", exc)
                return k
            if message is None:
                return k
            self.stats.received += 1
            try:
                name, v = decode_frame(message.arbitration_id, bytes(message.data))
            except ProtocolError as exc:
                self.stats.malformed += 1
                self.stats.last_error = str(exc)
                continue
            self.stats.accepted += 1
            self._apply(name, v, now)
        return RECEIVE_BATCH

    def _apply(self, name: str, v: dict[str, float], now: float) -> None:
        from dataclasses import replace

        s = self._state
        if name == "MIA_STATUS_POSITION":
            self._positions_rad = np.array([v["THUMB_POS"], v["MRL_POS"], v["INDEX_POS"]])
            self._state = replace(s, positions=rad_to_units(self._positions_rad), time=now)
        elif name == "MIA_STATUS_CURRENT":
            cur = np.array([v["THUMB_CUR"], v["MRL_CUR"], v["INDEX_CUR"]])
            self._state = replace(s, currents=cur, time=now)
        elif name in ("MIA_STATUS_FORCE_NORMAL", "MIA_STATUS_FORCE_TANGENTIAL"):
            col = 0 if name.endswith("NORMAL") else 1
            key = "NORMAL" if col == 0 else "TANGENTIAL"
            strain = s.strain.copy()
            strain[:, col] = [v[f"THUMB_{key}"], v[f"MRL_{key}"], v[f"INDEX_{key}"]]
            self._state = replace(s, strain=strain, time=now)
        elif name == "MIA_STATUS_FAULT":
            self.faults = Fault(int(v["FAULTS"]))
            self.bridge_counters = {k: int(v[k]) for k in ("MALFORMED", "CLAMPED", "REJECTED")}
        elif name == "BRIDGE_HEARTBEAT":
            self._last_bridge = now
            self.hand_connected = bool(v["HAND_CONNECTED"])
            self._state = replace(s, connected=self.hand_connected)

    def bridge_alive(self, now: float | None = None) -> bool:
        """Whether a bridge heartbeat came within ``bridge_timeout_s``."""
        now = self._clock() if now is None else now
        return self._last_bridge is not None and now - self._last_bridge <= self._bridge_timeout

    def state(self) -> HandState:
        """The latest readings (positions in motor units, from the status angles)."""
        return self._state

    @property
    def positions_rad(self) -> NDArray[np.float64]:
        """The latest measured joint angles, rad."""
        return self._positions_rad.copy()
