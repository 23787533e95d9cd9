"""A bridge session: the real-time loop camera -> perception -> policy -> trigger -> driver, over
CAN and the Mia bridge, to a simulated or a real hand.

Chain of one command: the loop's driver stage -> :class:`CanHandClient` -> CAN bus (python-can,
``virtual`` by default) -> :class:`CanBridge` (behind the safety layer) -> :class:`MiaSerialDriver`
-> the serial port -> the hand's firmware. With ``hand="sim"`` the port is a pty whose far end
is :class:`SimulatedMiaFirmware` serving an :class:`EnvHandPlant`: the grasp environment's own
episode (scene, object, the simulated user's approach, judge), so a policy meets through the
bridge the episodes the evaluation gives it. The simulated hand runs in a process of its own
(:mod:`~prosthesis_grasp.hardware.plant_process`, ``SessionConfig.plant_process``), as a real
hand runs on its own hardware: the bridge's process then holds the loop, the CAN bridge and the
serial driver only. With ``hand="serial:PORT"`` the port is a real Mia's (a USB serial adapter,
115200 baud), and no simulation runs.

Cameras: ``sim`` renders the env's wrist camera through the env's own perception pipeline (its
points are the env's observation, bit for bit for the same state and draws); ``realsense``
reads an Intel RealSense and ``replay:DIR`` plays recorded depth frames, both turned into the
fused cloud by :mod:`~prosthesis_grasp.hardware.real_perception` at the measured motor angles.

The policy's observation is built by the policy's observation contract
(:class:`~prosthesis_grasp.envs.contract.ObservationContract`, through
:class:`~prosthesis_grasp.hardware.agents.AgentPolicy`): the session's perception builds the
contract of its env, and a policy whose contract differs is refused before anything moves.

Loop rates: a session runs between :func:`rate_range`'s bounds. The lowest rate sends
:data:`COMMANDS_PER_TIMEOUT` commands (and heartbeats) within the bridge's watchdog and heartbeat
timeouts, so that one late command does not trip them; the highest is what the hand's serial link
carries: each cycle can put one position command per motor on the 115200-baud line, beside the
driver's keep-alive and stream switches every 500 ms (docs/MIA_HAND.md, "Serial protocol" and
"Timing and control"). The default rate is the contract's control rate (20 Hz for the env's
default), the rate the policy was trained at.
"""

from __future__ import annotations

import collections
import itertools
import logging
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeGuard, cast

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice, check_positive, check_range
from prosthesis_grasp.errors import ConfigError, HardwareError
from prosthesis_grasp.hardware.agents import (
    BridgeObservation,
    Policy,
    PolicyContext,
    PolicyLoader,
    in_reach,
    load_scripted_policy,
)
from prosthesis_grasp.hardware.bus import open_endpoint
from prosthesis_grasp.hardware.cameras import parse_camera_option
from prosthesis_grasp.hardware.can_bridge import HEARTBEAT_TIMEOUT_S
from prosthesis_grasp.hardware.driver import KEEPALIVE_PERIOD_S
from prosthesis_grasp.hardware.realtime import Tick
from prosthesis_grasp.hardware.safety import Fault
from prosthesis_grasp.hardware.serial_protocol import (
    COMMAND_BYTES,
    STREAM_CODES,
    PositionCommand,
    SpeedCommand,
)
from prosthesis_grasp.hardware.transmission import MOTOR_NAMES, units_to_rad
from prosthesis_grasp.hardware.transport import MIA_BAUD_RATE

if TYPE_CHECKING:
    from prosthesis_grasp.envs import MiaGraspEnv

logger = logging.getLogger(__name__)

__all__ = [
    "EMG_MODES",
    "MAX_OVERRUN_FRACTION",
    "MAX_RATE_HZ",
    "BridgeSession",
    "EpisodeRun",
    "SessionConfig",
    "match_deliveries",
    "parse_hand",
    "rate_range",
]

#: Normal strain (counts) above which a finger group counts as touching (2 N at the simulated
#: hand's 50 counts/N).
CONTACT_COUNTS = 100.0
_channels = itertools.count()
#: Levels of the delivery probe's MRL dither (:meth:`BridgeSession.probe_driver`): values repeat
#: every 5 cycles, longer than any delivery.
PROBE_LEVELS = 5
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
#: EMG trigger sources: the simulated user's EMG, or none (the trigger engaged throughout, as the
#: env without EMG).
EMG_MODES = ("simulated", "none")
#: Time a real user's approach is taken to last until the object is seen in reach, s: the task
#: vector's goal time before the sighting (a real approach has no clock). The middle of the
#: simulated user's approaches: 0.8-2.0 s to the pre-grasp pose, then 0.5 s in
#: (``TrajectoryConfig.duration_range``, ``insert_duration``).
REAL_APPROACH_S = 1.9
#: Longest an episode on the simulated hand may run past its approach's goal, s, before the
#: session ends it (the env ends it by itself at the trajectory's end plus its hold).
EPISODE_MARGIN_S = 10.0
#: Longest the loop waits, once the simulated hand's process has gone, for the bridge to latch
#: the failed serial link, s (its thread reads the link every 2 ms).
HAND_LOSS_LATCH_S = 0.5


