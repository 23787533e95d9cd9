"""The trigger gate: what the user's EMG trigger lets the finger motors do in one control step.

Without EMG (``emg=None``) the gate is always engaged and passes the agent's velocities through.
With the simulated EMG user, the gate owns the :class:`~prosthesis_grasp.emg.EmgTrigger`:

- ``idle`` (before the user initiates): nothing moves;
- opening requested (cancel, release): the motors are driven open;
- closing not yet allowed (``confirm`` mode before the confirmation): the agent's velocities,
  with each motor's position held within ``preshape_limit`` of its flexion range;
- otherwise: the agent's velocities.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice, check_range
from prosthesis_grasp.emg import (
    AUTONOMY_MODES,
    EmgTrigger,
    EpisodeEvent,
    SimulatedSource,
    TriggerConfig,
    TriggerState,
    UserConfig,
)
from prosthesis_grasp.hands import MotorModel

__all__ = ["EMG_SOURCES", "TriggerGate"]

#: EMG sources a gate accepts (``None``: no EMG, always engaged).
EMG_SOURCES = ("simulated",)


class TriggerGate:
    """Gates the finger motors by the user's EMG trigger (see the module's docstring).

    Arguments:
        motors: the hand's motor model, which :meth:`drive` advances.
        emg: ``None`` (no trigger) or ``"simulated"``.
        autonomy: the trigger's mode (``autonomous`` or ``confirm``).
        preshape_limit: largest closure, as a fraction of each motor's flexion range, while
            closing is not allowed.

    Raises:
        UnknownNameError: an unknown EMG source or autonomy mode.
        ConfigError: ``preshape_limit`` outside [0, 1].
    """

    def __init__(
        self, motors: MotorModel, emg: str | None, autonomy: str, preshape_limit: float
    ) -> None:
        check_choice("autonomy mode", autonomy, AUTONOMY_MODES)
        if emg is not None:
            check_choice("emg source", emg, EMG_SOURCES)
        check_range("pre-shape limit", preshape_limit, 0.0, 1.0)
        self.motors = motors
        self.emg = emg
        self.autonomy = autonomy
        self.preshape_limit = preshape_limit
        spec = motors.spec
        self._low = np.array([m.range[0] for m in spec.motors])
        self._high = np.array([m.range[1] for m in spec.motors])
        self._open = motors.preset_positions("open")
        #: Largest |motor position| (rad) while the trigger allows pre-shaping only.
        self.preshape_span = preshape_limit * np.maximum(np.abs(self._low), np.abs(self._high))
        #: The trigger (made at the first :meth:`reset` with EMG; ``None`` without EMG).
        self.trigger: EmgTrigger | None = None

    def reset(self, rng: np.random.Generator) -> None:
        """Start an episode: the trigger (made once, calibrated on its own fixed seed) reset on
        ``rng``, and told that the approach starts (the user initiates from there)."""
        if self.emg is None:
            return
        if self.trigger is None:
            config = TriggerConfig(mode=self.autonomy)
            source = SimulatedSource(user=UserConfig(autonomy=self.autonomy))
            calibration = source.calibrate(config, np.random.default_rng(0))
            self.trigger = EmgTrigger(config, calibration, source)
        self.trigger.reset(rng)
        self.trigger.notify(EpisodeEvent.APPROACH_STARTED)

    @property
    def state(self) -> TriggerState:
        """The trigger's state (``engaged`` without EMG)."""
        if self.trigger is None:
            return TriggerState.ENGAGED
        return self.trigger.state

    def drive(self, velocity: NDArray[np.float64], dt: float) -> None:
        """Advance the motors ``dt`` seconds under the agent's normalised ``velocity`` (checked
        and clipped to [-1, 1]: the motors do not check it again), as the trigger allows."""
        motors, trigger = self.motors, self.trigger
        if self.state == TriggerState.IDLE:
            return  # before the user's initiation nothing moves
        if trigger is not None and trigger.opening_requested:
            motors.set_position_targets(self._open)
            motors.step(dt)
            return
        motors.advance_velocity(velocity, dt)
        if trigger is not None and not trigger.closing_allowed:
            span = self.preshape_span
            limited = np.clip(motors.positions, -span, span)
            motors.positions = np.clip(limited, self._low, self._high)
            motors.set_position_targets(motors.positions)

    def drive_to(self, targets: NDArray[np.float64], dt: float) -> None:
        """Advance the motors ``dt`` seconds towards the agent's position ``targets`` (rad,
        within the motors' ranges) at their top speeds, as the trigger allows: nothing before
        the user's initiation, the open hand when the user asks to open, the targets held to
        the pre-shape span while closing is not allowed."""
        motors, trigger = self.motors, self.trigger
        if self.state == TriggerState.IDLE:
            return
        if trigger is not None and trigger.opening_requested:
            motors.set_position_targets(self._open)
        elif trigger is not None and not trigger.closing_allowed:
            span = self.preshape_span
            motors.set_position_targets(
                np.clip(np.clip(targets, -span, span), self._low, self._high)
            )
        else:
            motors.set_position_targets(targets)
        motors.step(dt)

    def advance(self, dt: float) -> None:
        """Run the trigger ``dt`` seconds (after the step's physics)."""
        if self.trigger is not None:
            self.trigger.advance(dt)
