"""CAN bus handles: opening one with clear errors, and one shared handle per channel.

Adapters such as PCAN and Kvaser allow one open handle per channel, so the bridge and the
controller of one process must not each open their own. :func:`open_shared_bus` opens one
python-can handle per (interface, channel) in the process, filtered to the ids of
``mia_can.dbc`` (:func:`dbc_can_filters`), and a :class:`can.Notifier` reads it in one thread
and hands every frame to the local endpoints (:meth:`SharedBus.endpoint`). An endpoint is a
``can.BusABC`` of its own (``send``, ``recv(timeout)``, filters, ``shutdown``), so
:class:`~prosthesis_grasp.hardware.can_bridge.CanBridge` and
:class:`~prosthesis_grasp.hardware.can_bridge.CanHandClient` take it as they take any bus.

A frame one endpoint sends goes out on the handle and to every other endpoint of the handle:
python-can does not hand a handle its own frames back, and on a real bus the other nodes see
it on the wire. A receive error of the handle (``can.CanError``, ``OSError``) is raised by the
next ``recv`` of every endpoint (the bridge latches ``BUS_ERROR``); the notifier keeps reading
after a pause of :data:`ERROR_BACKOFF_S`, so a bus that recovers carries frames again. A send
error is raised to the endpoint that sent.
"""

from __future__ import annotations

import collections
import logging
import threading
import time

import can
from can.typechecking import CanFilter, CanFilters

from prosthesis_grasp.errors import HardwareError, UnknownNameError

__all__ = [
    "ERROR_BACKOFF_S",
    "BusEndpoint",
    "SharedBus",
    "dbc_can_filters",
    "open_can_bus",
    "open_endpoint",
    "open_shared_bus",
]

logger = logging.getLogger(__name__)

#: Pause of the notifier's reader after a receive error, s (a failing bus must not spin it).
ERROR_BACKOFF_S = 0.05
#: Longest wait of the notifier's reader in one ``recv``, s (how soon it sees a shutdown).
_NOTIFIER_TIMEOUT_S = 0.1
_STANDARD_MASK = 0x7FF


def dbc_can_filters() -> list[CanFilter]:
    """python-can filters that pass exactly the standard ids of ``mia_can.dbc``."""
    from prosthesis_grasp.hardware.can_bridge import load_database

    return [
        CanFilter(can_id=m.frame_id, can_mask=_STANDARD_MASK, extended=False)
        for m in load_database().messages
    ]


def open_can_bus(
    interface: str, channel: str | None, *, can_filters: CanFilters | None = None
) -> can.BusABC:
    """Open a python-can bus.

    Args:
        interface: python-can interface (``virtual``, ``socketcan``, ``pcan``, ...).
        channel: its channel (``None``: python-can's configured default).
        can_filters: python-can receive filters (``None``: every frame).

    Raises:
        UnknownNameError: python-can has no such interface (the message lists those it has).
        HardwareError: the interface cannot open the channel (no such channel, the channel is
            down, the adapter's driver is missing); the message says how to check.
    """
    try:
        return can.Bus(interface=interface, channel=channel, can_filters=can_filters)
    except can.CanInterfaceNotImplementedError as exc:
        if interface not in can.VALID_INTERFACES:
            raise UnknownNameError(
                f"unknown python-can interface {interface!r}; python-can accepts: "
                f"{', '.join(sorted(can.VALID_INTERFACES))}"
            ) from exc
        raise HardwareError(
            f"python-can interface {interface!r} is not usable here: {exc}"
        ) from exc
    except (OSError, can.CanError) as exc:
        if interface == "socketcan":
            name = channel or "can0"
            hint = (
                f"check it with `ip link show {name}` (it must exist and be UP; errno 97 means "
                f"this kernel has no SocketCAN: `sudo modprobe can_raw`)"
            )
        else:
            hint = "check that the adapter is connected and its driver installed"
        raise HardwareError(
            f"CAN channel {channel!r} of interface {interface!r} is not available ({exc}); "
            f"{hint}; `--can virtual` needs no hardware"
        ) from exc


