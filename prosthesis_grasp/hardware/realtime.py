"""A fixed-rate loop of plain callable stages (camera -> perception -> policy -> trigger ->
driver) with per-stage latency statistics and overrun counts.

Cycle ``k`` is released at ``t0 + k / rate_hz`` (absolute deadlines, no drift). The first stage
receives a :class:`Tick`; each later stage receives the previous stage's output. A cycle that
ends after its deadline (the next release) is an overrun; releases already missed are skipped
and counted, so the loop never runs a burst of late cycles.

Garbage collection: with ``gc_control`` the loop collects and freezes the heap it starts with
(``gc.freeze``: the long-lived objects of the set-up leave the collector's scans), disables the
automatic collector while it runs and collects the young generation in each cycle's slack
instead, when at least ``gc_slack_s`` remain before the next release; a pause of the automatic
collector can otherwise land inside a stage at any time.

Real-time scheduling: :func:`enter_realtime` puts the calling thread under Linux's round-robin
real-time policy (``SCHED_RR``); every thread and process it starts afterwards inherits it. On
a loaded machine the loop's threads otherwise wait in the kernel's run queue behind other
processes' work (measured on 2 cores under a test run: 20-90 ms in the slowest cycles), which no
arrangement inside the process removes.
"""

from __future__ import annotations

import gc
import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_positive
from prosthesis_grasp.errors import ConfigError, HardwareError

__all__ = [
    "RT_PRIORITY_RANGE",
    "LatencyStats",
    "LoopStats",
    "RealtimeLoop",
    "Tick",
    "check_rt_priority",
    "enter_realtime",
]

#: Default loop rate, Hz (DexPoint and the grasp environment control at 20-50 Hz).
DEFAULT_RATE_HZ = 50.0
#: Real-time priorities ``SCHED_RR`` accepts on Linux (higher runs first; the kernel's threaded
#: interrupt handlers run at 50).
RT_PRIORITY_RANGE = (1, 99)


def check_rt_priority(name: str, priority: object) -> int:
    """``priority`` if it is an integer within :data:`RT_PRIORITY_RANGE`.

    Raises:
        ConfigError: anything else (the message names ``name``).
    """
    low, high = RT_PRIORITY_RANGE
    if isinstance(priority, bool) or not isinstance(priority, int) or not low <= priority <= high:
        raise ConfigError(f"{name} must be an integer in [{low}, {high}]; got {priority!r}")
    return priority


def enter_realtime(priority: int) -> Callable[[], None]:
    """Run the calling thread under ``SCHED_RR`` at ``priority``; the threads and processes it
    starts from now on inherit the policy (the kernel's real-time throttling still leaves 5 %
    of each core to the rest). Returns a function that restores the thread's previous policy.

    Raises:
        ConfigError: ``priority`` outside :data:`RT_PRIORITY_RANGE`, or a platform without
            ``os.sched_setscheduler`` (Linux has it).
        HardwareError: the kernel refused (no ``CAP_SYS_NICE`` and an ``RLIMIT_RTPRIO`` below
            ``priority``); the message says how to grant it.
    """
    check_rt_priority("real-time priority", priority)
    if not hasattr(os, "sched_setscheduler"):
        raise ConfigError("real-time scheduling (SCHED_RR) needs Linux; this platform has none")
    previous_policy = os.sched_getscheduler(0)
    previous_param = os.sched_getparam(0)
    try:
        os.sched_setscheduler(0, os.SCHED_RR, os.sched_param(priority))
    except PermissionError as exc:
        raise HardwareError(
            f"real-time priority {priority} (SCHED_RR) refused: {exc}; it needs CAP_SYS_NICE "
            f"(root, or `setcap cap_sys_nice+ep` on the interpreter) or a real-time priority "
            f"limit of at least {priority} (`ulimit -r`; rtprio in /etc/security/limits.conf)"
        ) from exc

    def restore() -> None:
        os.sched_setscheduler(0, previous_policy, previous_param)

    return restore


@dataclass(frozen=True)
class Tick:
    """What the first stage receives: the cycle index and its release time (clock, s)."""

    index: int
    release_time: float


@dataclass(frozen=True)
class LatencyStats:
    """Latency summary, s: median, 99th percentile, maximum, over ``count`` samples."""

    median: float
    p99: float
    max: float
    count: int

    @classmethod
    def of(cls, samples: Sequence[float]) -> LatencyStats:
        """Summarise samples (s); NaN statistics for no samples."""
        if len(samples) == 0:
            return cls(float("nan"), float("nan"), float("nan"), 0)
        a = np.asarray(samples, float)
        return cls(float(np.median(a)), float(np.percentile(a, 99)), float(a.max()), a.size)


@dataclass(frozen=True)
class LoopStats:
    """Result of a run: cycles run, overruns, skipped releases, per-stage latency, the cycle's
    end-to-end latency (release to last stage done, s) and release jitter (s).

    Attributes:
        releases: each cycle's release time (clock, s), in order.
        end_to_end_samples: each cycle's end-to-end latency, s.
        overrun_stages: for the overrun cycles, how often each stage was the slowest one.
        gc_collections: young-generation collections the loop ran in its slack (gc_control).
        interrupted: the run ended on ``KeyboardInterrupt`` (``stop_on_interrupt``).
        elapsed_s: clock time from the start of the run to its end, s.
    """

    cycles: int
    overruns: int
    skipped: int
    stages: dict[str, LatencyStats]
    end_to_end: LatencyStats
    jitter: LatencyStats
    releases: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    end_to_end_samples: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    overrun_stages: dict[str, int] = field(default_factory=dict)
    gc_collections: int = 0
    interrupted: bool = False
    elapsed_s: float = 0.0


