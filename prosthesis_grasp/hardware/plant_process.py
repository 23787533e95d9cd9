"""The simulated hand in a process of its own: the grasp env's episode
(:class:`~prosthesis_grasp.hardware.env_plant.EnvHandPlant`) and
:class:`~prosthesis_grasp.hardware.sim_hand.SimulatedMiaFirmware` serving it on the far end of
a pty, as a real Mia sits at the far end of its serial cable.

Why a process: in one interpreter the firmware's thread (the env's physics and its stream
replies, about 15 ms of CPU a second) takes the GIL from the loop, and the loop's render and
cloud (about 3 ms of each control cycle) hold it against the bridge's thread. In a process of
its own the plant's work runs on its own interpreter, and the bridge process holds only what a
real hand's controller holds: the loop, the CAN bridge and the serial driver. (It does not
shield the loop from other processes' load on the machine: that takes real-time scheduling,
``SessionConfig.realtime_priority``, which this process inherits.)

What crosses the process boundary:

- the serial link: the pty, exactly as with a real hand (the bridge's driver opens its path
  with :class:`~prosthesis_grasp.hardware.transport.SerialTransport`);
- the camera: the env's wrist camera is rendered and turned into the fused cloud by the env's
  own pipeline in the hand's process (:meth:`PlantProcess.observe`), at the state of the
  request, with the env's own random draws, and only the cloud (and, when recording, the depth
  frame) comes back over a pipe. Rendering in the bridge process instead would need a second
  copy of the scene there, reset to the same object, and draws of its own;
- the episode's clock and state (ready, episode time, goal time, ended): a shared block of
  doubles the hand's process rewrites after each control step, read without a round trip on
  every loop cycle (each slot is one aligned double, written whole; the goal time is constant
  within an episode, and readiness is cleared before a reset and set after it);
- everything else (begin an episode, the end info, the firmware's command log and counters,
  direct targets for the in-process baseline) as calls over the pipe.

The process is created with the ``spawn`` start method (a forked MuJoCo GL context is not
usable), ignores SIGINT (Ctrl-C reaches the whole process group; the bridge process sends the
hand to its safe state over the chain, which needs the hand alive, then closes it), exits when
the bridge process goes away, and exits with :data:`EXIT_FIRMWARE_FAILED` when its firmware
thread fails. A call to a hand's process that has exited raises :class:`PlantProcessError` at
once, naming its exit code; its serial link fails at the same moment (the pty's far end is
gone), which the bridge latches as ``SERIAL_ERROR``.
"""

from __future__ import annotations

import collections
import logging
import multiprocessing
import os
import signal
import sys
import threading
import time
import traceback
from collections.abc import Mapping
from multiprocessing.connection import Connection
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp.errors import HardwareError
from prosthesis_grasp.hardware.env_plant import EnvHandPlant

logger = logging.getLogger(__name__)

__all__ = [
    "CALL_TIMEOUT_S",
    "EXIT_FIRMWARE_FAILED",
    "LOG_LENGTH",
    "START_TIMEOUT_S",
    "PlantProcess",
    "PlantProcessError",
    "RemoteFirmware",
]

#: Longest wait for the hand's process to build its env and open its pty, s (imports, the
#: env's set-up; 2-5 s on a 2-core machine).
START_TIMEOUT_S = 120.0
#: Longest wait for a call to the hand's process, s; beginning an episode on a new object
#: compiles its scene and synthesises its grasps (1-5 s), everything else takes milliseconds.
CALL_TIMEOUT_S = 60.0
#: Longest wait for the hand's process to exit after it was asked to close, s, before it is
#: terminated.
CLOSE_TIMEOUT_S = 10.0
#: How often a waiting call checks that the hand's process is still alive, s.
_POLL_S = 0.05
#: Commands the firmware's log keeps: over 40 minutes of a 50 Hz loop's 3 position commands
#: (the delivery probe and the safe-state check read it).
LOG_LENGTH = 1 << 17
#: Exit code of the hand's process when its firmware thread failed.
EXIT_FIRMWARE_FAILED = 70
#: Slots of the shared state block.
_READY, _TIME, _GOAL, _ENDED, _N_SLOTS = 0, 1, 2, 3, 4


