"""Tests of the fixed-rate loop with an injected clock (deterministic) and with real time."""

from __future__ import annotations

import gc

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


def test_overruns_name_the_slowest_stage_and_samples_line_up():
    clock = SimClock()
    calls = []

    def camera(tick: Tick) -> Tick:
        calls.append(tick.index)
        clock.t += 0.03 if len(calls) == 4 else 0.001  # the 4th frame is slow
        return tick

    def policy(tick: Tick) -> None:
        clock.t += 0.002

    loop = RealtimeLoop(
        [("camera", camera), ("policy", policy)], rate_hz=50.0, clock=clock, sleep=clock.sleep
    )
    stats = loop.run(n_cycles=6)
    assert stats.overruns == 1 and stats.overrun_stages == {"camera": 1}
    assert stats.releases.shape == stats.end_to_end_samples.shape == (6,)
    assert stats.end_to_end_samples[3] == pytest.approx(0.032)
    assert stats.releases[4] == pytest.approx(0.02 * 5)  # one release skipped after it


def test_gc_control_collects_in_the_slack_only_and_restores_the_collector():
    clock = SimClock()
    gc.enable()
    seen_enabled = []

    def stage(tick: Tick) -> None:
        seen_enabled.append(gc.isenabled())
        clock.t += 0.018 if tick.index % 2 else 0.001  # odd cycles leave 2 ms of slack

    loop = RealtimeLoop(
        [("s", stage)], rate_hz=50.0, clock=clock, sleep=clock.sleep, gc_control=True
    )
    stats = loop.run(n_cycles=10)
    assert not any(seen_enabled)  # the automatic collector was off inside the loop
    assert stats.gc_collections == 5  # only the even cycles had >= 5 ms of slack
    assert gc.isenabled() and gc.get_freeze_count() == 0  # restored afterwards
    with pytest.raises(
        ConfigError, match=r"gc_slack_s must be finite and non-negative; got -1\.0 s"
    ):
        RealtimeLoop([("s", stage)], gc_slack_s=-1.0)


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
