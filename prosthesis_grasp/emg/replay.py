"""Replay of recorded EMG: CSV (time + channels) and Ninapro-style ``.mat``, validated, resampled.

Ninapro channel mapping (Atzori et al. 2014, Sci. Data 1:140053, database 2): twelve Delsys
Trigno electrodes at 2 kHz; electrodes 1-8 are spaced around the forearm, electrode 9 sits on
the flexor digitorum superficialis and electrode 10 on the extensor digitorum superficialis
(11 and 12 on biceps and triceps). The ``emg`` field holds one column per electrode, so the
default mapping takes column 8 (0-based) as the flexor and column 9 as the extensor.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import io as sio
from scipy import signal as sps

from prosthesis_grasp._checks import as_array, check_positive
from prosthesis_grasp.emg.processing import EmgProcessor, ProcessingConfig
from prosthesis_grasp.emg.signal import N_CHANNELS
from prosthesis_grasp.errors import ConfigError, DataFormatError

__all__ = [
    "MAX_RATE_HZ",
    "MIN_RATE_HZ",
    "NINAPRO_EXTENSOR",
    "NINAPRO_FLEXOR",
    "ChannelMappingError",
    "EmgRecording",
    "EmgReplayError",
    "EndOfRecordingError",
    "IrregularSamplingError",
    "MalformedValueError",
    "MissingColumnError",
    "MissingFieldError",
    "NonFiniteSampleError",
    "NonMonotonicTimeError",
    "RecordingNotFoundError",
    "RecordingSource",
    "RecordingTooShortError",
    "SampleRateError",
    "UnreadableFileError",
    "as_recording",
    "check_rest_span",
    "load_csv",
    "load_ninapro_mat",
    "resample",
    "save_csv",
    "save_ninapro_mat",
    "span_slice",
]

#: 0-based ``emg`` columns of the flexor / extensor digitorum superficialis in Ninapro DB2.
NINAPRO_FLEXOR = 8
NINAPRO_EXTENSOR = 9
#: Accepted source rates (Hz): raw surface EMG needs >= 500 Hz to keep most of its 20-450 Hz
#: band (Ninapro DB1's 100 Hz RMS signals are not raw EMG).
MIN_RATE_HZ = 500.0
MAX_RATE_HZ = 20000.0
#: Largest relative deviation of a CSV time step from the median step.
JITTER_TOLERANCE = 0.05
#: Fewest samples a recording may have.
MIN_SAMPLES = 16
#: Largest activity allowed in a rest span: its envelope above the recording's quiet level, as
#: a fraction of the recording's peak envelope above that level. Rest surface EMG stays within
#: a few per cent of its contraction level; a command contraction (30 % MVC for the virtual
#: user) reaches the peak. A rest span over a burst would calibrate the detector's thresholds
#: above the bursts it has to detect.
REST_MAX_ACTIVITY = 0.1
#: Quantile of the recording's envelope taken as its quiet (rest) level.
QUIET_QUANTILE = 0.05
#: Filter transient dropped from the start of a processed recording, s (as ``calibrate``).
SETTLE_S = 0.2


class EmgReplayError(DataFormatError):
    """A recorded EMG file cannot be used; the message names the file and the fault."""


class RecordingNotFoundError(EmgReplayError):
    """The file does not exist or cannot be read."""


class UnreadableFileError(EmgReplayError):
    """The file exists but is not a readable file of its format."""


class MissingColumnError(EmgReplayError):
    """A CSV file lacks its header, its time column or a requested channel column."""


class MalformedValueError(EmgReplayError):
    """A CSV cell is not a number (or a row has the wrong number of cells)."""


class MissingFieldError(EmgReplayError):
    """A ``.mat`` file has no ``emg`` field."""


class ChannelMappingError(EmgReplayError):
    """The data has the wrong shape for the requested channel mapping."""


class NonFiniteSampleError(EmgReplayError):
    """A sample is NaN or infinite."""


class NonMonotonicTimeError(EmgReplayError):
    """CSV times do not strictly increase."""


class IrregularSamplingError(EmgReplayError):
    """CSV time steps vary by more than the tolerance."""


class SampleRateError(EmgReplayError):
    """The sampling rate is missing, outside the accepted range, or cannot be resampled to."""


class RecordingTooShortError(EmgReplayError):
    """The recording has too few samples."""


class EndOfRecordingError(EmgReplayError):
    """More samples were requested than the recording has left."""


@dataclass(frozen=True)
class EmgRecording:
    """Two-channel EMG (V) at a uniform rate.

    Attributes:
        samples: shape ``(n, 2)``, columns flexor and extensor, V.
        fs_hz: sampling rate (Hz).
        source: where it came from (a path, or a description).
    """

    samples: NDArray[np.float64]
    fs_hz: float
    source: str = ""

    def __post_init__(self) -> None:
        x = np.array(self.samples, dtype=np.float64, copy=True)
        if x.ndim != 2 or x.shape[1] != N_CHANNELS:
            raise ChannelMappingError(
                f"{self.source or 'recording'}: samples must have shape (N, 2) (flexor, "
                f"extensor); got shape {x.shape}"
            )
        _check_samples(x, self.source or "recording")
        _check_rate(float(self.fs_hz), self.source or "recording")
        object.__setattr__(self, "samples", x)
        object.__setattr__(self, "fs_hz", float(self.fs_hz))

    @property
    def duration_s(self) -> float:
        """Duration (s)."""
        return self.samples.shape[0] / self.fs_hz


def _check_samples(x: NDArray[np.float64], where: str) -> None:
    if x.shape[0] < MIN_SAMPLES:
        raise RecordingTooShortError(
            f"{where}: a recording needs at least {MIN_SAMPLES} samples; got {x.shape[0]}"
        )
    bad = ~np.isfinite(x)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        raise NonFiniteSampleError(
            f"{where}: samples must be finite; got {float(x[row, col])!r} at sample {row}, "
            f"channel {col}"
        )


def _check_rate(fs: float, where: str) -> None:
    if not np.isfinite(fs) or not MIN_RATE_HZ <= fs <= MAX_RATE_HZ:
        raise SampleRateError(
            f"{where}: sampling rate must lie in [{MIN_RATE_HZ:g}, {MAX_RATE_HZ:g}] Hz; got "
            f"{fs!r} Hz"
        )


def _check_distinct(flexor: object, extensor: object, where: str) -> None:
    """Refuse one column mapped to both channels (every flexion would read as co-contraction)."""
    if flexor == extensor:
        raise ChannelMappingError(
            f"{where}: flexor and extensor columns must differ; got {flexor!r} twice"
        )


def _existing(path: str | Path) -> Path:
    p = Path(path)
    if not p.is_file():
        raise RecordingNotFoundError(f"{p}: no such EMG file")
    return p


def load_csv(
    path: str | Path,
    channels: tuple[str, str] | None = None,
    scale: float = 1.0,
) -> EmgRecording:
    """Read a CSV with a header row: a ``time`` (or ``time_s``) column in s, then channels.

    Args:
        path: the file.
        channels: header names of the (flexor, extensor) columns; ``None`` takes the two
            columns after the time column and requires there to be exactly two.
        scale: factor from the file's unit to V (``1e-3`` for mV).

    Raises:
        RecordingNotFoundError, MissingColumnError, MalformedValueError, NonFiniteSampleError,
        NonMonotonicTimeError, IrregularSamplingError, SampleRateError, RecordingTooShortError.
    """
    p = _existing(path)
    check_positive("scale", scale)
    try:
        with p.open(encoding="utf-8") as fh:
            header = [h.strip() for h in fh.readline().strip().split(",")]
    except UnicodeDecodeError as exc:
        raise _not_text(p, exc) from exc
    if not header or header[0].lower() not in ("time", "time_s"):
        raise MissingColumnError(
            f"{p}: the first header column must be 'time' or 'time_s' (s); got header {header}"
        )
    names = header[1:]
    if channels is None:
        if len(names) != N_CHANNELS:
            raise MissingColumnError(
                f"{p}: without a channel mapping the file must have exactly 2 channel columns "
                f"(flexor, extensor); got {names}; pass channels=(flexor, extensor)"
            )
        cols = [1, 2]
    else:
        if len(channels) == N_CHANNELS:
            _check_distinct(channels[0], channels[1], str(p))
        missing = [c for c in channels if c not in names]
        if missing or len(channels) != N_CHANNELS:
            raise MissingColumnError(
                f"{p}: no channel column {missing or list(channels)}; columns are: "
                f"{', '.join(names)}"
            )
        cols = [1 + names.index(c) for c in channels]
    try:
        data = np.loadtxt(p, delimiter=",", skiprows=1, ndmin=2)
    except UnicodeDecodeError as exc:
        raise _not_text(p, exc) from exc
    except ValueError as exc:
        raise MalformedValueError(f"{p}: not a numeric CSV table: {exc}") from exc
    if data.shape[1] != len(header):
        raise MalformedValueError(
            f"{p}: rows must have {len(header)} cells like the header; got {data.shape[1]}"
        )
    t = data[:, 0]
    x = data[:, cols] * scale
    if not np.all(np.isfinite(t)):
        k = int(np.flatnonzero(~np.isfinite(t))[0])
        raise NonFiniteSampleError(f"{p}: time must be finite; got {t[k]!r} at row {k + 1}")
    _check_samples(x, str(p))
    dt = np.diff(t)
    if np.any(dt <= 0.0):
        k = int(np.flatnonzero(dt <= 0.0)[0])
        raise NonMonotonicTimeError(
            f"{p}: time must strictly increase; got {float(t[k])!r} s then "
            f"{float(t[k + 1])!r} s at rows {k + 1} and {k + 2}"
        )
    step = float(np.median(dt))
    jitter = float(np.max(np.abs(dt - step)) / step)
    if jitter > JITTER_TOLERANCE:
        raise IrregularSamplingError(
            f"{p}: time steps must be uniform within {JITTER_TOLERANCE:.0%} of the median "
            f"{step:g} s; got a deviation of {jitter:.1%}"
        )
    return EmgRecording(x, 1.0 / step, str(p))


def _not_text(p: Path, exc: UnicodeDecodeError) -> UnreadableFileError:
    return UnreadableFileError(
        f"{p}: not a text CSV file (byte 0x{exc.object[exc.start]:02x} at offset {exc.start} "
        f"is not UTF-8); expected a header row such as 'time,flexor,extensor' and rows of "
        f"numbers, or a .mat file"
    )


def save_csv(
    path: str | Path, recording: EmgRecording, names: tuple[str, str] = ("flexor", "extensor")
) -> None:
    """Write ``recording`` as CSV: ``time`` (s) then the two channels (V)."""
    t = np.arange(recording.samples.shape[0]) / recording.fs_hz
    np.savetxt(
        path,
        np.column_stack([t, recording.samples]),
        delimiter=",",
        header=",".join(("time", *names)),
        comments="",
        fmt="%.10g",
    )


def load_ninapro_mat(
    path: str | Path,
    fs_hz: float | None = None,
    flexor: int = NINAPRO_FLEXOR,
    extensor: int = NINAPRO_EXTENSOR,
    scale: float = 1.0,
) -> EmgRecording:
    """Read a Ninapro-style MATLAB file: an ``emg`` field of shape ``(n, electrodes)``.

    Args:
        path: the ``.mat`` file.
        fs_hz: sampling rate (Hz); when ``None`` it is read from a ``frequency`` field.
        flexor: 0-based ``emg`` column of the flexor (Ninapro DB2: 8, electrode 9).
        extensor: 0-based ``emg`` column of the extensor (Ninapro DB2: 9, electrode 10).
        scale: factor from the file's unit to V.

    Raises:
        RecordingNotFoundError, UnreadableFileError, MissingFieldError, ChannelMappingError,
        SampleRateError, NonFiniteSampleError, RecordingTooShortError.
    """
    p = _existing(path)
    check_positive("scale", scale)
    try:
        content = sio.loadmat(p)
    except Exception as exc:  # scipy raises assorted errors on a corrupt file
        raise UnreadableFileError(f"{p}: not a readable MATLAB file: {exc}") from exc
    fields = sorted(k for k in content if not k.startswith("__"))
    if "emg" not in content:
        raise MissingFieldError(f"{p}: no 'emg' field; fields are: {', '.join(fields) or 'none'}")
    emg = np.asarray(content["emg"])
    if emg.ndim != 2 or not np.issubdtype(emg.dtype, np.number):
        raise ChannelMappingError(
            f"{p}: 'emg' must be a numeric (samples, electrodes) matrix; got shape {emg.shape}, "
            f"dtype {emg.dtype}"
        )
    n_el = emg.shape[1]
    for name, col in (("flexor", flexor), ("extensor", extensor)):
        if not 0 <= col < n_el:
            raise ChannelMappingError(
                f"{p}: {name} column must lie in [0, {n_el - 1}] for {n_el} electrodes; got {col}"
            )
    _check_distinct(flexor, extensor, str(p))
    if fs_hz is None:
        if "frequency" not in content:
            raise SampleRateError(
                f"{p}: no 'frequency' field; pass fs_hz (Ninapro DB2 records at 2000 Hz)"
            )
        fs_hz = _read_frequency(content["frequency"], p)
    x = emg[:, [flexor, extensor]].astype(np.float64) * scale
    _check_samples(x, str(p))
    _check_rate(float(fs_hz), str(p))
    return EmgRecording(x, float(fs_hz), str(p))


def _read_frequency(value: object, p: Path) -> float:
    """The sampling rate held in a ``.mat`` file's ``frequency`` field: one number, Hz."""
    arr = np.asarray(value)
    accepted = "one number in Hz (Ninapro DB2: 2000); or pass fs_hz (--fs)"
    if arr.size != 1:
        got = "an empty field" if arr.size == 0 else f"{arr.size} values {arr.ravel()[:4]}"
        raise SampleRateError(f"{p}: 'frequency' must hold {accepted}; got {got}")
    item = arr.ravel()[0]
    if not np.issubdtype(arr.dtype, np.number) or np.issubdtype(arr.dtype, np.complexfloating):
        raise SampleRateError(f"{p}: 'frequency' must hold {accepted}; got {str(item)!r}")
    return float(item)