class PlantProcessError(HardwareError):
    """The simulated hand's process has exited or does not answer."""


# ---------------------------------------------------------------------------- bridge side


class PlantProcess:
    """The simulated hand's process, seen from the bridge: a plant-like proxy of its env
    episode (``begin_episode``, ``ready``, ``time``, ``goal_time``, ``outcome``,
    ``set_position_targets_rad``, :meth:`observe`) and the firmware's (:attr:`firmware`).

    Args:
        env_kwargs: keyword arguments of the grasp env (``prosthesis_grasp.make_env``) the
            hand's process builds.
        switch_interval_s: the hand process's thread switch interval, s
            (``sys.setswitchinterval``; its firmware thread and its call server share one
            interpreter), or ``None`` for the interpreter's default.

    Call :meth:`wait_ready` before anything else (the process builds its env meanwhile, so
    the bridge process can build its own side at the same time), and :meth:`close` at the end.

    Raises:
        PlantProcessError: the process could not be started.
    """

    def __init__(
        self, env_kwargs: Mapping[str, Any], *, switch_interval_s: float | None = None
    ) -> None:
        context = multiprocessing.get_context("spawn")
        self._conn, child = context.Pipe(duplex=True)
        self._shared = context.RawArray("d", _N_SLOTS)
        self._lock = threading.Lock()
        self._outcome: dict[str, Any] | None = None
        self._path: str | None = None
        self._closed = False
        self.firmware = RemoteFirmware(self)
        self._process = context.Process(
            target=_serve,
            args=(child, dict(env_kwargs), self._shared, switch_interval_s),
            name="mia-hand",
            daemon=True,
        )
        try:
            self._process.start()
        except OSError as exc:
            raise PlantProcessError(f"cannot start the simulated hand's process: {exc}") from exc
        finally:
            child.close()

    # ------------------------------------------------------------------ lifetime

    def wait_ready(self, timeout_s: float = START_TIMEOUT_S) -> str:
        """Wait until the hand's process has built its env and opened its pty; return the
        pty's path (the serial port to open).

        Raises:
            PlantProcessError: it exited or failed first (with its error), or took longer than
                ``timeout_s`` s.
        """
        if self._path is None:
            self._path = str(self._receive("start", timeout_s))
        return self._path

    @property
    def pid(self) -> int | None:
        """The hand process's id."""
        return self._process.pid

    @property
    def exitcode(self) -> int | None:
        """The hand process's exit code (negative: the signal that ended it), ``None`` while it
        runs."""
        return self._process.exitcode

    def is_alive(self) -> bool:
        """Whether the hand's process runs."""
        return self._process.is_alive()

    def exit_reason(self) -> str:
        """What became of the hand's process, in words (``is still running``, ``was killed by
        SIGKILL (exit code -9)``, ``exited with code 1``, ...)."""
        code = self._process.exitcode
        return "is still running" if code is None else _describe_exit(code)

    def close(self) -> None:
        """Keep the firmware's final log and counters (:attr:`firmware`), stop the firmware,
        close the env and end the process; terminate it if it does not exit within
        :data:`CLOSE_TIMEOUT_S` (idempotent; a process that has already exited is only
        joined)."""
        if self._closed:
            return
        if self._path is None and self._process.is_alive():
            # Still starting (its first answer, the pty's path, not read): nothing to keep.
            self._process.terminate()
        elif self._process.is_alive():
            try:
                self.firmware.refresh()
            except PlantProcessError as exc:
                logger.warning("could not read the simulated hand's final log: %s", exc)
            self._closed = True
            try:
                self._call_unlocked("close", timeout_s=CLOSE_TIMEOUT_S)
            except PlantProcessError as exc:
                logger.warning("the simulated hand's process did not close: %s", exc)
        self._process.join(CLOSE_TIMEOUT_S)
        if self._process.is_alive():
            logger.warning(
                "the simulated hand's process %s did not exit within %g s; terminating it",
                self._process.pid,
                CLOSE_TIMEOUT_S,
            )
            self._process.terminate()
            self._process.join(CLOSE_TIMEOUT_S)
        self._closed = True
        self._conn.close()

    # ------------------------------------------------------------------ calls

    def _exited(self, what: str) -> PlantProcessError:
        self._process.join(0.5)  # a process whose pipe just broke is about to exit
        return PlantProcessError(f"the simulated hand's process {self.exit_reason()} ({what})")

    def _receive(self, what: str, timeout_s: float) -> Any:
        deadline = time.monotonic() + timeout_s
        try:
            while not self._conn.poll(_POLL_S):
                if not self._process.is_alive() and not self._conn.poll(0.0):
                    raise self._exited(f"while waiting for {what}")
                if time.monotonic() > deadline:
                    raise PlantProcessError(
                        f"the simulated hand's process did not answer {what} within {timeout_s:g} s"
                    )
            status, value = self._conn.recv()
        except (EOFError, OSError) as exc:
            raise self._exited(f"{what}: {exc}") from exc
        if status == "error":
            raise PlantProcessError(f"the simulated hand's process failed in {what}: {value}")
        return value

    def _call_unlocked(self, method: str, *args: Any, timeout_s: float = CALL_TIMEOUT_S) -> Any:
        if self._closed and method != "close":
            raise PlantProcessError(f"the simulated hand's process is closed ({method})")
        try:
            self._conn.send((method, args))
        except (OSError, ValueError) as exc:  # BrokenPipeError, or the pipe already closed
            raise self._exited(f"sending {method}: {exc}") from exc
        return self._receive(method, timeout_s)

    def call(self, method: str, *args: Any, timeout_s: float = CALL_TIMEOUT_S) -> Any:
        """Call ``method`` of the hand's server (:func:`_serve`) and return its result.

        Raises:
            PlantProcessError: the process has exited, failed in the call, or did not answer
                within ``timeout_s`` s.
        """
        with self._lock:
            return self._call_unlocked(method, *args, timeout_s=timeout_s)

    # ------------------------------------------------------------------ the plant's side

    def begin_episode(
        self, seed: int | None = None, options: Mapping[str, Any] | None = None
    ) -> tuple[None, dict[str, Any]]:
        """Reset the env in the hand's process (``env.reset(seed=seed, options=options)``) and
        forget every command; return ``(None, info)``: the reset's info (no observation
        crosses the boundary; the bridge builds its own)."""
        self._outcome = None
        info = self.call("begin_episode", seed, dict(options) if options else None)
        return None, info

    @property
    def ready(self) -> bool:
        """Whether an episode has begun."""
        return bool(self._shared[_READY])

    @property
    def time(self) -> float:
        """Episode time, s (as of the hand's last control step)."""
        return float(self._shared[_TIME])

    @property
    def goal_time(self) -> float:
        """Episode time at which the approach reaches its goal, s."""
        return float(self._shared[_GOAL])

    @property
    def outcome(self) -> dict[str, Any] | None:
        """The episode's end info once the env has ended it, else ``None`` (also when the
        process has exited before the end info was fetched)."""
        if self._outcome is None and self._shared[_ENDED] and self.is_alive():
            self._outcome = self.call("outcome")
        return self._outcome

    def observe(self, record: bool = False) -> tuple[NDArray[np.float32], Any]:
        """The env's fused cloud of the current state (its wrist camera rendered and processed
        by the env's pipeline in the hand's process), and, with ``record``, the noiseless depth
        frame (:class:`~prosthesis_grasp.hardware.cameras.DepthFrame`) the recorder writes,
        else ``None``.

        Raises:
            PlantProcessError: the hand's process has exited or failed.
        """
        cloud, frame = self.call("observe", bool(record))
        return cloud, frame

    def set_position_targets_rad(self, rad: ArrayLike, speed: float = 90.0) -> None:
        """Drive all joints to ``rad`` (rad) at up to ``speed`` (speed units) straight in the
        plant, without the serial link (the bench's baseline)."""
        self.call("set_position_targets_rad", np.asarray(rad, float), float(speed))


