"""Tests of the safety layer over the simulated plant, with an injected clock."""

from __future__ import annotations

import logging
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from prosthesis_grasp.errors import ConfigError, HardwareError, UnknownNameError
from prosthesis_grasp.hardware.presets import open_pose_units, preset_targets
from prosthesis_grasp.hardware.safety import Fault, SafeHand, SafetyConfig
from prosthesis_grasp.hardware.sim_hand import FirstOrderPlant, PlantConfig, PlantHand
from prosthesis_grasp.hardware.transmission import UNITS_PER_S_PER_SPEED


class FakeClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def make(config: SafetyConfig | None = None, plant_config: PlantConfig | None = None):
    clock = FakeClock()
    plant = FirstOrderPlant(plant_config)
    hand = PlantHand(plant, clock=clock)
    hand.set_stream("positions", True)
    safe = SafeHand(hand, config or SafetyConfig(), clock=clock)
    safe.service()
    return clock, plant, safe


def run(clock, safe, seconds, dt=0.01, each=None):
    for _ in range(round(seconds / dt)):
        clock.t += dt
        if each is not None:
            each()
        safe.service()


def test_watchdog_fires_within_its_period_and_holds():
    clock, plant, safe = make(SafetyConfig(watchdog_timeout_s=0.2))
    safe.set_positions([0, 255, 0])
    run(clock, safe, 0.19)
    assert safe.faults == Fault.NONE
    run(clock, safe, 0.02)  # t = 0.21 s > 0.2 s: tripped at the first service past the period
    assert safe.faults & Fault.WATCHDOG and safe.stats.watchdog_trips == 1
    tripped_at = plant.positions()[1]
    run(clock, safe, 0.1)  # speed 0: coasts to a stop within ~ v * tau = 840 * 0.02 units
    held = plant.positions()[1]
    assert held - tripped_at < 20.0
    run(clock, safe, 0.5)
    assert plant.positions()[1] == pytest.approx(held, abs=0.5)  # held, not closing to 255
    assert held < 200
    safe.set_positions([0, 255, 0])  # refused while latched
    assert safe.stats.rejected == 3
    safe.reset()
    safe.set_positions([0, 255, 0])
    run(clock, safe, 0.15, each=lambda: safe.set_positions([0, 255, 0]))
    assert safe.faults == Fault.NONE


def test_watchdog_open_action_opens_the_hand():
    clock, plant, safe = make(SafetyConfig(watchdog_timeout_s=0.1, safe_state="open"))
    run(clock, safe, 0.6, each=lambda: safe.set_positions([200, 200, -200]))
    assert plant.positions()[1] > 150
    run(clock, safe, 1.0)
    assert safe.faults & Fault.WATCHDOG
    np.testing.assert_allclose(plant.positions(), open_pose_units(), atol=2.0)


def test_preset_grasp_disarms_the_watchdog_but_not_the_heartbeat():
    clock, plant, safe = make(SafetyConfig(watchdog_timeout_s=0.2, heartbeat_timeout_s=0.3))
    safe.heartbeat()
    safe.set_positions([0, 50, 0])  # a streamed target arms the watchdog
    run(clock, safe, 0.1)
    safe.grasp("cylindrical", "close")
    # 0.6 s without a command: the thumb's full closure (0.5 s) completes, no watchdog trip.
    run(clock, safe, 0.6, each=safe.heartbeat)
    assert safe.faults == Fault.NONE and safe.stats.watchdog_trips == 0
    np.testing.assert_allclose(plant.positions(), preset_targets("cylindrical", "close"), atol=1.0)
    safe.set_positions([0, 50, 0])  # streaming again re-arms it
    run(clock, safe, 0.21, each=safe.heartbeat)
    assert safe.faults & Fault.WATCHDOG and safe.stats.watchdog_trips == 1
    safe.reset()
    safe.grasp("pinch", "close")
    run(clock, safe, 0.31)  # no heartbeat: lost, even with the watchdog disarmed
    assert safe.faults & Fault.HEARTBEAT_LOST and safe.stats.heartbeat_trips == 1


