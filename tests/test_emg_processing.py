"""Tests of prosthesis_grasp.emg.processing: block-by-block filtering equals scipy offline."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy import signal as sps

from prosthesis_grasp.emg.processing import EmgProcessor, ProcessingConfig
from prosthesis_grasp.errors import ConfigError, UnknownNameError

FS = 2000.0


def _blocks(x: np.ndarray, rng: np.random.Generator) -> list[np.ndarray]:
    """Cut ``x`` into random-length blocks, including empty and one-sample blocks."""
    cuts = np.sort(rng.integers(1, x.shape[0], size=40))
    cuts = np.concatenate([[0, 0, 1], cuts, [x.shape[0]]])
    return [x[a:b] for a, b in itertools.pairwise(cuts)]


@pytest.mark.parametrize("notch", [None, 50.0])
def test_filter_block_by_block_matches_offline_sosfilt(notch: float | None) -> None:
    rng = np.random.default_rng(0)
    x = 1e-4 * rng.standard_normal((6000, 2))
    cfg = ProcessingConfig(fs_hz=FS, notch_hz=notch)
    proc = EmgProcessor(cfg)
    parts = [proc.process(b) for b in _blocks(x, rng)]
    filtered = np.concatenate([p.filtered for p in parts])
    # Independent offline reference built directly from scipy's design functions.
    ref = sps.sosfilt(
        sps.butter(2, [20.0, 450.0], btype="bandpass", fs=FS, output="sos"), x, axis=0
    )
    if notch is not None:
        b, a = sps.iirnotch(notch, 30.0, fs=FS)
        ref = sps.lfilter(b, a, ref, axis=0)
    np.testing.assert_allclose(filtered, ref, rtol=1e-9, atol=1e-18)
    np.testing.assert_allclose(
        np.concatenate([p.rectified for p in parts]), np.abs(ref), atol=1e-18
    )


def test_rms_envelope_matches_offline_moving_rms() -> None:
    rng = np.random.default_rng(1)
    x = 1e-4 * rng.standard_normal((5000, 2))
    cfg = ProcessingConfig(fs_hz=FS, envelope="rms", rms_window_s=0.025)
    proc = EmgProcessor(cfg)
    env = np.concatenate([proc.process(b).envelope for b in _blocks(x, rng)])
    filt = sps.sosfilt(cfg.filter_sos(), x, axis=0)
    w = cfg.rms_window
    ref = np.sqrt(
        np.stack([np.convolve(filt[:, c] ** 2, np.ones(w) / w)[:5000] for c in range(2)], 1)
    )
    np.testing.assert_allclose(env, ref, rtol=1e-8, atol=1e-15)


def test_lowpass_envelope_matches_offline() -> None:
    rng = np.random.default_rng(2)
    x = 1e-4 * rng.standard_normal((5000, 2))
    cfg = ProcessingConfig(fs_hz=1000.0, band_hz=(20.0, 450.0), envelope="lowpass", lowpass_hz=8.0)
    proc = EmgProcessor(cfg)
    env = np.concatenate([proc.process(b).envelope for b in _blocks(x, rng)])
    filt = sps.sosfilt(cfg.filter_sos(), x, axis=0)
    ref = sps.sosfilt(sps.butter(2, 8.0, fs=1000.0, output="sos"), np.abs(filt), axis=0)
    np.testing.assert_allclose(env, ref, rtol=1e-9, atol=1e-18)


def test_band_pass_removes_out_of_band_and_keeps_in_band() -> None:
    t = np.arange(8000) / FS
    proc = EmgProcessor(ProcessingConfig(fs_hz=FS))
    x = np.column_stack([np.sin(2 * np.pi * 2.0 * t), np.sin(2 * np.pi * 100.0 * t)])
    out = proc.process(x).filtered[4000:]
    assert np.std(out[:, 0]) < 0.01 * np.std(x[:, 0])  # 2 Hz drift (motion artefact band)
    assert np.std(out[:, 1]) == pytest.approx(np.std(x[:, 1]), rel=0.02)  # 100 Hz passes


def test_notch_removes_mains() -> None:
    t = np.arange(8000) / FS
    x = np.column_stack([np.sin(2 * np.pi * 50.0 * t)] * 2)
    with_notch = EmgProcessor(ProcessingConfig(fs_hz=FS, notch_hz=50.0)).process(x).filtered
    without = EmgProcessor(ProcessingConfig(fs_hz=FS)).process(x).filtered
    assert np.std(with_notch[4000:]) < 0.02 * np.std(without[4000:])


def test_reset_restores_zero_state() -> None:
    rng = np.random.default_rng(3)
    x = rng.standard_normal((500, 2))
    proc = EmgProcessor()
    first = proc.process(x).envelope
    proc.process(rng.standard_normal((300, 2)))
    proc.reset()
    np.testing.assert_array_equal(proc.process(x).envelope, first)


def test_bad_inputs() -> None:
    with pytest.raises(
        ConfigError,
        match=r"band-pass edges must satisfy 0 < low < high < fs/2 = 400 Hz; "
        r"got \(20.0, 450.0\) Hz",
    ):
        ProcessingConfig(fs_hz=800.0)
    with pytest.raises(UnknownNameError, match="no envelope 'peak'; envelopes are: lowpass, rms"):
        ProcessingConfig(envelope="peak")
    with pytest.raises(
        ConfigError, match=r"notch frequency must lie in \[40, 70\] Hz; got 100.0 Hz"
    ):
        ProcessingConfig(notch_hz=100.0)
    with pytest.raises(
        ConfigError, match=r"EMG block must have shape \('N', 2\); got shape \(10, 3\)"
    ):
        EmgProcessor().process(np.zeros((10, 3)))
    with pytest.raises(ConfigError, match="EMG block must be finite"):
        EmgProcessor().process(np.full((4, 2), np.nan))
