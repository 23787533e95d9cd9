"""The simulated hand in a process of its own (``hardware/plant_process.py``): it serves the
firmware on its pty as a real hand on its port, renders the env's cloud for the bridge, closes
cleanly, and a crash of it is a fault with its exit code, not a hang. Real-time scheduling
(``enter_realtime``) refuses bad priorities and says how to grant a refused one."""

from __future__ import annotations

import os
import re
import signal
import time
from typing import Any

import numpy as np
import pytest

from prosthesis_grasp.cli import main
from prosthesis_grasp.errors import ConfigError, HardwareError
from prosthesis_grasp.hardware.check import check_hand
from prosthesis_grasp.hardware.faults import FaultClass
from prosthesis_grasp.hardware.plant_process import PlantProcess, PlantProcessError
from prosthesis_grasp.hardware.realtime import enter_realtime
from prosthesis_grasp.hardware.serial_protocol import KeepAliveCommand
from prosthesis_grasp.hardware.session import BridgeSession, SessionConfig


def test_the_hand_process_serves_its_pty_renders_the_cloud_and_closes_cleanly():
    hand = PlantProcess({})
    try:
        path = hand.wait_ready()
        assert path.startswith("/dev/pts/") and hand.is_alive()
        assert not hand.ready and hand.time == 0.0
        _, info = hand.begin_episode(seed=3, options={"object": "mug_00"})
        assert info["object"] == "mug_00"
        assert hand.ready and hand.goal_time > 0.0 and hand.outcome is None
        cloud, frame = hand.observe(record=True)
        assert cloud.ndim == 2 and cloud.shape[1] > 3 and np.count_nonzero(cloud[:, 3]) > 0
        assert frame is not None and frame.depth.ndim == 2
        hand.firmware.start()
        result = check_hand(path, timeout_s=3.0)  # the code path of a real hand's port
        assert result.ok and result.plugged, result.lines()
        deadline = time.monotonic() + 2.0
        while hand.time == 0.0 and time.monotonic() < deadline:
            time.sleep(0.01)
        assert hand.time > 0.0  # the firmware steps the episode (in 50 ms control steps)
        assert any(isinstance(c, KeepAliveCommand) for _, c in hand.firmware.log)
    finally:
        hand.close()
    assert not hand.is_alive() and hand.exitcode == 0
    # The log and counters outlive the process.
    assert hand.firmware.commands >= 1 and hand.firmware.malformed == 0
    assert any(isinstance(c, KeepAliveCommand) for _, c in hand.firmware.log)
    with pytest.raises(PlantProcessError, match="closed"):
        hand.observe()
    hand.close()  # idempotent


def test_a_killed_hand_process_is_reported_at_once_not_waited_for():
    hand = PlantProcess({})
    try:
        hand.wait_ready()
        assert hand.pid is not None
        os.kill(hand.pid, signal.SIGKILL)
        start = time.monotonic()
        with pytest.raises(PlantProcessError, match=r"killed by SIGKILL \(exit code -9\)"):
            hand.begin_episode(seed=0)
        assert time.monotonic() - start < 2.0
    finally:
        hand.close()
    assert hand.exitcode == -signal.SIGKILL


def test_a_hand_process_that_fails_to_start_says_why():
    hand = PlantProcess({"split": "no_such_split"})
    try:
        with pytest.raises(PlantProcessError, match=r"failed in start: .*no_such_split"):
            hand.wait_ready()
    finally:
        hand.close()
    assert not hand.is_alive()


@pytest.mark.slow
def test_a_crash_of_the_hand_process_mid_run_is_a_serial_fault_with_its_exit_code(
    monkeypatch, capsys
):
    """The hand's process is killed in the middle of a run: the bridge latches the failed serial
    link (the pty's far end is gone), the run ends at once, and the command exits 4 with the
    serial fault's line and the lost process's."""
    sessions: list[BridgeSession] = []
    camera = BridgeSession.camera
    calls = [0]

    def patched(self: BridgeSession, tick: Any) -> Any:
        if not sessions:
            sessions.append(self)
        if tick.index >= 0:
            calls[0] += 1
            if calls[0] == 10:
                os.kill(self._hand_process.pid, signal.SIGKILL)
                self._hand_process._process.join(2.0)
        return camera(self, tick)

    monkeypatch.setattr(BridgeSession, "camera", patched)
    argv = ["bridge", "--duration", "20", "--watchdog", "1", "--heartbeat-timeout", "1"]
    start = time.monotonic()
    assert main(argv) == int(FaultClass.SERIAL_ERROR) == 4
    assert time.monotonic() - start < 15.0  # ended at the crash, not after 20 s
    captured = capsys.readouterr()
    cycles = int(re.match(r"(\d+) cycles at 20 Hz", captured.out).group(1))
    assert 10 <= cycles <= 13
    lines = captured.err.strip().splitlines()
    assert lines[0].startswith("prosthesis-grasp: bridge: SERIAL_ERROR (exit 4): ")
    assert any(
        "RUN_FAILED (exit 1): the simulated hand's process was killed by SIGKILL" in line
        for line in lines
    ), lines
    assert sessions[0].hand_process_lost is not None


def test_realtime_priority_is_checked_and_a_refusal_says_how_to_grant_it(monkeypatch):
    for bad in (0, 100, 1.5, True):
        with pytest.raises(ConfigError, match=r"integer in \[1, 99\]"):
            enter_realtime(bad)
    with pytest.raises(ConfigError, match="realtime_priority must be an integer"):
        SessionConfig(realtime_priority=0)

    def refuse(*args: object) -> None:
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(os, "sched_setscheduler", refuse)
    with pytest.raises(HardwareError, match=r"CAP_SYS_NICE .*`ulimit -r`"):
        enter_realtime(20)


def test_the_bridge_command_refuses_a_bad_realtime_priority(capsys):
    assert main(["bridge", "--realtime-priority", "0"]) == 2
    assert capsys.readouterr().err.strip() == (
        "prosthesis-grasp: error: realtime_priority must be an integer in [1, 99]; got 0"
    )


def test_realtime_priority_is_taken_and_given_back():
    policy = os.sched_getscheduler(0)
    try:
        restore = enter_realtime(5)
    except HardwareError:
        pytest.skip("this machine does not grant real-time scheduling")
    try:
        assert os.sched_getscheduler(0) == os.SCHED_RR
        assert os.sched_getparam(0).sched_priority == 5
    finally:
        restore()
    assert os.sched_getscheduler(0) == policy


def test_a_failed_firmware_thread_is_seen_by_its_failure():
    """What the hand's process watches to exit with EXIT_FIRMWARE_FAILED: the firmware
    thread's error, kept by ``failure`` (``stop`` raises it again)."""
    from prosthesis_grasp.hardware.sim_hand import FirstOrderPlant, SimulatedMiaFirmware
    from prosthesis_grasp.hardware.transport import open_pty_pair

    class BrokenPlant(FirstOrderPlant):
        def step(self, dt: float) -> None:
            raise RuntimeError("plant broke")

    master, _ = open_pty_pair()
    firmware = SimulatedMiaFirmware(BrokenPlant(), master)
    assert firmware.failure is None  # no thread yet
    firmware.start(period_s=0.001, block_s=0.0)
    deadline = time.monotonic() + 2.0
    while firmware.failure is None and time.monotonic() < deadline:
        time.sleep(0.005)
    assert isinstance(firmware.failure, RuntimeError)
    with pytest.raises(RuntimeError, match="plant broke"):
        firmware.close()
