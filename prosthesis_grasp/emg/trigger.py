"""The EMG trigger an environment owns per episode: processing, detection, commands, states."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array, check_choice, check_positive
from prosthesis_grasp.emg.calibration import Calibration, calibrate
from prosthesis_grasp.emg.commands import AUTONOMY_MODES, Command, EpisodeEvent
from prosthesis_grasp.emg.detection import (
    CommandClassifier,
    CommandConfig,
    DetectorConfig,
    DoubleThresholdDetector,
)
from prosthesis_grasp.emg.processing import EmgProcessor, ProcessingConfig
from prosthesis_grasp.emg.signal import (
    N_CHANNELS,
    SignalConfig,
    SyntheticEmg,
    synthetic_calibration,
)
from prosthesis_grasp.emg.state_machine import TriggerEvent, TriggerState, TriggerStateMachine
from prosthesis_grasp.emg.user import UserConfig, VirtualUser
from prosthesis_grasp.errors import ConfigError

__all__ = [
    "EmgSource",
    "EmgTrigger",
    "SimulatedSource",
    "TriggerConfig",
    "TriggerTrace",
]


@dataclass(frozen=True)
class TriggerConfig:
    """Everything the trigger runs with; the sub-configs must share ``fs_hz``.

    Use :meth:`for_rate` to build the defaults at another sampling rate.

    Attributes:
        mode: ``"confirm"`` or ``"autonomous"`` (seed 004 Figure 4.1).
        processing: band-pass, notch and envelope.
        detector: double-threshold detector.
        commands: decoding of channel activity into commands.
        release_time_s: time (s) from a cancel or release back to ``IDLE``.
    """

    mode: str = "confirm"
    processing: ProcessingConfig = field(default_factory=ProcessingConfig)
    detector: DetectorConfig = field(default_factory=DetectorConfig)
    commands: CommandConfig = field(default_factory=CommandConfig)
    release_time_s: float = 0.5

    def __post_init__(self) -> None:
        check_choice("autonomy mode", self.mode, AUTONOMY_MODES)
        rates = {self.processing.fs_hz, self.detector.fs_hz, self.commands.fs_hz}
        if len(rates) != 1:
            raise ConfigError(
                f"processing, detector and command sampling rates must be equal; got "
                f"{self.processing.fs_hz!r}, {self.detector.fs_hz!r}, {self.commands.fs_hz!r} Hz"
            )
        check_positive("release time", self.release_time_s, unit="s")

    @property
    def fs_hz(self) -> float:
        """Sampling rate (Hz)."""
        return self.processing.fs_hz

    @classmethod
    def for_rate(cls, fs_hz: float, mode: str = "confirm", **kwargs: float) -> TriggerConfig:
        """Default configuration at ``fs_hz`` (Hz); ``kwargs`` go to :class:`TriggerConfig`."""
        return cls(
            mode=mode,
            processing=ProcessingConfig(fs_hz=fs_hz),
            detector=DetectorConfig(fs_hz=fs_hz),
            commands=CommandConfig(fs_hz=fs_hz),
            **kwargs,
        )


@runtime_checkable
class EmgSource(Protocol):
    """Where the trigger pulls raw two-channel EMG (V) from in :meth:`EmgTrigger.advance`."""

    fs_hz: float

    def reset(self, rng: np.random.Generator) -> None:
        """Restart the stream."""

    def read(self, n: int) -> NDArray[np.float64]:
        """Return the next ``n`` samples, shape ``(n, 2)``."""
        ...

    def notify(self, event: EpisodeEvent, time_s: float) -> None:
        """Hear an episode event (a virtual user reacts; a recording ignores it)."""


class SimulatedSource:
    """A :class:`VirtualUser` driving a :class:`SyntheticEmg`."""

    def __init__(self, signal: SignalConfig | None = None, user: UserConfig | None = None) -> None:
        self.signal_config = signal if signal is not None else SignalConfig()
        self.fs_hz = self.signal_config.fs_hz
        self.synth = SyntheticEmg(self.signal_config)
        self.user = VirtualUser(user, self.fs_hz)

    def reset(self, rng: np.random.Generator) -> None:
        """Restart at time 0; the signal and the user draw from children of ``rng``."""
        signal_rng, user_rng = rng.spawn(2)
        self.synth.reset(signal_rng)
        self.user.reset(user_rng)

    def read(self, n: int) -> NDArray[np.float64]:
        """Next ``n`` samples of EMG (V), shape ``(n, 2)``."""
        act = self.user.activation(self.synth.sample, n)
        return self.synth.generate(act)

    def notify(self, event: EpisodeEvent, time_s: float) -> None:
        """Pass the event to the virtual user."""
        self.user.notify(event, time_s)

    def calibrate(self, config: TriggerConfig, rng: np.random.Generator) -> Calibration:
        """Simulate a rest and MVC session with this signal model and calibrate on it."""
        rest, mvc = synthetic_calibration(self.signal_config, rng)
        return calibrate(rest, mvc, config.processing, config.detector)


@dataclass(frozen=True)
class TriggerTrace:
    """Per-sample record of a stretch of processing (for plots and analysis).

    Arrays of shape ``(n, 2)`` are per channel (flexor, extensor).

    Attributes:
        time_s: sample times (s), shape ``(n,)``.
        raw: input EMG (V).
        filtered: band-passed EMG (V).
        envelope: envelope (V).
        normalised: envelope as a fraction of MVC above rest.
        statistic: detector statistic (V^2).
        threshold: detector first threshold (V^2), shape ``(2,)``.
        level_on: envelope gate (fraction of MVC).
        detector_active: detector state.
        contracted: detector state and envelope gate.
        code: decoded pattern per sample (``Command`` values), shape ``(n,)``.
        state: trigger state per sample (``TriggerState`` values), shape ``(n,)``.
        commands: commands decoded in the stretch, as ``(time_s, Command)``.
        events: transitions in the stretch.
    """

    time_s: NDArray[np.float64]
    raw: NDArray[np.float64]
    filtered: NDArray[np.float64]
    envelope: NDArray[np.float64]
    normalised: NDArray[np.float64]
    statistic: NDArray[np.float64]
    threshold: NDArray[np.float64]
    level_on: float
    detector_active: NDArray[np.bool_]
    contracted: NDArray[np.bool_]
    code: NDArray[np.int64]
    state: NDArray[np.int64]
    commands: list[tuple[float, Command]]
    events: list[TriggerEvent]

    @classmethod
    def concatenate(cls, traces: list[TriggerTrace]) -> TriggerTrace:
        """Join consecutive traces into one."""
        if not traces:
            raise ConfigError("cannot concatenate an empty list of traces")
        arrays = {
            name: np.concatenate([getattr(t, name) for t in traces], axis=0)
            for name in (
                "time_s", "raw", "filtered", "envelope", "normalised", "statistic",
                "detector_active", "contracted", "code", "state",
            )
        }  # fmt: skip
        return cls(
            threshold=traces[0].threshold,
            level_on=traces[0].level_on,
            commands=[c for t in traces for c in t.commands],
            events=[e for t in traces for e in t.events],
            **arrays,
        )


class EmgTrigger:
    """Processing chain, onset detector, command decoder and state machine in one object.

    Feed it raw EMG with :meth:`process` (a real device, a replay) or let it pull from its
    ``source`` with :meth:`advance` (simulation). Time (s) counts samples since :meth:`reset`.

    Args:
        config: the trigger configuration.
        calibration: per-channel calibration (see :func:`calibrate`).
        source: optional signal source for :meth:`advance`; its rate must be ``config.fs_hz``.
    """

    def __init__(
        self,
        config: TriggerConfig,
        calibration: Calibration,
        source: EmgSource | None = None,
    ) -> None:
        self.config = config
        if len(calibration.threshold) != N_CHANNELS:
            raise ConfigError(
                f"calibration must have {N_CHANNELS} channels (flexor, extensor); got "
                f"{len(calibration.threshold)}"
            )
        if source is not None and source.fs_hz != config.fs_hz:
            raise ConfigError(
                f"source sampling rate must equal the trigger's {config.fs_hz:g} Hz; got "
                f"{source.fs_hz!r} Hz"
            )
        self.calibration = calibration
        self.source = source
        self._processor = EmgProcessor(config.processing, N_CHANNELS)
        self._detector = DoubleThresholdDetector(config.detector, calibration.threshold)
        self._classifier = CommandClassifier(config.commands)
        self._machine = TriggerStateMachine(config.mode, config.release_time_s)
        self._threshold = np.asarray(calibration.threshold)
        self._rest = np.asarray(calibration.rest_envelope)
        self._scale = np.asarray(calibration.mvc_envelope) - self._rest
        self._reset_state()

    def _reset_state(self) -> None:
        self._processor.reset()
        self._detector.reset()
        self._classifier.reset()
        self._machine.reset()
        self._samples = 0
        self.commands: list[tuple[float, Command]] = []
        self.episode_events: list[tuple[float, EpisodeEvent]] = []

    def reset(self, rng: np.random.Generator | int | None = None) -> None:
        """Start an episode: time 0, ``IDLE``, filters at rest, empty logs.

        Args:
            rng: generator (or seed) for the source's draws; required when there is a source.

        Raises:
            ConfigError: a source is attached and ``rng`` is ``None``.
        """
        self._reset_state()
        if self.source is not None:
            if rng is None:
                raise ConfigError(
                    "a trigger with a signal source needs a numpy Generator or an integer seed "
                    "in reset(rng); got None"
                )
            gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
            self.source.reset(gen)

    # -- state -----------------------------------------------------------------------------

    @property
    def time_s(self) -> float:
        """Time (s) at the end of the samples processed so far."""
        return self._samples / self.config.fs_hz

    @property
    def state(self) -> TriggerState:
        """Current state."""
        return self._machine.state

    @property
    def closing_allowed(self) -> bool:
        """Whether the policy's closing commands may reach the motors (mask them otherwise)."""
        return self._machine.closing_allowed

    @property
    def opening_requested(self) -> bool:
        """Whether the hand must open (after a cancel or release)."""
        return self._machine.opening_requested

    @property
    def cancelled(self) -> bool:
        """Whether the latest engagement was cancelled by the user."""
        return self._machine.cancelled

    @property
    def events(self) -> list[TriggerEvent]:
        """Every transition since the reset, in time order."""
        return list(self._machine.events)

    # -- inputs ----------------------------------------------------------------------------

    def notify(self, event: EpisodeEvent) -> None:
        """Report an episode event at the current time (to the source, and ``grasp_closed``)."""
        event = EpisodeEvent(event)
        self.episode_events.append((self.time_s, event))
        if self.source is not None:
            self.source.notify(event, self.time_s)
        if event is EpisodeEvent.GRASP_CLOSED:
            self._machine.grasp_closed(self.time_s)

    def process(self, block: ArrayLike) -> TriggerState:
        """Process the next block of raw EMG (V), shape ``(n, 2)``; return the state after it."""
        self._step(block, traced=False)
        return self.state

    def process_traced(self, block: ArrayLike) -> TriggerTrace:
        """Like :meth:`process`, returning the per-sample :class:`TriggerTrace`."""
        trace = self._step(block, traced=True)
        assert trace is not None
        return trace

    def _pull(self, duration_s: float) -> NDArray[np.float64]:
        if self.source is None:
            raise ConfigError("advance() needs a signal source; use process(block) without one")
        check_positive("duration", duration_s, unit="s", allow_zero=True)
        target = round((self.time_s + duration_s) * self.config.fs_hz)
        return self.source.read(max(target - self._samples, 0))

    def advance(self, duration_s: float) -> TriggerState:
        """Pull ``duration_s`` (s) of signal from the source and process it; return the state."""
        return self.process(self._pull(duration_s))

    def advance_traced(self, duration_s: float) -> TriggerTrace:
        """Like :meth:`advance`, returning the per-sample :class:`TriggerTrace`."""
        return self.process_traced(self._pull(duration_s))

    def _step(self, block: ArrayLike, traced: bool) -> TriggerTrace | None:
        x = as_array("EMG block", block, (None, N_CHANNELS))
        fs = self.config.fs_hz
        n = x.shape[0]
        start = self._samples
        n_events = len(self._machine.events)
        n_commands = len(self.commands)
        state0 = self._machine.state
        p = self._processor.process(x)
        norm = (p.envelope - self._rest) / self._scale
        d = self._detector.process(p.filtered)
        contracted = d.active & (norm >= self.config.commands.level_on)
        codes, decoded = self._classifier.process(contracted)
        for ev in decoded:
            t = ev.sample / fs
            self.commands.append((t, ev.command))
            self._machine.handle(ev.command, t)
        self._samples += n
        self._machine.advance_time(self.time_s)
        if not traced:
            return None
        new_events = self._machine.events[n_events:]
        state = np.full(n, int(state0), dtype=np.int64)
        for e in new_events:
            k = max(int(np.ceil(e.time_s * fs - 1e-9)) - start, 0)
            state[k:] = int(e.target)
        return TriggerTrace(
            time_s=(start + np.arange(n)) / fs,
            raw=x,
            filtered=p.filtered,
            envelope=p.envelope,
            normalised=norm,
            statistic=d.statistic,
            threshold=self._threshold.copy(),
            level_on=self.config.commands.level_on,
            detector_active=d.active,
            contracted=contracted,
            code=codes,
            state=state,
            commands=self.commands[n_commands:],
            events=list(new_events),
        )

    # -- reporting -------------------------------------------------------------------------

    def summary(self) -> dict[str, float | str | bool | None]:
        """Trigger times (s) and latencies (s) from the reported episode events, for ``info``.

        Keys: ``state``, ``cancelled``, ``<cause>_s`` for the first transition of each cause,
        and ``initiate_latency_s`` (from ``approach_started``), ``confirm_latency_s`` (from
        ``near_goal``), ``release_latency_s`` (from ``lift_done``); ``None`` when not seen.
        """
        first: dict[str, float] = {}
        for e in self._machine.events:
            first.setdefault(e.cause, e.time_s)
        reported: dict[EpisodeEvent, float] = {}
        for t, ev in self.episode_events:
            reported.setdefault(ev, t)
        out: dict[str, float | str | bool | None] = {
            "state": self.state.name.lower(),
            "cancelled": self.cancelled,
        }
        for cause in (
            "initiate",
            "confirm",
            "close",
            "cancel",
            "grasp_closed",
            "release",
            "released",
        ):
            out[f"{cause}_s"] = first.get(cause)
        pairs = (
            ("initiate_latency_s", "initiate", EpisodeEvent.APPROACH_STARTED),
            ("confirm_latency_s", "confirm", EpisodeEvent.NEAR_GOAL),
            ("release_latency_s", "release", EpisodeEvent.LIFT_DONE),
        )
        for key, cause, ev in pairs:
            ok = cause in first and ev in reported and first[cause] >= reported[ev]
            out[key] = first[cause] - reported[ev] if ok else None
        return out
