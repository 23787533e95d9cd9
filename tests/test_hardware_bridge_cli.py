"""Tests of the ``bridge`` command: its refusals (CAN interfaces and channels, loop rates, hands and
cameras), its exits (faults, overruns, Ctrl-C), ``bridge check``, whole episodes on the simulated
hand, and ``--hand serial:PORT`` against the simulated firmware on a pty."""

from __future__ import annotations

import re
import time
from typing import Any

import pytest

from prosthesis_grasp.cli import main
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hardware.cli import EXIT_INTERRUPTED, EXIT_RUN_FAILED
from prosthesis_grasp.hardware.faults import FaultClass
from prosthesis_grasp.hardware.safety import Fault
from prosthesis_grasp.hardware.serial_protocol import PositionCommand, SpeedCommand
from prosthesis_grasp.hardware.session import (
    MAX_RATE_HZ,
    BridgeSession,
    SessionConfig,
    parse_hand,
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


def test_hands_and_cameras_are_checked_before_anything_opens(capsys):
    assert parse_hand("serial:/dev/ttyUSB0").port == "/dev/ttyUSB0"
    assert parse_hand("sim").kind == "sim"
    assert _error(["bridge", "--hand", "usb"], capsys) == (
        "a hand is 'sim' (the simulated Mia) or 'serial:PORT' (a real Mia on a serial port, "
        "e.g. serial:/dev/ttyUSB0); got 'usb'"
    )
    assert _error(["bridge", "--hand", "serial:"], capsys) == (
        "--hand serial:PORT needs the port, e.g. serial:/dev/ttyUSB0"
    )
    assert _error(["bridge", "--hand", "serial:/dev/ttyUSB0"], capsys) == (
        "--camera sim renders the simulated scene and needs --hand sim; with --hand "
        "serial:/dev/ttyUSB0 use --camera realsense or --camera replay:DIR"
    )
    assert _error(["bridge", "--camera", "kinect"], capsys) == (
        "camera must be sim, realsense or replay:DIR; got 'kinect'"
    )
    assert _error(["bridge", "--episodes", "0"], capsys) == "--episodes must be >= 1; got 0"
    message = _error(
        ["bridge", "--hand", "serial:/dev/ttyUSB9", "--camera", "replay:x", "--episodes", "2"],
        capsys,
    )
    assert message == (
        "--episodes needs --hand sim (a real hand's runs last --duration seconds); got --hand "
        "serial:/dev/ttyUSB9"
    )


def test_a_missing_serial_port_is_named_with_what_to_check(capsys, tmp_path):
    message = _error(["bridge", "check", "--hand", "serial:/dev/ttyUSB9"], capsys)
    assert message.startswith(
        "serial port '/dev/ttyUSB9' does not exist; check that the hand is plugged in"
    )


def test_bridge_check_pings_the_simulated_firmware_and_opens_the_bus(capsys):
    assert main(["bridge", "check"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"hand on /dev/pts/\d+: answers its keep-alive \(<\? after [\d.]+ ms\)", out)
    assert "streams answering: positions, speeds, analog, currents" in out
    assert "positions (thumb, mrl, index): 0, 0, 14 motor units" in out
    assert "CAN virtual channel None: open" in out
    assert out.rstrip().endswith(
        "ok: the hand answers and the CAN interface is open; nothing was moved"
    )


def _patch_camera(monkeypatch: pytest.MonkeyPatch, action: Any) -> list[BridgeSession]:
    """Run ``action(k)`` before the camera stage of the ``k``-th loop cycle (from 0; the dry
    cycle of an episode's start is not counted); return the list the session lands in."""
    sessions: list[BridgeSession] = []
    camera = BridgeSession.camera
    calls = [0]

    def patched(self: BridgeSession, tick: Any) -> Any:
        if not sessions:
            sessions.append(self)
        if tick.index >= 0:
            calls[0] += 1
            action(calls[0] - 1)
        return camera(self, tick)

    monkeypatch.setattr(BridgeSession, "camera", patched)
    return sessions


@pytest.mark.slow
def test_ctrl_c_sends_the_hand_to_its_safe_state_and_exits_130(monkeypatch, capsys, caplog):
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
    assert "10 cycles at 20 Hz" in captured.out
    assert "Traceback" not in captured.err
    assert re.fullmatch(
        r"prosthesis-grasp: bridge: INTERRUPTED \(exit 130\): Ctrl-C: interrupted after 10 cycles "
        r"\(\d+\.\d\d s\); the hand was sent to its safe state \(hold\)",
        captured.err.strip(),
    )
    assert re.search(
        r"bridge interrupted after 10 cycles \(\d+\.\d\d s of 5 s\) at 20 Hz, \d+ overruns: hand "
        r"sent to its safe state \(hold; the bridge latched\); faults <Fault.STOPPED: 8>",
        caplog.text,
    )
    # The stop went over CAN through the safety layer: every motor was set to speed 0.
    session = sessions[0]
    assert session.bridge.safe.faults & Fault.STOPPED
    speeds = {c.motor: c.speed for _, c in session.firmware.log if isinstance(c, SpeedCommand)}
    assert speeds == {"thumb": 0, "mrl": 0, "index": 0}


@pytest.mark.slow
def test_ctrl_c_with_the_open_safe_state_opens_the_hand(monkeypatch, capsys):
    def interrupt(cycle: int) -> None:
        if cycle == 5:
            raise KeyboardInterrupt

    sessions = _patch_camera(monkeypatch, interrupt)
    argv = ["bridge", "--duration", "5", "--safe-state", "open", "--watchdog", "1"]
    assert main(argv) == EXIT_INTERRUPTED
    assert "the hand was sent to its safe state (open)" in capsys.readouterr().err
    session = sessions[0]
    assert session.bridge.safe.faults & Fault.CANCELLED
    last = {c.motor: c.position for _, c in session.firmware.log if isinstance(c, PositionCommand)}
    assert last == {"thumb": 0, "mrl": 0, "index": 14}  # the open pose, motor units


@pytest.mark.slow
def test_a_run_whose_watchdog_trips_exits_6_with_its_summary(monkeypatch, capsys):
    def stall(cycle: int) -> None:
        if cycle == 10:
            time.sleep(0.5)  # no command for 0.5 s: the 0.2 s watchdog holds the hand

    _patch_camera(monkeypatch, stall)
    argv = ["bridge", "--duration", "1.5", "--max-overruns", "1", "--heartbeat-timeout", "2"]
    assert main(argv) == int(FaultClass.WATCHDOG) == 6
    assert capsys.readouterr().err.strip() == (
        "prosthesis-grasp: bridge: WATCHDOG (exit 6): no command reached the bridge for more than "
        "0.2 s, 1 trip; the hand was sent to its safe state; check the controller loop's overruns "
        "and the CAN bus load"
    )


@pytest.mark.slow
def test_a_run_that_overruns_exits_1_with_the_reason(monkeypatch, capsys):
    _patch_camera(monkeypatch, lambda cycle: time.sleep(0.06))  # longer than the 50 ms period
    argv = ["bridge", "--duration", "1", "--watchdog", "1", "--heartbeat-timeout", "1"]
    assert main(argv) == EXIT_RUN_FAILED == 1
    err = capsys.readouterr().err
    match = re.fullmatch(
        re.escape("prosthesis-grasp: bridge: RUN_FAILED (exit 1): ")
        + r"(\d+) of (\d+) cycles \(100%\) overran the 50 ms period at 20 Hz \(at most 5% may; "
        r"slowest stage 'camera', end-to-end median \d+(\.\d+)? ms\); lower the rate",
        err.strip(),
    )
    assert match is not None, err
    assert match.group(1) == match.group(2) and int(match.group(1)) >= 3


def test_ctrl_c_while_the_session_starts_exits_130(monkeypatch, capsys):
    """Ctrl-C while the simulated hand's process starts: the session closes it (no process
    left behind) and the command exits 130."""
    from prosthesis_grasp.hardware.plant_process import PlantProcess

    started: list[PlantProcess] = []

    def interrupted(self: PlantProcess, timeout_s: float = 0.0) -> str:
        started.append(self)
        raise KeyboardInterrupt

    monkeypatch.setattr(PlantProcess, "wait_ready", interrupted)
    assert main(["bridge"]) == EXIT_INTERRUPTED
    assert capsys.readouterr().err == (
        "prosthesis-grasp: bridge: interrupted while the session was starting or closing\n"
    )
    assert len(started) == 1 and not started[0].is_alive()


@pytest.mark.slow
def test_whole_episodes_on_the_simulated_hand_are_judged_by_the_env(capsys, tmp_path):
    argv = ["bridge", "--episodes", "2", "--object", "cylinder_03", "--policy", "close_at_goal"]
    argv += ["--emg", "none", "--watchdog", "1", "--record", str(tmp_path / "rec")]
    assert main(argv) == 0
    out = capsys.readouterr().out.splitlines()
    assert re.fullmatch(
        r"episode 1/2  cylinder_03    seed 0: success \(\d+ cycles, \d+ overruns, loop p99 "
        r"[\d.]+ ms\)",
        out[0],
    ), out
    assert out[1].startswith("episode 2/2  cylinder_03    seed 1: ")
    assert re.fullmatch(r"\d of 2 episodes succeeded \(\d+\.\d %\)", out[2])
    frames = sorted((tmp_path / "rec" / "frames").iterdir())
    assert len(frames) >= 40  # every loop cycle of both episodes, at 20 Hz


@pytest.mark.slow
def test_a_serial_port_hand_runs_the_loop_on_a_replayed_camera(capsys, tmp_path):
    """``--hand serial:PORT`` takes the code path a real port takes (SerialTransport on a tty);
    the far end of the pty is the simulated firmware, the camera a recording of the simulated
    wrist camera; the run ends with the recording."""
    from prosthesis_grasp.hardware.sim_hand import FirstOrderPlant, SimulatedMiaFirmware
    from prosthesis_grasp.hardware.transport import open_pty_pair

    # Timeouts a loaded CI machine keeps (the heartbeat's default, 0.3 s, is the hand's; the
    # neighbouring tests use the same): this test is about the serial code path.
    tolerant = ["--watchdog", "1", "--heartbeat-timeout", "1"]
    rec = tmp_path / "rec"
    assert main(["bridge", "--duration", "2.5", "--record", str(rec), *tolerant]) == 0
    n_frames = len(list((rec / "frames").iterdir()))
    capsys.readouterr()
    master, path = open_pty_pair()
    firmware = SimulatedMiaFirmware(FirstOrderPlant(), master).start()
    try:
        argv = ["bridge", "--hand", f"serial:{path}", "--camera", f"replay:{rec}"]
        argv += ["--duration", "10", "--policy", "close_at_goal", *tolerant]
        assert main(argv) == 0
    finally:
        firmware.close()
    out = capsys.readouterr().out
    # The recording's frames, then its end: ended with the recording, not after 10 s (200).
    assert out.startswith(f"{n_frames + 1} cycles at 20 Hz")
    assert firmware.malformed == 0
    # The policy saw the object in the replayed frames and closed: MRL targets beyond open
    # reached the hand.
    mrl = [
        c.position for _, c in firmware.log if isinstance(c, PositionCommand) and c.motor == "mrl"
    ]
    assert mrl and max(mrl) > 100, mrl
    assert "bridge frames" in out and "firmware commands" not in out  # no simulated hand here
