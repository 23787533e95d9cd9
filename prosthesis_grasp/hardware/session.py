"""A hardware-in-the-loop bridge session: the real-time loop camera -> perception -> policy ->
trigger -> driver over CAN, the bridge, the serial link (a pty) and the simulated firmware
driving the MuJoCo hand.

Chain of one command: the loop's driver stage -> :class:`CanHandClient` -> CAN bus (python-can,
``virtual`` by default) -> :class:`CanBridge` (behind the safety layer) -> :class:`MiaSerialDriver`
-> pty -> :class:`SimulatedMiaFirmware` -> :class:`MujocoHandPlant`. The camera renders the wrist
depth camera of the plant's scene; perception turns it into the fused cloud (hand frame, m).

A policy is a callable ``policy(cloud, positions_rad) -> joint targets (rad, thumb, mrl,
index)``; a policy *loader* is a callable ``loader(session) -> policy``, named on the command line
as ``scripted`` (the default, :class:`ScriptedGraspPolicy`), ``rule_based``, ``close_at_goal``,
``shipped`` (:mod:`prosthesis_grasp.hardware.agents`) or ``module:function``
(:func:`resolve_policy_loader`).

Loop rates: a session runs between :func:`rate_range`'s bounds. The lowest rate sends
:data:`COMMANDS_PER_TIMEOUT` commands (and heartbeats) within the bridge's watchdog and heartbeat
timeouts, so that one late command does not trip them; the highest is what the hand's serial link
carries: each cycle can put one position command per motor on the 115200-baud line, beside the
driver's keep-alive and stream switches every 500 ms (docs/MIA_HAND.md, "Serial protocol" and
"Timing and control"). A run that trips the watchdog, loses the heartbeat or the hand, reads
malformed frames or overruns more than ``max_overrun_fraction`` of its cycles has failed
(:meth:`BridgeSession.failure`). Ctrl-C ends a run: the loop stops, the hand is stopped (the
bridge holds every motor and latches) and the run's statistics are kept.
"""

from __future__ import annotations

import collections
import importlib
import itertools
import logging
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, TypeGuard

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice, check_positive, check_range
from prosthesis_grasp.errors import ConfigError, HardwareError, UnknownNameError
from prosthesis_grasp.hardware.driver import KEEPALIVE_PERIOD_S
from prosthesis_grasp.hardware.mujoco_plant import TABLE_TOP_Z, MujocoHandPlant, MujocoPlantConfig
from prosthesis_grasp.hardware.presets import preset_units
from prosthesis_grasp.hardware.realtime import LoopStats, RealtimeLoop, Tick
from prosthesis_grasp.hardware.safety import Fault
from prosthesis_grasp.hardware.serial_protocol import (
    COMMAND_BYTES,
    STREAM_CODES,
    PositionCommand,
    SpeedCommand,
)
from prosthesis_grasp.hardware.transmission import MOTOR_NAMES, units_to_rad
from prosthesis_grasp.hardware.transport import MIA_BAUD_RATE

logger = logging.getLogger(__name__)

__all__ = [
    "DEFAULT_POLICY",
    "HANDOVER_START_M",
    "MAX_OVERRUN_FRACTION",
    "MAX_RATE_HZ",
    "RUN_FAULTS",
    "BridgeSession",
    "Observation",
    "Policy",
    "ScriptedGraspPolicy",
    "SessionConfig",
    "load_scripted_policy",
    "match_deliveries",
    "open_can_bus",
    "rate_range",
    "resolve_policy_loader",
]

