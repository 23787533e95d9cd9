"""Bench: the bridge session with the shipped policy, its latency against an in-process baseline,
and its parity with the env.

Latency (default): the loop at 50 Hz (camera -> perception -> policy -> trigger -> driver) on
the simulated hand (the grasp env's episode, in a process of its own as a real hand is, unless
``--plant-in-process``), with each cycle's command delivered over the CAN client, the virtual
bus, CanBridge (safety layer), the serial driver, a pty and the simulated firmware, against a
baseline measured in the same session whose driver stage writes the targets straight into the
plant (a call to the hand's process; no CAN, no serial link). The session runs under SCHED_RR
at ``--realtime-priority`` (default 20) when the kernel grants it, else at normal scheduling,
and the run says which. End-to-end latency of a cycle = its release -> the
firmware's log of that cycle's command (the delivery probe dithers the MRL target by one unit
each cycle so every command is found in the log; baseline: release -> the plant call returns).
Prints median and p99 against the 100-125 ms controller-delay budget of Farrell and Weir 2007
and seed 004's 200 ms response-time requirement 3(e), the ratios bridge / baseline, overruns
(with the stage that was slowest in each overrun cycle), release jitter and the issue's target
(p99 < 20 ms, no overrun in 60 s). Baseline runs come before and after the bridge run (half
each), so that a load change on the machine shows as a difference between the two.

Parity (``--parity N``): the shipped policy on N planned episodes (protocol v2's plan over the
seen split, one episode on each of N objects spread evenly over the split: the same objects and
reset seeds) run in the env in-process and through the whole
chain (CAN -> bridge -> serial over a pty -> simulated firmware -> the env's episode) at the
policy's 20 Hz; prints both success rates with Wilson 95 % intervals, the paired table and
whether the bridge's rate lies in the env's interval.

Usage: MUJOCO_GL=egl python bench/bridge.py [--policy shipped] [--duration 60] [--baseline 20]
[--no-gc-control] [--switch-interval S] [--nice N] [--plant-in-process]
[--realtime-priority N]; python bench/bridge.py --parity 40
"""

from __future__ import annotations

import argparse
import dataclasses
import gc
import os
import sys
import time

import numpy as np

from prosthesis_grasp.errors import HardwareError
from prosthesis_grasp.hardware.agents import policy_env_kwargs, resolve_policy_loader
from prosthesis_grasp.hardware.realtime import LatencyStats, LoopStats, RealtimeLoop, enter_realtime
from prosthesis_grasp.hardware.session import BridgeSession, SessionConfig

BUDGET_FARRELL_WEIR_S = (0.100, 0.125)  # Farrell and Weir 2007, IEEE TNSRE 15(1):111-118
BUDGET_SEMI_AUTONOMOUS_S = 0.200  # the project's end-to-end budget from trigger to motor command
TARGET_P99_S = 0.020  # one control period at 50 Hz: a late cycle delays the next command
UNLIMITED = (1e6, 1e6, 1e6)  # motor units/s
#: SCHED_RR priority of the bench's session: above every normal process, below the kernel's
#: threaded interrupt handlers (50).
DEFAULT_RT_PRIORITY = 20
BASELINE = "no CAN or serial: targets straight to the plant"


def _ms(stats: LatencyStats) -> str:
    return f"median {stats.median * 1e3:7.3f} ms   p99 {stats.p99 * 1e3:7.3f} ms"


def report(title: str, stats: LoopStats, total: LatencyStats) -> None:
    """Print one run's per-stage and end-to-end figures."""
    print(
        f"{title}: {stats.cycles} cycles, {stats.overruns} overruns {stats.overrun_stages}, "
        f"{stats.skipped} skipped releases, {stats.gc_collections} slack gc collections"
    )
    for name, s in stats.stages.items():
        print(f"  {name:<22} {_ms(s)}")
    print(f"  {'release jitter':<22} {_ms(stats.jitter)}   max {stats.jitter.max * 1e3:.3f} ms")
    print(f"  {'loop (release->driver)':<22} {_ms(stats.end_to_end)}")
    print(f"  {'end-to-end':<22} {_ms(total)}   max {total.max * 1e3:.3f} ms")