def save_ninapro_mat(path: str | Path, recording: EmgRecording, n_electrodes: int = 12) -> None:
    """Write ``recording`` Ninapro-style: ``emg`` with the channels in the default columns."""
    if n_electrodes <= NINAPRO_EXTENSOR:
        raise ChannelMappingError(
            f"n_electrodes must exceed the extensor column {NINAPRO_EXTENSOR}; got {n_electrodes}"
        )
    emg = np.zeros((recording.samples.shape[0], n_electrodes))
    emg[:, NINAPRO_FLEXOR] = recording.samples[:, 0]
    emg[:, NINAPRO_EXTENSOR] = recording.samples[:, 1]
    sio.savemat(path, {"emg": emg, "frequency": np.array([[recording.fs_hz]])})


def resample(recording: EmgRecording, fs_hz: float, max_denominator: int = 1000) -> EmgRecording:
    """Resample to ``fs_hz`` (Hz) with a polyphase anti-aliasing filter (``resample_poly``).

    Raises:
        SampleRateError: ``fs_hz`` is out of range or not a ratio ``up/down`` of the source rate
            with ``down <= max_denominator``.
    """
    _check_rate(float(fs_hz), f"resampling {recording.source or 'recording'}")
    ratio = Fraction(float(fs_hz) / recording.fs_hz).limit_denominator(max_denominator)
    achieved = recording.fs_hz * ratio.numerator / ratio.denominator
    if abs(achieved - fs_hz) > 1e-6 * fs_hz:
        raise SampleRateError(
            f"cannot resample {recording.fs_hz:g} Hz to {fs_hz:g} Hz with a ratio of integers "
            f"up to {max_denominator}; closest is {achieved:g} Hz"
        )
    if ratio == 1:
        return EmgRecording(recording.samples, recording.fs_hz, recording.source)
    y = sps.resample_poly(recording.samples, ratio.numerator, ratio.denominator, axis=0)
    return EmgRecording(y, float(fs_hz), recording.source)