class RemoteFirmware:
    """The simulated firmware's command log and counters, read from the hand's process.

    :attr:`log` and the counters are fetched on access (the log incrementally). Once the process
    has closed or exited they are the last ones fetched (at its close, or before it exited), so
    that a run's log can be read after its session ended, and a run that lost its hand can
    still report (the session records the loss: ``BridgeSession.hand_process_lost``).
    """

    def __init__(self, owner: PlantProcess) -> None:
        self._owner = owner
        self._log: collections.deque[tuple[float, Any]] = collections.deque(maxlen=LOG_LENGTH)
        self._seen = 0  # commands fetched so far
        self._counters: dict[str, Any] = {
            "commands": 0,
            "malformed": 0,
            "dropped_s": 0.0,
            "last_error": "",
        }

    def refresh(self) -> None:
        """Fetch the commands logged since the last fetch and the counters.

        Nothing is fetched once the process has closed or exited.
        """
        if self._owner._closed or not self._owner.is_alive():
            return
        entries, counters = self._owner.call("firmware_log", self._seen)
        self._log.extend(entries)
        self._counters = counters
        self._seen = int(counters["commands"])

    def _fresh(self) -> dict[str, Any]:
        self.refresh()
        return self._counters

    @property
    def log(self) -> collections.deque[tuple[float, Any]]:
        """(clock time, command) of the latest :data:`LOG_LENGTH` commands, newest last (clock:
        ``time.monotonic``, one clock for every process of the machine)."""
        self.refresh()
        return self._log

    @property
    def commands(self) -> int:
        """Well-formed command lines the firmware executed."""
        return int(self._fresh()["commands"])

    @property
    def malformed(self) -> int:
        """Malformed command lines the firmware dropped."""
        return int(self._fresh()["malformed"])

    @property
    def dropped_s(self) -> float:
        """Real time the firmware did not simulate after stalls longer than its step, s."""
        return float(self._fresh()["dropped_s"])

    @property
    def last_error(self) -> str:
        """Why the last malformed line was dropped."""
        return str(self._fresh()["last_error"])

    def start(self) -> RemoteFirmware:
        """Start serving the pty in the hand's process; return self."""
        self._owner.call("start_firmware")
        return self

    def stop(self) -> None:
        """Stop serving (the process and its pty stay; no-op once the process has closed).

        Raises:
            PlantProcessError: the firmware's thread had failed (its error).
        """
        if not self._owner._closed and self._owner.is_alive():
            self._owner.call("stop_firmware")

    def close(self) -> None:
        """Close the hand's process (:meth:`PlantProcess.close`)."""
        self._owner.close()


