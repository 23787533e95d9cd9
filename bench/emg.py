"""Benchmark of the EMG trigger: onset latency, false triggers at rest, processing cost.

Run: ``.venv/bin/python bench/emg.py`` (about 15 s on one core). Prints, per SNR (dB of a
30 % MVC contraction over the baseline noise) and detector conditioning: the median and p95
onset latency of the detector and of the decoded command on clean synthetic flexions, and
false detector onsets and false commands per minute over 10 minutes of rest. Then the
processing cost per 1 ms of signal as a fraction of real time for several block sizes, with
the ratio to a baseline measured in the same process (scipy ``sosfilt`` of the band-pass alone
on the same blocks).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy import signal as sps

from prosthesis_grasp.emg import (
    Command,
    DetectorConfig,
    EmgTrigger,
    SignalConfig,
    SimulatedSource,
    TriggerConfig,
    noise_rms_for_snr,
)

LEVEL = 0.3  # contraction level (fraction of MVC) at which the SNR is defined
MVC_RMS = 0.5e-3  # V, SignalConfig default for the flexor


def make_trigger(snr: float, conditioning: str, seed: int) -> EmgTrigger:
    signal = SignalConfig(noise_rms_v=noise_rms_for_snr(snr, LEVEL, MVC_RMS))
    config = TriggerConfig(detector=DetectorConfig(conditioning=conditioning))
    source = SimulatedSource(signal)
    trigger = EmgTrigger(config, source.calibrate(config, np.random.default_rng(seed)), source)
    trigger.reset(np.random.default_rng(seed + 1))
    return trigger


def latencies(trigger: EmgTrigger, trials: int) -> tuple[np.ndarray, np.ndarray, int]:
    onset_lat, cmd_lat, misses = [], [], 0
    for k in range(trials):
        trigger.reset(np.random.default_rng(1000 + k))
        onset = 1.0 + 0.37 * (k % 7) / 7.0
        trigger.source.user.schedule(Command.FLEX, onset, level=LEVEL, duration_s=0.4)
        tr = trigger.advance_traced(1.8)
        hit = np.flatnonzero(tr.detector_active[:, 0] & (tr.time_s >= onset - 0.2))
        flex = [t for t, c in tr.commands if c is Command.FLEX]
        if hit.size == 0 or not flex:
            misses += 1
            continue
        onset_lat.append(tr.time_s[hit[0]] - onset)
        cmd_lat.append(flex[0] - onset)
    return np.array(onset_lat), np.array(cmd_lat), misses


def rest(trigger: EmgTrigger, minutes: float) -> tuple[float, float]:
    onsets = 0
    for _ in range(int(minutes * 6)):
        tr = trigger.advance_traced(10.0)
        onsets += int(np.sum(np.diff(tr.detector_active.astype(np.int8), axis=0) == 1))
    return onsets / minutes, len(trigger.commands) / minutes


def cost(block_ms: float, seconds: float = 20.0) -> tuple[float, float]:
    """Processing time per 1 ms of signal (fraction of real time) and baseline ratio."""
    trigger = make_trigger(20.0, "none", 0)
    fs = trigger.config.fs_hz
    n = max(round(block_ms * 1e-3 * fs), 1)
    data = trigger.source.read(int(seconds * fs))
    blocks = [data[i : i + n] for i in range(0, data.shape[0] - n + 1, n)]
    trigger.reset(np.random.default_rng(0))
    t0 = time.perf_counter()
    for b in blocks:
        trigger.process(b)
    elapsed = time.perf_counter() - t0
    sos = trigger.config.processing.filter_sos()
    zi = np.zeros((sos.shape[0], 2, 2))
    t0 = time.perf_counter()
    for b in blocks:
        _, zi = sps.sosfilt(sos, b, axis=0, zi=zi)
    base = time.perf_counter() - t0
    signal_s = len(blocks) * n / fs
    return elapsed / signal_s, elapsed / base


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=100, help="onsets per SNR")
    parser.add_argument("--minutes", type=float, default=10.0, help="rest per SNR")
    args = parser.parse_args()
    print(
        f"onset latency over {args.trials} flexions at {LEVEL:.0%} MVC; rest {args.minutes:g} min"
    )
    print(
        f"{'cond':>5} {'SNR dB':>6} | {'onset med':>9} {'p95':>6} | {'cmd med':>7} {'p95':>6} | "
        f"{'miss':>4} | {'det onsets/min':>14} {'false cmd/min':>13}"
    )
    for conditioning in ("tkeo", "none"):
        for snr in (6.0, 10.0, 14.0, 20.0, 26.0):
            trig = make_trigger(snr, conditioning, 1)
            on, cmd, miss = latencies(trig, args.trials)
            trig.reset(np.random.default_rng(7))
            det_rate, false_rate = rest(trig, args.minutes)
            med = lambda a, q=50: 1e3 * np.percentile(a, q) if a.size else float("nan")  # noqa: E731
            print(
                f"{conditioning:>5} {snr:6.0f} | {med(on):7.1f}ms {med(on, 95):4.1f}ms | "
                f"{med(cmd):5.1f}ms {med(cmd, 95):4.1f}ms | {miss:4d} | {det_rate:14.3f} "
                f"{false_rate:13.3f}"
            )
    print("\nprocessing cost (full trigger, 2 channels at 2 kHz), fraction of real time")
    print(f"{'block':>8} | {'cost per 1 ms':>13} | {'x sosfilt baseline':>18}")
    for block_ms in (1.0, 10.0, 20.0, 100.0, 1000.0):
        frac, ratio = cost(block_ms)
        print(f"{block_ms:6.0f}ms | {100 * frac:12.3f}% | {ratio:18.1f}")


if __name__ == "__main__":
    main()