def rate_range(watchdog_timeout_s: float, heartbeat_timeout_s: float) -> tuple[float, float]:
    """The loop rates (Hz) a session accepts with these bridge timeouts (s): at least
    :data:`COMMANDS_PER_TIMEOUT` periods within the shorter timeout, at most :data:`MAX_RATE_HZ`.
    """
    return COMMANDS_PER_TIMEOUT / min(watchdog_timeout_s, heartbeat_timeout_s), MAX_RATE_HZ


@dataclass(frozen=True)
class HandTarget:
    """Where the bridge's serial driver goes: ``sim`` (a pty to the simulated firmware) or a
    real hand's serial ``port``."""

    kind: str
    port: str | None = None


def parse_hand(text: str) -> HandTarget:
    """``sim`` or ``serial:PORT`` (``serial:/dev/ttyUSB0``, ``serial:COM3``).

    Raises:
        ConfigError: anything else, or ``serial:`` without a port.
    """
    if text == "sim":
        return HandTarget("sim")
    kind, sep, port = text.partition(":")
    if kind == "serial" and sep:
        if not port:
            raise ConfigError("--hand serial:PORT needs the port, e.g. serial:/dev/ttyUSB0")
        return HandTarget("serial", port)
    raise ConfigError(
        f"a hand is 'sim' (the simulated Mia) or 'serial:PORT' (a real Mia on a serial port, "
        f"e.g. serial:/dev/ttyUSB0); got {text!r}"
    )


@dataclass(frozen=True)
class SessionConfig:
    """Settings of a :class:`BridgeSession`.

    Attributes:
        hand: ``sim`` or ``serial:PORT`` (:func:`parse_hand`).
        camera: ``sim``, ``realsense`` or ``replay:DIR``
            (:func:`~prosthesis_grasp.hardware.cameras.parse_camera_option`); ``sim`` needs the
            simulated hand (it renders its scene).
        env_kwargs: keyword arguments of the grasp env (``prosthesis_grasp.make_env``) whose
            episodes the simulated hand runs and whose observation contract the session's
            perception builds (a real hand uses the contract only: point counts, control
            rate). A trained policy needs its training env's (``bridge --policy shipped`` passes
            them).
        can_interface: python-can interface (``virtual``, ``socketcan``, ``pcan``, ...).
        can_channel: bus channel; ``None``: a fresh channel name on ``virtual``, python-can's
            configured default on other interfaces.
        rate_hz: loop rate, Hz, within :func:`rate_range` of the two timeouts; ``None``: the
            contract's control rate (a policy acts at the rate it was trained at).
        emg: ``simulated`` (the simulated user's EMG drives the trigger) or ``none`` (the
            trigger engaged throughout, as the env without EMG).
        mode: EMG trigger autonomy, ``autonomous`` or ``confirm``.
        seed: seed of the session's own draws (EMG signal and user, real-camera perception).
        reach_radius_m: an object point nearer than this to the grasp point (hand frame) is in
            reach, m.
        reach_points: observed points in reach needed to count the object as in reach.
        approach_start_s: loop time at which the user starts the approach (initiates), s.
        max_slew_units_per_s: the bridge's slew limits, motor units/s (``None``: the safety
            layer's defaults, the motors' full speed).
        watchdog_timeout_s: the bridge's command watchdog, s (the safety layer's 0.2 s).
        heartbeat_timeout_s: the bridge's controller-heartbeat timeout, s (0.3 s: three missed
            heartbeats of the client's 0.1 s period).
        switch_interval_s: the interpreter's thread switch interval while the session runs, s
            (``sys.setswitchinterval``; restored by :meth:`BridgeSession.close`; the simulated
            hand's process uses it too), or ``None`` to leave it. The loop, the bridge and the
            notifier are threads of one process: with CPython's default 5 ms a thread that is
            ready waits up to 5 ms for the GIL, on each hop of a command (client -> bridge).
        plant_process: run the simulated hand (its firmware and the env's episode) in a
            process of its own (:mod:`~prosthesis_grasp.hardware.plant_process`); ``False``:
            as threads of the bridge's process, where the plant's work competes with the loop
            for the interpreter (the comparison of ``bench/bridge.py --plant-in-process``).
            Ignored with a real hand.
        realtime_priority: run the session's threads and the simulated hand's process under
            the real-time round-robin policy at this priority (1-99;
            :func:`~prosthesis_grasp.hardware.realtime.enter_realtime`), so that the loop does
            not wait behind other processes on a loaded machine; ``None``: the default
            scheduling. Taken by the thread that creates the session, before it starts any
            thread or process (so they inherit it; the set-up runs at it too), and given back
            on close. Needs ``CAP_SYS_NICE`` or a real-time priority limit at least as high.
        max_overrun_fraction: largest fraction of cycles that may overrun before a run has
            failed (:meth:`BridgeSession.failure`).
        safe_state: what the bridge does on a fault: ``hold`` every motor or ``open`` the hand.
        record: a new folder to record every loop cycle's depth frame in
            (:class:`~prosthesis_grasp.hardware.cameras.DepthRecorder`; ``--camera
            replay:DIR`` plays it back), or ``None``.
    """

    hand: str = "sim"
    camera: str = "sim"
    env_kwargs: Mapping[str, Any] = field(default_factory=dict)
    can_interface: str = "virtual"
    can_channel: str | None = None
    rate_hz: float | None = None
    emg: str = "simulated"
    mode: str = "autonomous"
    seed: int = 0
    reach_radius_m: float = 0.08
    reach_points: int = 30
    approach_start_s: float = 0.0
    max_slew_units_per_s: tuple[float, float, float] | None = None
    watchdog_timeout_s: float = 0.2
    heartbeat_timeout_s: float = HEARTBEAT_TIMEOUT_S
    switch_interval_s: float | None = 0.0005
    plant_process: bool = True
    realtime_priority: int | None = None
    max_overrun_fraction: float = MAX_OVERRUN_FRACTION
    safe_state: str = "hold"
    record: Path | None = None

    def __post_init__(self) -> None:
        check_choice("safe_state", self.safe_state, ("hold", "open"))
        hand, camera = parse_hand(self.hand), parse_camera_option(self.camera)
        if camera.kind == "sim" and hand.kind != "sim":
            raise ConfigError(
                f"--camera sim renders the simulated scene and needs --hand sim; with --hand "
                f"{self.hand} use --camera realsense or --camera replay:DIR"
            )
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
        if self.rate_hz is not None:
            check_rate(self.rate_hz, self.watchdog_timeout_s, self.heartbeat_timeout_s)
        check_choice("emg", self.emg, EMG_MODES)
        check_choice("autonomy mode", self.mode, ("autonomous", "confirm"))
        check_range("reach_radius_m", self.reach_radius_m, 0.01, 0.5, unit="m")
        if self.reach_points < 1:
            raise ConfigError(f"reach_points must be >= 1; got {self.reach_points}")
        check_positive("approach_start_s", self.approach_start_s, unit="s", allow_zero=True)
        check_range("max_overrun_fraction", self.max_overrun_fraction, 0.0, 1.0)
        if self.switch_interval_s is not None:
            check_range("switch_interval_s", self.switch_interval_s, 1e-5, 0.1, unit="s")
        if self.realtime_priority is not None:
            from prosthesis_grasp.hardware.realtime import check_rt_priority

            check_rt_priority("realtime_priority", self.realtime_priority)


