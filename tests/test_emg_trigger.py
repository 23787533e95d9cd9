"""Tests of the EMG trigger end to end: detection latency, rest, invariants, determinism."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from prosthesis_grasp.emg import (
    Command,
    DetectorConfig,
    DoubleThresholdDetector,
    EmgTrigger,
    EpisodeEvent,
    SignalConfig,
    SimulatedSource,
    TriggerConfig,
    TriggerState,
    UserConfig,
    detector_statistic,
    tkeo,
)
from prosthesis_grasp.emg.demo import run_episode
from prosthesis_grasp.errors import ConfigError

CONFIG = TriggerConfig()


def _trigger(mode: str = "confirm", seed: int = 0, **signal: float) -> EmgTrigger:
    source = SimulatedSource(SignalConfig(**signal), UserConfig(autonomy=mode))
    config = TriggerConfig(mode=mode)
    trigger = EmgTrigger(config, source.calibrate(config, np.random.default_rng(seed)), source)
    trigger.reset(np.random.default_rng(seed + 1))
    return trigger


def test_tkeo_definition() -> None:
    x = np.array([1.0, 2.0, 3.0, 5.0])
    np.testing.assert_array_equal(tkeo(x), [0.0, 4.0 - 3.0, 9.0 - 10.0, 0.0])
    # A sinusoid A sin(w n) has psi = A^2 sin^2(w) exactly (Kaiser 1990).
    n = np.arange(200)
    psi = tkeo(2.0 * np.sin(0.3 * n))
    np.testing.assert_allclose(psi[1:-1], 4.0 * np.sin(0.3) ** 2, rtol=1e-12)
    # Bonato's statistic without conditioning: the sum of two consecutive squares.
    y = np.array([[1.0], [2.0], [-3.0]])
    np.testing.assert_array_equal(detector_statistic(y, "none")[:, 0], [1.0, 5.0, 13.0])


def test_detector_block_by_block_equals_one_shot() -> None:
    rng = np.random.default_rng(5)
    x = rng.standard_normal((4000, 2)) * np.where(np.arange(4000) % 1500 < 400, 5.0, 1.0)[:, None]
    det = DoubleThresholdDetector(DetectorConfig(conditioning="tkeo"), [4.0, 4.0])
    whole = det.process(x)
    det.reset()
    cuts = np.concatenate([[0], np.sort(rng.integers(1, 4000, 30)), [4000]])
    parts = [det.process(x[a:b]) for a, b in itertools.pairwise(cuts)]
    np.testing.assert_array_equal(np.concatenate([p.active for p in parts]), whole.active)
    np.testing.assert_array_equal(np.concatenate([p.count for p in parts]), whole.count)
    np.testing.assert_allclose(whole.statistic, detector_statistic(x, "tkeo"))


def _onset_latencies(snr_db: float, n: int = 30) -> tuple[np.ndarray, np.ndarray]:
    from prosthesis_grasp.emg.signal import noise_rms_for_snr

    noise = noise_rms_for_snr(snr_db, 0.3, 0.5e-3)
    trig = _trigger(noise_rms_v=noise)
    onset_lat, command_lat = [], []
    for k in range(n):
        trig.reset(np.random.default_rng(100 + k))
        onset = 1.0 + 0.01 * k
        trig.source.user.schedule(Command.FLEX, onset, level=0.3, duration_s=0.4)
        tr = trig.advance_traced(1.6)
        hit = np.flatnonzero(tr.detector_active[:, 0])
        assert hit.size and tr.time_s[hit[0]] >= onset  # no detection before the onset
        onset_lat.append(tr.time_s[hit[0]] - onset)
        assert [c for _, c in tr.commands] == [Command.FLEX]
        command_lat.append(tr.commands[0][0] - onset)
    return np.array(onset_lat), np.array(command_lat)


def test_onset_latency_on_clean_synthetic_onsets_within_30_ms() -> None:
    onset, command = _onset_latencies(20.0)
    assert np.median(onset) < 0.030 and np.max(onset) < 0.030
    # Commands add the minimum duration (40 ms) and stay under Farrell and Weir's ~100 ms.
    assert np.all(command >= 0.040) and np.median(command) < 0.100


def test_no_trigger_in_ten_minutes_of_rest() -> None:
    trig = _trigger(seed=7)
    for _ in range(60):
        trig.advance(10.0)
    assert trig.time_s == pytest.approx(600.0)
    assert trig.commands == [] and trig.events == [] and trig.state is TriggerState.IDLE


@pytest.mark.parametrize("mode", ["confirm", "autonomous"])
def test_scripted_episode_goes_through_every_phase(mode: str) -> None:
    trigger, trace = run_episode(mode, seed=3)
    causes = [e.cause for e in trigger.events]
    first = "confirm" if mode == "confirm" else "grasp_closed"
    assert causes[:2] == ["initiate", first]
    assert causes[-2:] == ["release", "released"]
    summary = trigger.summary()
    assert 0.05 < summary["initiate_latency_s"] < 1.5
    assert (summary["confirm_latency_s"] is None) is (mode == "autonomous")
    # Closing is never allowed before the initiation in the per-sample trace.
    allowed = np.isin(trace.state, [TriggerState.CLOSING, TriggerState.HOLDING])
    t_init = trigger.events[0].time_s
    assert not np.any(allowed & (trace.time_s < t_init))


def test_user_cancel_is_reported() -> None:
    source = SimulatedSource(SignalConfig(), UserConfig(cancel_probability=1.0))
    trig = EmgTrigger(CONFIG, source.calibrate(CONFIG, np.random.default_rng(0)), source)
    trig.reset(4)
    trig.notify(EpisodeEvent.APPROACH_STARTED)
    trig.advance(3.0)
    assert [e.cause for e in trig.events][:2] == ["initiate", "cancel"]
    assert trig.cancelled and trig.summary()["cancel_s"] is not None


def test_same_seed_is_bit_identical_and_block_size_does_not_matter() -> None:
    def run(step: float) -> tuple:
        trig = _trigger(seed=11)
        trig.notify(EpisodeEvent.APPROACH_STARTED)
        trace = [trig.advance_traced(step) for _ in range(round(2.0 / step))]
        raw = np.concatenate([t.raw for t in trace])
        return raw, trig.events

    raw_a, ev_a = run(0.02)
    raw_b, ev_b = run(0.02)
    raw_c, ev_c = run(0.5)
    np.testing.assert_array_equal(raw_a, raw_b)
    assert ev_a == ev_b and ev_a
    np.testing.assert_allclose(raw_a, raw_c, rtol=1e-12, atol=1e-18)
    assert ev_a == ev_c


@settings(max_examples=15, deadline=None)
@given(
    seed=st.integers(0, 2**31),
    plan=st.lists(
        st.tuples(
            st.sampled_from([Command.FLEX, Command.EXTEND]),
            st.floats(0.0, 2.8),
            st.floats(0.05, 1.0),
            st.floats(0.05, 1.0),
        ),
        max_size=8,
    ),
)
def test_never_closes_without_initiation_on_random_signals(seed: int, plan: list) -> None:
    """Random flexions and extensions (no co-contraction scheduled): the hand never closes."""
    trig = _trigger("autonomous", seed=seed % 1000, motion_artefact_rate_hz=1.0)
    for command, onset, duration, level in plan:
        trig.source.user.schedule(command, onset, level=level, duration_s=duration)
    for _ in range(15):
        trig.advance(0.2)
        initiated = any(e.cause == "initiate" for e in trig.events)
        assert initiated or not trig.closing_allowed
    for e in trig.events:
        if e.target in (TriggerState.CLOSING, TriggerState.HOLDING):
            assert any(p.cause == "initiate" and p.time_s <= e.time_s for p in trig.events)


def test_bad_inputs() -> None:
    trig = _trigger()
    with pytest.raises(
        ConfigError, match=r"needs a numpy Generator or an integer seed in reset\(rng\); got None"
    ):
        trig.reset()
    bare = EmgTrigger(CONFIG, trig.calibration)
    with pytest.raises(ConfigError, match=r"advance\(\) needs a signal source"):
        bare.advance(0.1)
    with pytest.raises(
        ConfigError, match="processing, detector and command sampling rates must be equal"
    ):
        TriggerConfig(detector=DetectorConfig(fs_hz=1000.0))
    with pytest.raises(
        ConfigError, match=r"source sampling rate must equal the trigger's 1000 Hz; got 2000\.0 Hz"
    ):
        EmgTrigger(TriggerConfig.for_rate(1000.0), trig.calibration, SimulatedSource())