def span_slice(recording: EmgRecording, span: tuple[float, float], what: str) -> slice:
    """The samples of ``span`` ``(start, end)`` (s) of ``recording``.

    Raises:
        ConfigError: the span is not ``0 <= start < end`` or ends after the recording.
    """
    start, end = (float(v) for v in span)
    where = recording.source or "recording"
    length = recording.duration_s
    if not (np.isfinite(start) and np.isfinite(end) and 0.0 <= start < end):
        raise ConfigError(f"{where}: {what} span must satisfy 0 <= START < END s; got {span}")
    # Half a sample of tolerance: an END at the recording's length is inside it.
    if end > length + 0.5 / recording.fs_hz:
        raise ConfigError(
            f"{where}: {what} span {start:g}:{end:g} s ends after the recording, which is "
            f"{length:g} s long; choose START:END within 0:{length:g}"
        )
    n = recording.samples.shape[0]
    a, b = (min(round(v * recording.fs_hz), n) for v in (start, end))
    return slice(a, max(b, a + 1))


def check_rest_span(
    recording: EmgRecording,
    span: tuple[float, float],
    processing: ProcessingConfig,
    max_activity: float = REST_MAX_ACTIVITY,
) -> slice:
    """The samples of a rest span (:func:`span_slice`); refuse one that overlaps muscle activity.

    The envelope of the whole recording (``processing``, the first :data:`SETTLE_S` dropped) is
    compared, per channel, with its quiet level (the :data:`QUIET_QUANTILE` quantile) and its
    peak: inside the rest span the envelope must stay below
    ``quiet + max_activity * (peak - quiet)``.

    Returns:
        The span's slice of ``recording.samples``.

    Raises:
        ConfigError: the span is outside the recording (:func:`span_slice`), or the envelope
            rises above that level in it; the message gives the burst's extent and level.
    """
    rest = span_slice(recording, span, "rest")
    fs = recording.fs_hz
    envelope = EmgProcessor(processing, n_channels=N_CHANNELS).process(recording.samples).envelope
    skip = min(round(SETTLE_S * fs), envelope.shape[0] - 1)
    body = envelope[skip:]
    quiet = np.quantile(body, QUIET_QUANTILE, axis=0)
    peak = body.max(axis=0)
    activity = (envelope - quiet) / np.maximum(peak - quiet, np.finfo(float).tiny)
    lo = max(rest.start, skip)
    if lo >= rest.stop:
        return rest
    inside = activity[lo : rest.stop]
    k, channel = (int(v) for v in np.unravel_index(int(np.argmax(inside)), inside.shape))
    level = float(inside[k, channel])
    if level <= max_activity:
        return rest
    active = activity[:, channel] > max_activity
    i = j = lo + k
    while i > skip and active[i - 1]:
        i -= 1
    while j + 1 < active.size and active[j + 1]:
        j += 1
    name = ("flexor", "extensor")[channel]
    raise ConfigError(
        f"{recording.source or 'recording'}: rest span {span[0]:g}:{span[1]:g} s overlaps a "
        f"{name} burst from {i / fs:.2f} to {(j + 1) / fs:.2f} s (its envelope reaches "
        f"{level:.0%} of the recording's peak above its quiet level; a rest span must stay "
        f"below {max_activity:.0%}); choose a quiet stretch with --rest START:END"
    )


