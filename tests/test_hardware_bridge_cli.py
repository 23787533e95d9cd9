"""Tests of the ``bridge`` command's refusals and exits: unknown CAN interfaces and channels, loop
rates the hand cannot follow, runs that fault or overrun, and Ctrl-C."""

from __future__ import annotations

import re
import time
from typing import Any

import pytest

from prosthesis_grasp.cli import main
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hardware.cli import EXIT_INTERRUPTED, EXIT_RUN_FAILED
from prosthesis_grasp.hardware.safety import Fault
from prosthesis_grasp.hardware.serial_protocol import SpeedCommand
from prosthesis_grasp.hardware.session import (
    MAX_RATE_HZ,
    BridgeSession,
    SessionConfig,
    rate_range,
)


def _error(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    """Run the CLI; check the error exit (2) and return the message."""
    assert main(argv) == 2
    err = capsys.readouterr().err
    prefix = "prosthesis-grasp: error: "
    assert err.startswith(prefix)
    return err[len(prefix) :].strip()


def test_rate_range_follows_the_watchdog_and_the_serial_link():
    # 18-byte position commands, three a cycle, on 11520 bytes/s less the keep-alive's 180.
    assert pytest.approx((11520.0 - 5 * 18 / 0.5) / (3 * 18), rel=1e-12) == MAX_RATE_HZ
    low, high = rate_range(0.2, 0.3)
    assert low == pytest.approx(10.0) and high == pytest.approx(210.0)
    assert rate_range(1.0, 0.1)[0] == pytest.approx(20.0)  # the shorter timeout rules
    SessionConfig(rate_hz=10.0)  # both ends are accepted
    SessionConfig(rate_hz=210.0)


def test_bridge_refuses_an_unknown_can_interface(capsys):
    import can

    message = _error(["bridge", "--can", "nonexistent_interface"], capsys)
    assert message == (
        "unknown python-can interface 'nonexistent_interface'; python-can accepts: "
        + ", ".join(sorted(can.VALID_INTERFACES))
    )
    assert "socketcan" in message and "virtual" in message


def test_bridge_refuses_a_can_channel_that_is_not_there(capsys):
    message = _error(["bridge", "--can", "socketcan", "--channel", "can7"], capsys)
    # The OS error between the parentheses depends on the kernel (errno 97 without SocketCAN,
    # errno 19 for a missing interface).
    assert re.fullmatch(
        re.escape("CAN channel 'can7' of interface 'socketcan' is not available (")
        + r".*Errno \d+.*"
        + re.escape(
            "); check it with `ip link show can7` (it must exist and be UP; errno 97 means this "
            "kernel has no SocketCAN: `sudo modprobe can_raw`); `--can virtual` needs no hardware"
        ),
        message,
    )


@pytest.mark.parametrize("rate", ["100000", "1"])
def test_bridge_refuses_rates_the_hand_cannot_follow(rate, capsys):
    assert _error(["bridge", "--rate", rate], capsys) == (
        "rate_hz must lie in [10, 210] Hz with a 0.2 s watchdog and a 0.3 s heartbeat timeout "
        "(at least 2 commands per timeout; at most the position commands the 115200-baud serial "
        f"link carries); got {float(rate)!r} Hz"
    )


def test_bridge_refuses_a_watchdog_no_rate_can_feed(capsys):
    assert _error(["bridge", "--watchdog", "0.005"], capsys) == (
        "a 0.005 s watchdog or heartbeat timeout needs a loop rate of at least 400 Hz, above the "
        "210 Hz the serial link carries; timeouts must be at least 0.00952 s"
    )


def test_session_config_refuses_an_overrun_fraction_outside_0_1():
    with pytest.raises(ConfigError, match=re.escape("max_overrun_fraction must lie in [0, 1]")):
        SessionConfig(max_overrun_fraction=1.5)


def _patch_camera(monkeypatch: pytest.MonkeyPatch, action: Any) -> list[BridgeSession]:
    """Run ``action(k)`` before the camera stage of the ``k``-th cycle (from 0); return the list
    that the session lands in."""
    sessions: list[BridgeSession] = []
    camera = BridgeSession.camera
    calls = [0]

    def patched(self: BridgeSession, tick: Any) -> Any:
        if not sessions:
            sessions.append(self)
        calls[0] += 1
        action(calls[0] - 1)
        return camera(self, tick)

    monkeypatch.setattr(BridgeSession, "camera", patched)
    return sessions


@pytest.mark.slow
def test_ctrl_c_stops_the_hand_and_exits_130(monkeypatch, capsys, caplog):
    def interrupt(cycle: int) -> None:
        if cycle == 10:
            raise KeyboardInterrupt

    sessions = _patch_camera(monkeypatch, interrupt)
    argv = ["bridge", "--duration", "5", "--watchdog", "1", "--heartbeat-timeout", "1"]
    start = time.monotonic()
    with caplog.at_level("WARNING", logger="prosthesis_grasp.hardware.session"):
        assert main(argv) == EXIT_INTERRUPTED == 130
    assert time.monotonic() - start < 30.0  # the run ended at the interrupt, not after 5 s
    captured = capsys.readouterr()
    assert "10 cycles at 50 Hz" in captured.out
    assert re.search(
        r"prosthesis-grasp: bridge: interrupted after 10 cycles \(\d+\.\d\d s of 5 s\); "
        r"the hand was stopped",
        captured.err,
    )
    assert re.search(
        r"bridge interrupted after 10 cycles \(\d+\.\d\d s of 5 s\) at 50 Hz, \d+ overruns: hand "
        r"stopped \(bridge latched, every motor at speed 0\); faults <Fault.STOPPED: 8>",
        caplog.text,
    )
    # The stop went over CAN through the safety layer: every motor was set to speed 0.
    session = sessions[0]
    assert session.bridge.safe.faults & Fault.STOPPED
    speeds = {c.motor: c.speed for _, c in session.firmware.log if isinstance(c, SpeedCommand)}
    assert speeds == {"thumb": 0, "mrl": 0, "index": 0}


@pytest.mark.slow
def test_a_run_whose_watchdog_trips_exits_1_with_the_reason(monkeypatch, capsys):
    def stall(cycle: int) -> None:
        if cycle == 10:
            time.sleep(0.5)  # no command for 0.5 s: the 0.2 s watchdog holds the hand

    _patch_camera(monkeypatch, stall)
    argv = ["bridge", "--duration", "1.5", "--max-overruns", "1", "--heartbeat-timeout", "2"]
    assert main(argv) == EXIT_RUN_FAILED == 1
    err = capsys.readouterr().err
    assert err.strip() == (
        "prosthesis-grasp: bridge: the run failed: the bridge faulted (WATCHDOG: watchdog: no "
        "command for more than 0.2 s, 1 trip)"
    )


@pytest.mark.slow
def test_a_run_that_overruns_exits_1_with_the_reason(monkeypatch, capsys):
    _patch_camera(monkeypatch, lambda cycle: time.sleep(0.025))  # longer than the 20 ms period
    argv = ["bridge", "--duration", "1", "--watchdog", "1", "--heartbeat-timeout", "1"]
    assert main(argv) == EXIT_RUN_FAILED
    err = capsys.readouterr().err
    match = re.fullmatch(
        re.escape("prosthesis-grasp: bridge: the run failed: ")
        + r"(\d+) of (\d+) cycles \(100%\) overran the 20 ms period at 50 Hz \(at most 5% may; "
        r"slowest stage 'camera', end-to-end median \d+(\.\d+)? ms\); lower the rate",
        err.strip(),
    )
    assert match is not None, err
    assert match.group(1) == match.group(2) and int(match.group(1)) >= 3


def test_ctrl_c_while_the_session_starts_exits_130(monkeypatch, capsys):
    def interrupted(self: Any, config: Any = None) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr("prosthesis_grasp.hardware.session.MujocoHandPlant.__init__", interrupted)
    assert main(["bridge"]) == EXIT_INTERRUPTED
    assert capsys.readouterr().err == (
        "prosthesis-grasp: bridge: interrupted while the session was starting or closing\n"
    )