class BusEndpoint(can.BusABC):
    """One local user of a :class:`SharedBus`: a python-can bus whose frames come from the
    shared handle's notifier and whose sends go out on it (and to the other endpoints).

    Built by :meth:`SharedBus.endpoint` or :func:`open_endpoint`; :meth:`shutdown` releases
    it (and, for an endpoint of :func:`open_endpoint`, its use of the shared handle: the last
    one closes the handle).
    """

    def __init__(
        self,
        shared: SharedBus,
        name: str,
        can_filters: CanFilters | None = None,
        *,
        holds_handle: bool = False,
    ) -> None:
        self._shared = shared
        self._holds_handle = holds_handle
        self.name = name
        self.channel_info = f"{shared.channel_info} endpoint {name!r}"
        self._queue: collections.deque[can.Message | BaseException] = collections.deque()
        self._ready = threading.Condition()
        super().__init__(channel=shared.channel_info, can_filters=can_filters)

    def _deliver(self, item: can.Message | BaseException) -> None:
        with self._ready:
            self._queue.append(item)
            self._ready.notify()

    def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
        with self._ready:
            if not self._queue and not self._ready.wait_for(lambda: bool(self._queue), timeout):
                return None, False
            item = self._queue.popleft()
        if isinstance(item, BaseException):
            raise item
        return item, False

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        """Send a frame on the shared handle and hand it to the other local endpoints.

        Raises:
            can.CanError: the handle's send failed (or the endpoint is shut down).
        """
        self._shared._send(self, msg, timeout)

    def shutdown(self) -> None:
        """Release the endpoint (idempotent)."""
        if self._is_shutdown:
            return
        super().shutdown()
        self._shared._release(self)
        if self._holds_handle:
            self._shared.shutdown()

    @property
    def shared(self) -> SharedBus:
        """The shared handle this endpoint uses."""
        return self._shared


class SharedBus:
    """One python-can handle read by a :class:`can.Notifier` and shared by local endpoints.

    Args:
        bus: the open handle (the shared bus owns it and shuts it down).
        key: its entry in :func:`open_shared_bus`'s registry (``None``: not registered).
    """

    def __init__(self, bus: can.BusABC, *, key: tuple[str, str | None] | None = None) -> None:
        self.bus = bus
        self.channel_info = str(getattr(bus, "channel_info", None) or type(bus).__name__)
        self._key = key
        self._lock = threading.Lock()
        self._send_lock = threading.Lock()
        self._endpoints: list[BusEndpoint] = []
        self._users = 0
        self._closed = False
        #: The latest receive error of the handle (``None`` if none yet).
        self.error: BaseException | None = None
        #: Receive errors of the handle so far.
        self.errors = 0
        self._notifier = can.Notifier(bus, [self], timeout=_NOTIFIER_TIMEOUT_S)

    # ------------------------------------------------------------------ the notifier's listener

    def __call__(self, msg: can.Message) -> None:
        """Hand a received frame to every endpoint."""
        with self._lock:
            endpoints = list(self._endpoints)
        for endpoint in endpoints:
            endpoint._deliver(msg)

    def on_error(self, exc: Exception) -> None:
        """A receive of the handle raised: every endpoint's next ``recv`` raises it."""
        self.error = exc
        self.errors += 1
        if self.errors == 1:
            logger.error("CAN receive failed on %s: %s", self.channel_info, exc)
        with self._lock:
            endpoints = list(self._endpoints)
        for endpoint in endpoints:
            endpoint._deliver(exc)
        time.sleep(ERROR_BACKOFF_S)

    def stop(self) -> None:
        """Called by the notifier when it stops (nothing to flush)."""

    # ------------------------------------------------------------------ endpoints

    def endpoint(
        self,
        name: str,
        can_filters: CanFilters | None = None,
        *,
        holds_handle: bool = False,
    ) -> BusEndpoint:
        """A new local endpoint of this handle (``name`` tells endpoints apart in messages);
        with ``holds_handle`` its :meth:`~BusEndpoint.shutdown` also releases one use of the
        handle (:meth:`shutdown`).

        Raises:
            HardwareError: the shared bus has been shut down.
        """
        with self._lock:
            if self._closed:
                raise HardwareError(
                    f"the shared CAN bus {self.channel_info} is shut down; open it again"
                )
            endpoint = BusEndpoint(self, name, can_filters, holds_handle=holds_handle)
            self._endpoints.append(endpoint)
        return endpoint

    @property
    def endpoints(self) -> tuple[BusEndpoint, ...]:
        """The endpoints not shut down."""
        with self._lock:
            return tuple(self._endpoints)

    def _send(self, sender: BusEndpoint, msg: can.Message, timeout: float | None) -> None:
        if self._closed:
            raise can.CanOperationError(f"the shared CAN bus {self.channel_info} is shut down")
        with self._send_lock:
            self.bus.send(msg, timeout=timeout)
        with self._lock:
            others = [e for e in self._endpoints if e is not sender]
        for endpoint in others:
            endpoint._deliver(_echo(msg, self.channel_info))

    def _release(self, endpoint: BusEndpoint) -> None:
        with self._lock:
            if endpoint in self._endpoints:
                self._endpoints.remove(endpoint)

    # ------------------------------------------------------------------ lifetime

    def _acquire(self) -> SharedBus:
        with self._lock:
            self._users += 1
        return self

    def shutdown(self) -> None:
        """Release one user of the handle; the last one (or any, on an unregistered shared
        bus) stops the notifier, shuts down every endpoint and the handle. Idempotent."""
        with _registry_lock:
            with self._lock:
                if self._closed:
                    return
                self._users = max(0, self._users - 1)
                if self._key is not None and self._users > 0:
                    return
                self._closed = True
                endpoints, self._endpoints = self._endpoints, []
            if self._key is not None and _registry.get(self._key) is self:
                del _registry[self._key]
        self._notifier.stop(timeout=5 * _NOTIFIER_TIMEOUT_S)
        for endpoint in endpoints:
            endpoint.shutdown()
        self.bus.shutdown()

    def __enter__(self) -> SharedBus:
        return self

    def __exit__(self, *exc: object) -> None:
        self.shutdown()


