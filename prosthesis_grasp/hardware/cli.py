"""The ``prosthesis-grasp bridge`` command: the hardware-in-the-loop loop over CAN and serial.

Exit codes: 0 for a run that completed, 1 for a run that failed (the bridge faulted or the loop
overran too often; the reason goes to stderr), 2 for a bad argument or an unavailable device
(the CLI's error exit), 130 for Ctrl-C (the shell's convention for SIGINT: 128 + 2), after the
hand has been stopped.
"""

from __future__ import annotations

import argparse
import sys

#: Default hand-over distance, m (as prosthesis_grasp.hardware.session.HANDOVER_START_M, kept
#: here so that registering the command imports nothing heavy).
HANDOVER_START_M = (0.0, 0.25, 0.0)
#: Exit code of a run that completed but failed.
EXIT_RUN_FAILED = 1
#: Exit code after Ctrl-C: 128 + SIGINT (2), as shells report a command ended by SIGINT.
EXIT_INTERRUPTED = 130

__all__ = ["EXIT_INTERRUPTED", "EXIT_RUN_FAILED", "register"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``bridge`` command."""
    p = subparsers.add_parser(
        "bridge",
        help="run camera -> perception -> policy -> trigger -> driver over CAN and the Mia bridge",
    )
    p.add_argument("--can", default="virtual", help="python-can interface (default virtual)")
    p.add_argument(
        "--channel",
        default=None,
        help="CAN channel (default: a fresh one on virtual, python-can's default otherwise)",
    )
    p.add_argument("--hand", choices=("sim",), default="sim", help="the simulated MuJoCo hand")
    p.add_argument("--duration", type=float, default=10.0, help="run time, s (default 10)")
    p.add_argument(
        "--rate",
        type=float,
        default=50.0,
        help="loop rate, Hz (default 50; 10-210 Hz with the default timeouts)",
    )
    p.add_argument("--mode", choices=("autonomous", "confirm"), default="autonomous")
    p.add_argument("--object", default="cylinder_03", help="catalog object in the grasp")
    p.add_argument("--placement", choices=("held", "table"), default="held")
    p.add_argument(
        "--handover",
        type=float,
        default=HANDOVER_START_M[1],
        help="held: the object is handed over from this far out along the palm normal, m "
        f"(default {HANDOVER_START_M[1]:g}; 0: in the grasp from the start)",
    )
    p.add_argument(
        "--policy",
        default=None,
        help="scripted (default), rule_based, close_at_goal, shipped (the trained policy, "
        "once shipped) or a loader 'module:function' (loader(session) -> policy)",
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--watchdog", type=float, default=0.2, help="command watchdog of the bridge, s (0.2)"
    )
    p.add_argument(
        "--heartbeat-timeout",
        type=float,
        default=0.3,
        help="controller heartbeat timeout of the bridge, s (0.3)",
    )
    p.add_argument(
        "--max-overruns",
        type=float,
        default=0.05,
        help="fraction of cycles that may overrun before the run fails (default 0.05)",
    )
    p.set_defaults(handler=_bridge)


def _bridge(args: argparse.Namespace) -> int:
    from prosthesis_grasp.hardware.mujoco_plant import MujocoPlantConfig
    from prosthesis_grasp.hardware.session import (
        DEFAULT_POLICY,
        BridgeSession,
        SessionConfig,
        resolve_policy_loader,
    )

    config = SessionConfig(
        plant=MujocoPlantConfig(
            object_name=args.object,
            placement=args.placement,
            handover_start_m=(0.0, args.handover, 0.0) if args.placement == "held" else (0, 0, 0),
        ),
        can_interface=args.can,
        can_channel=args.channel,
        rate_hz=args.rate,
        mode=args.mode,
        seed=args.seed,
        watchdog_timeout_s=args.watchdog,
        heartbeat_timeout_s=args.heartbeat_timeout,
        max_overrun_fraction=args.max_overruns,
    )
    loader = resolve_policy_loader(args.policy or DEFAULT_POLICY)
    try:
        with BridgeSession(config, loader) as session:
            stats = session.run(args.duration)
            strain = session.client.state().strain[:, 0]
            faults = session.client.faults
            events = session.trigger.events
            bridge = session.bridge.stats
            firmware = (session.firmware.commands, session.firmware.malformed)
            reach, grasp = session.in_reach_at, session.grasp_closed_at
            failure = None if stats.interrupted else session.failure(stats)
            stopped = session.hand_stopped
    except KeyboardInterrupt:
        # Ctrl-C while the session was being built or closed; the loop itself reports below.
        print(
            "prosthesis-grasp: bridge: interrupted while the session was starting or closing",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    print(
        f"{stats.cycles} cycles at {args.rate:g} Hz, {stats.overruns} overruns, "
        f"{stats.skipped} skipped releases"
    )
    for name, s in stats.stages.items():
        print(f"  {name:<11} median {s.median * 1e3:7.3f} ms   p99 {s.p99 * 1e3:7.3f} ms")
    e = stats.end_to_end
    print(f"  end-to-end  median {e.median * 1e3:7.3f} ms   p99 {e.p99 * 1e3:7.3f} ms")
    for ev in events:
        print(
            f"  trigger {ev.time_s:7.3f} s  {ev.source.name.lower()} -> {ev.target.name.lower()}"
            f" ({ev.cause})"
        )
    print(
        f"  object in reach at {reach} s, grasp closed at {grasp} s; normal strain "
        f"(thumb, mrl, index) {strain.tolist()}; faults {faults!r}"
    )
    print(
        f"  bridge frames {bridge.received} received, {bridge.malformed} malformed; firmware "
        f"commands {firmware[0]}, malformed {firmware[1]}"
    )
    if stats.interrupted:
        print(
            f"prosthesis-grasp: bridge: interrupted after {stats.cycles} cycles "
            f"({stats.elapsed_s:.2f} s of {args.duration:g} s); "
            + ("the hand was stopped" if stopped else "the stop was not confirmed"),
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    if failure is not None:
        print(f"prosthesis-grasp: bridge: the run failed: {failure}", file=sys.stderr)
        return EXIT_RUN_FAILED
    return 0
