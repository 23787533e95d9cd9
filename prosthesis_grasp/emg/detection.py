"""Onset detection: Bonato's double-threshold detector, Teager-Kaiser conditioning, commands."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array, check_choice, check_range
from prosthesis_grasp.emg.commands import Command
from prosthesis_grasp.errors import ConfigError

__all__ = [
    "CONDITIONINGS",
    "CommandClassifier",
    "CommandConfig",
    "CommandEvent",
    "DetectorBlock",
    "DetectorConfig",
    "DoubleThresholdDetector",
    "detector_statistic",
    "run_length",
    "tkeo",
]

#: Conditioning of the band-passed signal before the detector: its square (Bonato et al. 1998)
#: or the Teager-Kaiser energy operator (Solnik et al. 2010).
CONDITIONINGS = ("none", "tkeo")


def tkeo(x: ArrayLike) -> NDArray[np.float64]:
    """Teager-Kaiser energy operator ``psi[n] = x[n]^2 - x[n+1] x[n-1]`` along axis 0.

    Solnik et al. 2010 (Eur. J. Appl. Physiol. 110:489-498); the first and last samples, which
    lack a neighbour, are 0. This is the offline (centred) form; the detector uses the same
    operator one sample late, so that it is causal.
    """
    arr = as_array("signal", x)
    out = np.zeros_like(arr)
    out[1:-1] = arr[1:-1] ** 2 - arr[2:] * arr[:-2]
    return out


def detector_statistic(filtered: ArrayLike, conditioning: str) -> NDArray[np.float64]:
    """Offline detector statistic of a band-passed record, shape ``(n, channels)``.

    The conditioned energy ``e[n]`` is ``x[n]^2`` or ``|psi[n-1]|`` (the causal TKEO); the
    statistic is Bonato's sum over two consecutive samples, ``e[n] + e[n-1]`` (zero history).
    """
    check_choice("conditioning", conditioning, CONDITIONINGS)
    x = as_array("band-passed EMG", filtered, (None, None))
    padded = np.concatenate([np.zeros((2, x.shape[1])), x], axis=0)
    return _statistic(padded, conditioning, np.zeros((1, x.shape[1])))[0]


def _statistic(
    padded: NDArray[np.float64], conditioning: str, prev_energy: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Statistic of ``padded[2:]`` given the two samples before it; returns it and last energy."""
    x = padded[2:]
    if conditioning == "none":
        energy = x * x
    else:
        # Causal TKEO: psi at n - 1 needs x[n]; rectified as in Solnik et al. 2010.
        energy = np.abs(padded[1:-1] ** 2 - padded[2:] * padded[:-2])
    both = np.concatenate([prev_energy, energy], axis=0)
    return both[1:] + both[:-1], both[-1:]