def _describe_exit(code: int) -> str:
    if code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        return f"was killed by {name} (exit code {code})"
    if code == EXIT_FIRMWARE_FAILED:
        return f"exited with code {code}: its firmware thread failed"
    return f"exited with code {code}"


# ---------------------------------------------------------------------------- hand side


def _serve(
    conn: Connection,
    env_kwargs: dict[str, Any],
    shared: Any,
    switch_interval_s: float | None,
) -> None:
    """The hand process's main: build the env, the plant and the firmware on a new pty, report
    the pty's path, then answer calls until ``close`` or the bridge process is gone."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the bridge process handles Ctrl-C
    if switch_interval_s is not None:
        sys.setswitchinterval(switch_interval_s)
    try:
        server = _HandServer(env_kwargs, shared)
    except BaseException as exc:  # reported to the bridge process, which raises it
        conn.send(("error", f"{type(exc).__name__}: {exc}\n{traceback.format_exc()}"))
        conn.close()
        return
    conn.send(("ok", server.path))
    parent = os.getppid()
    code = 0
    try:
        while True:
            if not conn.poll(_POLL_S):
                if os.getppid() != parent:  # the bridge process has gone
                    break
                if server.firmware_failed():
                    code = EXIT_FIRMWARE_FAILED
                    break
                continue
            try:
                method, args = conn.recv()
            except (EOFError, OSError):  # the bridge process has gone
                break
            try:
                value = getattr(server, f"rpc_{method}")(*args)
            except Exception as exc:
                conn.send(("error", f"{type(exc).__name__}: {exc}"))
                continue
            conn.send(("ok", value))
            if method == "close":
                break
    finally:
        server.shutdown()
        conn.close()
    if code:
        os._exit(code)  # a daemon thread may still hold the env: no interpreter shutdown


class _HandServer:
    """The hand process's objects and the calls :class:`PlantProcess` makes (``rpc_*``)."""

    def __init__(self, env_kwargs: dict[str, Any], shared: Any) -> None:
        import prosthesis_grasp
        from prosthesis_grasp.hardware.sim_hand import SimulatedMiaFirmware
        from prosthesis_grasp.hardware.transport import open_pty_pair

        self.env = prosthesis_grasp.make_env("mia_grasp", **env_kwargs)
        self.plant = _PublishingPlant(self.env, shared)
        master, self.path = open_pty_pair()
        self.firmware = SimulatedMiaFirmware(self.plant, master, clock=time.monotonic)
        self.firmware.log = collections.deque(maxlen=LOG_LENGTH)
        self._reported = False

    def firmware_failed(self) -> bool:
        """Whether the firmware's thread has ended with an error (logged to stderr)."""
        error = self.firmware.failure
        if error is None:
            return False
        self._reported = True
        print(
            f"simulated Mia firmware failed: {type(error).__name__}: {error}\n"
            + "".join(traceback.format_exception(error)),
            file=sys.stderr,
        )
        return True

    def shutdown(self) -> None:
        """Stop the firmware (its error, if any, is logged), close the pty and the env."""
        try:
            self.firmware.close()
        except BaseException as exc:  # the thread's error (re-raised by its stop)
            if not self._reported:
                print(f"simulated Mia firmware failed: {exc}", file=sys.stderr)
        self.env.close()

    # ------------------------------------------------------------------ calls

    def rpc_start_firmware(self) -> None:
        self.firmware.start()

    def rpc_stop_firmware(self) -> None:
        self.firmware.stop()

    def rpc_begin_episode(self, seed: int | None, options: dict[str, Any] | None) -> dict[str, Any]:
        _, info = self.plant.begin_episode(seed=seed, options=options)
        return info

    def rpc_outcome(self) -> dict[str, Any] | None:
        return self.plant.outcome

    def rpc_observe(self, record: bool) -> tuple[NDArray[np.float32], Any]:
        model, data = self.plant.snapshot()
        pipeline = self.plant.env.pipeline
        frame = None
        if record:
            from prosthesis_grasp.hardware.cameras import as_depth_frame

            frame = as_depth_frame(pipeline.render_depth(data).copy(), pipeline.intrinsics)
        return pipeline.observe(model, data), frame

    def rpc_set_position_targets_rad(self, rad: NDArray[np.float64], speed: float) -> None:
        self.plant.set_position_targets_rad(rad, speed)

    def rpc_firmware_log(self, since: int) -> tuple[list[tuple[float, Any]], dict[str, Any]]:
        return self.firmware.log_since(since)

    def rpc_close(self) -> None:
        return None


class _PublishingPlant(EnvHandPlant):
    """An :class:`EnvHandPlant` that writes its readiness, episode time, goal time and end into
    the shared block after each reset and each :meth:`step`."""

    def __init__(self, env: Any, shared: Any) -> None:
        super().__init__(env)
        self._shared = shared
        self._publish()

    def _publish(self) -> None:
        with self.lock:
            ready = self.ready
            self._shared[_TIME] = self.env.episode_time if ready else 0.0
            self._shared[_GOAL] = self.env.goal_time if ready else 0.0
            self._shared[_ENDED] = 1.0 if self.outcome is not None else 0.0
            self._shared[_READY] = 1.0 if ready else 0.0

    def begin_episode(
        self, seed: int | None = None, options: Mapping[str, Any] | None = None
    ) -> tuple[dict[str, NDArray[Any]], dict[str, Any]]:
        """Reset the env (:meth:`EnvHandPlant.begin_episode`), not ready meanwhile."""
        self._shared[_READY] = 0.0
        out = super().begin_episode(seed=seed, options=options)
        self._publish()
        return out

    def step(self, dt: float) -> None:
        """Advance (:meth:`EnvHandPlant.step`), then publish the new time."""
        super().step(dt)
        self._publish()
