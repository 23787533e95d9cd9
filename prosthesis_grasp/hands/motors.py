"""Motor model: motor commands (position or velocity, rad or motor units) to servo targets.

A real prosthetic hand's motors move at bounded speed towards their set-points, and each motor
drives its joints through a mechanical coupling. :class:`MotorModel` keeps the motors' current
set-points, moves them at most ``max_speed`` per second, and maps them through the spec's
couplings to the targets of the MJCF position servos (``data.ctrl``). Mimic couplings need no
target: their equality constraints move the joints.

Commands are checked, never silently clipped: a non-finite value, a wrong shape, a position
outside the motor's range or a velocity outside [-1, 1] raises ``ConfigError``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import as_array, check_choice, check_positive
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hands.spec import HandSpec

__all__ = ["MotorModel"]

Units = Literal["rad", "motor"]


class MotorModel:
    """Speed-limited motors and their couplings for one hand.

    Args:
        spec: the hand.

    Attributes:
        positions: the motors' current set-points (rad), in ``spec.motor_names`` order.
    """

    def __init__(self, spec: HandSpec) -> None:
        self.spec = spec
        self._low = np.array([m.range[0] for m in spec.motors])
        self._high = np.array([m.range[1] for m in spec.motors])
        self._speed = np.array([m.max_speed for m in spec.motors])
        self._units = np.array([m.units_per_rad for m in spec.motors])
        self._servos = spec.servo_couplings()
        self._servo_motor = np.array([spec.motor_names.index(c.motor) for c in self._servos])
        # The servo couplings' laws as arrays, so that servo_targets is one vectorised
        # Coupling.joint_target (same operations per element: gain * f(q) + offset, then a clip
        # whose missing bounds are infinite, which np.clip leaves every value through).
        # Measured: 17.7 -> 4 us per call, called twice per env step (bench/env.py).
        self._servo_gain = np.array([float(c.gain) for c in self._servos])
        self._servo_offset = np.array([float(c.offset) for c in self._servos])
        self._servo_absolute = np.array([c.absolute for c in self._servos], dtype=bool)
        self._servo_low = np.array([-np.inf if c.clip is None else c.clip[0] for c in self._servos])
        self._servo_high = np.array([np.inf if c.clip is None else c.clip[1] for c in self._servos])
        self.positions = np.zeros(len(spec.motors))
        self._targets = np.zeros(len(spec.motors))
        self.reset()

    # ------------------------------------------------------------------------------ state
    @property
    def num_motors(self) -> int:
        """Number of motors (the size of a command)."""
        return len(self.spec.motors)

    @property
    def targets(self) -> NDArray[np.float64]:
        """The position targets the motors move towards (rad), a copy."""
        return self._targets.copy()

    def reset(self, preset: str = "open") -> None:
        """Put every motor at a preset's position at once (no motion), targets included."""
        targets = self.preset_positions(preset)
        self.positions = targets.copy()
        self._targets = targets.copy()

    def preset_positions(self, name: str) -> NDArray[np.float64]:
        """Motor positions (rad) of a preset grasp, in motor order.

        Raises:
            UnknownNameError: listing the presets that exist.
        """
        targets = self.spec.preset(name)
        return np.array([targets[m] for m in self.spec.motor_names])

    def range_closure(self, name: str) -> NDArray[np.float64]:
        """Motor positions (rad) with each motor at the end of its range in the direction of
        preset ``name`` (a motor the preset leaves at zero stays there): the targets of a
        grasp closed as far as the motors go, which on an object stop at contact and press
        with the motors' torque limits.

        Raises:
            UnknownNameError: listing the presets that exist.
        """
        direction = np.sign(self.preset_positions(name))
        return np.where(direction > 0, self._high, np.where(direction < 0, self._low, 0.0))

    # ------------------------------------------------------------------------------ commands
    def _vector(self, name: str, command: ArrayLike | Mapping[str, float]) -> NDArray[np.float64]:
        if isinstance(command, Mapping):
            for key in command:
                check_choice("motor", str(key), self.spec.motor_names)
            missing = [m for m in self.spec.motor_names if m not in command]
            if missing:
                raise ConfigError(
                    f"{name} misses motors {missing}; motors are {list(self.spec.motor_names)}"
                )
            command = [command[m] for m in self.spec.motor_names]
        elif (
            type(command) is np.ndarray
            and command.dtype == np.float64
            and command.shape == self._low.shape
        ):
            # The common case (the environment's per-step command): the same new copy as
            # as_array without its generic conversion; as_array still words the errors.
            # Measured: 4.5 -> 1.5 us per command.
            values = command.copy()
            if np.isfinite(values).all():
                return values
        return as_array(name, command, (self.num_motors,))

    def set_position_targets(
        self, targets: ArrayLike | Mapping[str, float], units: Units = "rad"
    ) -> None:
        """Set the positions the motors move towards at their speed limits.

        Args:
            targets: one value per motor (motor order) or a mapping motor name -> value.
            units: ``rad`` or the hand's own motor ``units`` (``MotorSpec.units_per_rad``).

        Raises:
            ConfigError: wrong shape, non-finite value, or a target outside a motor's range.
            UnknownNameError: a mapping names a motor that does not exist.
        """
        check_choice("unit", units, ("rad", "motor"))
        values = self._vector("motor position target", targets)
        if units == "motor":
            values = values / self._units
        outside = (values < self._low - 1e-9) | (values > self._high + 1e-9)
        if np.any(outside):
            i = int(np.flatnonzero(outside)[0])
            motor = self.spec.motors[i]
            scale = self._units[i] if units == "motor" else 1.0
            raise ConfigError(
                f"motor {motor.name!r} position target {values[i] * scale:g} {units} lies outside "
                f"[{self._low[i] * scale:g}, {self._high[i] * scale:g}] {units}"
            )
        self._targets = np.clip(values, self._low, self._high)

    def set_preset(self, name: str) -> None:
        """Move towards a preset grasp (``open``, ``cylindrical``, ...)."""
        self._targets = self.preset_positions(name)

    def step_velocity(self, command: ArrayLike | Mapping[str, float], dt: float) -> None:
        """Advance by ``dt`` seconds under normalised velocity commands.

        Args:
            command: one value per motor in [-1, 1], a fraction of each motor's ``max_speed``.
            dt: time step (s).

        Raises:
            ConfigError: wrong shape, non-finite, or a value outside [-1, 1].
        """
        check_positive("dt", dt, unit="s")
        values = self._vector("motor velocity command", command)
        outside = np.abs(values) > 1.0
        if outside.any():
            i = int(np.flatnonzero(outside)[0])
            raise ConfigError(
                f"motor {self.spec.motor_names[i]!r} velocity command must lie in [-1, 1] "
                f"(a fraction of {self._speed[i]:.3g} rad/s); got {values[i]:g}"
            )
        self.advance_velocity(values, dt)

    def advance_velocity(self, values: NDArray[np.float64], dt: float) -> None:
        """:meth:`step_velocity` for a command and ``dt`` its caller has checked (finite values
        in [-1, 1], ``dt > 0``): the environment's per-step path, which checks its action once.
        Measured: 18 -> 6 us per env step (bench/env.py)."""
        # ndarray.clip is np.clip without its dispatch layer (same ufunc); measured 1.5 -> 0.6 us.
        self.positions = (self.positions + values * self._speed * dt).clip(self._low, self._high)
        self._targets = self.positions.copy()

    def step(self, dt: float) -> None:
        """Advance by ``dt`` seconds towards the position targets at each motor's max speed."""
        check_positive("dt", dt, unit="s")
        max_move = self._speed * dt
        self.positions = self.positions + np.clip(
            self._targets - self.positions, -max_move, max_move
        )

    # ------------------------------------------------------------------------------ outputs
    def servo_targets(self, positions: ArrayLike | None = None) -> NDArray[np.float64]:
        """Targets (rad) of the MJCF position servos, in actuator order, for motor positions
        (default: the current set-points)."""
        q = self.positions if positions is None else self._vector("motor positions", positions)
        return self._servo_law(np.asarray(q, dtype=np.float64))

    def _servo_law(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """Coupling.joint_target of every servo coupling, vectorised."""
        q = q[self._servo_motor]
        value = self._servo_gain * np.where(self._servo_absolute, np.abs(q), q) + self._servo_offset
        return value.clip(self._servo_low, self._servo_high)

    def joint_targets(self, positions: ArrayLike | None = None) -> dict[str, float]:
        """Target angle (rad) of every joint, mimic joints included, for motor positions."""
        q = self.positions if positions is None else self._vector("motor positions", positions)
        names = self.spec.motor_names
        out: dict[str, float] = {}
        for c in self.spec.couplings:
            if c.mechanism == "servo":
                out[c.joint] = float(c.joint_target(q[names.index(c.motor)]))
        for c in self.spec.couplings:
            if c.mechanism == "mimic" and c.mimic_of is not None:
                out[c.joint] = c.gain * out[c.mimic_of] + c.offset
        return out

    def to_motor_units(self, radians: ArrayLike) -> NDArray[np.float64]:
        """Motor positions in the hand's own units."""
        return self._vector("motor positions", radians) * self._units
