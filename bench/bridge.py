"""Bench: the 50 Hz loop (camera -> perception -> policy -> trigger -> driver) with the driver
stage going through the CAN client, the virtual bus, CanBridge, the serial driver, a pty and the
simulated firmware, against a baseline loop whose driver stage writes to an in-process plant.

Prints per-stage and end-to-end latency (median, p99), overruns, the ratio to the baseline, and
the ratio of the p99 to the 100-125 ms controller-delay budget of Farrell and Weir 2007 and to
seed 004's 200 ms response-time requirement 3(e). Usage: python bench/bridge.py [--duration S]
"""

from __future__ import annotations

import argparse

import can
import numpy as np

from prosthesis_grasp.hardware.can_bridge import CanBridge, CanHandClient
from prosthesis_grasp.hardware.driver import MiaSerialDriver
from prosthesis_grasp.hardware.realtime import LoopStats, RealtimeLoop, Tick
from prosthesis_grasp.hardware.safety import SafeHand
from prosthesis_grasp.hardware.sim_hand import (
    FirstOrderPlant,
    PlantConfig,
    PlantHand,
    SimulatedMiaFirmware,
)
from prosthesis_grasp.hardware.transport import SerialTransport, open_pty_pair

BUDGET_FARRELL_WEIR_S = (0.100, 0.125)  # Farrell and Weir 2007, IEEE TNSRE 15(1):111-118
BUDGET_SEED_004_S = 0.200  # seed 004, requirement 3(e)


def stages(send):
    """Small real stages: a 64 x 64 depth frame, back-projection to points, a scripted policy,
    a scripted trigger, and ``send`` as the driver."""
    rays = np.random.default_rng(0).normal(size=(64 * 64, 3))

    def camera(tick: Tick):
        return tick, np.full((64, 64), 0.6 - 0.002 * (tick.index % 200))

    def perception(frame):
        tick, depth = frame
        points = rays * depth.reshape(-1, 1)
        return tick, float(np.linalg.norm(points, axis=1).min())

    def policy(obs):
        tick, distance = obs
        phase = (tick.index % 200) / 200.0
        return tick, np.array([1.0, 1.3, -1.2]) * phase * (distance < 1.0)

    def trigger(act):
        tick, target = act
        return target if tick.index % 200 > 20 else np.zeros(3)

    return [
        ("camera", camera),
        ("perception", perception),
        ("policy", policy),
        ("trigger", trigger),
        ("driver", send),
    ]


def report(title: str, stats: LoopStats) -> None:
    print(f"{title}: {stats.cycles} cycles, {stats.overruns} overruns, {stats.skipped} skipped")
    for name, s in stats.stages.items():
        print(f"  {name:<11} median {s.median * 1e3:7.3f} ms   p99 {s.p99 * 1e3:7.3f} ms")
    e = stats.end_to_end
    print(f"  end-to-end  median {e.median * 1e3:7.3f} ms   p99 {e.p99 * 1e3:7.3f} ms")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--duration", type=float, default=60.0, help="seconds per run")
    parser.add_argument("--rate", type=float, default=50.0, help="loop rate, Hz")
    args = parser.parse_args()
    contact = PlantConfig(contact_units=(110, 140, 160))

    # Baseline: the same stages, the driver stage writing straight to an in-process plant.
    plant = PlantHand(FirstOrderPlant(contact))
    plant.set_stream("positions", True)
    safe = SafeHand(plant)

    def send_local(target):
        safe.set_positions_rad(target)
        safe.service()

    base = RealtimeLoop(stages(send_local), rate_hz=args.rate).run(duration_s=args.duration)

    # Full chain: CAN client -> virtual bus -> CanBridge -> serial driver -> pty -> firmware.
    master, path = open_pty_pair()
    firmware = SimulatedMiaFirmware(FirstOrderPlant(contact), master).start()
    driver = MiaSerialDriver(SerialTransport(path))
    bus_bridge = can.Bus(interface="virtual", channel="bench")
    bus_client = can.Bus(interface="virtual", channel="bench")
    bridge = CanBridge(bus_bridge, driver).start()
    client = CanHandClient(bus_client)

    def send_can(target):
        client.service()
        client.set_positions_rad(target)

    try:
        full = RealtimeLoop(stages(send_can), rate_hz=args.rate).run(duration_s=args.duration)
    finally:
        bridge.stop()
        firmware.stop()
        driver.close()
        firmware.close()
        bus_bridge.shutdown()
        bus_client.shutdown()

    report("baseline (in-process plant)", base)
    report("bridge (CAN virtual + pty serial + simulated firmware)", full)
    p99 = full.end_to_end.p99
    print(
        f"ratio bridge / baseline, end-to-end median: "
        f"{full.end_to_end.median / base.end_to_end.median:.2f}, "
        f"p99: {p99 / base.end_to_end.p99:.2f}"
    )
    print(
        f"bridge p99 / Farrell-Weir budget {BUDGET_FARRELL_WEIR_S[0] * 1e3:.0f}-"
        f"{BUDGET_FARRELL_WEIR_S[1] * 1e3:.0f} ms: {p99 / BUDGET_FARRELL_WEIR_S[0]:.3f}-"
        f"{p99 / BUDGET_FARRELL_WEIR_S[1]:.3f}"
    )
    print(f"bridge p99 / seed 004 200 ms: {p99 / BUDGET_SEED_004_S:.3f}")
    print(
        f"target p99 < 20 ms: {'met' if p99 < 0.020 else 'NOT met'}; "
        f"overruns: {full.overruns} (target 0)"
    )
    print(
        f"bridge frames: {bridge.stats.received} received, {bridge.stats.malformed} malformed; "
        f"firmware commands {firmware.commands}, malformed {firmware.malformed}"
    )


if __name__ == "__main__":
    main()