def check_rate(rate_hz: float, watchdog_timeout_s: float, heartbeat_timeout_s: float) -> float:
    """``rate_hz`` if it lies within :func:`rate_range` of the timeouts.

    Raises:
        ConfigError: outside it.
    """
    low, high = rate_range(watchdog_timeout_s, heartbeat_timeout_s)
    rate = float(rate_hz)
    if not (np.isfinite(rate) and low <= rate <= high):
        raise ConfigError(
            f"rate_hz must lie in [{low:g}, {high:g}] Hz with a {watchdog_timeout_s:g} s "
            f"watchdog and a {heartbeat_timeout_s:g} s heartbeat timeout (at least "
            f"{COMMANDS_PER_TIMEOUT} commands per timeout; at most the position commands the "
            f"{MIA_BAUD_RATE}-baud serial link carries); got {rate_hz!r} Hz"
        )
    return rate


@dataclass
class EpisodeRun:
    """One episode on the simulated hand through the bridge.

    Attributes:
        object: the object's catalog name.
        seed: the env's reset seed.
        outcome: the env's outcome (``success``, ``push``, ``timeout``, ...); ``unfinished``
            when the session ended the episode (:data:`EPISODE_MARGIN_S` past its goal),
            ``interrupted`` after Ctrl-C and ``hand_lost`` when the simulated hand's process
            exited.
        is_success: whether the env judged it a success.
        info: the env's end info.
        stats: the loop's statistics of the episode.
    """

    object: str
    seed: int | None
    outcome: str
    is_success: bool
    info: dict[str, Any]
    stats: Any