def granted_priority(priority: int) -> int | None:
    """``priority`` if the kernel grants this process SCHED_RR at it (tried and given back at
    once; the session takes it), else ``None`` with the reason printed; ``None`` for 0."""
    if priority == 0:
        return None
    try:
        enter_realtime(priority)()
    except HardwareError as exc:
        print(f"{exc}; this run uses normal scheduling")
        return None
    return priority


def baseline_run(session: BridgeSession, duration: float, gc_control: bool) -> LoopStats:
    """The same stages, the driver stage writing the targets straight into the plant (in its
    process, or in this one with ``--plant-in-process``; the bridge paused meanwhile, and left
    paused)."""
    if not session.bridge.safe.latched:
        session.pause()
    stages = session.stages()
    stages[-1] = ("driver", session.plant.set_position_targets_rad)
    loop = RealtimeLoop(
        stages, rate_hz=session.rate_hz, clock=time.monotonic, gc_control=gc_control
    )
    return loop.run(duration_s=duration)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--duration", type=float, default=60.0, help="bridge run, s")
    parser.add_argument("--baseline", type=float, default=20.0, help="baseline runs, s in all")
    parser.add_argument("--rate", type=float, default=50.0, help="loop rate, Hz")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--policy", default="shipped", help="the policy in the loop (default: the shipped one)"
    )
    parser.add_argument(
        "--parity",
        type=int,
        default=None,
        metavar="N",
        help="instead of the latency run: N planned episodes in the env and through the bridge",
    )
    parser.add_argument(
        "--no-gc-control", action="store_true", help="leave the automatic garbage collector on"
    )
    parser.add_argument(
        "--switch-interval",
        type=float,
        default=None,
        help="the interpreter's thread switch interval during the runs, s (default: the session's)",
    )
    parser.add_argument(
        "--plant-in-process",
        action="store_true",
        help="run the simulated hand (firmware and env episode) as threads of the bridge's "
        "process instead of a process of its own (the comparison)",
    )
    parser.add_argument(
        "--realtime-priority",
        type=int,
        default=DEFAULT_RT_PRIORITY,
        metavar="N",
        help=f"run the session (its threads and the simulated hand's process) under SCHED_RR "
        f"at priority N (default {DEFAULT_RT_PRIORITY}; 0: normal scheduling); refused without "
        f"CAP_SYS_NICE or `ulimit -r` >= N, and the run then says so and goes on at normal "
        f"scheduling",
    )
    parser.add_argument(
        "--nice",
        type=int,
        default=0,
        help="add this to the process's nice value first (negative: higher CPU priority, "
        "needs the privilege; 0: unchanged)",
    )
    args = parser.parse_args()
    if args.parity is not None:
        parity(args.parity, args.seed, args.policy, granted_priority(args.realtime_priority))
        return
    if args.nice:
        try:
            print(f"nice value now {os.nice(args.nice)}")
        except PermissionError as exc:
            print(f"nice {args.nice} refused ({exc}); running at the default priority")
    priority = granted_priority(args.realtime_priority)
    gc_control = not args.no_gc_control
    load = os.getloadavg()
    print(
        f"{os.cpu_count()} cores, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} at "
        f"start; gc control {'on' if gc_control else 'off'}"
    )
    # Slew limits far above the motors' speeds: the bridge forwards each cycle's target at once,
    # so the probe measures the transport, not the safety ramp (which takes 0.27 s to carry the
    # MRL through a full closure at its 840 units/s default and would hold back the probe's
    # value for that long).
    config = SessionConfig(
        env_kwargs=policy_env_kwargs(args.policy),
        rate_hz=args.rate,
        seed=args.seed,
        max_slew_units_per_s=UNLIMITED,
        plant_process=not args.plant_in_process,
        realtime_priority=priority,
    )
    if args.switch_interval is not None:
        config = dataclasses.replace(config, switch_interval_s=args.switch_interval)
    where = "threads of this process" if args.plant_in_process else "a process of its own"
    print(f"policy {args.policy!r} at {args.rate:g} Hz; the simulated hand in {where}")
    sched = "normal scheduling" if priority is None else f"SCHED_RR priority {priority}"
    print(f"scheduling: {sched}")
    with BridgeSession(config, resolve_policy_loader(args.policy)) as session:
        session.begin_episode(seed=args.seed)
        print(f"thread switch interval {sys.getswitchinterval() * 1e3:g} ms")
        baseline_run(session, 1.0, gc_control)  # warm-up: GL contexts, caches
        base_a = baseline_run(session, args.baseline / 2, gc_control)
        if gc_control:
            # The loop's start-up collection takes 0.2-0.3 s on this heap, longer than the
            # bridge's heartbeat timeout: collect and freeze while the bridge is paused, so that
            # the loop's own collection finds little to do once the bridge is live.
            gc.collect()
            gc.freeze()
        session.resume()
        full = session.run(args.duration, probe=True, gc_control=gc_control)
        received = session.delivery_times()
        sent = session.probe_send_times()
        base_b = baseline_run(session, args.baseline / 2, gc_control)
        grasp = (session.in_reach_at, session.grasp_closed_at, session.plant.outcome)
        strain = session.client.state().strain[:, 0]
        bridge, firmware = session.bridge.stats, session.firmware
    load = os.getloadavg()
    found = np.isfinite(received)
    total = LatencyStats.of(received[found] - full.releases[found])
    delivery = LatencyStats.of(received[found] - sent[found])
    base_total = np.concatenate([base_a.end_to_end_samples, base_b.end_to_end_samples])
    base = LatencyStats.of(base_total)

    report(f"baseline A ({args.baseline / 2:g} s, {BASELINE})", base_a, base_a.end_to_end)
    report(
        f"bridge ({args.duration:g} s: CAN virtual + bridge + pty serial + firmware)", full, total
    )
    print(f"  {'delivery (send->log)':<22} {_ms(delivery)}   max {delivery.max * 1e3:.3f} ms")
    print(f"  probes found in the firmware log: {int(found.sum())} of {found.size}")
    late = np.flatnonzero(full.end_to_end_samples > 1.0 / args.rate)
    at = [round(float(full.releases[i] - full.releases[0]), 2) for i in late]
    print(f"  overrun cycles, s from the start of the run: {at}")
    report(f"baseline B ({args.baseline / 2:g} s, {BASELINE})", base_b, base_b.end_to_end)
    print(
        f"ratio bridge / baseline (A+B), end-to-end median {total.median / base.median:.2f}, "
        f"p99 {total.p99 / base.p99:.2f}"
    )
    p99 = total.p99
    low, high = BUDGET_FARRELL_WEIR_S
    print(
        f"bridge p99 / Farrell-Weir budget {low * 1e3:.0f}-{high * 1e3:.0f} ms: "
        f"{p99 / low:.3f}-{p99 / high:.3f}; / seed 004 200 ms: {p99 / BUDGET_SEMI_AUTONOMOUS_S:.3f}"
    )
    print(
        f"target p99 < {TARGET_P99_S * 1e3:.0f} ms: {'met' if p99 < TARGET_P99_S else 'NOT met'}"
        f" ({p99 * 1e3:.2f} ms); overruns in {args.duration:g} s: {full.overruns} (target 0)"
    )
    print(
        f"grasp (episode times of the one episode the runs share): object in reach at "
        f"{grasp[0]} s, closed at {grasp[1]} s, outcome "
        f"{(grasp[2] or {}).get('outcome', 'none yet')}; normal strain at the end "
        f"{strain.tolist()}; bridge frames {bridge.received} received, {bridge.malformed} "
        f"malformed; firmware commands {firmware.commands}, malformed {firmware.malformed}, "
        f"physics time dropped {firmware.dropped_s:.3f} s"
    )
    print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} at the end")


