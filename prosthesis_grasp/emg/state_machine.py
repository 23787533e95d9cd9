"""Trigger state machine for both autonomy modes, with every transition timestamped."""

from __future__ import annotations

import enum
from dataclasses import dataclass

from prosthesis_grasp._checks import check_choice, check_positive
from prosthesis_grasp.emg.commands import AUTONOMY_MODES, Command
from prosthesis_grasp.errors import ConfigError

__all__ = ["TRANSITIONS", "TriggerEvent", "TriggerState", "TriggerStateMachine"]


class TriggerState(enum.IntEnum):
    """Where the grasp stands.

    ``IDLE``: the autonomous module is off; the hand stays open. ``ENGAGED``: initiated, the
    policy pre-shapes on the approach (and, in ``autonomous`` mode, may close). ``CLOSING``: the
    user confirmed (or forced) the closing. ``HOLDING``: the grasp closed. ``RELEASING``: the
    hand opens after a cancel or release, back to ``IDLE`` after the release time.
    """

    IDLE = 0
    ENGAGED = 1
    CLOSING = 2
    HOLDING = 3
    RELEASING = 4


#: (state, input) -> (next state, cause). Inputs are commands or ``"grasp_closed"`` (reported
#: by the environment) or ``"timeout"`` (release time elapsed). Pairs not listed are ignored.
TRANSITIONS: dict[tuple[TriggerState, Command | str], tuple[TriggerState, str]] = {
    (TriggerState.IDLE, Command.COCONTRACT): (TriggerState.ENGAGED, "initiate"),
    (TriggerState.ENGAGED, Command.FLEX): (TriggerState.CLOSING, "confirm"),
    (TriggerState.ENGAGED, Command.EXTEND): (TriggerState.RELEASING, "cancel"),
    (TriggerState.CLOSING, Command.EXTEND): (TriggerState.RELEASING, "cancel"),
    (TriggerState.CLOSING, "grasp_closed"): (TriggerState.HOLDING, "grasp_closed"),
    (TriggerState.HOLDING, Command.EXTEND): (TriggerState.RELEASING, "release"),
    (TriggerState.RELEASING, "timeout"): (TriggerState.IDLE, "released"),
}


@dataclass(frozen=True)
class TriggerEvent:
    """One timestamped transition.

    Attributes:
        time_s: time (s, trigger clock from the last reset).
        source: state before.
        target: state after.
        cause: ``initiate``, ``confirm`` (``close`` in autonomous mode), ``cancel``,
            ``grasp_closed``, ``release`` or ``released``.
    """

    time_s: float
    source: TriggerState
    target: TriggerState
    cause: str


class TriggerStateMachine:
    """The user-in-command grasp state machine (seed 004 chapter 4, Figure 4.1).

    ``confirm`` mode: closing is allowed only after the user's flexion (``CLOSING``) and while
    holding. ``autonomous`` mode: closing is also allowed while ``ENGAGED`` (the policy closes),
    and ``grasp_closed`` from ``ENGAGED`` goes to ``HOLDING``. In both modes an extension cancels
    (``ENGAGED``, ``CLOSING``) or releases (``HOLDING``), and closing is never allowed in
    ``IDLE``: the hand never closes without an initiation.

    Args:
        mode: ``"confirm"`` or ``"autonomous"``.
        release_time_s: time (s) the hand takes to open before ``RELEASING`` returns to
            ``IDLE``. Default 0.5 s: a full Mia thumb stroke takes about 0.5 s (docs/MIA_HAND.md,
            Prensilia driver transmissions).
    """

    def __init__(self, mode: str = "confirm", release_time_s: float = 0.5) -> None:
        self.mode = check_choice("autonomy mode", mode, AUTONOMY_MODES)
        self.release_time_s = check_positive("release time", release_time_s, unit="s")
        self._table = dict(TRANSITIONS)
        if self.mode == "autonomous":
            # The policy closes by itself; a flexion forces the closing.
            self._table[(TriggerState.ENGAGED, Command.FLEX)] = (TriggerState.CLOSING, "close")
            self._table[(TriggerState.ENGAGED, "grasp_closed")] = (
                TriggerState.HOLDING,
                "grasp_closed",
            )
        self.reset()

    def reset(self) -> None:
        """Back to ``IDLE`` at time 0 with an empty event log."""
        self.state = TriggerState.IDLE
        self.time_s = 0.0
        self.events: list[TriggerEvent] = []
        self.cancelled = False
        self._entered_s = 0.0

    @property
    def closing_allowed(self) -> bool:
        """Whether the policy's closing commands may reach the motors now."""
        if self.state is TriggerState.ENGAGED:
            return self.mode == "autonomous"
        return self.state in (TriggerState.CLOSING, TriggerState.HOLDING)

    @property
    def opening_requested(self) -> bool:
        """Whether the hand must open now (after a cancel or a release)."""
        return self.state is TriggerState.RELEASING

    def _fire(self, key: Command | str, time_s: float) -> TriggerEvent | None:
        hit = self._table.get((self.state, key))
        if hit is None:
            return None
        target, cause = hit
        event = TriggerEvent(time_s, self.state, target, cause)
        self.events.append(event)
        self.state = target
        self._entered_s = time_s
        if cause == "initiate":
            self.cancelled = False
        elif cause == "cancel":
            self.cancelled = True
        return event

    def advance_time(self, time_s: float) -> TriggerEvent | None:
        """Move the clock to ``time_s`` (s); end a release whose time has elapsed."""
        if time_s < self.time_s:
            raise ConfigError(f"time must not go back: at {self.time_s!r} s, got {time_s!r} s")
        self.time_s = float(time_s)
        done = self._entered_s + self.release_time_s
        if self.state is TriggerState.RELEASING and self.time_s >= done:
            return self._fire("timeout", done)
        return None

    def handle(self, command: Command, time_s: float) -> TriggerEvent | None:
        """Apply a decoded command at ``time_s`` (s); return the transition, if any."""
        self.advance_time(time_s)
        return self._fire(Command(command), self.time_s)

    def grasp_closed(self, time_s: float) -> TriggerEvent | None:
        """The environment reports that the grasp closed at ``time_s`` (s)."""
        self.advance_time(time_s)
        return self._fire("grasp_closed", self.time_s)
