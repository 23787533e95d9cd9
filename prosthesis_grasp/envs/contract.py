"""The policy's observation contract: one definition of what a grasp policy observes and does.

:class:`ObservationContract` fixes the observation's keys, shapes and dtypes, the point counts
and label channels of the fused cloud, the motors (names, ranges in rad, top speeds in rad/s)
that normalise proprioception, the trigger states of the task one-hot, the control rate and the
action's meaning. :class:`~prosthesis_grasp.envs.MiaGraspEnv` builds its observation space and
its proprioception and task vectors from it (``env.contract``); a trained policy carries the
contract of its env (``contract.json`` beside its ``model.zip``) and refuses an observation that
breaks it; the hardware bridge builds its observation from a real hand's readings with
:meth:`ObservationContract.observation`, so that sim and bridge cannot drift apart.

The observation (``docs/DESIGN.md``, Observation):

====================  ===========================================================================
key                   value
====================  ===========================================================================
``points``            ``(n_observed + n_imagined, 3 + L)`` float32: the fused cloud in the hand
                      frame (m), x, y, z, then the label channel(s) (``onehot``, L = 2: ``[1, 0]``
                      observed, ``[0, 1]`` imagined, ``[0, 0]`` padding; ``scalar``, L = 1:
                      +1, -1, 0); observed rows first.
``proprio``           ``(2 * motors,)`` float32: motor positions normalised to [-1, 1] over each
                      range (``2 (q - low) / (high - low) - 1``), then velocities as fractions of
                      top speed; each clipped to [-1, 1].
``task``              ``(2 + trigger states,)`` float32: the approach phase
                      ``min(t / t_goal, 1)`` (1 when ``t_goal <= 0``), the time to the goal
                      ``max(t_goal - t, 0)`` (s), then the one-hot trigger state.
====================  ===========================================================================

The action: ``(n_actions,)`` values in [-1, 1], the first one per motor, in one of two modes
(``action_mode``): ``motor_velocity_fraction``, a velocity as a fraction of that motor's top
speed, held for one control period (``1 / control_hz`` s); ``motor_position_fraction``, a
position target over the motor's range (``low + (a + 1) (high - low) / 2``), which the motor
moves to at its top speed, as the Mia's firmware does with its position commands. With the
wrist correction three more, the wrist's rotation rates (fractions of 1 rad/s).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from gymnasium import spaces
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp.emg import TriggerState
from prosthesis_grasp.errors import ConfigError, DataFormatError, ObservationMismatchError
from prosthesis_grasp.perception.fusion import LABEL_MODES, label_channels

if TYPE_CHECKING:
    from prosthesis_grasp.hands import HandSpec

__all__ = [
    "ACTIONS",
    "ACTION_MODES",
    "CONTRACT_FILE",
    "CONTRACT_FORMAT",
    "CONTRACT_VERSION",
    "OBSERVATION_KEYS",
    "ObservationContract",
    "check_arrays",
]

#: The file a policy's contract is saved in, beside its ``model.zip``.
CONTRACT_FILE = "contract.json"
#: The ``format`` tag of a contract file.
CONTRACT_FORMAT = "prosthesis_grasp.observation_contract"
#: The contract file's format version (this library reads and writes this version).
CONTRACT_VERSION = 1
#: The keys of a contract's observation, in order.
OBSERVATION_KEYS = ("points", "proprio", "task")
#: Meanings of the action: ``motor_velocity_fraction``, each motor's velocity as a fraction of
#: its top speed, held for one control period; ``motor_position_fraction``, each motor's
#: position target over its range, reached at its top speed.
ACTION_MODES = ("motor_velocity_fraction", "motor_position_fraction")
#: The env's ``action=`` names and the action modes they mean.
ACTIONS = {"velocity": "motor_velocity_fraction", "position": "motor_position_fraction"}
#: The dtype of every key.
_DTYPE = np.dtype(np.float32)


def _shape_text(shape: tuple[int, ...]) -> str:
    return str(tuple(shape))


def _expected_text(expected: Mapping[str, tuple[tuple[int, ...], np.dtype[Any]]]) -> str:
    """``'points' (320, 5) float32, 'proprio' (6,) float32, ...``."""
    return ", ".join(
        f"{key!r} {_shape_text(shape)} {dtype}" for key, (shape, dtype) in expected.items()
    )


def check_arrays(
    observation: Any,
    expected: Mapping[str, tuple[tuple[int, ...], np.dtype[Any]]],
    *,
    batch: bool | None = False,
    extra: bool = False,
    taker: str = "the observation contract",
    hint: str = "",
) -> dict[str, NDArray[Any]]:
    """Check a dict observation's keys, shapes and dtypes against ``expected``.

    Args:
        observation: the observation.
        expected: key -> (shape, dtype) of one observation.
        batch: ``False``: one observation; ``True``: a batch ``(n, *shape)``; ``None``: either.
        extra: whether keys outside ``expected`` are allowed (they are left out of the result).
        taker: who takes the observation, for the messages (``policy 'shipped'``).
        hint: what to do about a mismatch, appended to each message (but that of an
            observation that is not a dict).

    Returns:
        The expected keys' values (as arrays), in ``expected``'s order.

    Raises:
        ObservationMismatchError: not a dict, a key missing or extra, a shape or dtype other
            than ``expected``'s; the message names the key, what was expected and what came.
    """
    tail = f"; {hint}" if hint else ""
    if not isinstance(observation, Mapping):
        raise ObservationMismatchError(
            f"{taker} takes a dict observation with keys {', '.join(expected)}; got "
            f"{type(observation).__name__}",
            expected=tuple(expected),
            got=type(observation).__name__,
        )
    missing = [key for key in expected if key not in observation]
    if missing:
        raise ObservationMismatchError(
            f"observation lacks {', '.join(map(repr, missing))}; {taker} takes "
            f"{_expected_text(expected)}{tail}",
            key=missing[0],
            expected=_expected_text(expected),
            got="no such key",
        )
    if not extra:
        unknown = [str(key) for key in observation if key not in expected]
        if unknown:
            raise ObservationMismatchError(
                f"observation has key(s) {', '.join(map(repr, unknown))} that {taker} does not "
                f"take; it takes {_expected_text(expected)}{tail}",
                key=unknown[0],
                expected=tuple(expected),
                got=unknown[0],
            )
    selected: dict[str, NDArray[Any]] = {}
    for key, (want, dtype) in expected.items():
        value = np.asarray(observation[key])
        shape = tuple(value.shape)
        single = shape == want
        batched = len(shape) == len(want) + 1 and shape[1:] == want
        if not ((single and batch is not True) or (batched and batch is not False)):
            if batch is None:
                accepted = f"{_shape_text(want)} (or a batch (n, {', '.join(map(str, want))}))"
            elif batch:
                accepted = f"a batch (n, {', '.join(map(str, want))})"
            else:
                accepted = _shape_text(want)
            raise ObservationMismatchError(
                f"observation {key!r} has shape {_shape_text(shape)}; {taker} takes "
                f"{accepted}{tail}",
                key=key,
                expected=want,
                got=shape,
            )
        if value.dtype != dtype:
            raise ObservationMismatchError(
                f"observation {key!r} has dtype {value.dtype}; {taker} takes {dtype}{tail}",
                key=key,
                expected=str(dtype),
                got=str(value.dtype),
            )
        selected[key] = value
    return selected


def _finite_vector(name: str, value: ArrayLike, size: int, what: str) -> list[float]:
    """``value`` as ``size`` finite Python floats."""
    array = np.asarray(value, dtype=np.float64)
    if array.shape != (size,):
        raise ConfigError(f"{name} must hold {size} values ({what}); got shape {array.shape}")
    values: list[float] = array.tolist()
    if not all(math.isfinite(v) for v in values):
        raise ConfigError(f"{name} must be finite; got {values}")
    return values


def _finite_float(name: str, value: float) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a number; got {value!r}") from None
    if not math.isfinite(number):
        raise ConfigError(f"{name} must be finite; got {value!r}")
    return number


@dataclass(frozen=True)
class ObservationContract:
    """What a grasp policy observes and what its actions mean (module docstring).

    Attributes:
        n_observed: observed (camera) rows of the cloud.
        n_imagined: imagined (hand model) rows of the cloud.
        motor_names: the motors, in action and proprioception order.
        motor_ranges: each motor's (lower, upper) position, rad.
        motor_max_speeds: each motor's top speed, rad/s.
        control_hz: the control rate, Hz (one observation and one action per period).
        hand: the hand model's name.
        label_mode: the cloud's label channels, ``onehot`` or ``scalar``.
        trigger_states: the trigger states of the task one-hot, in order (lower-case names).
        n_actions: the action's size: one velocity per motor, three wrist rates with the
            wrist correction (0, the default, gives one per motor).
        action_mode: the action's meaning (:data:`ACTION_MODES`).
        version: the format version (:data:`CONTRACT_VERSION`).

    Raises:
        ConfigError: a count below zero, no points, motor tuples of different lengths, a range
            with lower >= upper, a top speed <= 0, an unknown mode or trigger state, a control
            rate <= 0, fewer actions than motors, or another format version.
    """

    n_observed: int
    n_imagined: int
    motor_names: tuple[str, ...]
    motor_ranges: tuple[tuple[float, float], ...]
    motor_max_speeds: tuple[float, ...]
    control_hz: float
    hand: str = "mia_right"
    label_mode: str = "onehot"
    trigger_states: tuple[str, ...] = field(
        default_factory=lambda: tuple(state.name.lower() for state in TriggerState)
    )
    n_actions: int = 0
    action_mode: str = ACTION_MODES[0]
    version: int = CONTRACT_VERSION

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        for name in ("n_observed", "n_imagined", "n_actions", "version"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 0:
                raise ConfigError(f"contract {name} must be an integer >= 0; got {value!r}")
            set_(self, name, int(value))
        if self.n_observed + self.n_imagined < 1:
            raise ConfigError(
                f"contract needs at least one point; got n_observed {self.n_observed} and "
                f"n_imagined {self.n_imagined}"
            )
        if self.version != CONTRACT_VERSION:
            raise ConfigError(
                f"contract format version {self.version} is not supported; this library reads "
                f"version {CONTRACT_VERSION}"
            )
        if self.label_mode not in LABEL_MODES:
            raise ConfigError(
                f"contract label_mode {self.label_mode!r} is unknown; accepted: "
                f"{', '.join(LABEL_MODES)}"
            )
        if self.action_mode not in ACTION_MODES:
            raise ConfigError(
                f"contract action_mode {self.action_mode!r} is unknown; accepted: "
                f"{', '.join(ACTION_MODES)}"
            )
        names = tuple(str(n) for n in self.motor_names)
        ranges = tuple((float(lo), float(hi)) for lo, hi in self.motor_ranges)
        speeds = tuple(float(s) for s in self.motor_max_speeds)
        if not names or not len(names) == len(ranges) == len(speeds):
            raise ConfigError(
                "contract motor_names, motor_ranges and motor_max_speeds must name the same "
                f"motors (at least one); got {len(names)} names, {len(ranges)} ranges and "
                f"{len(speeds)} speeds"
            )
        for name, (low, high), speed in zip(names, ranges, speeds, strict=True):
            if not (math.isfinite(low) and math.isfinite(high) and low < high):
                raise ConfigError(
                    f"contract motor {name!r} range must be finite with lower < upper (rad); "
                    f"got {(low, high)}"
                )
            if not (math.isfinite(speed) and speed > 0.0):
                raise ConfigError(
                    f"contract motor {name!r} max speed must be > 0 rad/s; got {speed}"
                )
        set_(self, "motor_names", names)
        set_(self, "motor_ranges", ranges)
        set_(self, "motor_max_speeds", speeds)
        states = tuple(str(s) for s in self.trigger_states)
        known = [state.name.lower() for state in TriggerState]
        if sorted(states) != sorted(known):
            raise ConfigError(
                f"contract trigger_states must name each trigger state once; got "
                f"{list(states)}, expected an order of {', '.join(known)}"
            )
        set_(self, "trigger_states", states)
        rate = float(self.control_hz)
        if not (math.isfinite(rate) and rate > 0.0):
            raise ConfigError(f"contract control_hz must be > 0 Hz; got {self.control_hz!r}")
        set_(self, "control_hz", rate)
        if self.n_actions == 0:
            set_(self, "n_actions", len(names))
        elif self.n_actions < len(names):
            raise ConfigError(
                f"contract n_actions must be at least the {len(names)} motors; got {self.n_actions}"
            )
        # Python-float constants of proprio_values() (see its docstring).
        set_(self, "_low", [r[0] for r in ranges])
        set_(self, "_span", [r[1] - r[0] for r in ranges])
        set_(self, "_speed", list(speeds))
        set_(self, "_trigger_index", {name: i for i, name in enumerate(states)})

    # ------------------------------------------------------------------------------ building
    @classmethod
    def for_env(
        cls,
        hand: HandSpec,
        n_points: int,
        n_imagined: int,
        control_hz: float,
        *,
        wrist_correction: bool = False,
        label_mode: str = "onehot",
        action: str = "velocity",
    ) -> ObservationContract:
        """The contract of a :class:`~prosthesis_grasp.envs.MiaGraspEnv` with these arguments:
        ``hand``'s motors, ``n_points`` observed and ``n_imagined`` imagined points, one
        action per motor (three more with ``wrist_correction``), velocities or positions
        (``action``, a key of :data:`ACTIONS`).

        Raises:
            UnknownNameError: an ``action`` that is not a key of :data:`ACTIONS`.
        """
        from prosthesis_grasp._checks import check_choice

        check_choice("action", action, ACTIONS)
        motors = hand.motors
        return cls(
            n_observed=n_points,
            n_imagined=n_imagined,
            motor_names=tuple(m.name for m in motors),
            motor_ranges=tuple((float(m.range[0]), float(m.range[1])) for m in motors),
            motor_max_speeds=tuple(float(m.max_speed) for m in motors),
            control_hz=control_hz,
            hand=hand.name,
            label_mode=label_mode,
            n_actions=len(motors) + (3 if wrist_correction else 0),
            action_mode=ACTIONS[action],
        )

    @classmethod
    def for_env_kwargs(cls, env_kwargs: Mapping[str, Any]) -> ObservationContract:
        """The contract of ``MiaGraspEnv(**env_kwargs)`` (a training config's ``env_kwargs``),
        the env's defaults filling what ``env_kwargs`` leaves out, without building the env.

        Raises:
            UnknownNameError: an unknown hand.
            ConfigError: a value the contract refuses.
        """
        import inspect

        from prosthesis_grasp.envs.mia_grasp import MiaGraspEnv
        from prosthesis_grasp.hands import get_hand

        defaults = {
            name: p.default
            for name, p in inspect.signature(MiaGraspEnv.__init__).parameters.items()
            if p.default is not inspect.Parameter.empty
        }
        values = {**defaults, **dict(env_kwargs)}
        return cls.for_env(
            get_hand(str(values["hand"])),
            values["n_points"],
            values["n_imagined"],
            values["control_hz"],
            wrist_correction=bool(values["wrist_correction"]),
            action=str(values["action"]),
        )

    # ------------------------------------------------------------------------------ shapes
    @property
    def n_motors(self) -> int:
        """The motors."""
        return len(self.motor_names)

    @property
    def n_points(self) -> int:
        """Rows of the cloud: observed, then imagined."""
        return self.n_observed + self.n_imagined

    @property
    def control_dt(self) -> float:
        """The control period, s."""
        return 1.0 / self.control_hz

    @property
    def shapes(self) -> dict[str, tuple[int, ...]]:
        """Each key's shape (one observation)."""
        return {
            "points": (self.n_points, 3 + label_channels(self.label_mode)),
            "proprio": (2 * self.n_motors,),
            "task": (2 + len(self.trigger_states),),
        }

    @property
    def dtypes(self) -> dict[str, np.dtype[Any]]:
        """Each key's dtype (float32 throughout)."""
        return dict.fromkeys(OBSERVATION_KEYS, _DTYPE)

    def space(self) -> spaces.Dict:
        """The observation space (a new ``gymnasium.spaces.Dict`` of Boxes)."""
        shapes = self.shapes
        return spaces.Dict(
            {
                "points": spaces.Box(-np.inf, np.inf, shapes["points"], dtype=np.float32),
                "proprio": spaces.Box(-1.0, 1.0, shapes["proprio"], dtype=np.float32),
                "task": spaces.Box(-np.inf, np.inf, shapes["task"], dtype=np.float32),
            }
        )

    def action_space(self) -> spaces.Box:
        """The action space: a new ``Box(-1, 1, (n_actions,))``."""
        return spaces.Box(-1.0, 1.0, (self.n_actions,), dtype=np.float32)

    # ------------------------------------------------------------------------------ comparing
    def differences(self, other: ObservationContract) -> list[str]:
        """The fields in which ``other`` differs from this contract, each as
        ``"name other's value (this one: value)"``."""
        found = []
        for f in fields(self):
            mine, theirs = getattr(self, f.name), getattr(other, f.name)
            if mine != theirs:
                found.append(f"{f.name} {theirs!r} (this one: {mine!r})")
        return found

    def require_compatible(self, other: ObservationContract, who: str) -> None:
        """Refuse ``other`` (a policy's contract, ``who`` naming it) unless it is this contract
        (the observation this side builds).

        Raises:
            ObservationMismatchError: listing each field that differs.
        """
        found = self.differences(other)
        if found:
            raise ObservationMismatchError(
                f"{who} takes another observation than the one built here: "
                f"{'; '.join(found)}; build the observation with the policy's contract (its env "
                "settings: policy.make_env(), or the env_kwargs of its config.yaml)",
                expected=self,
                got=other,
            )

    # ------------------------------------------------------------------------------ values
    def proprio_values(
        self, positions: Sequence[float], velocities: Sequence[float]
    ) -> list[float]:
        """:meth:`proprio` on Python floats, as float64 values in a list (the env's step path).

        Per motor on Python floats: the same IEEE operations in the same order as the array
        expressions they replace (``2 (q - low) / (high - low) - 1``, ``qdot / speed``, then
        np.clip's rule), without some twenty numpy calls on 3-element arrays: 15 us per step of
        the observation's own time against 37 us for the array expressions (bench/env.py).
        No checks: :meth:`proprio` checks its input.
        """
        low: list[float] = self._low  # type: ignore[attr-defined]
        span: list[float] = self._span  # type: ignore[attr-defined]
        speed: list[float] = self._speed  # type: ignore[attr-defined]
        values = [2.0 * (q - lo) / s - 1.0 for q, lo, s in zip(positions, low, span, strict=True)]
        values.extend(v / s for v, s in zip(velocities, speed, strict=True))
        # np.clip(x, -1, 1) of one value: NaN and -0.0 pass through.
        return [-1.0 if v < -1.0 else (1.0 if v > 1.0 else v) for v in values]

    def proprio(
        self, motor_positions_rad: ArrayLike, motor_velocities_rad_s: ArrayLike
    ) -> NDArray[np.float32]:
        """The ``proprio`` vector of the motors' signed positions (rad) and signed velocities
        (rad/s), as a hand's encoders report them, in :attr:`motor_names` order (the index
        motor's sign: < 0 opposes the thumb).

        The env observes each motor's primary joint: its position signed by the motor (the
        finger flexes by ``|q|`` either way) and the joint's own velocity. For a motor with a
        signed range (the index) that velocity is the finger's flexion rate, ``sign(q)`` times
        the motor's velocity; this method converts a reported motor velocity to it.

        Raises:
            ConfigError: not one finite value per motor.
        """
        what = ", ".join(self.motor_names)
        q = _finite_vector("motor_positions_rad", motor_positions_rad, self.n_motors, what)
        v = _finite_vector("motor_velocities_rad_s", motor_velocities_rad_s, self.n_motors, what)
        flexion = [
            (-vi if qi < 0.0 else vi) if lo < 0.0 else vi
            for qi, vi, (lo, _) in zip(q, v, self.motor_ranges, strict=True)
        ]
        return np.array(self.proprio_values(q, flexion), dtype=np.float32)

    def trigger_index(self, trigger_state: TriggerState | int | str) -> int:
        """The position of ``trigger_state`` (a TriggerState, its lower-case name, or its
        value) in the task one-hot.

        Raises:
            ConfigError: not a trigger state.
        """
        index: dict[str, int] = self._trigger_index  # type: ignore[attr-defined]
        if isinstance(trigger_state, TriggerState):
            return index[trigger_state.name.lower()]
        if isinstance(trigger_state, str):
            if trigger_state.lower() in index:
                return index[trigger_state.lower()]
        elif isinstance(trigger_state, int | np.integer) and not isinstance(trigger_state, bool):
            try:
                return index[TriggerState(int(trigger_state)).name.lower()]
            except ValueError:
                pass
        raise ConfigError(
            f"trigger state {trigger_state!r} is unknown; accepted: "
            f"{', '.join(self.trigger_states)} (or a TriggerState)"
        )

    def task(
        self, time_s: float, goal_time_s: float, trigger_state: TriggerState | int | str
    ) -> NDArray[np.float32]:
        """The ``task`` vector: the approach phase ``min(t / t_goal, 1)`` (1 when
        ``t_goal <= 0``), the time to the goal ``max(t_goal - t, 0)`` (s), the one-hot trigger
        state.

        Raises:
            ConfigError: a time that is not finite, or an unknown trigger state.
        """
        index = self.trigger_index(trigger_state)
        time = _finite_float("time_s", time_s)
        t_goal = _finite_float("goal_time_s", goal_time_s)
        phase = min(time / t_goal, 1.0) if t_goal > 0 else 1.0
        # Built in float32 directly: a Python float assigned to a float32 array rounds as
        # astype does.
        task = np.zeros(2 + len(self.trigger_states), dtype=np.float32)
        task[0] = phase
        task[1] = max(t_goal - time, 0.0)
        task[2 + index] = 1.0
        return task

    def _label_columns(self) -> tuple[int, int, float, float]:
        """(observed column, imagined column, observed value, imagined value)."""
        if self.label_mode == "onehot":
            return 3, 4, 1.0, 1.0
        return 3, 3, 1.0, -1.0

    def fit_points(self, cloud: ArrayLike) -> NDArray[np.float32]:
        """Resample a fused cloud of any length to the contract's ``n_observed`` observed then
        ``n_imagined`` imagined rows (evenly spaced picks, repeated when there are fewer), the
        layout the policy was trained on. A kind with no rows at all (the camera saw nothing)
        becomes the env's padding: zero rows with the labels 0.

        Raises:
            ConfigError: the cloud is not ``(N, 3 + label channels)``.
        """
        width = 3 + label_channels(self.label_mode)
        array = np.asarray(cloud)
        if array.ndim != 2 or array.shape[1] != width:
            raise ConfigError(
                f"a fused {self.label_mode} cloud has shape (N, {width}); got {array.shape}"
            )
        obs_col, img_col, obs_value, img_value = self._label_columns()
        parts = []
        for column, value, count in (
            (obs_col, obs_value, self.n_observed),
            (img_col, img_value, self.n_imagined),
        ):
            if count == 0:
                continue
            rows = array[array[:, column] * value > 0.5]
            if len(rows) == 0:  # the env's padding: zero rows with the labels 0
                parts.append(np.zeros((count, width), np.float32))
                continue
            picks = np.floor(np.arange(count) * (len(rows) / count)).astype(np.intp)
            parts.append(rows[picks])
        return np.concatenate(parts).astype(np.float32, copy=False)

    def observation(
        self,
        points: ArrayLike,
        motor_positions_rad: ArrayLike,
        motor_velocities_rad_s: ArrayLike,
        time_s: float,
        goal_time_s: float,
        trigger_state: TriggerState | int | str,
    ) -> dict[str, NDArray[np.float32]]:
        """The observation of a fused cloud and the hand's state, checked (:meth:`check`).

        ``points`` of the contract's shape is taken as it is (the env's own cloud, padding
        rows included); a cloud of another length is resampled by :meth:`fit_points`.

        Raises:
            ConfigError: bad input (see :meth:`fit_points`, :meth:`proprio`, :meth:`task`).
            ObservationMismatchError: the result breaks the contract (labels not one-hot).
        """
        cloud = np.asarray(points)
        if cloud.shape == self.shapes["points"]:
            cloud = cloud.astype(np.float32)
        else:
            cloud = self.fit_points(cloud)
        obs = {
            "points": cloud,
            "proprio": self.proprio(motor_positions_rad, motor_velocities_rad_s),
            "task": self.task(time_s, goal_time_s, trigger_state),
        }
        self.check(obs)
        return obs

    # ------------------------------------------------------------------------------ checking
    def check(
        self,
        observation: Any,
        *,
        batch: bool | None = False,
        extra: bool = False,
        taker: str = "the observation contract",
        hint: str = "",
    ) -> dict[str, NDArray[Any]]:
        """Check an observation against the contract: its keys, shapes, dtypes and the cloud's
        label columns (observed rows labelled observed or padding, imagined rows imagined or
        padding).

        Args:
            observation: the observation (a dict).
            batch: ``False``: one observation; ``True``: a batch; ``None``: either.
            extra: whether keys beyond the contract's are allowed (left out of the result).
            taker: who takes the observation, for the messages.
            hint: what to do about a mismatch, appended to every message.

        Returns:
            The contract's keys of ``observation`` (as arrays).

        Raises:
            ObservationMismatchError: naming the key, what was expected and what came.
        """
        shapes, dtypes = self.shapes, self.dtypes
        expected = {key: (shapes[key], dtypes[key]) for key in OBSERVATION_KEYS}
        selected = check_arrays(
            observation, expected, batch=batch, extra=extra, taker=taker, hint=hint
        )
        self._check_labels(selected["points"], taker, hint)
        return selected

    def _check_labels(self, points: NDArray[Any], taker: str, hint: str) -> None:
        """Refuse label columns other than the contract's layout."""
        n_obs = self.n_observed
        if self.label_mode == "onehot":
            labels = points[..., 3:5]
            first, second = labels[..., 0], labels[..., 1]
            zero_first, zero_second = first == 0.0, second == 0.0
            good = np.concatenate(
                [
                    ((first[..., :n_obs] == 1.0) | zero_first[..., :n_obs])
                    & zero_second[..., :n_obs],
                    zero_first[..., n_obs:]
                    & ((second[..., n_obs:] == 1.0) | zero_second[..., n_obs:]),
                ],
                axis=-1,
            )
            layout = "one-hot labels in columns 3-4: [1, 0] observed"
            values = "[0, 1] imagined"
            padding = "[0, 0] padding"
        else:
            label = points[..., 3]
            good = np.concatenate(
                [
                    (label[..., :n_obs] == 1.0) | (label[..., :n_obs] == 0.0),
                    (label[..., n_obs:] == -1.0) | (label[..., n_obs:] == 0.0),
                ],
                axis=-1,
            )
            layout = "scalar labels in column 3: +1 observed"
            values = "-1 imagined"
            padding = "0 padding"
        if bool(good.all()):
            return
        where = tuple(int(i) for i in np.argwhere(~good)[0])
        row = where[-1]
        item = f" of batch item {where[0]}" if len(where) > 1 else ""
        got = [float(x) for x in points[where][3:]]
        n = self.n_points
        observed = f"rows 0-{n_obs - 1}" if n_obs else "no rows"
        imagined = f"rows {n_obs}-{n - 1}" if n > n_obs else "no rows"
        tail = f"; {hint}" if hint else ""
        raise ObservationMismatchError(
            f"observation 'points' row {row}{item} has labels {got}; {taker} takes {layout} "
            f"({observed}), {values} ({imagined}), {padding}{tail}",
            key="points",
            expected=layout,
            got=got,
        )

    def velocities(self, action: ArrayLike) -> NDArray[np.float64]:
        """The motor velocities (rad/s) a velocity action asks for: its first ``n_motors``
        values, clipped to [-1, 1], times each motor's top speed (held for one control period).

        Raises:
            ConfigError: not ``n_actions`` finite values, or a contract of position actions.
        """
        self._check_mode("motor_velocity_fraction", "velocities")
        values = _finite_vector("action", action, self.n_actions, "the contract's actions")
        clipped = np.clip(np.array(values[: self.n_motors]), -1.0, 1.0)
        return clipped * np.array(self.motor_max_speeds)

    def positions(self, action: ArrayLike) -> NDArray[np.float64]:
        """The motor position targets (rad) a position action asks for: its first ``n_motors``
        values, clipped to [-1, 1], mapped onto each motor's range.

        Raises:
            ConfigError: not ``n_actions`` finite values, or a contract of velocity actions.
        """
        self._check_mode("motor_position_fraction", "positions")
        values = _finite_vector("action", action, self.n_actions, "the contract's actions")
        clipped = np.clip(np.array(values[: self.n_motors]), -1.0, 1.0)
        low = np.array([r[0] for r in self.motor_ranges])
        return low + (clipped + 1.0) * 0.5 * np.array(self._span)  # type: ignore[attr-defined]

    def _check_mode(self, mode: str, method: str) -> None:
        if self.action_mode != mode:
            raise ConfigError(
                f"the contract's actions are {self.action_mode}; {method}() reads {mode} actions"
            )

    # ------------------------------------------------------------------------------ files
    def to_dict(self) -> dict[str, Any]:
        """The contract as JSON-ready data (the layout of ``contract.json``)."""
        shapes = self.shapes
        return {
            "format": CONTRACT_FORMAT,
            "version": self.version,
            "hand": self.hand,
            "control_hz": self.control_hz,
            "points": {
                "n_observed": self.n_observed,
                "n_imagined": self.n_imagined,
                "label_mode": self.label_mode,
                "frame": "hand",
                "unit": "m",
            },
            "motors": [
                {"name": name, "range_rad": list(rng), "max_speed_rad_s": speed}
                for name, rng, speed in zip(
                    self.motor_names, self.motor_ranges, self.motor_max_speeds, strict=True
                )
            ],
            "trigger_states": list(self.trigger_states),
            "action": {"mode": self.action_mode, "size": self.n_actions},
            "observation": {
                key: {"shape": list(shapes[key]), "dtype": str(_DTYPE)} for key in OBSERVATION_KEYS
            },
        }

    @classmethod
    def from_dict(cls, data: Any, source: str = "observation contract") -> ObservationContract:
        """The contract of :meth:`to_dict`'s data; ``source`` names it in the messages (the
        file).

        Raises:
            DataFormatError: a field missing or of the wrong type or value, naming the field; a
                format or version this library does not read; an ``observation`` section that
                disagrees with the fields.
        """

        def fault(field_name: str, message: str) -> DataFormatError:
            return DataFormatError(f"{source}: field {field_name!r} {message}")

        def get(mapping: Any, key: str, path: str, kind: type | tuple[type, ...]) -> Any:
            if not isinstance(mapping, Mapping):
                raise fault(path.rsplit(".", 1)[0], f"must be a mapping; got {mapping!r}")
            if key not in mapping:
                raise fault(path, "is missing")
            value = mapping[key]
            if isinstance(value, bool) and bool not in (
                kind if isinstance(kind, tuple) else (kind,)
            ):
                raise fault(path, f"must be {_kind_name(kind)}; got {value!r}")
            if not isinstance(value, kind):
                raise fault(path, f"must be {_kind_name(kind)}; got {value!r}")
            return value

        if not isinstance(data, Mapping):
            raise DataFormatError(f"{source}: must be a JSON object; got {type(data).__name__}")
        tag = get(data, "format", "format", str)
        if tag != CONTRACT_FORMAT:
            raise fault("format", f"must be {CONTRACT_FORMAT!r}; got {tag!r}")
        version = get(data, "version", "version", int)
        if version != CONTRACT_VERSION:
            raise fault(
                "version",
                f"is {version}; this library reads version {CONTRACT_VERSION} (a newer "
                "prosthesis_grasp wrote the file)"
                if version > CONTRACT_VERSION
                else f"is {version}; this library reads version {CONTRACT_VERSION}",
            )
        points = get(data, "points", "points", Mapping)
        for key, fixed in (("frame", "hand"), ("unit", "m")):
            if key in points and points[key] != fixed:
                raise fault(f"points.{key}", f"must be {fixed!r}; got {points[key]!r}")
        motors = get(data, "motors", "motors", list)
        names, ranges, speeds = [], [], []
        for i, motor in enumerate(motors):
            names.append(get(motor, "name", f"motors[{i}].name", str))
            rng = get(motor, "range_rad", f"motors[{i}].range_rad", list)
            if len(rng) != 2 or not all(
                isinstance(x, int | float) and not isinstance(x, bool) for x in rng
            ):
                raise fault(f"motors[{i}].range_rad", f"must be [lower, upper] in rad; got {rng!r}")
            ranges.append((float(rng[0]), float(rng[1])))
            speeds.append(
                float(get(motor, "max_speed_rad_s", f"motors[{i}].max_speed_rad_s", (int, float)))
            )
        states = get(data, "trigger_states", "trigger_states", list)
        action = get(data, "action", "action", Mapping)
        try:
            contract = cls(
                n_observed=get(points, "n_observed", "points.n_observed", int),
                n_imagined=get(points, "n_imagined", "points.n_imagined", int),
                motor_names=tuple(names),
                motor_ranges=tuple(ranges),
                motor_max_speeds=tuple(speeds),
                control_hz=float(get(data, "control_hz", "control_hz", (int, float))),
                hand=get(data, "hand", "hand", str),
                label_mode=get(points, "label_mode", "points.label_mode", str),
                trigger_states=tuple(str(s) for s in states),
                n_actions=get(action, "size", "action.size", int),
                action_mode=get(action, "mode", "action.mode", str),
                version=version,
            )
        except ConfigError as exc:
            raise DataFormatError(f"{source}: {exc}") from None
        if "observation" in data:
            written = data["observation"]
            derived = contract.to_dict()["observation"]
            if written != derived:
                raise fault(
                    "observation",
                    f"disagrees with the other fields: it says {written!r}, they give {derived!r}",
                )
        return contract

    def save(self, path: str | Path) -> Path:
        """Write the contract as JSON to ``path`` (a ``contract.json``, or a folder to hold
        one); returns the file."""
        target = Path(path)
        if target.is_dir():
            target = target / CONTRACT_FILE
        target.write_text(json.dumps(self.to_dict(), indent=2) + "\n", encoding="utf-8")
        return target

    @classmethod
    def load(cls, path: str | Path) -> ObservationContract:
        """Read a contract written by :meth:`save` (a file, or a folder holding
        ``contract.json``).

        Raises:
            DataFormatError: the file does not exist, is not JSON, or a field is missing or
                wrong (naming the file and the field).
        """
        file = Path(path)
        if file.is_dir():
            file = file / CONTRACT_FILE
        try:
            text = file.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise DataFormatError(
                f"observation contract {str(file)!r} does not exist; a policy's contract is "
                f"the {CONTRACT_FILE} beside its model.zip"
            ) from None
        except OSError as exc:
            raise DataFormatError(f"cannot read observation contract {str(file)!r}: {exc}") from exc
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise DataFormatError(
                f"observation contract {str(file)!r} is not valid JSON: {exc}"
            ) from None
        return cls.from_dict(data, source=f"observation contract {str(file)!r}")


def _kind_name(kind: type | tuple[type, ...]) -> str:
    kinds = kind if isinstance(kind, tuple) else (kind,)
    if float in kinds:
        return "a number"
    words = {int: "an integer", str: "a string", list: "a list"}
    return " or ".join(words.get(k, "a mapping") for k in kinds)