#: A policy: (fused cloud float32 (N, 5) hand frame, motor angles rad (3,)) -> targets rad (3,).
Policy = Callable[[NDArray[np.float32], NDArray[np.float64]], NDArray[np.float64]]
#: The loader used when ``--policy`` is not given.
DEFAULT_POLICY = "scripted"
#: Normal strain (counts) above which a finger group counts as touching (2 N at the simulator's
#: 50 counts/N).
CONTACT_COUNTS = 100.0
_channels = itertools.count()
#: Levels of the delivery probe's MRL dither (:meth:`BridgeSession.probe_driver`): values repeat
#: every 5 cycles (100 ms at 50 Hz), longer than any delivery.
PROBE_LEVELS = 5
#: Default start of the object's hand-over, world offset from its grasp position, m: 25 cm out
#: along the palm normal (world +y), in the wrist camera's view (the simulator's choice).
HANDOVER_START_M = (0.0, 0.25, 0.0)
#: Commands (and heartbeats) a timeout must span at the lowest loop rate: one may be late or lost.
COMMANDS_PER_TIMEOUT = 2
#: Bytes per second of the hand's serial link: 115200 baud, 10 bits a byte (start, 8 data, stop;
#: docs/MIA_HAND.md, "Serial protocol").
SERIAL_BYTES_PER_S = MIA_BAUD_RATE / 10
#: Link bytes per second of the driver's keep-alive and the stream switches it re-sends with it
#: (the bridge switches every stream on), once per KEEPALIVE_PERIOD_S.
KEEPALIVE_BYTES_PER_S = (1 + len(STREAM_CODES)) * COMMAND_BYTES / KEEPALIVE_PERIOD_S
#: Highest loop rate, Hz: one position command per motor each cycle fills the rest of the link
#: (210 Hz). Faster, commands queue up behind the serial line and arrive ever later.
MAX_RATE_HZ = (SERIAL_BYTES_PER_S - KEEPALIVE_BYTES_PER_S) / (len(MOTOR_NAMES) * COMMAND_BYTES)
#: Largest fraction of a run's cycles that may overrun their period before the run has failed.
MAX_OVERRUN_FRACTION = 0.05
#: Fault bits of the bridge's safety layer that make a run a failure (the stop and cancel
#: latches are commands, clamping is the safety layer doing its work).
RUN_FAULTS = Fault.WATCHDOG | Fault.HEARTBEAT_LOST | Fault.HAND_LOST | Fault.MALFORMED


def rate_range(watchdog_timeout_s: float, heartbeat_timeout_s: float) -> tuple[float, float]:
    """The loop rates (Hz) a session accepts with these bridge timeouts (s): at least
    :data:`COMMANDS_PER_TIMEOUT` periods within the shorter timeout, at most :data:`MAX_RATE_HZ`.
    """
    return COMMANDS_PER_TIMEOUT / min(watchdog_timeout_s, heartbeat_timeout_s), MAX_RATE_HZ