def run_length(
    flags: NDArray[np.bool_], prev: NDArray[np.int64]
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Length of the current run of ``True`` at each sample, per column, carrying ``prev``.

    Args:
        flags: ``(n, channels)`` booleans.
        prev: ``(channels,)`` run length of ``True`` at the end of the previous block.

    Returns:
        ``(lengths, last)``: ``(n, channels)`` run lengths (0 where ``flags`` is False) and
        the run length at the block's last sample (``prev`` for an empty block).
    """
    n = flags.shape[0]
    if n == 0:
        return np.zeros(flags.shape, dtype=np.int64), prev.copy()
    idx = np.arange(n)[:, None]
    # Index of the last False at or before each sample (-1 if none in this block).
    last_false = np.maximum.accumulate(np.where(flags, -1, idx), axis=0)
    lengths = np.where(last_false >= 0, idx - last_false, idx + 1 + prev[None, :])
    lengths = np.where(flags, lengths, 0)
    return lengths, lengths[-1].copy()


@dataclass(frozen=True)
class DetectorConfig:
    """Parameters of the double-threshold detector (Bonato et al. 1998, IEEE TBME 45(3)).

    The first threshold ``zeta`` is set at rest (calibration) so that the statistic exceeds it
    with probability ``exceed_probability`` per sample; the second requires at least
    ``on_fraction`` of the last ``window_s`` of samples above ``zeta`` for an onset. Hysteresis:
    an active channel turns off only after the count has stayed below ``off_fraction`` of the
    window for ``min_off_s``.

    Attributes:
        fs_hz: sampling rate (Hz).
        conditioning: ``"none"`` (Bonato's squared samples) or ``"tkeo"`` (Teager-Kaiser,
            Solnik et al. 2010). Default ``"none"``: on this package's synthetic EMG it gave the
            lower latency and no raw false onsets at rest (``bench/emg.py`` prints both).
        exceed_probability: first-threshold false-alarm probability per sample at rest.
            Assumption: 0.01.
        window_s: observation window ``m`` (s). Assumption: 0.01 s (20 samples at 2 kHz), short
            so that the latency stays well under Farrell and Weir's ~100 ms (docs/MIA_HAND.md).
        on_fraction: ``r0 / m`` for an onset. Assumption: 0.5.
        off_fraction: count fraction below which an offset may start. Assumption: 0.2.
        min_off_s: time (s) below ``off_fraction`` before the channel turns off. Assumption:
            0.03 s (bridges the gaps of a sustained contraction).
    """

    fs_hz: float = 2000.0
    conditioning: str = "none"
    exceed_probability: float = 0.01
    window_s: float = 0.01
    on_fraction: float = 0.5
    off_fraction: float = 0.2
    min_off_s: float = 0.03

    def __post_init__(self) -> None:
        check_range("sampling rate", self.fs_hz, 500.0, 20000.0, unit="Hz")
        check_choice("conditioning", self.conditioning, CONDITIONINGS)
        check_range("exceed probability", self.exceed_probability, 1e-6, 0.5)
        check_range("detector window", self.window_s, 2.0 / self.fs_hz, 0.5, unit="s")
        check_range("onset fraction", self.on_fraction, 0.0, 1.0)
        check_range("offset fraction", self.off_fraction, 0.0, 1.0)
        if not 0.0 < self.off_fraction < self.on_fraction:
            raise ConfigError(
                f"offset fraction must lie in (0, onset fraction = {self.on_fraction:g}); "
                f"got {self.off_fraction!r}"
            )
        check_range("minimum off time", self.min_off_s, 0.0, 1.0, unit="s")

    @property
    def window(self) -> int:
        """Observation window ``m`` in samples."""
        return max(round(self.window_s * self.fs_hz), 2)

    @property
    def on_count(self) -> int:
        """Second threshold ``r0``: exceedances in the window for an onset (at least 1)."""
        return max(int(np.ceil(self.on_fraction * self.window)), 1)

    @property
    def off_count(self) -> int:
        """Count below which an offset may start."""
        return max(int(np.ceil(self.off_fraction * self.window)), 1)

    @property
    def min_off(self) -> int:
        """Minimum off time in samples."""
        return round(self.min_off_s * self.fs_hz)


@dataclass(frozen=True)
class DetectorBlock:
    """Detector output for one block; arrays of shape ``(n, channels)``.

    Attributes:
        statistic: Bonato's two-sample statistic (V^2).
        count: exceedances of the first threshold in the last ``window`` samples.
        active: channel state after the second threshold and hysteresis.
    """

    statistic: NDArray[np.float64]
    count: NDArray[np.int64]
    active: NDArray[np.bool_]


class DoubleThresholdDetector:
    """Causal, stateful double-threshold onset detector on band-passed EMG (V)."""

    def __init__(self, config: DetectorConfig, threshold: ArrayLike) -> None:
        self.config = config
        zeta = as_array("detector threshold", threshold, (None,))
        if zeta.size == 0 or np.any(zeta <= 0.0):
            raise ConfigError(f"detector threshold must be positive per channel (V^2); got {zeta}")
        self.threshold = zeta
        self.n_channels = zeta.size
        self.reset()

    def reset(self) -> None:
        """Return to rest: no history, every channel off."""
        c = self.n_channels
        self._x_tail = np.zeros((2, c))
        self._energy_tail = np.zeros((1, c))
        self._exceed_tail = np.zeros((self.config.window - 1, c), dtype=np.int64)
        self._below_run = np.zeros(c, dtype=np.int64)
        self._active = np.zeros(c, dtype=bool)

    def process(self, filtered: ArrayLike) -> DetectorBlock:
        """Run the detector on the next band-passed block, shape ``(n, channels)``."""
        cfg = self.config
        x = as_array("band-passed EMG", filtered, (None, self.n_channels))
        n = x.shape[0]
        padded = np.concatenate([self._x_tail, x], axis=0)
        self._x_tail = padded[-2:].copy()
        stat, self._energy_tail = _statistic(padded, cfg.conditioning, self._energy_tail)
        exceed = np.concatenate([self._exceed_tail, (stat > self.threshold).astype(np.int64)])
        csum = np.cumsum(exceed, axis=0)
        w = cfg.window
        count = csum[w - 1 :].copy()
        if n > 1:
            count[1:] -= csum[: n - 1]
        self._exceed_tail = exceed[n:].copy()
        below, self._below_run = run_length(count < cfg.off_count, self._below_run)
        on = count >= cfg.on_count
        off = below >= max(cfg.min_off, 1)
        idx = np.arange(n)[:, None]
        last = np.maximum.accumulate(np.where(on | off, idx, -1), axis=0)
        decided = np.take_along_axis(on, np.maximum(last, 0), axis=0)
        active = np.where(last >= 0, decided, self._active[None, :])
        if n:
            self._active = active[-1].copy()
        return DetectorBlock(stat, count, active.astype(bool))


@dataclass(frozen=True)
class CommandConfig:
    """How channel activity becomes commands (co-contraction, flexion, extension).

    A channel counts as contracted where its detector is active and its normalised envelope is
    at least ``level_on`` (fraction of MVC; rejects crosstalk and low-level activity). The
    pattern (flexor only, extensor only, both) must hold for ``min_on_s`` to emit its command,
    and both channels must then rest for ``min_rest_s`` before the next command can be emitted.

    Attributes:
        fs_hz: sampling rate (Hz).
        level_on: envelope gate (fraction of MVC). Assumption: 0.05.
        min_on_s: minimum pattern duration (s). Assumption: 0.04 s; with the onset latency it
            keeps the command latency under Farrell and Weir's ~100 ms (docs/MIA_HAND.md).
        min_rest_s: rest (s) required between commands. Assumption: 0.1 s.
    """

    fs_hz: float = 2000.0
    level_on: float = 0.05
    min_on_s: float = 0.04
    min_rest_s: float = 0.1

    def __post_init__(self) -> None:
        check_range("sampling rate", self.fs_hz, 500.0, 20000.0, unit="Hz")
        check_range("envelope gate", self.level_on, 0.0, 1.0, unit="of MVC")
        check_range("minimum command duration", self.min_on_s, 1.0 / self.fs_hz, 2.0, unit="s")
        check_range(
            "minimum rest between commands", self.min_rest_s, 1.0 / self.fs_hz, 5.0, unit="s"
        )

    @property
    def min_on(self) -> int:
        """Minimum pattern duration in samples."""
        return max(round(self.min_on_s * self.fs_hz), 1)

    @property
    def min_rest(self) -> int:
        """Minimum rest between commands in samples."""
        return max(round(self.min_rest_s * self.fs_hz), 1)


@dataclass(frozen=True)
class CommandEvent:
    """A decoded command.

    Attributes:
        sample: index (from the last reset) of the sample at which it was decided.
        command: the command.
    """

    sample: int
    command: Command


class CommandClassifier:
    """Causal, stateful decoding of two contracted-channel flags into commands."""

    def __init__(self, config: CommandConfig | None = None) -> None:
        self.config = config if config is not None else CommandConfig()
        self.reset()

    def reset(self) -> None:
        """Start at rest, ready for a command."""
        self._code = 0
        self._run = 0
        self._armed = True
        self._sample = 0

    def process(
        self, contracted: NDArray[np.bool_]
    ) -> tuple[NDArray[np.int64], list[CommandEvent]]:
        """Decode the next block of flags, shape ``(n, 2)`` (flexor, extensor).

        Returns:
            ``(codes, events)``: the per-sample pattern (``Command`` values) and the commands
            emitted in this block.
        """
        cfg = self.config
        flags = np.asarray(contracted, dtype=bool)
        if flags.ndim != 2 or flags.shape[1] != 2:
            raise ConfigError(f"contracted flags must have shape (N, 2); got shape {flags.shape}")
        n = flags.shape[0]
        codes = flags[:, 0].astype(np.int64) + 2 * flags[:, 1].astype(np.int64)
        if n == 0:
            return codes, []
        same = np.empty(n, dtype=bool)
        same[0] = codes[0] == self._code
        same[1:] = codes[1:] == codes[:-1]
        # Pattern run length: 1 at a change, else one more than at the previous sample.
        runs, _ = run_length(same[:, None], np.array([self._run - 1]))
        runs = runs[:, 0] + 1
        # Candidate samples: a pattern reaching min_on, or rest reaching min_rest (few per block).
        ready = np.flatnonzero((codes != 0) & (runs == cfg.min_on))
        rearm = np.flatnonzero((codes == 0) & (runs == cfg.min_rest))
        events: list[CommandEvent] = []
        for i in np.union1d(ready, rearm):
            if codes[i] == 0:
                self._armed = True
            elif self._armed:
                events.append(CommandEvent(self._sample + int(i), Command(int(codes[i]))))
                self._armed = False
        self._code = int(codes[-1])
        self._run = int(runs[-1])
        self._sample += n
        return codes, events
