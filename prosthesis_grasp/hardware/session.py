"""A hardware-in-the-loop bridge session: the real-time loop camera -> perception -> policy ->
trigger -> driver over CAN, the bridge, the serial link (a pty) and the simulated firmware
driving the MuJoCo hand.

Chain of one command: the loop's driver stage -> :class:`CanHandClient` -> CAN bus (python-can,
``virtual`` by default) -> :class:`CanBridge` (behind the safety layer) -> :class:`MiaSerialDriver`
-> pty -> :class:`SimulatedMiaFirmware` -> :class:`MujocoHandPlant`. The camera renders the wrist
depth camera of the plant's scene; perception turns it into the fused cloud (hand frame, m).

A policy is a callable ``policy(cloud, positions_rad) -> joint targets (rad, thumb, mrl,
index)``; a policy *loader* is a callable ``loader(session) -> policy``, named on the command line
as ``module:function``. The default loader builds :class:`ScriptedGraspPolicy`.
"""

from __future__ import annotations

import collections
import importlib
import itertools
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice, check_positive, check_range
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hardware.mujoco_plant import TABLE_TOP_Z, MujocoHandPlant, MujocoPlantConfig
from prosthesis_grasp.hardware.realtime import LoopStats, RealtimeLoop, Tick
from prosthesis_grasp.hardware.serial_protocol import PositionCommand
from prosthesis_grasp.hardware.sim_hand import PRESET_POSES
from prosthesis_grasp.hardware.transmission import units_to_rad

__all__ = [
    "DEFAULT_POLICY",
    "BridgeSession",
    "Observation",
    "Policy",
    "ScriptedGraspPolicy",
    "SessionConfig",
    "load_policy",
    "load_scripted_policy",
]

#: A policy: (fused cloud float32 (N, 5) hand frame, motor angles rad (3,)) -> targets rad (3,).
Policy = Callable[[NDArray[np.float32], NDArray[np.float64]], NDArray[np.float64]]
#: The loader used when ``--policy`` is not given.
DEFAULT_POLICY = "prosthesis_grasp.hardware.session:load_scripted_policy"
#: Normal strain (counts) above which a finger group counts as touching (2 N at the simulator's
#: 50 counts/N).
CONTACT_COUNTS = 100.0
_channels = itertools.count()


