"""Tests of the synthetic EMG model, the virtual user and calibration."""

from __future__ import annotations

import numpy as np
import pytest

from prosthesis_grasp.emg import (
    Command,
    EpisodeEvent,
    ProcessingConfig,
    SignalConfig,
    SyntheticEmg,
    UserConfig,
    VirtualUser,
    calibrate,
    noise_rms_for_snr,
    snr_db,
    synthetic_calibration,
)
from prosthesis_grasp.emg.detection import DetectorConfig
from prosthesis_grasp.errors import ConfigError


def test_amplitudes_follow_activation_and_calibration() -> None:
    cfg = SignalConfig(crosstalk=0.0, amplitude_cv=0.0)
    synth = SyntheticEmg(cfg)
    synth.reset(np.random.default_rng(0))
    rest = synth.generate(np.zeros((20000, 2)))
    act = synth.generate(np.full((20000, 2), 0.5))
    assert np.std(rest, axis=0) == pytest.approx([cfg.noise_rms_v] * 2, rel=0.03)
    expected = np.sqrt((0.5 * np.asarray(cfg.mvc_rms_v)) ** 2 + cfg.noise_rms_v**2)
    np.testing.assert_allclose(np.std(act, axis=0), expected, rtol=0.05)


def test_spectrum_is_band_limited() -> None:
    cfg = SignalConfig(noise_rms_v=1e-9, crosstalk=0.0)
    synth = SyntheticEmg(cfg)
    synth.reset(np.random.default_rng(1))
    x = synth.generate(np.ones((40000, 2)))[:, 0]
    power = np.abs(np.fft.rfft(x)) ** 2
    f = np.fft.rfftfreq(x.size, 1 / cfg.fs_hz)
    in_band = power[(f > 30) & (f < 200)].mean()
    assert power[f < 3].mean() < 0.01 * in_band and power[f > 800].mean() < 0.01 * in_band


def test_crosstalk_mains_artefacts_liftoff() -> None:
    cfg = SignalConfig(
        crosstalk=0.1, mains_rms_v=50e-6, motion_artefact_rate_hz=2.0, liftoff_rate_hz=0.5
    )
    synth = SyntheticEmg(cfg)
    synth.reset(np.random.default_rng(2))
    act = np.zeros((40000, 2))
    act[:, 0] = 0.5
    x = synth.generate(act)
    assert np.max(np.abs(x)) <= cfg.saturation_v
    assert np.mean(np.abs(x[:, 0]) >= cfg.saturation_v) > 0  # lift-off saturates
    spec = np.abs(np.fft.rfft(x[:, 1])) ** 2
    f = np.fft.rfftfreq(x.shape[0], 1 / cfg.fs_hz)
    assert spec[np.argmin(np.abs(f - 50.0))] > 100 * np.median(spec)


def test_generation_is_block_size_invariant_and_seeded() -> None:
    act = np.random.default_rng(3).random((3000, 2))
    cfg = SignalConfig(motion_artefact_rate_hz=3.0, liftoff_rate_hz=1.0, mains_rms_v=1e-5)
    a, b = SyntheticEmg(cfg), SyntheticEmg(cfg)
    a.reset(np.random.default_rng(9))
    b.reset(np.random.default_rng(9))
    whole = a.generate(act)
    parts = np.concatenate([b.generate(act[i : i + 700]) for i in range(0, 3000, 700)])
    np.testing.assert_allclose(parts, whole, rtol=1e-12, atol=1e-18)
    c = SyntheticEmg(cfg)
    c.reset(np.random.default_rng(10))
    assert not np.allclose(c.generate(act), whole)


def test_snr_helpers_are_inverse() -> None:
    noise = noise_rms_for_snr(20.0, 0.3, 0.5e-3)
    assert noise == pytest.approx(15e-6)
    assert snr_db(0.3, 0.5e-3, noise) == pytest.approx(20.0)


def test_virtual_user_reacts_to_events() -> None:
    user = VirtualUser(UserConfig(autonomy="confirm"), 2000.0)
    user.reset(np.random.default_rng(4))
    co = user.notify(EpisodeEvent.APPROACH_STARTED, 1.0)
    assert [c.channel for c in co] == [0, 1] and all(c.command is Command.COCONTRACT for c in co)
    assert all(1.05 < c.onset_s < 3.0 for c in co)
    assert [c.command for c in user.notify(EpisodeEvent.NEAR_GOAL, 4.0)] == [Command.FLEX]
    assert user.notify(EpisodeEvent.GRASP_CLOSED, 5.0) == []
    assert [c.channel for c in user.notify(EpisodeEvent.LIFT_DONE, 6.0)] == [1]
    auto = VirtualUser(UserConfig(autonomy="autonomous"))
    assert auto.notify(EpisodeEvent.NEAR_GOAL, 1.0) == []
    # Reaction times vary: 200 draws have a spread and a median near the configured one.
    rts = []
    for k in range(200):
        auto.reset(np.random.default_rng(k))
        rts.append(auto.notify(EpisodeEvent.LIFT_DONE, 0.0)[0].onset_s)
    assert np.median(rts) == pytest.approx(0.3, rel=0.1) and np.std(rts) > 0.03


def test_activation_shape() -> None:
    user = VirtualUser(UserConfig(rise_s=0.02, fall_s=0.04), 1000.0)
    user.schedule(Command.FLEX, 0.1, level=0.4, duration_s=0.2)
    a = user.activation(0, 500)
    assert np.all(a[:100] == 0.0) and np.all(a[:, 1] == 0.0)
    np.testing.assert_allclose(a[120:300, 0], 0.4)
    assert a[110, 0] == pytest.approx(0.4 * np.sin(0.25 * np.pi) ** 2)
    assert np.all(a[340:, 0] == 0.0)
    np.testing.assert_array_equal(user.activation(150, 10), a[150:160])


def test_calibration_normalises_mvc_to_one() -> None:
    cfg = SignalConfig()
    rest, mvc = synthetic_calibration(cfg, np.random.default_rng(5))
    cal = calibrate(rest, mvc, ProcessingConfig(), DetectorConfig())
    np.testing.assert_allclose(cal.normalise(cal.mvc_envelope), [1.0, 1.0])
    # MVC envelope is about the MVC RMS after the 20-450 Hz band-pass (assumed spectrum).
    np.testing.assert_allclose(cal.mvc_envelope, cfg.mvc_rms_v, rtol=0.2)
    assert all(0.5 * cfg.noise_rms_v < r < cfg.noise_rms_v for r in cal.rest_envelope)


def test_bad_inputs() -> None:
    with pytest.raises(
        ConfigError,
        match=r"muscle activation must lie in \[0, 1\] of MVC; got values in \[0, 1.5\]",
    ):
        SyntheticEmg().generate(np.array([[0.0, 1.5]]))
    with pytest.raises(
        ConfigError, match=r"sampling rate must lie in \[1000, 10000\] Hz; got 500.0 Hz"
    ):
        SignalConfig(fs_hz=500.0)
    with pytest.raises(ConfigError, match=r"MVC RMS must be a pair \(flexor, extensor\) in V"):
        SignalConfig(mvc_rms_v=(1e-3,))
    with pytest.raises(ConfigError, match="cannot schedule a REST contraction"):
        VirtualUser().schedule(Command.REST, 1.0)
    rest = np.zeros((100, 2))
    with pytest.raises(
        ConfigError,
        match=r"rest recording must have at least 1400 samples \(0.7 s at 2000 Hz\); got 100",
    ):
        calibrate(rest, rest, ProcessingConfig(), DetectorConfig())