@dataclass(frozen=True)
class SessionConfig:
    """Settings of a :class:`BridgeSession`.

    Attributes:
        plant: the MuJoCo hand and its object (default: ``cylinder_03`` handed over into the
            grasp from :data:`HANDOVER_START_M`, as a person would offer it).
        can_interface: python-can interface (``virtual``, ``socketcan``, ``pcan``, ...).
        can_channel: bus channel; ``None``: a fresh channel name on ``virtual``, python-can's
            configured default on other interfaces.
        rate_hz: loop rate, Hz, within :func:`rate_range` of the two timeouts (10-210 Hz with
            the defaults).
        mode: EMG trigger autonomy, ``autonomous`` or ``confirm``.
        seed: seed of every random draw (EMG signal and user, perception noise and sampling).
        reach_radius_m: an object point nearer than this to the grasp point (hand frame) is in
            reach, m (8 cm: the camera still sees the handed-over object 5-9 cm from its grasp
            position and nothing nearer than its 0.1 m range).
        reach_points: observed points in reach needed to count the object as in reach.
        approach_start_s: loop time at which the user starts the approach (initiates), s.
        n_observed: observed points of the cloud.
        n_imagined: imagined hand points of the cloud.
        max_slew_units_per_s: the bridge's slew limits, motor units/s (``None``: the safety
            layer's defaults, the motors' full speed).
        watchdog_timeout_s: the bridge's command watchdog, s (the safety layer's 0.2 s: ten
            missed 50 Hz periods).
        heartbeat_timeout_s: the bridge's controller-heartbeat timeout, s (0.3 s: three missed
            heartbeats of the client's 0.1 s period).
        switch_interval_s: the interpreter's thread switch interval while the session runs, s
            (``sys.setswitchinterval``; restored by :meth:`BridgeSession.close`), or ``None``
            to leave it. The loop, the bridge and the firmware are threads of one process:
            with CPython's default 5 ms a thread that is ready waits up to 5 ms for the GIL,
            on each hop of a command (client -> bridge -> firmware).
        max_overrun_fraction: largest fraction of cycles that may overrun before a run has
            failed (:meth:`BridgeSession.failure`).
    """

    plant: MujocoPlantConfig = field(
        default_factory=lambda: MujocoPlantConfig(
            placement="held", handover_start_m=HANDOVER_START_M
        )
    )
    can_interface: str = "virtual"
    can_channel: str | None = None
    rate_hz: float = 50.0
    mode: str = "autonomous"
    seed: int = 0
    reach_radius_m: float = 0.08
    reach_points: int = 30
    approach_start_s: float = 0.2
    n_observed: int = 512
    n_imagined: int = 96
    max_slew_units_per_s: tuple[float, float, float] | None = None
    watchdog_timeout_s: float = 0.2
    heartbeat_timeout_s: float = 0.3
    switch_interval_s: float | None = 0.0005
    max_overrun_fraction: float = MAX_OVERRUN_FRACTION

    def __post_init__(self) -> None:
        if not isinstance(self.plant, MujocoPlantConfig):
            raise ConfigError(f"plant must be a MujocoPlantConfig; got {type(self.plant)!r}")
        if self.plant.camera is None:
            raise ConfigError("a bridge session needs the plant's wrist camera; got camera=None")
        check_positive("watchdog_timeout_s", self.watchdog_timeout_s, unit="s")
        check_positive("heartbeat_timeout_s", self.heartbeat_timeout_s, unit="s")
        low, high = rate_range(self.watchdog_timeout_s, self.heartbeat_timeout_s)
        if low > high:
            raise ConfigError(
                f"a {min(self.watchdog_timeout_s, self.heartbeat_timeout_s):g} s watchdog or "
                f"heartbeat timeout needs a loop rate of at least {low:g} Hz, above the "
                f"{high:g} Hz the serial link carries; timeouts must be at least "
                f"{COMMANDS_PER_TIMEOUT / high:.3g} s"
            )
        rate = float(self.rate_hz)
        if not (np.isfinite(rate) and low <= rate <= high):
            raise ConfigError(
                f"rate_hz must lie in [{low:g}, {high:g}] Hz with a {self.watchdog_timeout_s:g} s "
                f"watchdog and a {self.heartbeat_timeout_s:g} s heartbeat timeout (at least "
                f"{COMMANDS_PER_TIMEOUT} commands per timeout; at most the position commands the "
                f"{MIA_BAUD_RATE}-baud serial link carries); got {self.rate_hz!r} Hz"
            )
        check_choice("autonomy mode", self.mode, ("autonomous", "confirm"))
        check_range("reach_radius_m", self.reach_radius_m, 0.01, 0.5, unit="m")
        if self.reach_points < 1:
            raise ConfigError(f"reach_points must be >= 1; got {self.reach_points}")
        check_positive("approach_start_s", self.approach_start_s, unit="s", allow_zero=True)
        check_range("max_overrun_fraction", self.max_overrun_fraction, 0.0, 1.0)
        if self.switch_interval_s is not None:
            check_range("switch_interval_s", self.switch_interval_s, 1e-5, 0.1, unit="s")


@dataclass
class Observation:
    """What the perception stage hands on: the fused cloud (hand frame, m, float32), the
    measured motor angles (rad; zeros before the first status frame), and whether the object is
    within reach in the cloud."""

    tick: Tick
    cloud: NDArray[np.float32]
    positions_rad: NDArray[np.float64]
    in_reach: bool