@dataclass(frozen=True)
class SessionConfig:
    """Settings of a :class:`BridgeSession`.

    Attributes:
        plant: the MuJoCo hand and its object (default: ``cylinder_03`` held in the hand's
            grasp; standing free on the table, the preset grasp tips it over).
        can_interface: python-can interface (``virtual``, ``socketcan``, ``pcan``, ...).
        can_channel: bus channel; ``None``: a fresh virtual channel name.
        rate_hz: loop rate, Hz.
        mode: EMG trigger autonomy, ``autonomous`` or ``confirm``.
        seed: seed of every random draw (EMG signal and user, perception noise and sampling).
        reach_radius_m: an object point nearer than this to the grasp point (hand frame) is in
            reach, m.
        reach_points: observed points in reach needed to count the object as in reach.
        approach_start_s: loop time at which the user starts the approach (initiates), s.
        n_observed: observed points of the cloud.
        n_imagined: imagined hand points of the cloud.
        max_slew_units_per_s: the bridge's slew limits, motor units/s (``None``: the safety
            layer's defaults, the motors' full speed).
    """

    plant: MujocoPlantConfig = field(default_factory=lambda: MujocoPlantConfig(placement="held"))
    can_interface: str = "virtual"
    can_channel: str | None = None
    rate_hz: float = 50.0
    mode: str = "autonomous"
    seed: int = 0
    reach_radius_m: float = 0.04
    reach_points: int = 100
    approach_start_s: float = 0.2
    n_observed: int = 512
    n_imagined: int = 96
    max_slew_units_per_s: tuple[float, float, float] | None = None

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
    """Close the cylindrical preset once the object is within reach in the cloud, else open.

    Args:
        grasp_point: the grasp point in the hand frame, m.
        reach_radius_m: reach radius around it, m.
        reach_points: observed points in reach needed.
    """

    def __init__(
        self, grasp_point: NDArray[np.float64], reach_radius_m: float, reach_points: int
    ) -> None:
        self.grasp_point = np.asarray(grasp_point, float)
        self.reach_radius_m = reach_radius_m
        self.reach_points = reach_points
        self.closed = units_to_rad(np.array(PRESET_POSES["cylindrical"], float))

    def in_reach(self, cloud: NDArray[np.float32]) -> bool:
        """Whether at least ``reach_points`` observed points lie within the reach radius."""
        observed = cloud[:, 3] > 0.5  # one-hot label: column 3 marks observed rows
        d2 = np.sum((cloud[:, :3] - self.grasp_point) ** 2, axis=1)
        return int(np.count_nonzero(observed & (d2 < self.reach_radius_m**2))) >= self.reach_points

    def __call__(
        self, cloud: NDArray[np.float32], positions_rad: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Joint targets, rad: the cylindrical preset in reach, the open pose otherwise."""
        return self.closed.copy() if self.in_reach(cloud) else np.zeros(3)


def load_scripted_policy(session: BridgeSession) -> Policy:
    """The default policy loader: a :class:`ScriptedGraspPolicy` on the session's plant."""
    cfg = session.config
    return ScriptedGraspPolicy(session.plant.grasp_point_hand, cfg.reach_radius_m, cfg.reach_points)


def load_policy(name: str) -> Callable[[BridgeSession], Policy]:
    """Import a policy loader named ``module:function``.

    Raises:
        ConfigError: not of that form, or the module or function cannot be found, or it is not
            callable.
    """
    module_name, sep, attr = name.partition(":")
    if not sep or not module_name or not attr:
        raise ConfigError(f"a policy loader is named 'module:function'; got {name!r}")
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
            safety = SafetyConfig(heartbeat_timeout_s=0.3)
            if cfg.max_slew_units_per_s is not None:
                safety = SafetyConfig(
                    heartbeat_timeout_s=0.3, max_slew_units_per_s=cfg.max_slew_units_per_s
                )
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
            self.policy = (policy_loader or load_scripted_policy)(self)
            self._reach = ScriptedGraspPolicy(
                self.plant.grasp_point_hand, cfg.reach_radius_m, cfg.reach_points
            )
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

    # ------------------------------------------------------------------ lifetime

    def start(self) -> BridgeSession:
        """Start the firmware and bridge threads and the driver's stream switches."""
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
        return Observation(tick, cloud, positions, self._reach.in_reach(cloud))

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

    def stages(self) -> list[tuple[str, Callable[[Any], Any]]]:
        """The loop's stages in order."""
        return [
            ("camera", self.camera),
            ("perception", self.perception),
            ("policy", self.act),
            ("trigger", self.gate),
            ("driver", self.drive),
        ]

    def probe_driver(self, dither_units: int = 1) -> Callable[[NDArray[np.float64]], Any]:
        """A driver stage that adds an alternating ``dither_units`` on the MRL target each
        cycle and records the send time, so that each cycle's command can be found in the
        firmware's command log (:meth:`delivery_latencies`). Needs slew limits high enough
        that the bridge forwards each target at once."""
        from prosthesis_grasp.hardware.transmission import rad_to_units

        def drive(targets: NDArray[np.float64]) -> NDArray[np.float64]:
            units = np.rint(rad_to_units(np.asarray(targets, float)))
            units[1] = min(max(units[1], 10.0), 245.0) + dither_units * (len(self._probe) % 2)
            self.client.service()
            sent = time.monotonic()
            self.client.set_positions_rad(units_to_rad(units))
            self._probe.append((sent, int(units[1])))
            return targets

        return drive

    def delivery_latencies(self) -> tuple[NDArray[np.float64], int]:
        """Latency (s) from each probed send to the firmware's log of that MRL position
        command, and the number of probes never found in the log."""
        log = [(t, c.position) for t, c in list(self.firmware.log) if _is_mrl_position(c)]
        times = np.array([t for t, _ in log])
        values = np.array([v for _, v in log])
        latencies = []
        missing = 0
        for sent, value in self._probe:
            k = np.searchsorted(times, sent)
            hits = np.flatnonzero(values[k : k + 8] == value)
            if hits.size == 0:
                missing += 1
                continue
            latencies.append(times[k + hits[0]] - sent)
        return np.array(latencies), missing

    def run(self, duration_s: float, *, probe: bool = False) -> LoopStats:
        """Run the loop for ``duration_s`` seconds (started if needed)."""
        if not self._started:
            self.start()
        stages = self.stages()
        if probe:
            stages[-1] = ("driver", self.probe_driver())
        return RealtimeLoop(stages, rate_hz=self.config.rate_hz).run(duration_s=duration_s)


def _is_mrl_position(command: object) -> bool:
    return isinstance(command, PositionCommand) and command.motor == "mrl"