def parity(n_episodes: int, seed: int, policy: str, priority: int | None) -> None:
    """The shipped policy's planned episodes in the env and through the bridge, paired (the
    session under SCHED_RR at ``priority``, or at normal scheduling for ``None``). An episode
    that ends with the bridge latched by a fault (a watchdog trip after a stall of the loop,
    ...) counts as the outcome the env judged and is marked with the fault; the bridge is then
    reset for the next one."""
    import torch

    import prosthesis_grasp
    from prosthesis_grasp.policies.loading import load_policy
    from prosthesis_grasp.training.evaluation import make_plan, run_episodes
    from prosthesis_grasp.training.report import wilson_interval

    torch.set_num_threads(1)
    env_kwargs = policy_env_kwargs(policy)
    env = prosthesis_grasp.make_env("mia_grasp", **env_kwargs)
    objects = env.unwrapped.object_names
    # One episode per object, N of them evenly over the object list (every category).
    full = make_plan(objects, seed, episodes_per_object=1)
    picks = np.unique(np.linspace(0, len(full) - 1, min(n_episodes, len(full))).round())
    plan = [full[int(i)] for i in picks]
    split = env_kwargs.get("split", "seen")
    print(f"parity: {len(plan)} planned episodes of the {split!r} split, policy {policy!r}")
    start = time.perf_counter()
    records = run_episodes(env, load_policy(), plan, description="env")
    env.close()
    env_s = time.perf_counter() - start
    config = SessionConfig(env_kwargs=env_kwargs, emg="none", seed=seed, realtime_priority=priority)
    print(f"scheduling: {'normal' if priority is None else f'SCHED_RR priority {priority}'}")
    bridge = []
    faulted = 0
    start = time.perf_counter()
    with BridgeSession(config, resolve_policy_loader(policy)) as session:
        for p, record in zip(plan, records, strict=True):
            run = session.run_episode(p.object, p.reset_seed)
            bridge.append(run)
            s = run.stats
            fault = ""
            if session.bridge.safe.latched:
                faulted += 1
                fault = f"; bridge latched: {session.bridge.safe.fault_reason}"
                session.resume()
            print(
                f"  {p.object:<14} seed {p.reset_seed:>10}: env {record.outcome:<8} bridge "
                f"{run.outcome:<8} ({s.cycles} cycles, {s.overruns} overruns{fault})"
            )
        faults = session.bridge.safe.faults
    bridge_s = time.perf_counter() - start
    env_ok = np.array([r.is_success for r in records])
    bridge_ok = np.array([r.is_success for r in bridge])
    n = len(plan)
    lo, hi = wilson_interval(int(env_ok.sum()), n)
    blo, bhi = wilson_interval(int(bridge_ok.sum()), n)
    rate = bridge_ok.mean()
    print(
        f"env    {env_ok.sum()}/{n} = {100 * env_ok.mean():.1f} % ({100 * lo:.1f}-{100 * hi:.1f})"
        f" in {env_s:.0f} s"
    )
    print(
        f"bridge {bridge_ok.sum()}/{n} = {100 * rate:.1f} % ({100 * blo:.1f}-{100 * bhi:.1f})"
        f" in {bridge_s:.0f} s; faults {faults!r}; episodes that ended latched {faulted}"
    )
    both, only_env = int(np.sum(env_ok & bridge_ok)), int(np.sum(env_ok & ~bridge_ok))
    only_bridge, neither = int(np.sum(~env_ok & bridge_ok)), int(np.sum(~env_ok & ~bridge_ok))
    print(f"paired: both {both}, env only {only_env}, bridge only {only_bridge}, neither {neither}")
    inside = lo <= rate <= hi
    print(f"bridge rate inside the env's 95 % interval: {'yes' if inside else 'NO'}")


if __name__ == "__main__":
    main()
