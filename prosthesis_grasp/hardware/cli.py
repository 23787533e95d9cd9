"""The ``prosthesis-grasp bridge`` command: the hardware-in-the-loop loop over CAN and serial."""

from __future__ import annotations

import argparse

#: Default hand-over distance, m (as prosthesis_grasp.hardware.session.HANDOVER_START_M, kept
#: here so that registering the command imports nothing heavy).
HANDOVER_START_M = (0.0, 0.25, 0.0)

__all__ = ["register"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``bridge`` command."""
    p = subparsers.add_parser(
        "bridge",
        help="run camera -> perception -> policy -> trigger -> driver over CAN and the Mia bridge",
    )
    p.add_argument("--can", default="virtual", help="python-can interface (default virtual)")
    p.add_argument("--channel", default=None, help="CAN channel (default: a fresh virtual one)")
    p.add_argument("--hand", choices=("sim",), default="sim", help="the simulated MuJoCo hand")
    p.add_argument("--duration", type=float, default=10.0, help="run time, s (default 10)")
    p.add_argument("--rate", type=float, default=50.0, help="loop rate, Hz (default 50)")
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
    p.set_defaults(handler=_bridge)


def _bridge(args: argparse.Namespace) -> int:
    from prosthesis_grasp.hardware.mujoco_plant import MujocoPlantConfig
    from prosthesis_grasp.hardware.session import (
        DEFAULT_POLICY,
        BridgeSession,
        SessionConfig,
        load_policy,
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
    )
    loader = load_policy(args.policy or DEFAULT_POLICY)
    with BridgeSession(config, loader) as session:
        stats = session.run(args.duration)
        strain = session.client.state().strain[:, 0]
        faults = session.client.faults
        events = session.trigger.events
        bridge = session.bridge.stats
        firmware = (session.firmware.commands, session.firmware.malformed)
        reach, grasp = session.in_reach_at, session.grasp_closed_at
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
    return 0
