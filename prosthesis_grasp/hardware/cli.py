"""The ``prosthesis-grasp bridge`` command: the policy and the EMG trigger against a hand, over CAN
and the Mia bridge.

``prosthesis-grasp bridge --hand sim|serial:PORT --camera sim|realsense|replay:DIR ...`` runs the
loop; ``prosthesis-grasp bridge check --hand serial:PORT --can IF`` pings the hand and opens the
CAN interface before anything moves. Exit codes: :mod:`prosthesis_grasp.hardware.faults` (0 a
run that completed, 1 a run that failed, 2 a bad argument or an unavailable device, 3-8 a
fault of the bridge, each its own, 130 Ctrl-C after the hand reached its safe state).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

__all__ = ["register"]

#: Exit code after Ctrl-C: 128 + SIGINT (2), as shells report a command ended by SIGINT.
EXIT_INTERRUPTED = 130
#: Exit code of a run that completed but failed.
EXIT_RUN_FAILED = 1


def _add_link_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--hand",
        default="sim",
        help="sim (the simulated Mia running the grasp env's episodes, default) or serial:PORT "
        "(a real Mia on a serial port or USB adapter, e.g. serial:/dev/ttyUSB0)",
    )
    p.add_argument("--can", default="virtual", help="python-can interface (default virtual)")
    p.add_argument(
        "--channel",
        default=None,
        help="CAN channel (default: a fresh one on virtual, python-can's default otherwise)",
    )


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``bridge`` command (and its ``check``)."""
    p = subparsers.add_parser(
        "bridge",
        help="run camera -> perception -> policy -> trigger -> driver over CAN and the Mia bridge",
        description="Run the policy and the EMG trigger against a hand over CAN and the Mia "
        "bridge; `bridge check` tests the hand and the CAN interface first.",
    )
    _add_link_options(p)
    p.add_argument(
        "--camera",
        default="sim",
        help="sim (the simulated wrist camera; needs --hand sim), realsense (an Intel "
        "RealSense, the 'realsense' extra) or replay:DIR (recorded depth frames)",
    )
    p.add_argument(
        "--episodes",
        type=int,
        default=None,
        help="simulated hand: run this many whole episodes (the env judges each) instead of "
        "--duration seconds",
    )
    p.add_argument(
        "--duration", type=float, default=10.0, help="run time, s (default 10; real hands)"
    )
    p.add_argument(
        "--rate",
        type=float,
        default=None,
        help="loop rate, Hz (default: the policy's control rate, 20 Hz for the env's default; "
        "10-210 Hz with the default timeouts)",
    )
    p.add_argument(
        "--emg",
        choices=("simulated", "none"),
        default="simulated",
        help="the simulated user's EMG gates the grasp (default) or none (engaged throughout)",
    )
    p.add_argument("--mode", choices=("autonomous", "confirm"), default="autonomous")
    p.add_argument(
        "--object",
        default=None,
        help="simulated hand: the catalog object of every episode (default: the env's split)",
    )
    p.add_argument(
        "--policy",
        default=None,
        help="scripted (default), rule_based, close_at_goal, shipped (the trained policy) or a "
        "loader 'module:function' (loader(context) -> policy)",
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the first episode and the draws")
    p.add_argument(
        "--record",
        type=Path,
        default=None,
        metavar="DIR",
        help="record every cycle's depth frame in this new folder (replay it with --camera "
        "replay:DIR)",
    )
    p.add_argument(
        "--safe-state",
        choices=("hold", "open"),
        default="hold",
        help="what the bridge does on a fault: hold every motor (default) or open the hand",
    )
    p.add_argument(
        "--watchdog", type=float, default=0.2, help="command watchdog of the bridge, s (0.2)"
    )
    p.add_argument(
        "--heartbeat-timeout",
        type=float,
        default=None,
        help="controller heartbeat timeout of the bridge, s (default: three of mia_can.dbc's "
        "100 ms heartbeat periods)",
    )
    p.add_argument(
        "--realtime-priority",
        type=int,
        default=None,
        metavar="N",
        help="run the loop, the bridge and the simulated hand under real-time scheduling "
        "(SCHED_RR) at priority N (1-99; needs CAP_SYS_NICE or `ulimit -r` >= N), so that other "
        "processes do not delay the loop (default: normal scheduling)",
    )
    p.add_argument(
        "--max-overruns",
        type=float,
        default=0.05,
        help="fraction of cycles that may overrun before the run fails (default 0.05)",
    )
    p.set_defaults(handler=_bridge)
    sub = p.add_subparsers(dest="bridge_command", metavar="{check}")
    check = sub.add_parser(
        "check",
        help="ping the hand, read its status and positions, open the CAN interface; move nothing",
    )
    _add_link_options(check)
    check.set_defaults(handler=_check)


def _bridge(args: argparse.Namespace) -> int:
    from prosthesis_grasp.errors import ConfigError
    from prosthesis_grasp.hardware.agents import (
        DEFAULT_POLICY,
        policy_env_kwargs,
        resolve_policy_loader,
    )
    from prosthesis_grasp.hardware.session import BridgeSession, SessionConfig

    policy = args.policy or DEFAULT_POLICY
    loader = resolve_policy_loader(policy)
    if args.episodes is not None and args.episodes < 1:
        raise ConfigError(f"--episodes must be >= 1; got {args.episodes}")
    env_kwargs = policy_env_kwargs(policy)
    if args.object is not None:
        env_kwargs["objects"] = [args.object]
    timeouts = {"watchdog_timeout_s": args.watchdog}
    if args.heartbeat_timeout is not None:
        timeouts["heartbeat_timeout_s"] = args.heartbeat_timeout
    config = SessionConfig(
        hand=args.hand,
        camera=args.camera,
        env_kwargs=env_kwargs,
        can_interface=args.can,
        can_channel=args.channel,
        rate_hz=args.rate,
        emg=args.emg,
        mode=args.mode,
        seed=args.seed,
        safe_state=args.safe_state,
        record=args.record,
        max_overrun_fraction=args.max_overruns,
        realtime_priority=args.realtime_priority,
        **timeouts,
    )
    if args.episodes is not None and config.hand != "sim":
        raise ConfigError(
            f"--episodes needs --hand sim (a real hand's runs last --duration seconds); got "
            f"--hand {config.hand}"
        )
    try:
        with BridgeSession(config, loader) as session:
            if args.episodes is not None:
                return _episodes(session, args)
            stats = session.run(args.duration)
            _report_run(session, stats)
            return _exit(session, stats)
    except KeyboardInterrupt:
        # Ctrl-C while the session was being built or closed; the loop itself reports below.
        print(
            "prosthesis-grasp: bridge: interrupted while the session was starting or closing",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED


def _episodes(session: Any, args: argparse.Namespace) -> int:
    successes = 0
    for k in range(args.episodes):
        run = session.run_episode(args.object, args.seed + k)
        s = run.stats
        print(
            f"episode {k + 1}/{args.episodes}  {run.object:<14} seed {run.seed}: {run.outcome} "
            f"({s.cycles} cycles, {s.overruns} overruns, loop p99 "
            f"{s.end_to_end.p99 * 1e3:.2f} ms)"
        )
        successes += run.is_success
        code = _exit(session, s)
        if code:
            return code
    n = args.episodes
    print(f"{successes} of {n} episodes succeeded ({100.0 * successes / n:.1f} %)")
    return 0


def _report_run(session: Any, stats: Any) -> None:
    print(
        f"{stats.cycles} cycles at {session.rate_hz:g} Hz, {stats.overruns} overruns, "
        f"{stats.skipped} skipped releases"
    )
    for name, s in stats.stages.items():
        print(f"  {name:<11} median {s.median * 1e3:7.3f} ms   p99 {s.p99 * 1e3:7.3f} ms")
    e = stats.end_to_end
    print(
        f"  loop        median {e.median * 1e3:7.3f} ms   p99 {e.p99 * 1e3:7.3f} ms "
        "(release -> driver)"
    )
    if session.trigger is not None:
        for ev in session.trigger.events:
            print(
                f"  trigger {ev.time_s:7.3f} s  {ev.source.name.lower()} -> "
                f"{ev.target.name.lower()} ({ev.cause})"
            )
    strain = session.client.state().strain[:, 0]
    print(
        f"  object in reach at {session.in_reach_at} s, grasp closed at "
        f"{session.grasp_closed_at} s; normal strain (thumb, mrl, index) {strain.tolist()}; "
        f"faults {session.client.faults!r}"
    )
    bridge = session.bridge.stats
    line = f"  bridge frames {bridge.received} received, {bridge.malformed} malformed"
    if session.firmware is not None:
        fw = session.firmware
        line += f"; firmware commands {fw.commands}, malformed {fw.malformed}"
    print(line)
    if session.plant is not None and session.plant.outcome is not None:
        print(f"  episode outcome: {session.plant.outcome.get('outcome')}")


def _exit(session: Any, stats: Any) -> int:
    """Print the run's fault lines (most severe first) to stderr; return its exit code."""
    report = session.fault_report(stats)
    for line in report.lines():
        print(f"prosthesis-grasp: bridge: {line}", file=sys.stderr)
    return int(report.exit_code)


def _check(args: argparse.Namespace) -> int:
    """``bridge check``: the hand on its serial port (``--hand serial:PORT``; ``sim`` checks the
    simulated firmware over a pty) and the CAN interface; nothing moves."""
    from prosthesis_grasp.hardware.check import check_can, check_hand
    from prosthesis_grasp.hardware.faults import FaultClass
    from prosthesis_grasp.hardware.session import parse_hand

    target = parse_hand(args.hand)
    if target.kind == "sim":
        hand = _check_simulated_hand(check_hand)
    else:
        hand = check_hand(str(target.port))
    can = check_can(args.can, args.channel)
    for line in hand.lines() + can.lines():
        print(line)
    if not hand.ok:
        print(
            "prosthesis-grasp: bridge check: the hand did not answer as it should", file=sys.stderr
        )
        return int(FaultClass.HAND_LOST)
    if not can.ok:
        print("prosthesis-grasp: bridge check: the CAN interface is not usable", file=sys.stderr)
        return int(FaultClass.BUS_ERROR)
    print("ok: the hand answers and the CAN interface is open; nothing was moved")
    return 0


def _check_simulated_hand(check_hand: Any) -> Any:
    """``check_hand`` against the simulated firmware (a first-order plant) over a pty."""
    from prosthesis_grasp.hardware.sim_hand import FirstOrderPlant, SimulatedMiaFirmware
    from prosthesis_grasp.hardware.transport import open_pty_pair

    master, path = open_pty_pair()
    firmware = SimulatedMiaFirmware(FirstOrderPlant(), master).start()
    try:
        return check_hand(path)
    finally:
        firmware.close()
