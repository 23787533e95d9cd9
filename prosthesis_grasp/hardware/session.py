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
``shipped`` (:mod:`prosthesis_grasp.hardware.agents`) or ``module:function``.
"""

from __future__ import annotations

import collections
import importlib
import itertools
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice, check_positive, check_range
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hardware.mujoco_plant import TABLE_TOP_Z, MujocoHandPlant, MujocoPlantConfig
from prosthesis_grasp.hardware.presets import preset_units
from prosthesis_grasp.hardware.realtime import LoopStats, RealtimeLoop, Tick
from prosthesis_grasp.hardware.serial_protocol import PositionCommand
from prosthesis_grasp.hardware.transmission import units_to_rad

__all__ = [
    "DEFAULT_POLICY",
    "HANDOVER_START_M",
    "BridgeSession",
    "Observation",
    "Policy",
    "ScriptedGraspPolicy",
    "SessionConfig",
    "load_policy",
    "load_scripted_policy",
    "match_deliveries",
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


@dataclass(frozen=True)
class SessionConfig:
    """Settings of a :class:`BridgeSession`.

    Attributes:
        plant: the MuJoCo hand and its object (default: ``cylinder_03`` handed over into the
            grasp from :data:`HANDOVER_START_M`, as a person would offer it).
        can_interface: python-can interface (``virtual``, ``socketcan``, ``pcan``, ...).
        can_channel: bus channel; ``None``: a fresh virtual channel name.
        rate_hz: loop rate, Hz.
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

    def __post_init__(self) -> None:
        if not isinstance(self.plant, MujocoPlantConfig):
            raise ConfigError(f"plant must be a MujocoPlantConfig; got {type(self.plant)!r}")
        if self.plant.camera is None:
            raise ConfigError("a bridge session needs the plant's wrist camera; got camera=None")
        check_positive("rate_hz", self.rate_hz, unit="Hz")
        check_choice("autonomy mode", self.mode, ("autonomous", "confirm"))
        check_range("reach_radius_m", self.reach_radius_m, 0.01, 0.5, unit="m")
        if self.reach_points < 1:
            raise ConfigError(f"reach_points must be >= 1; got {self.reach_points}")
        check_positive("approach_start_s", self.approach_start_s, unit="s", allow_zero=True)
        check_positive("watchdog_timeout_s", self.watchdog_timeout_s, unit="s")
        check_positive("heartbeat_timeout_s", self.heartbeat_timeout_s, unit="s")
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


def load_policy(name: str) -> Callable[[BridgeSession], Policy]:
    """Return a policy loader: a named one (``scripted``, ``rule_based``, ``close_at_goal``,
    ``shipped``; :data:`~prosthesis_grasp.hardware.agents.NAMED_POLICIES`) or one imported from
    ``module:function``.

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
        import can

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
        try:
            self.plant = MujocoHandPlant(cfg.plant)
            master, path = open_pty_pair()
            self.firmware = SimulatedMiaFirmware(self.plant, master, clock=time.monotonic)
            # Room for a minute of commands at 50 Hz and more (the delivery probe reads it).
            self.firmware.log = collections.deque(maxlen=1 << 17)
            self._closers.append(self.firmware.close)
            self.driver = MiaSerialDriver(SerialTransport(path))
            self._closers.append(self.driver.close)
            channel = cfg.can_channel or f"bridge-{next(_channels)}"
            self._bus_bridge = can.Bus(interface=cfg.can_interface, channel=channel)
            self._closers.append(self._bus_bridge.shutdown)
            self._bus_client = can.Bus(interface=cfg.can_interface, channel=channel)
            self._closers.append(self._bus_client.shutdown)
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
        self._started = False
        self._notified: set[str] = set()
        #: Loop times (s) at which the object was first in reach and the grasp first closed.
        self.in_reach_at: float | None = None
        self.grasp_closed_at: float | None = None
        #: Plant (physics) time at which the grasp first closed, s.
        self.grasp_closed_plant_s: float | None = None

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
        """Stop every thread and release every resource (idempotent)."""
        closers, self._closers = self._closers, []
        for closer in closers:
            closer()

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
        (:class:`~prosthesis_grasp.hardware.realtime.RealtimeLoop`)."""
        if not self._started:
            self.start()
        stages = self.stages()
        if probe:
            stages[-1] = ("driver", self.probe_driver())
        loop = RealtimeLoop(
            stages, rate_hz=self.config.rate_hz, clock=time.monotonic, gc_control=gc_control
        )
        return loop.run(duration_s=duration_s)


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


def _is_mrl_position(command: object) -> bool:
    return isinstance(command, PositionCommand) and command.motor == "mrl"