class RecordingSource:
    """An :class:`~prosthesis_grasp.emg.trigger.EmgSource` that plays a recording once."""

    def __init__(self, recording: EmgRecording) -> None:
        self.recording = recording
        self.fs_hz = recording.fs_hz
        self._pos = 0

    def reset(self, rng: np.random.Generator | None = None) -> None:
        """Rewind to the start (a recording draws nothing from ``rng``)."""
        self._pos = 0

    @property
    def remaining(self) -> int:
        """Samples left."""
        return self.recording.samples.shape[0] - self._pos

    def read(self, n: int) -> NDArray[np.float64]:
        """The next ``n`` samples (V), shape ``(n, 2)``.

        Raises:
            EndOfRecordingError: fewer than ``n`` samples are left.
        """
        if n > self.remaining:
            raise EndOfRecordingError(
                f"{self.recording.source or 'recording'}: asked for {n} samples, "
                f"{self.remaining} left of {self.recording.samples.shape[0]}"
            )
        out = self.recording.samples[self._pos : self._pos + n].copy()
        self._pos += n
        return out

    def notify(self, event: object, time_s: float) -> None:
        """A recording does not react to episode events."""


def as_recording(samples: ArrayLike, fs_hz: float, source: str = "") -> EmgRecording:
    """Build a validated :class:`EmgRecording` from an array (V) of shape ``(n, 2)``."""
    return EmgRecording(
        as_array("EMG samples", samples, (None, N_CHANNELS), finite=False), fs_hz, source
    )