class RealtimeLoop:
    """Run named stages at a fixed rate.

    Args:
        stages: ``(name, callable)`` pairs, run in order each cycle.
        rate_hz: cycles per second (50 Hz by default).
        clock: monotonic time source, s (injectable).
        sleep: sleep function, s (injectable; a fake clock's sleep advances it).
        gc_control: freeze the set-up heap, turn the automatic garbage collector off during a
            run and collect the young generation in the slack (module docstring).
        gc_slack_s: least time left before the next release for a slack collection, s.
    """

    def __init__(
        self,
        stages: Sequence[tuple[str, Callable[[Any], Any]]],
        *,
        rate_hz: float = DEFAULT_RATE_HZ,
        clock: Callable[[], float] = time.perf_counter,
        sleep: Callable[[float], None] = time.sleep,
        gc_control: bool = False,
        gc_slack_s: float = 0.005,
    ) -> None:
        if len(stages) == 0:
            raise ConfigError("a loop needs at least one stage; got none")
        names = [name for name, _ in stages]
        if len(set(names)) != len(names):
            raise ConfigError(f"stage names must be unique; got {names}")
        for name, stage in stages:
            if not callable(stage):
                raise ConfigError(f"stage {name!r} must be callable; got {stage!r}")
        self.stages = list(stages)
        self.rate_hz = check_positive("rate_hz", rate_hz, unit="Hz")
        self.period = 1.0 / self.rate_hz
        self._clock = clock
        self._sleep = sleep
        self.gc_control = gc_control
        self.gc_slack_s = check_positive("gc_slack_s", gc_slack_s, unit="s", allow_zero=True)
        self.last_output: Any = None

    def run(
        self,
        n_cycles: int | None = None,
        *,
        duration_s: float | None = None,
        until: Callable[[], bool] | None = None,
        stop_on_interrupt: bool = False,
    ) -> LoopStats:
        """Run until ``n_cycles`` cycles, ``duration_s`` seconds, or ``until()`` is true (checked
        after each cycle), whichever comes first; return the statistics.

        With ``stop_on_interrupt`` a ``KeyboardInterrupt`` (Ctrl-C) ends the run instead of
        propagating: the statistics of the cycles so far come back with ``interrupted`` set, so
        that the caller can stop the hand and report. Without it the interrupt propagates.

        Raises:
            ConfigError: no stopping condition, or a negative count or duration.
        """
        if n_cycles is None and duration_s is None and until is None:
            raise ConfigError("run needs n_cycles, duration_s or until; got none of them")
        if n_cycles is not None and n_cycles < 0:
            raise ConfigError(f"n_cycles must be >= 0; got {n_cycles}")
        if duration_s is not None:
            check_positive("duration_s", duration_s, unit="s", allow_zero=True)
        if not self.gc_control:
            return self._run(n_cycles, duration_s, until, stop_on_interrupt)
        was_enabled = gc.isenabled()
        gc.collect()
        gc.freeze()
        gc.disable()
        try:
            return self._run(n_cycles, duration_s, until, stop_on_interrupt)
        finally:
            gc.unfreeze()
            if was_enabled:
                gc.enable()

    def _run(
        self,
        n_cycles: int | None,
        duration_s: float | None,
        until: Callable[[], bool] | None,
        stop_on_interrupt: bool,
    ) -> LoopStats:
        per_stage: dict[str, list[float]] = {name: [] for name, _ in self.stages}
        e2e: list[float] = []
        jitter: list[float] = []
        releases: list[float] = []
        slowest: dict[str, int] = {}
        overruns = skipped = cycles = collections = 0
        interrupted = False
        t0 = self._clock()
        try:
            k = 0
            while n_cycles is None or cycles < n_cycles:
                release = t0 + k * self.period
                # k * period, not release - t0: exact at the end even for a large clock offset.
                if duration_s is not None and k * self.period >= duration_s - 1e-12:
                    break
                now = self._clock()
                if now < release:
                    self._sleep(release - now)
                start = self._clock()
                jitter.append(max(0.0, start - release))
                value: Any = Tick(k, release)
                releases.append(release)
                before = start
                worst, worst_name = -1.0, ""
                for name, stage in self.stages:
                    value = stage(value)
                    after = self._clock()
                    per_stage[name].append(after - before)
                    if after - before > worst:
                        worst, worst_name = after - before, name
                    before = after
                self.last_output = value
                e2e.append(before - release)
                cycles += 1
                deadline = release + self.period
                if self.gc_control and deadline - before >= self.gc_slack_s:
                    gc.collect(0)
                    collections += 1
                if before > deadline:
                    overruns += 1
                    slowest[worst_name] = slowest.get(worst_name, 0) + 1
                    next_k = math.floor((before - t0) / self.period) + 1
                    skipped += next_k - (k + 1)
                    k = next_k
                else:
                    k += 1
                if until is not None and until():
                    break
        except KeyboardInterrupt:
            if not stop_on_interrupt:
                raise
            interrupted = True
        return LoopStats(
            cycles=cycles,
            overruns=overruns,
            skipped=skipped,
            stages={name: LatencyStats.of(v) for name, v in per_stage.items()},
            end_to_end=LatencyStats.of(e2e),
            jitter=LatencyStats.of(jitter),
            releases=np.asarray(releases, float),
            end_to_end_samples=np.asarray(e2e, float),
            overrun_stages=slowest,
            gc_collections=collections,
            interrupted=interrupted,
            elapsed_s=self._clock() - t0,
        )