class ScriptedGraspPolicy:
    """Close the cylindrical preset once the object has been seen within reach in the cloud
    and the approach has reached its goal; open before.

    The wrist depth camera sees nothing nearer than its minimum range (0.1 m for the
    PicoFlexx, seed 004 Table 4.2), so an object in the grasp is out of its view: the policy
    latches the sighting and closes at the approach's goal time, as the grasp environment's
    baselines close when the approach reaches its goal.

    Args:
        grasp_point: the grasp point in the hand frame, m.
        reach_radius_m: reach radius around it, m.
        reach_points: observed points in reach needed.
        time_to_goal: returns the time left until the approach's goal, s (default: always 0,
            close as soon as the object is seen in reach).

    Attributes:
        seen: whether the object has been seen in reach (latched until :meth:`reset`).
    """

    def __init__(
        self,
        grasp_point: NDArray[np.float64],
        reach_radius_m: float,
        reach_points: int,
        time_to_goal: Callable[[], float] | None = None,
    ) -> None:
        self.grasp_point = np.asarray(grasp_point, float)
        self.reach_radius_m = reach_radius_m
        self.reach_points = reach_points
        self.time_to_goal = time_to_goal or (lambda: 0.0)
        self.closed = units_to_rad(preset_units("cylindrical"))
        self.seen = False

    def reset(self) -> None:
        """Forget the sighting (a new approach)."""
        self.seen = False

    def in_reach(self, cloud: NDArray[np.float32]) -> bool:
        """Whether at least ``reach_points`` observed points lie within the reach radius."""
        observed = cloud[:, 3] > 0.5  # one-hot label: column 3 marks observed rows
        d2 = np.sum((cloud[:, :3] - self.grasp_point) ** 2, axis=1)
        return int(np.count_nonzero(observed & (d2 < self.reach_radius_m**2))) >= self.reach_points

    def __call__(
        self, cloud: NDArray[np.float32], positions_rad: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Joint targets, rad: the cylindrical preset once seen in reach and at the goal, the
        open pose otherwise."""
        self.seen = self.seen or self.in_reach(cloud)
        return self.closed.copy() if self.seen and self.time_to_goal() <= 0.0 else np.zeros(3)


def load_scripted_policy(session: BridgeSession) -> Policy:
    """The default policy loader: a :class:`ScriptedGraspPolicy` on the session's plant."""
    cfg = session.config
    return ScriptedGraspPolicy(
        session.plant.grasp_point_hand, cfg.reach_radius_m, cfg.reach_points, session.time_to_goal
    )


def resolve_policy_loader(name: str) -> Callable[[BridgeSession], Policy]:
    """Return the policy loader a name stands for: a named one (``scripted``, ``rule_based``,
    ``close_at_goal``, ``shipped``; :data:`~prosthesis_grasp.hardware.agents.NAMED_POLICIES`) or
    one imported from ``module:function``.

    Raises:
        ConfigError: neither a known name nor of that form, or the module or function cannot be
            found, or it is not callable.
    """
    from prosthesis_grasp.hardware.agents import NAMED_POLICIES

    if name in NAMED_POLICIES:
        return NAMED_POLICIES[name]
    module_name, sep, attr = name.partition(":")
    if not sep or not module_name or not attr:
        raise ConfigError(
            f"a policy is one of {sorted(NAMED_POLICIES)} or a loader named 'module:function'; "
            f"got {name!r}"
        )
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise ConfigError(f"cannot import policy module {module_name!r}: {exc}") from exc
    loader = getattr(module, attr, None)
    if not callable(loader):
        raise ConfigError(f"module {module_name!r} has no callable {attr!r}")
    return loader


def open_can_bus(interface: str, channel: str | None) -> Any:
    """Open a python-can bus.

    Raises:
        UnknownNameError: python-can has no such interface (the message lists those it has).
        HardwareError: the interface cannot open the channel (no such channel, the channel is
            down, the adapter's driver is missing); the message says how to check.
    """
    import can

    try:
        return can.Bus(interface=interface, channel=channel)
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


class BridgeSession:
    """Everything of one hardware-in-the-loop run, wired and started; :meth:`close` stops it.

    Args:
        config: the settings.
        policy_loader: ``loader(session) -> policy`` (default :func:`load_scripted_policy`).

    Attributes:
        plant, firmware, driver, bridge, client: the chain (module docstring).
        pipeline: the perception pipeline on the plant's model.
        trigger: the EMG trigger with its simulated source.
        delivery: (client send time, firmware receive time) of each probed command, s.
    """

    def __init__(
        self,
        config: SessionConfig | None = None,
        policy_loader: Callable[[BridgeSession], Policy] | None = None,
    ) -> None:
        from prosthesis_grasp.emg import EmgTrigger, SimulatedSource, TriggerConfig, UserConfig
        from prosthesis_grasp.hardware.can_bridge import CanBridge, CanHandClient
        from prosthesis_grasp.hardware.driver import MiaSerialDriver
        from prosthesis_grasp.hardware.safety import SafetyConfig
        from prosthesis_grasp.hardware.sim_hand import SimulatedMiaFirmware
        from prosthesis_grasp.hardware.transport import SerialTransport, open_pty_pair
        from prosthesis_grasp.perception import PerceptionConfig, PerceptionPipeline
        from prosthesis_grasp.perception.camera import camera_preset

        self.config = cfg = config or SessionConfig()
        self._closers: list[Callable[[], None]] = []
        self._started = False
        try:
            # The buses first: a wrong interface or channel fails before the scene is built.
            channel = cfg.can_channel
            if channel is None and cfg.can_interface == "virtual":
                channel = f"bridge-{next(_channels)}"
            self._bus_bridge = open_can_bus(cfg.can_interface, channel)
            self._closers.append(self._bus_bridge.shutdown)
            self._bus_client = open_can_bus(cfg.can_interface, channel)
            self._closers.append(self._bus_client.shutdown)
            self.plant = MujocoHandPlant(cfg.plant)
            master, path = open_pty_pair()
            self.firmware = SimulatedMiaFirmware(self.plant, master, clock=time.monotonic)
            # Room for a minute of commands at 50 Hz and more (the delivery probe reads it).
            self.firmware.log = collections.deque(maxlen=1 << 17)
            self._closers.append(self.firmware.close)
            self.driver = MiaSerialDriver(SerialTransport(path))
            self._closers.append(self.driver.close)
            limits: dict[str, Any] = {"watchdog_timeout_s": cfg.watchdog_timeout_s}
            if cfg.max_slew_units_per_s is not None:
                limits["max_slew_units_per_s"] = cfg.max_slew_units_per_s
            safety = SafetyConfig(heartbeat_timeout_s=cfg.heartbeat_timeout_s, **limits)
            self.bridge = CanBridge(self._bus_bridge, self.driver, safety=safety)
            self.client = CanHandClient(self._bus_client)
            camera = camera_preset(str(cfg.plant.camera))
            self.pipeline = PerceptionPipeline(
                self.plant.model,
                str(self.plant.camera_name),
                PerceptionConfig(
                    camera=camera,
                    see_hand=False,  # the cloud's observed part holds the scene only
                    table_height=TABLE_TOP_Z,
                    n_observed=cfg.n_observed,
                    n_imagined=cfg.n_imagined,
                ),
                hand_bodies=self.plant.hand_bodies,
            )
            self._closers.append(self.pipeline.close)
            rng = np.random.default_rng(cfg.seed)
            cal_rng, emg_rng, self._perception_rng = rng.spawn(3)
            source = SimulatedSource(user=UserConfig(autonomy=cfg.mode))
            trigger_config = TriggerConfig.for_rate(source.fs_hz, mode=cfg.mode)
            self.trigger = EmgTrigger(
                trigger_config, source.calibrate(trigger_config, cal_rng), source
            )
            self.trigger.reset(emg_rng)
            self.pipeline.reset(self._perception_rng)
            #: The reach test on the cloud (the scripted policy's, whatever policy runs).
            self.reach = ScriptedGraspPolicy(
                self.plant.grasp_point_hand, cfg.reach_radius_m, cfg.reach_points
            )
            self.policy = (policy_loader or load_scripted_policy)(self)
        except BaseException:
            self.close()
            raise
        self.delivery: list[tuple[float, float]] = []
        self._probe: list[tuple[float, int]] = []
        self._notified: set[str] = set()
        #: Loop times (s) at which the object was first in reach and the grasp first closed.
        self.in_reach_at: float | None = None
        self.grasp_closed_at: float | None = None
        #: Plant (physics) time at which the grasp first closed, s.
        self.grasp_closed_plant_s: float | None = None
        #: Whether :meth:`stop_hand` confirmed the stop after an interrupted run (``None``: no
        #: run was interrupted).
        self.hand_stopped: bool | None = None

    # ------------------------------------------------------------------ lifetime

    def start(self) -> BridgeSession:
        """Start the firmware and bridge threads and the driver's stream switches; set the
        thread switch interval (``switch_interval_s``)."""
        if self.config.switch_interval_s is not None:
            previous = sys.getswitchinterval()
            sys.setswitchinterval(self.config.switch_interval_s)
            self._closers.append(lambda: sys.setswitchinterval(previous))
        self.firmware.start()
        self._closers.insert(0, self.firmware.stop)
        self.bridge.start()
        self._closers.insert(0, self.bridge.stop)
        self._started = True
        return self

    def close(self) -> None:
        """Stop the hand (:meth:`stop_hand`) if the session has started, then every thread, and
        release every resource (idempotent)."""
        if self._started and not self.bridge.safe.faults & Fault.STOPPED:
            try:
                self.stop_hand()
            except Exception as exc:  # a broken bus or hand must not keep the rest open
                logger.warning("could not stop the hand on close: %s", exc)
        self._started = False
        closers, self._closers = self._closers, []
        for closer in closers:
            closer()

    def stop_hand(self, timeout_s: float = 0.5) -> bool:
        """Send the stop command over CAN, as a controller would: the bridge holds every motor
        (speed 0) and latches until a reset. Wait up to ``timeout_s`` for the bridge to latch
        and the hand's firmware to receive speed 0 for every motor.

        Returns:
            Whether both happened within ``timeout_s``.
        """
        sent = time.monotonic()
        self.client.stop()
        deadline = sent + timeout_s
        while time.monotonic() < deadline:
            if self.bridge.safe.faults & Fault.STOPPED and self._held_since(sent):
                return True
            time.sleep(0.002)
        return False

    def _held_since(self, since: float) -> bool:
        """Whether the firmware has logged speed 0 for every motor since ``since`` (s)."""
        held = {
            c.motor
            for t, c in list(self.firmware.log)
            if t >= since and isinstance(c, SpeedCommand) and c.speed == 0
        }
        return held >= set(MOTOR_NAMES)

    def __enter__(self) -> BridgeSession:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ stages

    def camera(self, tick: Tick) -> tuple[Tick, Any, NDArray[np.float64]]:
        """Render the wrist depth image (m) of the plant's current state."""
        data = self.plant.snapshot()
        return tick, data, self.pipeline.render_depth(data)

    def perception(self, frame: tuple[Tick, Any, NDArray[np.float64]]) -> Observation:
        """Depth -> fused cloud (hand frame), measured motor angles, the reach test."""
        from prosthesis_grasp.perception.fusion import fuse

        tick, data, depth = frame
        observed, filled = self.pipeline.observed_points(data, depth, self._perception_rng)
        imagined = self.pipeline.imagined_points(data)
        cloud = fuse(observed, filled, imagined, mode="onehot")
        measured = self.client.positions_rad
        positions = np.where(np.isfinite(measured), measured, 0.0)
        return Observation(tick, cloud, positions, self.reach.in_reach(cloud))

    def act(self, obs: Observation) -> tuple[Observation, NDArray[np.float64]]:
        """Run the policy."""
        return obs, np.asarray(self.policy(obs.cloud, obs.positions_rad), float)

    def gate(self, act: tuple[Observation, NDArray[np.float64]]) -> NDArray[np.float64]:
        """Advance the EMG trigger by one period, report episode events, mask the targets:
        open on a cancel or release, no closing beyond the measured pose unless allowed."""
        from prosthesis_grasp.emg import EpisodeEvent

        obs, targets = act
        trigger = self.trigger
        t = obs.tick.index / self.config.rate_hz
        if t >= self.config.approach_start_s:
            self._notify_once(EpisodeEvent.APPROACH_STARTED)
        if obs.in_reach:
            if self.in_reach_at is None:
                self.in_reach_at = t
            self._notify_once(EpisodeEvent.NEAR_GOAL)
        trigger.advance(1.0 / self.config.rate_hz)
        strain = self.client.state().strain[:, 0]
        if self.grasp_closed_at is None and self.in_grasp(strain):
            self.grasp_closed_at = t
            self.grasp_closed_plant_s = self.plant.time
            self._notify_once(EpisodeEvent.GRASP_CLOSED)
        if trigger.opening_requested:
            return np.zeros(3)
        if not trigger.closing_allowed:
            current = obs.positions_rad
            return np.where(np.abs(targets) > np.abs(current), current, targets)
        return targets

    def _notify_once(self, event: Any) -> None:
        if event.value not in self._notified:
            self._notified.add(event.value)
            self.trigger.notify(event)

    @staticmethod
    def in_grasp(strain_normal: NDArray[np.float64]) -> bool:
        """Whether the thumb and another finger group press (normal strain, counts)."""
        touching = np.nan_to_num(strain_normal) > CONTACT_COUNTS
        return bool(touching[0] and (touching[1] or touching[2]))

    def drive(self, targets: NDArray[np.float64]) -> NDArray[np.float64]:
        """Service the CAN client (status in, heartbeat out) and send the targets; the send
        time (monotonic clock, s) is kept for the delivery probe."""
        self.client.service()
        self.client.set_positions_rad(targets)
        return targets

    def time_to_goal(self) -> float:
        """Time left until the object reaches its grasp position, s (plant time; 0 without a
        hand-over)."""
        cfg = self.plant.config
        if not any(cfg.handover_start_m):
            return 0.0
        return max(cfg.handover_delay_s + cfg.handover_duration_s - self.plant.time, 0.0)

    def stages(self) -> list[tuple[str, Callable[[Any], Any]]]:
        """The loop's stages in order."""
        return [
            ("camera", self.camera),
            ("perception", self.perception),
            ("policy", self.act),
            ("trigger", self.gate),
            ("driver", self.drive),
        ]

    def probe_driver(self, levels: int = PROBE_LEVELS) -> Callable[[NDArray[np.float64]], Any]:
        """A driver stage that adds ``k % levels`` motor units to the MRL target of cycle ``k``
        and records the send time, so that each cycle's command can be told apart in the
        firmware's command log (:meth:`delivery_times`). Needs slew limits high enough that
        the bridge forwards each target at once."""
        from prosthesis_grasp.hardware.transmission import rad_to_units

        def drive(targets: NDArray[np.float64]) -> NDArray[np.float64]:
            units = np.rint(rad_to_units(np.asarray(targets, float)))
            units[1] = min(max(units[1], 10.0), 255.0 - levels) + len(self._probe) % levels
            self.client.service()
            sent = time.monotonic()
            self.client.set_positions_rad(units_to_rad(units))
            self._probe.append((sent, int(units[1])))
            return targets

        return drive

    def delivery_times(self) -> NDArray[np.float64]:
        """Time (monotonic clock, s) at which each probed command, or a newer one that
        superseded it, reached the firmware (:func:`match_deliveries`), in probe order."""
        log = [(t, c.position) for t, c in list(self.firmware.log) if _is_mrl_position(c)]
        return match_deliveries(
            self.probe_send_times(),
            np.array([v for _, v in self._probe], float),
            np.array([t for t, _ in log], float),
            np.array([v for _, v in log], float),
        )

    def probe_send_times(self) -> NDArray[np.float64]:
        """Send time (monotonic clock, s) of each probed command, in probe order."""
        return np.array([sent for sent, _ in self._probe])

    def delivery_latencies(self) -> tuple[NDArray[np.float64], int]:
        """Latency (s) from each probed send to the firmware's log of that MRL position
        command, and the number of probes never found in the log."""
        received = self.delivery_times()
        found = np.isfinite(received)
        return received[found] - self.probe_send_times()[found], int(np.count_nonzero(~found))

    def run(self, duration_s: float, *, probe: bool = False, gc_control: bool = False) -> LoopStats:
        """Run the loop for ``duration_s`` seconds (started if needed), on the monotonic clock
        (the firmware log's), with the delivery probe as the driver stage if ``probe``, and
        the loop's garbage-collector control if ``gc_control``
        (:class:`~prosthesis_grasp.hardware.realtime.RealtimeLoop`).

        Ctrl-C (``KeyboardInterrupt``) ends the loop: the hand is stopped (:meth:`stop_hand`), a
        summary logged, and the statistics so far returned with ``interrupted`` set.
        """
        if not self._started:
            self.start()
        stages = self.stages()
        if probe:
            stages[-1] = ("driver", self.probe_driver())
        loop = RealtimeLoop(
            stages, rate_hz=self.config.rate_hz, clock=time.monotonic, gc_control=gc_control
        )
        stats = loop.run(duration_s=duration_s, stop_on_interrupt=True)
        if stats.interrupted:
            self.hand_stopped = stopped = self.stop_hand()
            logger.warning(
                "bridge interrupted after %d cycles (%.2f s of %g s) at %g Hz, %d overruns: %s; "
                "faults %r",
                stats.cycles,
                stats.elapsed_s,
                duration_s,
                self.config.rate_hz,
                stats.overruns,
                "hand stopped (bridge latched, every motor at speed 0)"
                if stopped
                else "the stop was not confirmed",
                self.bridge.safe.faults,
            )
        return stats

    def failure(self, stats: LoopStats) -> str | None:
        """Why a run has failed, or ``None``: the bridge's safety layer tripped its watchdog,
        lost the controller's heartbeat or the hand, or read malformed frames
        (:data:`RUN_FAULTS`), or more than ``max_overrun_fraction`` of the cycles overran."""
        reasons = []
        safe = self.bridge.safe
        faults = safe.faults & RUN_FAULTS
        if faults:
            cfg = self.config
            names = "|".join(f.name or "" for f in Fault if f & faults)
            detail = []
            if faults & Fault.WATCHDOG:
                trips = safe.stats.watchdog_trips
                detail.append(
                    f"watchdog: no command for more than {cfg.watchdog_timeout_s:g} s, "
                    f"{trips} trip{'' if trips == 1 else 's'}"
                )
            if faults & Fault.HEARTBEAT_LOST:
                detail.append(f"no controller heartbeat for {cfg.heartbeat_timeout_s:g} s")
            if faults & Fault.HAND_LOST:
                detail.append("the hand stopped answering its keep-alive")
            if faults & Fault.MALFORMED:
                detail.append(f"{self.bridge.stats.malformed} malformed CAN frames")
            reasons.append(f"the bridge faulted ({names}: {'; '.join(detail)})")
        if stats.cycles and stats.overruns > self.config.max_overrun_fraction * stats.cycles:
            slowest = max(stats.overrun_stages, key=lambda k: stats.overrun_stages[k], default="")
            reasons.append(
                f"{stats.overruns} of {stats.cycles} cycles ({stats.overruns / stats.cycles:.0%}) "
                f"overran the {1e3 / self.config.rate_hz:.3g} ms period at "
                f"{self.config.rate_hz:g} Hz (at most {self.config.max_overrun_fraction:.0%} "
                f"may; slowest stage {slowest!r}, end-to-end median "
                f"{stats.end_to_end.median * 1e3:.3g} ms); lower the rate"
            )
        return "; ".join(reasons) or None


def match_deliveries(
    sent: NDArray[np.float64],
    values: NDArray[np.float64],
    log_times: NDArray[np.float64],
    log_values: NDArray[np.float64],
    window: int = PROBE_LEVELS,
) -> NDArray[np.float64]:
    """Delivery time of each probed command: when it, or a newer probe that superseded it,
    was logged by the firmware (s, NaN if neither was).

    A log entry at time ``t`` belongs to the newest probe sent by ``t`` (among the last
    ``window``) that carries its value. A bridge that reads two queued targets in one service
    forwards only the newer one, so an older probe counts as delivered when a newer one is:
    the controller's command took effect then. With probe values cycling through ``window``
    levels each entry matches one probe.

    Args:
        sent: probe send times, s, increasing.
        values: the probes' MRL values, motor units.
        log_times: the firmware log's MRL position commands, times (s, increasing)...
        log_values: ... and values, motor units.
        window: probes back from the newest one that an entry may belong to.
    """
    n = len(sent)
    out = np.full(n, np.nan)
    if n == 0 or len(log_times) == 0:
        return out
    newest = np.searchsorted(sent, log_times, side="right") - 1  # newest probe sent by then
    owner = np.full(len(log_times), -1)
    for back in range(window - 1, -1, -1):  # the newest match wins
        j = newest - back
        ok = (j >= 0) & (log_values == values[np.clip(j, 0, n - 1)])
        owner = np.where(ok, j, owner)
    reach = np.maximum.accumulate(owner)  # newest probe delivered by each entry
    first = np.searchsorted(reach, np.arange(n), side="left")
    found = first < len(log_times)
    out[found] = log_times[first[found]]
    return out


def _is_mrl_position(command: object) -> TypeGuard[PositionCommand]:
    return isinstance(command, PositionCommand) and command.motor == "mrl"
