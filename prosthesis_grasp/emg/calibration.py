"""Calibration from rest and MVC recordings: envelope normalisation and detector thresholds."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array, check_range
from prosthesis_grasp.emg.detection import DetectorConfig, detector_statistic
from prosthesis_grasp.emg.processing import EmgProcessor, ProcessingConfig
from prosthesis_grasp.errors import ConfigError

__all__ = ["Calibration", "calibrate"]


@dataclass(frozen=True)
class Calibration:
    """Per-channel calibration (flexor, extensor).

    Attributes:
        rest_envelope: mean envelope (V) at rest.
        mvc_envelope: envelope (V) at maximum voluntary contraction.
        threshold: first threshold ``zeta`` of the double-threshold detector (V^2).
    """

    rest_envelope: tuple[float, ...]
    mvc_envelope: tuple[float, ...]
    threshold: tuple[float, ...]

    def __post_init__(self) -> None:
        rest = as_array("rest envelope", self.rest_envelope, (None,))
        mvc = as_array("MVC envelope", self.mvc_envelope, (rest.size,))
        zeta = as_array("detector threshold", self.threshold, (rest.size,))
        if rest.size == 0 or np.any(rest < 0.0):
            raise ConfigError(f"rest envelope must be non-negative per channel (V); got {rest}")
        if np.any(mvc <= rest):
            raise ConfigError(
                f"MVC envelope must exceed the rest envelope on every channel; got MVC {mvc} V, "
                f"rest {rest} V"
            )
        if np.any(zeta <= 0.0):
            raise ConfigError(f"detector threshold must be positive per channel (V^2); got {zeta}")
        for name, arr in (("rest_envelope", rest), ("mvc_envelope", mvc), ("threshold", zeta)):
            object.__setattr__(self, name, tuple(float(v) for v in arr))

    def normalise(self, envelope: ArrayLike) -> NDArray[np.float64]:
        """Envelope (V) -> fraction of MVC above rest: ``(env - rest) / (mvc - rest)``."""
        rest = np.asarray(self.rest_envelope)
        return (np.asarray(envelope, dtype=np.float64) - rest) / (
            np.asarray(self.mvc_envelope) - rest
        )


def calibrate(
    rest: ArrayLike,
    mvc: ArrayLike,
    processing: ProcessingConfig,
    detector: DetectorConfig,
    settle_s: float = 0.2,
    mvc_window_s: float = 0.25,
) -> Calibration:
    """Measure a calibration from a rest and an MVC recording (V), each ``(n, channels)``.

    Each recording is processed from zero state and its first ``settle_s`` (filter transient)
    dropped. Rest: the mean envelope, and the detector threshold at the ``1 -
    exceed_probability`` quantile of the rest statistic. MVC: the largest ``mvc_window_s``
    moving average of the envelope (the MVC trials of all channels may be in one recording).

    Raises:
        ConfigError: a recording is too short, of the wrong shape, or the MVC is not above rest.
    """
    if processing.fs_hz != detector.fs_hz:
        raise ConfigError(
            f"processing and detector sampling rates differ: {processing.fs_hz!r} Hz and "
            f"{detector.fs_hz!r} Hz"
        )
    check_range("settling time", settle_s, 0.0, 10.0, unit="s")
    check_range("MVC window", mvc_window_s, 1.0 / processing.fs_hz, 10.0, unit="s")
    rest_x = as_array("rest recording", rest, (None, None))
    mvc_x = as_array("MVC recording", mvc, (None, rest_x.shape[1]))
    fs = processing.fs_hz
    skip = round(settle_s * fs)
    win = max(round(mvc_window_s * fs), 1)
    for name, x in (("rest", rest_x), ("MVC", mvc_x)):
        need = skip + max(win, round(0.5 * fs))
        if x.shape[0] < need:
            raise ConfigError(
                f"{name} recording must have at least {need} samples ({need / fs:g} s at "
                f"{fs:g} Hz); got {x.shape[0]}"
            )
    proc = EmgProcessor(processing, n_channels=rest_x.shape[1])
    rest_p = proc.process(rest_x)
    proc.reset()
    mvc_p = proc.process(mvc_x)
    rest_env = rest_p.envelope[skip:].mean(axis=0)
    kernel = np.ones(win) / win
    mvc_env = np.array(
        [np.convolve(col, kernel, mode="valid").max() for col in mvc_p.envelope[skip:].T]
    )
    stat = detector_statistic(rest_p.filtered, detector.conditioning)[skip:]
    zeta = np.quantile(stat, 1.0 - detector.exceed_probability, axis=0)
    return Calibration(tuple(rest_env), tuple(mvc_env), tuple(zeta))