class BridgeSession:
    """Everything of one bridge run, wired and started; :meth:`close` stops it.

    Args:
        config: the settings.
        policy_loader: ``loader(context) -> policy`` (default: the scripted grasp).

    Attributes:
        env: the grasp env (the simulated hand's episodes; the contract's source).
        contract: the observation the session's perception builds.
        plant, firmware: the simulated hand (``None`` with a real hand).
        driver, bridge, client: the chain (module docstring).
        camera_source: the depth camera's kind and folder.
        trigger: the EMG trigger with its simulated source (``None`` with ``emg="none"``).
        policy: the running policy.
    """

    def __init__(
        self, config: SessionConfig | None = None, policy_loader: PolicyLoader | None = None
    ) -> None:
        import prosthesis_grasp
        from prosthesis_grasp.hardware.can_bridge import CanBridge, CanHandClient
        from prosthesis_grasp.hardware.driver import MiaSerialDriver
        from prosthesis_grasp.hardware.safety import SafetyConfig
        from prosthesis_grasp.hardware.transport import SerialTransport

        self.config = cfg = config or SessionConfig()
        self.hand_target = parse_hand(cfg.hand)
        self.camera_source = parse_camera_option(cfg.camera)
        self._closers: list[Callable[[], None]] = []
        self._started = False
        self.plant: Any = None
        self.firmware: Any = None
        self._hand_process: Any = None
        #: Why the simulated hand's process was lost during a run (it exited), else ``None``.
        self.hand_process_lost: str | None = None
        self._probe: list[tuple[float, int]] = []
        self._begin_run_state()
        try:
            if cfg.realtime_priority is not None:
                from prosthesis_grasp.hardware.realtime import enter_realtime

                # Before any thread or process starts: they inherit the policy.
                self._closers.append(enter_realtime(cfg.realtime_priority))
            # The buses first: a wrong interface or channel fails before the scene is built.
            channel = cfg.can_channel
            if channel is None and cfg.can_interface == "virtual":
                channel = f"bridge-{next(_channels)}"
            # One python-can handle for the channel, shared by the bridge's and the client's
            # endpoints (adapters such as PCAN and Kvaser open a channel once per process).
            self.channel = channel
            self._bus_bridge = open_endpoint(cfg.can_interface, channel, "bridge")
            self._closers.append(self._bus_bridge.shutdown)
            self._bus_client = open_endpoint(cfg.can_interface, channel, "client")
            self._closers.append(self._bus_client.shutdown)
            if self.hand_target.kind == "sim" and cfg.plant_process:
                # Started first: the hand's process builds its env while this one builds its
                # own (the contract, the policy).
                from prosthesis_grasp.hardware.plant_process import PlantProcess

                self._hand_process = PlantProcess(
                    cfg.env_kwargs, switch_interval_s=cfg.switch_interval_s
                )
                self._closers.insert(0, self._hand_process.close)
            env = prosthesis_grasp.make_env("mia_grasp", **dict(cfg.env_kwargs)).unwrapped
            self.env = cast("MiaGraspEnv", env)
            self._closers.append(self.env.close)
            self.contract = self.env.contract
            self.rate_hz = check_rate(
                cfg.rate_hz if cfg.rate_hz is not None else self.contract.control_hz,
                cfg.watchdog_timeout_s,
                cfg.heartbeat_timeout_s,
            )
            self.spec = self.env.spec_hand
            if self.hand_target.kind == "sim":
                transport_path = self._start_simulated_hand()
            else:
                transport_path = str(self.hand_target.port)
            self.driver = MiaSerialDriver(SerialTransport(transport_path))
            self._closers.insert(0, self.driver.close)
            limits: dict[str, Any] = {"watchdog_timeout_s": cfg.watchdog_timeout_s}
            if cfg.max_slew_units_per_s is not None:
                limits["max_slew_units_per_s"] = cfg.max_slew_units_per_s
            safety = SafetyConfig(
                heartbeat_timeout_s=cfg.heartbeat_timeout_s, safe_state=cfg.safe_state, **limits
            )
            self.bridge = CanBridge(self._bus_bridge, self.driver, safety=safety)
            self.client = CanHandClient(self._bus_client)
            rng = np.random.default_rng(cfg.seed)
            self._trigger_rng, self._perception_rng = rng.spawn(2)
            self._open_camera()
            self.trigger = self._make_trigger() if cfg.emg == "simulated" else None
            site = self.spec.grasp_site.pose
            #: The reach test's centre: 3 cm out of the palm along the grasp site's approach
            #: axis, where a grasped object's surface lies.
            self.grasp_point_hand = site.pos + site.rotation[:, 2] * 0.03
            self.context = PolicyContext(
                spec=self.spec,
                rate_hz=self.rate_hz,
                grasp_point_hand=self.grasp_point_hand,
                reach_radius_m=cfg.reach_radius_m,
                reach_points=cfg.reach_points,
                contract=self.contract,
                env=self.env if self.plant is not None else None,
            )
            self.policy: Policy = (policy_loader or load_scripted_policy)(self.context)
            if self.plant is not None:
                # The first episode and one dry cycle before the bridge's threads run: the first
                # scene compile, render and network call of a process hold the interpreter for
                # longer than the bridge's heartbeat timeout allows.
                self.plant.begin_episode(seed=cfg.seed)
                self._dry_cycle()
        except BaseException:
            self.close()
            raise
        #: Whether :meth:`stop_hand` confirmed the stop after an interrupted run (``None``: no
        #: run was interrupted).
        self.hand_stopped: bool | None = None

    # ------------------------------------------------------------------ set-up

    def _start_simulated_hand(self) -> str:
        """The env plant and the simulated firmware on the far end of a pty (in the hand's
        process, or as a thread of this one); the pty's path."""
        if self._hand_process is not None:
            path = self._hand_process.wait_ready()
            self.plant, self.firmware = self._hand_process, self._hand_process.firmware
            return path
        from prosthesis_grasp.hardware.env_plant import EnvHandPlant
        from prosthesis_grasp.hardware.sim_hand import SimulatedMiaFirmware
        from prosthesis_grasp.hardware.transport import open_pty_pair

        self.plant = EnvHandPlant(self.env)
        master, path = open_pty_pair()
        self.firmware = SimulatedMiaFirmware(self.plant, master, clock=time.monotonic)
        # Room for a minute of commands at 50 Hz and more (the delivery probe reads it).
        self.firmware.log = collections.deque(maxlen=1 << 17)
        self._closers.insert(0, self.firmware.close)
        return path

    def _open_camera(self) -> None:
        """The real camera and its perception (none for ``sim``: the env's pipeline renders)."""
        self.camera_device: Any = None
        self.real_perception: Any = None
        #: Whether a replayed recording has run out (the run ends after that cycle).
        self.camera_ended = False
        self._last_frame: Any = None
        self.recorder: Any = None
        if self.config.record is not None:
            from prosthesis_grasp.hardware.cameras import DepthRecorder

            name = self.env.camera_spec.name
            self.recorder = DepthRecorder(
                self.config.record,
                camera_name=name,
                mount=self.spec.mounts["wrist_camera"],
                hand=self.spec.name,
            )
            self._closers.insert(0, self.recorder.close)
        if self.camera_source.kind == "sim":
            return
        from prosthesis_grasp.hardware.cameras import open_depth_camera
        from prosthesis_grasp.hardware.real_perception import perception_for_camera

        camera = open_depth_camera(self.camera_source)
        self._closers.insert(0, camera.close)
        self.camera_device = camera.start()
        self.real_perception = perception_for_camera(
            camera,
            self.spec,
            n_observed=self.contract.n_observed,
            n_imagined=self.contract.n_imagined,
            rng=self._perception_rng,
        )

    def _make_trigger(self) -> Any:
        from prosthesis_grasp.emg import EmgTrigger, SimulatedSource, TriggerConfig, UserConfig

        cfg = self.config
        source = SimulatedSource(user=UserConfig(autonomy=cfg.mode))
        trigger_config = TriggerConfig.for_rate(source.fs_hz, mode=cfg.mode)
        cal_rng, emg_rng = self._trigger_rng.spawn(2)
        trigger = EmgTrigger(trigger_config, source.calibrate(trigger_config, cal_rng), source)
        trigger.reset(emg_rng)
        return trigger

    def _begin_run_state(self) -> None:
        self._notified: set[str] = set()
        self._control_period = -1
        self._last_cloud: NDArray[np.float32] | None = None
        self._last_seen = False
        #: Loop times (s) at which the object was first in reach and the grasp first closed.
        self.in_reach_at: float | None = None
        self.grasp_closed_at: float | None = None
        self._cycle0 = 0
        self._loop_t0 = 0.0

    # ------------------------------------------------------------------ lifetime

    def start(self) -> BridgeSession:
        """Start the firmware (thread or process) and the bridge thread; set the thread switch
        interval."""
        if self.config.switch_interval_s is not None:
            previous = sys.getswitchinterval()
            sys.setswitchinterval(self.config.switch_interval_s)
            self._closers.append(lambda: sys.setswitchinterval(previous))
        if self.firmware is not None:
            self.firmware.start()
            self._closers.insert(0, self.firmware.stop)
        self.bridge.start()
        self._closers.insert(0, self.bridge.stop)
        self._started = True
        return self

    def close(self) -> None:
        """Stop the hand (:meth:`stop_hand`) if the session has started, then every thread, and
        release every resource (idempotent)."""
        if self._started and not self.bridge.safe.latched:
            try:
                self.stop_hand()
            except Exception as exc:  # a broken bus or hand must not keep the rest open
                logger.warning("could not stop the hand on close: %s", exc)
        self._started = False
        closers, self._closers = self._closers, []
        for closer in closers:
            closer()

    def stop_hand(self, timeout_s: float = 0.5) -> bool:
        """Send the hand to its safe state over CAN, as a controller would: ``hold`` sends the
        stop command (the bridge holds every motor at speed 0), ``open`` the cancel command (the
        bridge opens the hand); either latches until a reset. Wait up to ``timeout_s`` for the
        bridge to latch (and, on the simulated hand, for its firmware to receive the hold or
        the open pose for every motor).

        Returns:
            Whether that happened within ``timeout_s``.
        """
        sent = time.monotonic()
        opening = self.config.safe_state == "open"
        latch = Fault.CANCELLED if opening else Fault.STOPPED
        if opening:
            self.client.cancel()
        else:
            self.client.stop()
        deadline = sent + timeout_s
        while time.monotonic() < deadline:
            latched = bool(self.bridge.safe.faults & latch)
            if latched and (self.firmware is None or self._safe_since(sent, opening)):
                return True
            # The controller's heartbeat goes on while it waits: a lost heartbeat now would be
            # a fault of its own.
            self.client.service()
            time.sleep(0.002)
        return False

    def _safe_since(self, since: float, opening: bool) -> bool:
        """Whether the firmware was told the safe state: speed 0 for every motor since
        ``since`` (s; hold), or, as the last position command of every motor, the open pose
        (open; a bridge does not resend a target the hand already has)."""
        from prosthesis_grasp.hardware.plant_process import PlantProcessError
        from prosthesis_grasp.hardware.presets import open_pose_units

        try:
            log = list(self.firmware.log)
        except PlantProcessError:  # the simulated hand has gone: nothing can be confirmed
            return False
        if not opening:
            held = {
                c.motor
                for t, c in log
                if t >= since and isinstance(c, SpeedCommand) and c.speed == 0
            }
            return held >= set(MOTOR_NAMES)
        last = {c.motor: c.position for _, c in log if isinstance(c, PositionCommand)}
        open_units = dict(zip(MOTOR_NAMES, open_pose_units().tolist(), strict=True))
        return all(m in last and abs(last[m] - open_units[m]) <= 1.0 for m in MOTOR_NAMES)

    def __enter__(self) -> BridgeSession:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ episodes

    def _require_sim(self, what: str) -> None:
        if self.plant is None:
            raise ConfigError(
                f"{what} needs the simulated hand (--hand sim); got {self.config.hand}"
            )

    def begin_episode(self, object_name: str | None = None, seed: int | None = None) -> str:
        """Start an episode on the simulated hand, as a controller pauses between grasps: the
        stop command holds the hand (the bridge latches and supervises nothing while latched),
        the env resets (``seed``, ``options={"object": object_name}``; a new object's scene and
        grasps take longer than the bridge's timeouts), one dry cycle of camera, perception and
        policy runs, and the reset command releases the bridge. The policy, the trigger and the
        run's events start afresh. Returns the episode's object name.

        Raises:
            ConfigError: a real hand (no episodes to begin).
            HardwareError: the bridge is latched by a fault, or does not follow the stop or
                the reset.
        """
        self._require_sim("begin_episode()")
        if not self._started:
            self.start()
        safe = self.bridge.safe
        if safe.latched:
            raise HardwareError(
                f"the bridge is latched ({safe.faults!r}): it refuses motion until a reset, so "
                f"no episode can begin; {safe.fault_reason or ''}"
            )
        self.pause()
        options = {"object": object_name} if object_name is not None else None
        _, info = self.plant.begin_episode(seed=seed, options=options)
        self._dry_cycle()
        reset = getattr(self.policy, "reset", None)
        if callable(reset):
            reset()
        if self.trigger is not None:
            self.trigger.reset(self._trigger_rng.spawn(1)[0])
        self._begin_run_state()
        self.resume()
        return str(info.get("object", object_name))

    def pause(self) -> None:
        """Hold the hand through the bridge (the stop command) and wait for the latch: a
        latched bridge supervises neither its watchdog nor the controller's heartbeat, so the
        controller may then do slow work (an env reset, a garbage collection).

        Raises:
            HardwareError: the bridge does not latch within 1 s.
        """
        self.client.stop()
        self._await(lambda: bool(self.bridge.safe.faults & Fault.STOPPED), "latch the stop")

    def resume(self) -> None:
        """Release the bridge (the reset command), wait until it clears its latches, and read
        the status frames the bridge published meanwhile (``CanHandClient.drain``): the loop's
        first driver stages would otherwise decode the backlog, a batch of 256 frames (8 ms)
        each, for a dozen cycles after a 10 s pause.

        Raises:
            HardwareError: the latches stay set for 1 s.
        """
        self.client.reset()
        self._await(lambda: not self.bridge.safe.latched, "clear its latches on the reset")
        self.client.drain()

    def _await(self, condition: Callable[[], bool], what: str, timeout_s: float = 1.0) -> None:
        """Service the client (its heartbeat) until ``condition()`` holds.

        Raises:
            HardwareError: not within ``timeout_s``.
        """
        deadline = time.monotonic() + timeout_s
        while not condition():
            if time.monotonic() > deadline:
                raise HardwareError(
                    f"the bridge did not {what} within {timeout_s:g} s; faults "
                    f"{self.bridge.safe.faults!r}"
                )
            self.client.service()
            time.sleep(0.002)

    def _dry_cycle(self) -> None:
        """One cycle of the camera, perception and policy, its targets not sent (its tick's
        index is -1): an episode's first render and network call take longer than a loop
        period."""
        self.act(self.perception(self.camera(Tick(-1, time.monotonic()))))

    def run_episode(
        self, object_name: str | None = None, seed: int | None = None, *, gc_control: bool = False
    ) -> EpisodeRun:
        """One whole episode on the simulated hand through the bridge: :meth:`begin_episode`,
        then the loop until the env ends the episode (or :data:`EPISODE_MARGIN_S` past its
        goal).

        Raises:
            ConfigError: a real hand.
        """
        from prosthesis_grasp.hardware.realtime import RealtimeLoop

        name = self.begin_episode(object_name, seed)
        plant = self.plant
        limit = plant.goal_time + EPISODE_MARGIN_S
        loop = RealtimeLoop(
            self.stages(), rate_hz=self.rate_hz, clock=time.monotonic, gc_control=gc_control
        )
        stats = loop.run(
            until=lambda: self._ended() or plant.outcome is not None or plant.time > limit,
            stop_on_interrupt=True,
        )
        if stats.interrupted:
            self._interrupted(stats, None)
        if self.hand_process_lost is not None:
            info: dict[str, Any] = {}
            outcome = "hand_lost"
        else:
            info = dict(plant.outcome) if plant.outcome is not None else {}
            ended = "interrupted" if stats.interrupted else "unfinished"
            outcome = str(info.get("outcome", ended))
        return EpisodeRun(name, seed, outcome, bool(info.get("is_success", False)), info, stats)

    # ------------------------------------------------------------------ stages

    def _loop_time(self, tick: Any) -> float:
        return float(tick.index) / self.rate_hz

    def _control_cycle(self, tick: Any) -> bool:
        """Whether this cycle starts a new control period of the contract (the policy's trained
        rate): perception and the policy's network run on those cycles only, the trigger and
        the commands on every one. The dry cycle (index -1) always does."""
        if tick.index < 0:
            return True
        period = int(np.floor(tick.index * self.contract.control_hz / self.rate_hz + 1e-9))
        if period == self._control_period:
            return False
        self._control_period = period
        return True

    def _lose_hand_process(self, exc: Exception) -> None:
        """Note that the simulated hand's process has gone (the run ends after this cycle) and
        wait briefly for the bridge to latch the failed serial link (the pty's far end closed
        with the process)."""
        if self.hand_process_lost is None:
            self.hand_process_lost = str(exc)
            logger.error("%s; the run ends", exc)
            deadline = time.monotonic() + HAND_LOSS_LATCH_S
            while not self.bridge.safe.latched and time.monotonic() < deadline:
                time.sleep(0.002)

    def camera(self, tick: Any) -> tuple[Any, Any]:
        """The camera's frame on a control cycle (:meth:`_control_cycle`): the fused cloud of
        the simulated scene (from the hand's process), a snapshot of it (rendered by the
        perception stage through the env's pipeline; the in-process hand) or a depth frame of
        the real camera; ``None`` on the cycles between (and once the simulated hand's process
        has gone)."""
        from prosthesis_grasp.hardware.cameras import ReplayEndedError

        if not self._control_cycle(tick):
            return tick, None
        if self.camera_source.kind == "sim" and self._hand_process is not None:
            from prosthesis_grasp.hardware.plant_process import PlantProcessError

            record = self.recorder is not None and tick.index >= 0
            try:
                cloud, frame = self._hand_process.observe(record=record)
            except PlantProcessError as exc:
                self._lose_hand_process(exc)
                return tick, None
            if frame is not None:
                self.recorder.write(frame)
            return tick, cloud
        if self.camera_source.kind == "sim":
            snapshot = self.plant.snapshot()
            if self.recorder is not None and tick.index >= 0:
                from prosthesis_grasp.hardware.cameras import as_depth_frame

                pipeline = self.env.pipeline
                depth = pipeline.render_depth(snapshot[1])
                self.recorder.write(as_depth_frame(depth, pipeline.intrinsics))
            return tick, snapshot
        try:
            self._last_frame = self.camera_device.read()
        except ReplayEndedError:
            # The recording is over: this cycle runs on its last frame and the run ends.
            self.camera_ended = True
        if self.recorder is not None and tick.index >= 0 and not self.camera_ended:
            self.recorder.write(self._last_frame)
        return tick, self._last_frame

    def perception(self, frame: tuple[Any, Any]) -> BridgeObservation:
        """Frame -> fused cloud (hand frame), measured motor angles and speeds, the approach's
        timing, the trigger state, the reach test. Between control cycles (no frame) the last
        cloud stands (``fresh`` False) and the readings are this cycle's."""
        from prosthesis_grasp.emg import TriggerState
        from prosthesis_grasp.hardware.transmission import speed_units_to_rad_s

        tick, image = frame
        state = self.client.state()
        measured = self.client.positions_rad
        positions = np.where(np.isfinite(measured), measured, 0.0)
        speeds = speed_units_to_rad_s(np.nan_to_num(state.speeds), np.nan_to_num(state.positions))
        fresh = image is not None or self._last_cloud is None
        if not fresh:
            assert self._last_cloud is not None
            cloud, seen = self._last_cloud, self._last_seen
        else:
            if isinstance(image, np.ndarray):  # the hand's process made the cloud
                cloud = image
            elif self.camera_source.kind == "sim":
                model, data = image
                cloud = self.env.pipeline.observe(model, data)
            else:
                cloud = self.real_perception.observe(image, positions)
            cfg = self.config
            seen = in_reach(cloud, self.grasp_point_hand, cfg.reach_radius_m, cfg.reach_points)
            self._last_cloud, self._last_seen = cloud, seen
        if self.plant is not None:
            time_s, goal_s = self.plant.time, self.plant.goal_time
        else:
            time_s = self._loop_time(tick)
            goal_s = time_s if (seen or self.in_reach_at is not None) else REAL_APPROACH_S
        trigger_state = TriggerState.ENGAGED if self.trigger is None else self.trigger.state
        return BridgeObservation(
            cloud, positions, speeds, time_s, goal_s, trigger_state, seen, fresh
        )

    def act(self, obs: BridgeObservation) -> tuple[BridgeObservation, NDArray[np.float64]]:
        """Run the policy."""
        return obs, np.asarray(self.policy(obs), float)

    def gate(self, act: tuple[BridgeObservation, NDArray[np.float64]]) -> NDArray[np.float64]:
        """Advance the EMG trigger by one period, report episode events, mask the targets:
        open on a cancel or release, no closing beyond the measured pose unless allowed."""
        from prosthesis_grasp.emg import EpisodeEvent

        obs, targets = act
        t = obs.time_s
        if obs.in_reach and self.in_reach_at is None:
            self.in_reach_at = t
        strain = self.client.state().strain[:, 0]
        grasp_closed = self.grasp_closed_at is None and self.in_grasp(strain)
        if grasp_closed:
            self.grasp_closed_at = t
        trigger = self.trigger
        if trigger is None:
            return targets
        if t >= self.config.approach_start_s:
            self._notify_once(EpisodeEvent.APPROACH_STARTED)
        if obs.in_reach:
            self._notify_once(EpisodeEvent.NEAR_GOAL)
        trigger.advance(1.0 / self.rate_hz)
        if grasp_closed:
            self._notify_once(EpisodeEvent.GRASP_CLOSED)
        if trigger.opening_requested:
            return np.zeros(3)
        if not trigger.closing_allowed:
            current = obs.positions_rad
            return np.where(np.abs(targets) > np.abs(current), current, targets)
        return targets

    def _notify_once(self, event: Any) -> None:
        assert self.trigger is not None
        if event.value not in self._notified:
            self._notified.add(event.value)
            self.trigger.notify(event)

    @staticmethod
    def in_grasp(strain_normal: NDArray[np.float64]) -> bool:
        """Whether the thumb and another finger group press (normal strain, counts)."""
        touching = np.nan_to_num(strain_normal) > CONTACT_COUNTS
        return bool(touching[0] and (touching[1] or touching[2]))

    def drive(self, targets: NDArray[np.float64]) -> NDArray[np.float64]:
        """Service the CAN client (status in, heartbeat out) and send the targets."""
        self.client.service()
        self.client.set_positions_rad(targets)
        return targets

    def stages(self) -> list[tuple[str, Callable[[Any], Any]]]:
        """The loop's stages in order."""
        return [
            ("camera", self.camera),
            ("perception", self.perception),
            ("policy", self.act),
            ("trigger", self.gate),
            ("driver", self.drive),
        ]

    # ------------------------------------------------------------------ runs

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
        superseded it, reached the simulated firmware (:func:`match_deliveries`), in probe
        order."""
        self._require_sim("the delivery probe")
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

    def run(self, duration_s: float, *, probe: bool = False, gc_control: bool = False) -> Any:
        """Run the loop for ``duration_s`` seconds (started if needed; on the simulated hand an
        episode is begun first if none is running), on the monotonic clock, with the delivery
        probe as the driver stage if ``probe``, and the loop's garbage-collector control if
        ``gc_control`` (:class:`~prosthesis_grasp.hardware.realtime.RealtimeLoop`).

        Ctrl-C (``KeyboardInterrupt``) ends the loop: the hand is stopped (:meth:`stop_hand`), a
        summary logged, and the statistics so far returned with ``interrupted`` set.
        """
        from prosthesis_grasp.hardware.realtime import RealtimeLoop

        if not self._started:
            self.start()
        if self.plant is not None and not self.plant.ready:
            self.begin_episode(seed=self.config.seed)
        stages = self.stages()
        if probe:
            stages[-1] = ("driver", self.probe_driver())
        loop = RealtimeLoop(
            stages, rate_hz=self.rate_hz, clock=time.monotonic, gc_control=gc_control
        )
        stats = loop.run(duration_s=duration_s, until=self._ended, stop_on_interrupt=True)
        if stats.interrupted:
            self._interrupted(stats, duration_s)
        return stats

    def _ended(self) -> bool:
        """Whether a run must end after this cycle: a replayed recording is over, or the
        simulated hand's process has gone (seen by a call to it, or found exited here)."""
        hand = self._hand_process
        if hand is not None and self.hand_process_lost is None and not hand.is_alive():
            from prosthesis_grasp.hardware.plant_process import PlantProcessError

            reason = f"the simulated hand's process {hand.exit_reason()}"
            self._lose_hand_process(PlantProcessError(reason))
        return self.camera_ended or self.hand_process_lost is not None

    def _interrupted(self, stats: Any, duration_s: float | None) -> None:
        self.hand_stopped = stopped = self.stop_hand()
        logger.warning(
            "bridge interrupted after %d cycles (%.2f s%s) at %g Hz, %d overruns: %s; faults %r",
            stats.cycles,
            stats.elapsed_s,
            "" if duration_s is None else f" of {duration_s:g} s",
            self.rate_hz,
            stats.overruns,
            (
                f"hand sent to its safe state ({self.config.safe_state}; the bridge latched)"
                if stopped
                else "the safe state was not confirmed"
            ),
            self.bridge.safe.faults,
        )

    def run_failure(self, stats: Any) -> str | None:
        """Why a run failed other than by a fault of the bridge, or ``None``: the simulated
        hand's process has gone, or more than ``max_overrun_fraction`` of its cycles overran
        their period."""
        if self.hand_process_lost is not None:
            return f"{self.hand_process_lost}; the run ended"
        if stats.cycles and stats.overruns > self.config.max_overrun_fraction * stats.cycles:
            slowest = max(stats.overrun_stages, key=lambda k: stats.overrun_stages[k], default="")
            return (
                f"{stats.overruns} of {stats.cycles} cycles ({stats.overruns / stats.cycles:.0%}) "
                f"overran the {1e3 / self.rate_hz:.3g} ms period at "
                f"{self.rate_hz:g} Hz (at most {self.config.max_overrun_fraction:.0%} "
                f"may; slowest stage {slowest!r}, end-to-end median "
                f"{stats.end_to_end.median * 1e3:.3g} ms); lower the rate"
            )
        return None

    def fault_report(self, stats: Any) -> Any:
        """The run's fault classes, exit code and summary lines
        (:func:`prosthesis_grasp.hardware.faults.report`): every fault the bridge's safety
        layer has seen, the overruns, and an interruption."""
        from prosthesis_grasp.hardware.faults import report

        interruption = ""
        if stats.interrupted:
            interruption = (
                f"interrupted after {stats.cycles} cycles ({stats.elapsed_s:.2f} s); the hand was "
                + ("sent to its safe state" if self.hand_stopped else "not confirmed safe")
                + f" ({self.config.safe_state})"
            )
        return report(
            self.bridge,
            client=self.client,
            run_failure=self.run_failure(stats),
            interrupted=bool(stats.interrupted),
            interruption=interruption,
            channel=str(self.channel or ""),
        )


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
