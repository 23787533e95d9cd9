"""Synthetic two-channel surface EMG (flexor, extensor): activation-modulated band-limited noise."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal as sps

from prosthesis_grasp._checks import as_array, check_positive, check_range
from prosthesis_grasp.errors import ConfigError

__all__ = [
    "N_CHANNELS",
    "SignalConfig",
    "SyntheticEmg",
    "noise_rms_for_snr",
    "snr_db",
    "synthetic_calibration",
]

#: Channel 0 is the forearm flexor, channel 1 the extensor (seed 004 chapter 4).
N_CHANNELS = 2


def snr_db(level: float, mvc_rms_v: float, noise_rms_v: float) -> float:
    """Signal-to-noise ratio (dB) of a contraction at ``level`` (fraction of MVC).

    The signal is the EMG RMS at that level (``level * mvc_rms_v``, V), the noise the RMS of the
    baseline noise (V): ``20 log10(level * mvc_rms_v / noise_rms_v)``.
    """
    check_range("contraction level", level, 1e-6, 1.0, unit="of MVC")
    check_positive("MVC RMS", mvc_rms_v, unit="V")
    check_positive("noise RMS", noise_rms_v, unit="V")
    return float(20.0 * np.log10(level * mvc_rms_v / noise_rms_v))


def noise_rms_for_snr(snr: float, level: float, mvc_rms_v: float) -> float:
    """Baseline noise RMS (V) that gives ``snr`` dB for a contraction at ``level`` of MVC."""
    check_range("signal-to-noise ratio", snr, -20.0, 80.0, unit="dB")
    check_range("contraction level", level, 1e-6, 1.0, unit="of MVC")
    check_positive("MVC RMS", mvc_rms_v, unit="V")
    return float(level * mvc_rms_v / 10.0 ** (snr / 20.0))


def _pair(name: str, value: tuple[float, float], unit: str) -> tuple[float, float]:
    """Return a positive per-channel pair (flexor, extensor)."""
    arr = as_array(name, value)
    if arr.shape != (N_CHANNELS,):
        raise ConfigError(f"{name} must be a pair (flexor, extensor) in {unit}; got {value!r}")
    for v in arr:
        check_positive(name, v, unit=unit)
    return (float(arr[0]), float(arr[1]))


@dataclass(frozen=True)
class SignalConfig:
    """Parameters of the synthetic surface EMG; figures marked "assumption" are choices.

    Attributes:
        fs_hz: sampling rate (Hz). Surface EMG is sampled at 1-2 kHz (docs/MIA_HAND.md, Timing);
            2 kHz is Ninapro DB2's Delsys Trigno rate (Atzori et al. 2014, Sci. Data 1:140053).
        mvc_rms_v: EMG RMS (V) at maximum voluntary contraction, per channel (flexor,
            extensor). Assumption: 0.5 and 0.4 mV, inside the 0-1.5 mV RMS range of surface EMG
            (De Luca 1997, J. Appl. Biomech. 13(2):135-163).
        noise_rms_v: RMS (V) of the white baseline noise (amplifier and electrode-skin noise).
            Assumption: 15 uV, so that a 30 % MVC flexion has an SNR of 20 dB (the default).
        shape_band_hz: pass band (Hz) of the 2nd-order Butterworth filter that shapes white
            noise into an EMG spectrum. Assumption: 20-250 Hz, covering the dominant 50-150 Hz
            energy of surface EMG (De Luca 1997).
        amplitude_cv: coefficient of variation of a slow multiplicative amplitude fluctuation
            (fatigue, force tremor). Assumption: 0.1.
        modulation_hz: bandwidth (Hz) of that fluctuation (1st-order low-pass). Assumption: 2 Hz.
        crosstalk: fraction of each channel's EMG that appears on the other channel (volume
            conduction). Assumption: 0.05.
        mains_hz: mains frequency (Hz), 50 (Europe) or 60 (Americas).
        mains_rms_v: RMS (V) of mains interference; 0 disables it.
        motion_artefact_rate_hz: mean rate (1/s) of motion artefacts (Poisson); 0 disables.
        motion_artefact_v: peak amplitude (V) scale of a motion artefact, a low-frequency
            (< 20 Hz) transient of about 0.1 s. Assumption: 1 mV.
        liftoff_rate_hz: mean rate (1/s) of electrode lift-off episodes per channel; 0 disables.
        liftoff_duration_s: duration (s) of a lift-off: the channel picks up large broadband
            noise and mains and saturates. Assumption: 0.3 s.
        saturation_v: amplifier input range (V); samples are clipped to +/- this. Assumption:
            5 mV (surface EMG peaks at about 10 mV peak to peak, De Luca 1997).
    """

    fs_hz: float = 2000.0
    mvc_rms_v: tuple[float, float] = (0.5e-3, 0.4e-3)
    noise_rms_v: float = 15e-6
    shape_band_hz: tuple[float, float] = (20.0, 250.0)
    amplitude_cv: float = 0.1
    modulation_hz: float = 2.0
    crosstalk: float = 0.05
    mains_hz: float = 50.0
    mains_rms_v: float = 0.0
    motion_artefact_rate_hz: float = 0.0
    motion_artefact_v: float = 1e-3
    liftoff_rate_hz: float = 0.0
    liftoff_duration_s: float = 0.3
    saturation_v: float = 5e-3

    def __post_init__(self) -> None:
        check_range("sampling rate", self.fs_hz, 1000.0, 10000.0, unit="Hz")
        object.__setattr__(self, "mvc_rms_v", _pair("MVC RMS", self.mvc_rms_v, "V"))
        check_positive("noise RMS", self.noise_rms_v, unit="V")
        lo, hi = (float(v) for v in self.shape_band_hz)
        if not 0.0 < lo < hi < self.fs_hz / 2.0:
            raise ConfigError(
                f"EMG shaping band must satisfy 0 < low < high < fs/2 = {self.fs_hz / 2:g} Hz; "
                f"got {self.shape_band_hz!r} Hz"
            )
        object.__setattr__(self, "shape_band_hz", (lo, hi))
        check_range("amplitude CV", self.amplitude_cv, 0.0, 1.0)
        check_positive("modulation bandwidth", self.modulation_hz, unit="Hz")
        check_range("crosstalk", self.crosstalk, 0.0, 0.5)
        check_range("mains frequency", self.mains_hz, 40.0, 70.0, unit="Hz")
        check_positive("mains RMS", self.mains_rms_v, unit="V", allow_zero=True)
        check_positive("motion artefact rate", self.motion_artefact_rate_hz, allow_zero=True)
        check_positive("motion artefact amplitude", self.motion_artefact_v, unit="V")
        check_positive("lift-off rate", self.liftoff_rate_hz, allow_zero=True)
        check_positive("lift-off duration", self.liftoff_duration_s, unit="s")
        check_positive("saturation", self.saturation_v, unit="V")


class SyntheticEmg:
    """Streaming generator of two-channel surface EMG (V) from muscle activations.

    ``generate`` may be called block by block: every filter keeps its state, and each random
    stream (EMG carrier, baseline noise, fluctuation, artefacts, lift-off) has its own child
    generator, so the output does not depend on how the signal is cut into blocks.
    """

    def __init__(self, config: SignalConfig | None = None) -> None:
        self.config = config if config is not None else SignalConfig()
        cfg = self.config
        self._shape_sos = sps.butter(
            2, cfg.shape_band_hz, btype="bandpass", fs=cfg.fs_hz, output="sos"
        )
        # Unit-variance carrier: the variance of filtered white noise is the impulse response
        # energy (the response has decayed far below 1e-12 after 2 s at >= 20 Hz).
        impulse = np.zeros(int(2.0 * cfg.fs_hz))
        impulse[0] = 1.0
        self._shape_gain = 1.0 / np.sqrt(np.sum(sps.sosfilt(self._shape_sos, impulse) ** 2))
        self._mod_sos = sps.butter(
            1, cfg.modulation_hz, btype="lowpass", fs=cfg.fs_hz, output="sos"
        )
        impulse_mod = np.zeros(int(20.0 * cfg.fs_hz / cfg.modulation_hz))
        impulse_mod[0] = 1.0
        self._mod_gain = 1.0 / np.sqrt(np.sum(sps.sosfilt(self._mod_sos, impulse_mod) ** 2))
        # Motion artefacts: impulses through a 2nd-order 5 Hz low-pass (a ~0.1 s transient).
        self._art_sos = sps.butter(2, 5.0, btype="lowpass", fs=cfg.fs_hz, output="sos")
        self._art_gain = 1.0 / np.max(np.abs(sps.sosfilt(self._art_sos, impulse)))
        self._mix = np.array([[1.0, cfg.crosstalk], [cfg.crosstalk, 1.0]])
        self._rngs: list[np.random.Generator] = []
        self.reset(np.random.default_rng(0))

    def reset(self, rng: np.random.Generator) -> None:
        """Restart at sample 0 with random streams spawned from ``rng`` and zero filter state."""
        self._rngs = list(rng.spawn(8))
        self._sample = 0
        c = N_CHANNELS
        self._shape_zi = np.zeros((self._shape_sos.shape[0], 2, c))
        self._mod_zi = np.zeros((self._mod_sos.shape[0], 2, c))
        self._art_zi = np.zeros((self._art_sos.shape[0], 2, c))
        self._mains_phase = float(self._rngs[7].uniform(0.0, 2.0 * np.pi))
        self._liftoff_left = np.zeros(c, dtype=np.int64)

    @property
    def sample(self) -> int:
        """Index of the next sample to be generated."""
        return self._sample

    def generate(self, activation: ArrayLike) -> NDArray[np.float64]:
        """Return the EMG (V), shape ``(n, 2)``, for activations in [0, 1] of MVC, shape (n, 2).

        Raises:
            ConfigError: the activation has the wrong shape, is not finite, or is outside [0, 1].
        """
        act = as_array("muscle activation", activation, (None, N_CHANNELS))
        if act.size and (act.min() < 0.0 or act.max() > 1.0):
            raise ConfigError(
                f"muscle activation must lie in [0, 1] of MVC; got values in "
                f"[{act.min():g}, {act.max():g}]"
            )
        cfg = self.config
        n = act.shape[0]
        if n == 0:
            return act
        r_carrier, r_noise, r_mod, r_hit, r_kick, r_lift, r_junk, _ = self._rngs
        carrier, self._shape_zi = sps.sosfilt(
            self._shape_sos, r_carrier.standard_normal((n, N_CHANNELS)), axis=0, zi=self._shape_zi
        )
        fluct, self._mod_zi = sps.sosfilt(
            self._mod_sos, r_mod.standard_normal((n, N_CHANNELS)), axis=0, zi=self._mod_zi
        )
        gain = np.maximum(1.0 + cfg.amplitude_cv * self._mod_gain * fluct, 0.0)
        emg = (act * np.asarray(cfg.mvc_rms_v)) * gain * (self._shape_gain * carrier)
        out = emg @ self._mix
        out += cfg.noise_rms_v * r_noise.standard_normal((n, N_CHANNELS))
        t = (self._sample + np.arange(n)) / cfg.fs_hz
        mains = np.sin(2.0 * np.pi * cfg.mains_hz * t + self._mains_phase)
        if cfg.mains_rms_v > 0.0:
            out += (np.sqrt(2.0) * cfg.mains_rms_v * mains)[:, None]
        if cfg.motion_artefact_rate_hz > 0.0:
            hits = r_hit.random((n, N_CHANNELS)) < cfg.motion_artefact_rate_hz / cfg.fs_hz
            kicks = np.where(hits, r_kick.standard_normal((n, N_CHANNELS)), 0.0)
            art, self._art_zi = sps.sosfilt(self._art_sos, kicks, axis=0, zi=self._art_zi)
            out += cfg.motion_artefact_v * self._art_gain * art
        if cfg.liftoff_rate_hz > 0.0:
            out = self._apply_liftoff(out, mains, r_lift, r_junk)
        self._sample += n
        return np.clip(out, -cfg.saturation_v, cfg.saturation_v)

    def _apply_liftoff(
        self,
        out: NDArray[np.float64],
        mains: NDArray[np.float64],
        rng: np.random.Generator,
        junk_rng: np.random.Generator,
    ) -> NDArray[np.float64]:
        """Overwrite lift-off stretches with mains pickup and broadband noise at full scale."""
        cfg = self.config
        n = out.shape[0]
        starts = rng.random((n, N_CHANNELS)) < cfg.liftoff_rate_hz / cfg.fs_hz
        junk = cfg.saturation_v * (0.8 * mains[:, None] + 0.5 * junk_rng.standard_normal(out.shape))
        length = round(cfg.liftoff_duration_s * cfg.fs_hz)
        idx = np.arange(n)
        for ch in range(N_CHANNELS):
            # Lift-off episodes are rare: loop over them, not over samples.
            mask = idx < self._liftoff_left[ch]
            end = int(self._liftoff_left[ch])
            for s in np.flatnonzero(starts[:, ch]).tolist():
                if s >= end:
                    mask[s : s + length] = True
                    end = s + length
            self._liftoff_left[ch] = max(end - n, 0)
            out[mask, ch] = junk[mask, ch]
        return out


def synthetic_calibration(
    config: SignalConfig, rng: np.random.Generator, rest_s: float = 2.0, mvc_s: float = 2.0
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Simulate a calibration session: ``rest_s`` of rest, then ``mvc_s`` of MVC on both channels.

    Returns:
        ``(rest, mvc)`` recordings (V), each of shape ``(n, 2)``, as one continuous stream.
    """
    check_positive("rest duration", rest_s, unit="s")
    check_positive("MVC duration", mvc_s, unit="s")
    synth = SyntheticEmg(config)
    synth.reset(rng)
    n_rest = round(rest_s * config.fs_hz)
    n_mvc = round(mvc_s * config.fs_hz)
    rest = synth.generate(np.zeros((n_rest, N_CHANNELS)))
    mvc = synth.generate(np.ones((n_mvc, N_CHANNELS)))
    return rest, mvc
