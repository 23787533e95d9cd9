"""Causal EMG processing with kept filter state: band-pass, notch, rectification, envelope."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal as sps

from prosthesis_grasp._checks import as_array, check_choice, check_positive, check_range
from prosthesis_grasp.errors import ConfigError

__all__ = ["ENVELOPES", "EmgProcessor", "ProcessedBlock", "ProcessingConfig"]

#: Envelope estimators: moving RMS of the band-passed signal, or low-pass of the rectified one.
ENVELOPES = ("lowpass", "rms")


@dataclass(frozen=True)
class ProcessingConfig:
    """Parameters of the causal processing chain.

    Attributes:
        fs_hz: sampling rate (Hz) of the input.
        band_hz: band-pass edges (Hz); 20-450 Hz is the surface EMG band (docs/MIA_HAND.md, Timing).
        band_order: Butterworth order of each of the high- and low-pass halves (so the
            band-pass has ``2 * band_order`` poles).
        notch_hz: mains frequency (Hz) to notch out (50 or 60), or ``None`` for no notch.
        notch_q: quality factor of the notch (centre / -3 dB width). Assumption: 30.
        envelope: ``"rms"`` (moving RMS over ``rms_window_s``) or ``"lowpass"`` (rectified
            signal through a 2nd-order Butterworth low-pass at ``lowpass_hz``).
        rms_window_s: moving RMS window (s). Assumption: 0.025 s.
        lowpass_hz: envelope low-pass cut-off (Hz). Assumption: 10 Hz.
    """

    fs_hz: float = 2000.0
    band_hz: tuple[float, float] = (20.0, 450.0)
    band_order: int = 2
    notch_hz: float | None = None
    notch_q: float = 30.0
    envelope: str = "rms"
    rms_window_s: float = 0.025
    lowpass_hz: float = 10.0

    def __post_init__(self) -> None:
        check_range("sampling rate", self.fs_hz, 500.0, 20000.0, unit="Hz")
        lo, hi = (float(v) for v in self.band_hz)
        if not 0.0 < lo < hi < self.fs_hz / 2.0:
            raise ConfigError(
                f"band-pass edges must satisfy 0 < low < high < fs/2 = {self.fs_hz / 2:g} Hz; "
                f"got {self.band_hz!r} Hz"
            )
        object.__setattr__(self, "band_hz", (lo, hi))
        if int(self.band_order) != self.band_order or not 1 <= self.band_order <= 8:
            raise ConfigError(
                f"band-pass order must be an integer in [1, 8]; got {self.band_order!r}"
            )
        if self.notch_hz is not None:
            check_range("notch frequency", self.notch_hz, 40.0, 70.0, unit="Hz")
        check_range("notch quality factor", self.notch_q, 1.0, 200.0)
        check_choice("envelope", self.envelope, ENVELOPES)
        check_range("RMS window", self.rms_window_s, 1.0 / self.fs_hz, 1.0, unit="s")
        check_positive("envelope low-pass cut-off", self.lowpass_hz, unit="Hz")
        if self.lowpass_hz >= self.fs_hz / 2.0:
            raise ConfigError(
                f"envelope low-pass cut-off must be below fs/2 = {self.fs_hz / 2:g} Hz; "
                f"got {self.lowpass_hz!r} Hz"
            )

    @property
    def rms_window(self) -> int:
        """Moving RMS window in samples."""
        return max(round(self.rms_window_s * self.fs_hz), 1)

    def filter_sos(self) -> NDArray[np.float64]:
        """Second-order sections of band-pass then notch (the whole pre-filter cascade)."""
        sos = sps.butter(
            self.band_order, self.band_hz, btype="bandpass", fs=self.fs_hz, output="sos"
        )
        if self.notch_hz is not None:
            b, a = sps.iirnotch(self.notch_hz, self.notch_q, fs=self.fs_hz)
            sos = np.vstack([sos, sps.tf2sos(b, a)])
        return sos

    def envelope_sos(self) -> NDArray[np.float64]:
        """Second-order sections of the envelope low-pass."""
        return sps.butter(2, self.lowpass_hz, btype="lowpass", fs=self.fs_hz, output="sos")


@dataclass(frozen=True)
class ProcessedBlock:
    """One block through the chain; every array has shape ``(n, channels)``, in V.

    Attributes:
        filtered: band-passed (and notched) signal.
        rectified: ``abs(filtered)``.
        envelope: amplitude envelope (RMS or low-passed rectified signal).
    """

    filtered: NDArray[np.float64]
    rectified: NDArray[np.float64]
    envelope: NDArray[np.float64]


class EmgProcessor:
    """Causal, stateful processing of ``(n, channels)`` blocks; block cuts do not change results.

    Starting from zero state, the output equals scipy's offline ``sosfilt`` of the whole record
    (and, for the RMS envelope, a causal moving average of the squares with zero history).
    """

    def __init__(self, config: ProcessingConfig | None = None, n_channels: int = 2) -> None:
        self.config = config if config is not None else ProcessingConfig()
        if int(n_channels) != n_channels or n_channels < 1:
            raise ConfigError(f"number of channels must be a positive integer; got {n_channels!r}")
        self.n_channels = int(n_channels)
        self._sos = self.config.filter_sos()
        self._env_sos = self.config.envelope_sos()
        self.reset()

    def reset(self) -> None:
        """Return every filter to zero state (a signal at rest before the first sample)."""
        c = self.n_channels
        self._zi = np.zeros((self._sos.shape[0], 2, c))
        self._env_zi = np.zeros((self._env_sos.shape[0], 2, c))
        self._sq_tail = np.zeros((self.config.rms_window - 1, c))

    def process(self, block: ArrayLike) -> ProcessedBlock:
        """Process the next block of raw EMG (V), shape ``(n, channels)``.

        Raises:
            ConfigError: wrong shape or non-finite samples.
        """
        x = as_array("EMG block", block, (None, self.n_channels))
        if x.shape[0] == 0:
            return ProcessedBlock(x, x.copy(), x.copy())
        filtered, self._zi = sps.sosfilt(self._sos, x, axis=0, zi=self._zi)
        rectified = np.abs(filtered)
        if self.config.envelope == "rms":
            envelope = self._moving_rms(filtered)
        else:
            envelope, self._env_zi = sps.sosfilt(self._env_sos, rectified, axis=0, zi=self._env_zi)
        return ProcessedBlock(filtered, rectified, envelope)

    def _moving_rms(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """Causal moving RMS over the window, with the last ``window - 1`` squares carried over."""
        w = self.config.rms_window
        n = x.shape[0]
        if n == 0:
            return np.zeros_like(x)
        sq = np.concatenate([self._sq_tail, x * x], axis=0)
        # Window sum ending at sq[j] is csum[j] - csum[j - w].
        csum = np.cumsum(sq, axis=0)
        total = csum[w - 1 :].copy()
        total[1:] -= csum[: n - 1]
        if w > 1:
            self._sq_tail = sq[-(w - 1) :].copy()
        return np.sqrt(np.maximum(total / w, 0.0))