def _echo(msg: can.Message, channel: str) -> can.Message:
    """The copy of a sent frame that another local endpoint receives."""
    return can.Message(
        timestamp=time.time(),
        arbitration_id=msg.arbitration_id,
        is_extended_id=msg.is_extended_id,
        is_remote_frame=msg.is_remote_frame,
        is_error_frame=msg.is_error_frame,
        dlc=msg.dlc,
        data=bytes(msg.data),
        is_fd=msg.is_fd,
        is_rx=True,
        channel=channel,
    )


_registry: dict[tuple[str, str | None], SharedBus] = {}
_registry_lock = threading.Lock()


def open_shared_bus(
    interface: str,
    channel: str | None,
    *,
    can_filters: CanFilters | None = None,
) -> SharedBus:
    """The process's shared handle of a channel: opened on the first call (with
    :func:`open_can_bus`, filtered to the DBC's ids unless ``can_filters`` is given), the same
    one on later calls until every caller has called :meth:`SharedBus.shutdown`.

    Raises:
        UnknownNameError, HardwareError: as :func:`open_can_bus`.
    """
    key = (interface, channel)
    with _registry_lock:
        shared = _registry.get(key)
        if shared is None:
            filters = dbc_can_filters() if can_filters is None else can_filters
            shared = SharedBus(open_can_bus(interface, channel, can_filters=filters), key=key)
            _registry[key] = shared
        return shared._acquire()


def open_endpoint(
    interface: str,
    channel: str | None,
    name: str,
    *,
    can_filters: CanFilters | None = None,
) -> BusEndpoint:
    """A local endpoint of the process's shared handle of a channel (:func:`open_shared_bus`);
    shutting the endpoint down releases its use of the handle, the last one closes it.

    The bridge and the controller of one process each take one: ``CanBridge(open_endpoint(
    interface, channel, "bridge"), driver)`` and ``CanHandClient(open_endpoint(interface,
    channel, "client"))`` share one python-can handle.

    Raises:
        UnknownNameError, HardwareError: as :func:`open_can_bus`.
    """
    shared = open_shared_bus(interface, channel, can_filters=can_filters)
    try:
        return shared.endpoint(name, holds_handle=True)
    except BaseException:
        shared.shutdown()
        raise