def test_heartbeat_loss_is_detected():
    clock, _plant, safe = make(SafetyConfig(watchdog_timeout_s=10.0, heartbeat_timeout_s=0.3))
    safe.heartbeat()
    run(clock, safe, 0.25, each=lambda: safe.set_positions([0, 100, 0]))
    assert safe.faults == Fault.NONE
    run(clock, safe, 0.1, each=lambda: safe.set_positions([0, 100, 0]))
    assert safe.faults & Fault.HEARTBEAT_LOST and safe.stats.heartbeat_trips == 1


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(*[st.integers(-100000, 100000)] * 3), min_size=1, max_size=30))
def test_limits_and_slew_hold_under_hostile_commands(targets):
    limits = ((10.0, 200.0), (0.0, 150.0), (-100.0, 120.0))
    slew = (300.0, 400.0, 500.0)
    clock, plant, safe = make(SafetyConfig(position_limits_units=limits, max_slew_units_per_s=slew))
    sent = [plant.positions()]
    for target in targets:
        safe.set_positions(np.clip(target, -255, 255))
        clock.t += 0.01
        safe.service()
        ramp = safe.ramp_targets()
        sent.append(np.where(np.isfinite(ramp), ramp, sent[-1]))
        assert np.all(ramp[np.isfinite(ramp)] >= np.array(limits)[np.isfinite(ramp), 0])
        assert np.all(ramp[np.isfinite(ramp)] <= np.array(limits)[np.isfinite(ramp), 1])
    steps = np.abs(np.diff(np.array(sent), axis=0))
    # Slew: at most slew * dt per 10 ms service, plus one unit of rounding.
    assert np.all(steps[1:] <= np.array(slew) * 0.01 + 1.0)


def test_speed_commands_are_clamped_and_zeroed_at_the_limit():
    config = SafetyConfig(
        max_speed_units=30, position_limits_units=((0, 255), (0, 150), (-255, 255))
    )
    clock, plant, safe = make(config)
    safe.set_motor_speed("mrl", 90)
    assert safe.stats.clamped == 1 and safe.faults & Fault.CLAMPED
    peak = 0.0
    for _ in range(100):
        clock.t += 0.01
        safe.set_motor_speed("mrl", 90)
        safe.service()
        peak = max(peak, abs(plant.speeds()[1]))
    assert peak <= 30.0 + 1e-9
    # Zeroed at the 150-unit limit; coasting after the zero command is v * tau ~ 6 units.
    assert 150.0 <= plant.positions()[1] <= 160.0


def test_stop_and_cancel_win_over_motion():
    clock, plant, safe = make()
    safe.set_positions([100, 200, -150])
    run(clock, safe, 0.1)
    safe.stop()
    safe.set_positions([255, 255, -255])
    run(clock, safe, 0.3)
    stopped = plant.positions()
    run(clock, safe, 0.3)
    np.testing.assert_allclose(plant.positions(), stopped, atol=1.0)
    assert safe.stats.rejected == 3 and safe.faults & Fault.STOPPED
    safe.cancel()  # cancel while stopped still opens
    run(clock, safe, 1.0)
    np.testing.assert_allclose(plant.positions(), open_pose_units(), atol=2.0)
    assert safe.faults & Fault.CANCELLED


def test_safety_config_errors():
    with pytest.raises(UnknownNameError, match="no safe state 'drop'; safe states are: hold, open"):
        SafetyConfig(safe_state="drop")
    with pytest.raises(
        ConfigError, match=r"watchdog_timeout_s must be finite and positive; got 0\.0"
    ):
        SafetyConfig(watchdog_timeout_s=0.0)
    with pytest.raises(ConfigError, match="position_limits_units must be ordered"):
        SafetyConfig(position_limits_units=((0, 300), (0, 255), (-255, 255)))


def test_plant_closure_times_follow_the_transmissions_and_object_loads_fingers():
    plant = FirstOrderPlant()
    plant.set_position_targets([255, 255, 255])
    times = np.full(3, np.nan)
    for k in range(1, 101):
        plant.step(0.01)
        done = np.isnan(times) & (plant.positions() >= 250)
        times[done] = k * 0.01
    expected = 250 / (UNITS_PER_S_PER_SPEED * 90)  # speed-limited: 0.48, 0.30, 0.37 s
    np.testing.assert_allclose(times, expected, atol=0.05)
    grasp = FirstOrderPlant(PlantConfig(contact_units=(120, 150, None)))
    grasp.set_position_targets([255, 255, -255])
    grasp.step(1.0)
    np.testing.assert_allclose(grasp.positions(), [120, 150, -255])
    assert grasp.forces()[0] == pytest.approx(70.0) and grasp.forces()[2] == 0.0
    assert grasp.strain_gauges()[0, 0] > 0 and grasp.currents()[0] > grasp.currents()[2]


