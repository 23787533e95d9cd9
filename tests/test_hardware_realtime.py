"""Tests of the fixed-rate loop with an injected clock (deterministic) and with real time."""

from __future__ import annotations

import pytest

from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hardware.realtime import LatencyStats, RealtimeLoop, Tick


class SimClock:
    """A clock whose sleep advances it; stages advance it by their 'cost'."""

    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t

    def sleep(self, dt: float) -> None:
        self.t += dt


def test_fixed_rate_releases_stage_order_and_latencies():
    clock = SimClock()
    seen: list[tuple[str, object]] = []

    def cost(name: str, seconds: float):
        def stage(value):
            seen.append((name, value))
            clock.t += seconds
            return name

        return stage

    loop = RealtimeLoop(
        [("camera", cost("camera", 0.004)), ("policy", cost("policy", 0.002))],
        rate_hz=50.0,
        clock=clock,
        sleep=clock.sleep,
    )
    stats = loop.run(n_cycles=10)
    ticks = [v for name, v in seen if name == "camera"]
    assert [t.index for t in ticks] == list(range(10))
    assert [t.release_time for t in ticks] == pytest.approx([0.02 * k for k in range(10)])
    assert [v for name, v in seen if name == "policy"] == ["camera"] * 10
    assert stats.cycles == 10 and stats.overruns == 0 and stats.skipped == 0
    assert stats.stages["camera"].median == pytest.approx(0.004)
    assert stats.end_to_end.p99 == pytest.approx(0.006)
    assert loop.last_output == "policy"


def test_overruns_are_counted_and_missed_releases_skipped():
    clock = SimClock()

    runs: list[int] = []

    def slow_every_third(tick: Tick) -> None:
        runs.append(tick.index)
        clock.t += 0.05 if len(runs) % 3 == 0 else 0.001

    loop = RealtimeLoop([("stage", slow_every_third)], rate_hz=50.0, clock=clock, sleep=clock.sleep)
    stats = loop.run(duration_s=1.0)
    # Each slow cycle (50 ms at a 20 ms period) overruns and skips two releases.
    assert stats.overruns > 0 and stats.skipped == 2 * stats.overruns
    assert stats.overruns == stats.cycles // 3
    # Released or skipped: every slot of the 1 s run (the last overrun may skip past its end).
    assert 50 <= stats.cycles + stats.skipped <= 52
    assert runs[3] - runs[2] == 3  # after a slow cycle the next release is two slots later


def test_real_clock_loop_keeps_its_rate():
    loop = RealtimeLoop([("noop", lambda tick: tick.index)], rate_hz=100.0)
    stats = loop.run(duration_s=0.3)
    assert 20 <= stats.cycles <= 30  # 30 releases in 0.3 s, skipped ones excluded
    assert 30 <= stats.cycles + stats.skipped <= 32


def test_until_stops_the_loop_and_stats_of_nothing():
    clock = SimClock()
    count = []
    loop = RealtimeLoop([("s", count.append)], clock=clock, sleep=clock.sleep)
    assert loop.run(until=lambda: len(count) >= 3).cycles == 3
    assert LatencyStats.of([]).count == 0


def test_loop_errors():
    with pytest.raises(ConfigError, match="a loop needs at least one stage; got none"):
        RealtimeLoop([])
    with pytest.raises(ConfigError, match=r"stage names must be unique; got \['a', 'a'\]"):
        RealtimeLoop([("a", print), ("a", print)])
    with pytest.raises(ConfigError, match="stage 'a' must be callable; got 3"):
        RealtimeLoop([("a", 3)])
    with pytest.raises(ConfigError, match="run needs n_cycles, duration_s or until"):
        RealtimeLoop([("a", print)]).run()
    with pytest.raises(ConfigError, match=r"rate_hz must be finite and positive; got -1\.0 Hz"):
        RealtimeLoop([("a", print)], rate_hz=-1)