def test_plant_is_deterministic():
    a, b = FirstOrderPlant(), FirstOrderPlant()
    for p in (a, b):
        p.set_position_targets([100, 200, -180])
        p.step(0.137)
        p.set_velocity_target("mrl", -40)
        p.step(0.05)
    assert a.positions().tobytes() == b.positions().tobytes()


class UnpluggableHand(PlantHand):
    """A plant hand whose link fails once unplugged, as a serial port that disappears: every
    command raises the transport's error, and ``link_error`` says why from the first failure
    on (as the serial driver's)."""

    ERROR = "write to '/dev/ttyUSB0' failed: [Errno 5] Input/output error"

    def __init__(self, plant, *, clock) -> None:
        super().__init__(plant, clock=clock)
        self.unplugged = False
        self.failed = False

    @property
    def link_error(self):
        return self.ERROR if self.failed else None

    def _write(self) -> None:
        if self.unplugged:
            self.failed = True
            raise HardwareError(self.ERROR)

    def set_motor_position(self, motor, position):
        self._write()
        super().set_motor_position(motor, position)

    def set_motor_speed(self, motor, speed):
        self._write()
        super().set_motor_speed(motor, speed)


def test_a_failed_hand_link_latches_serial_error_and_a_reset_does_not_clear_it(caplog):
    clock = FakeClock()
    plant = FirstOrderPlant()
    hand = UnpluggableHand(plant, clock=clock)
    safe = SafeHand(hand, SafetyConfig(max_slew_units_per_s=(100, 100, 100)), clock=clock)
    run(clock, safe, 0.2, each=lambda: safe.set_positions([0, 200, 0]))
    assert 10 < plant.positions()[1] < 40 and safe.faults == Fault.NONE
    hand.unplugged = True
    with caplog.at_level(logging.ERROR, logger="prosthesis_grasp.hardware.safety"):
        run(clock, safe, 0.1, each=lambda: safe.set_positions([0, 200, 0]))
    assert safe.faults & Fault.SERIAL_ERROR and safe.latched
    assert re.fullmatch(
        r"sending mrl position \d+ to the hand failed: " + re.escape(UnpluggableHand.ERROR),
        safe.fault_reason,
    )
    assert (
        f"SERIAL_ERROR fault: {safe.fault_reason}; safe state 'hold' not sent: the hand's link "
        f"is down ({UnpluggableHand.ERROR}), nothing reaches the hand, which keeps its last "
        f"command" in caplog.text
    )
    assert safe.stats.serial_trips == 1 and safe.stats.unsent == 1
    assert safe.stats.rejected > 0  # the commands that kept coming were refused
    safe.reset()
    run(clock, safe, 0.02)
    assert safe.faults & Fault.SERIAL_ERROR  # the link is still down: latched again
    assert safe.fault_reason == f"the hand's link failed: {UnpluggableHand.ERROR}"
    assert safe.reasons[Fault.SERIAL_ERROR].startswith("sending mrl position")
    hand.unplugged = hand.failed = False  # plugged back in: a reset clears the latch
    safe.reset()
    run(clock, safe, 0.02)
    assert safe.faults == Fault.NONE and safe.faults_seen & Fault.SERIAL_ERROR


def test_after_a_reset_the_heartbeat_rearms_with_the_next_heartbeat_or_command():
    clock, _plant, safe = make(SafetyConfig(watchdog_timeout_s=10.0, heartbeat_timeout_s=0.3))
    safe.heartbeat()
    run(clock, safe, 0.1, each=safe.heartbeat)
    safe.stop()
    safe.reset()
    run(clock, safe, 1.0)  # the controller pauses after its reset: nothing moves, nothing trips
    assert safe.faults == Fault.NONE and safe.stats.heartbeat_trips == 0
    safe.set_positions([0, 80, 0])  # its first command re-arms the heartbeat supervision ...
    run(clock, safe, 0.25)
    assert safe.faults == Fault.NONE
    run(clock, safe, 0.1)  # ... and 0.35 s without a heartbeat since then trips it
    assert safe.faults & Fault.HEARTBEAT_LOST and safe.stats.heartbeat_trips == 1
