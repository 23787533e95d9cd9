"""The grasp environment's own episode as the plant behind the simulated firmware.

:class:`EnvHandPlant` serves a :class:`~prosthesis_grasp.envs.MiaGraspEnv` to
:class:`~prosthesis_grasp.hardware.sim_hand.SimulatedMiaFirmware`: the scene, the object, the
simulated user's approach, the contact physics and the judge of success are the env's, built
by the env's own code (``env.reset``, ``env.advance``), so a policy run through the bridge meets
the episodes the evaluation gives it, for the same object and seed.

What the firmware changes is who drives the fingers: the firmware's position targets (motor
units, at up to the commanded speed) or velocity commands become, at each of the env's control
steps, the normalised motor velocity that moves each motor towards its target within one
control period, the action the env's motor model takes. The physics therefore advances in
whole control steps (``1 / control_hz`` s; 50 ms at 20 Hz): a command reaches the motors at the
next step boundary, up to one control period after it arrives, as a control-rate motor loop
would take it.

Readings are the env's state in firmware units: positions and speeds of each motor's primary
joint (the index's sign from its motor set-point, as the real hand's encoder reports the signed
motor position), currents from the primary servo's force over its nominal limit, strain gauges
from the contact forces on each finger group.

Thread safety: the firmware's thread steps the plant; the bridge loop reads snapshots of it for
the camera. Every access to the env goes through :attr:`EnvHandPlant.lock`; the env renders
nothing in :meth:`EnvHandPlant.step` (``env.advance`` builds no observation), so the renderer
stays in the thread that first rendered.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_positive, check_range
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hardware.sim_hand import HandPlant
from prosthesis_grasp.hardware.transmission import (
    MAX_SPEED_UNITS,
    MOTOR_NAMES,
    POSITION_LIMITS_UNITS,
    motor_index,
    rad_s_to_speed_units,
    rad_to_units,
    units_to_rad,
)

if TYPE_CHECKING:
    from prosthesis_grasp.envs import MiaGraspEnv

logger = logging.getLogger(__name__)

__all__ = ["STRAIN_COUNTS_PER_N", "EnvHandPlant"]

#: Strain gauge counts per newton of normal or tangential contact force (the simulator's own
#: scale: the Mia's gauges are not calibrated in newtons in any published figure).
STRAIN_COUNTS_PER_N = 50.0
#: Current reading of a free motor, firmware units of 0-1024 (the simulator's choice).
IDLE_CURRENT = 20.0
#: The index motor's set-point below which its sign counts as negative (opposed thumb), rad.
_SIGN_EPS = 1e-9


class EnvHandPlant(HandPlant):
    """A :class:`~prosthesis_grasp.envs.MiaGraspEnv` episode as a firmware plant.

    Args:
        env: the environment (``prosthesis_grasp.make_env(...)``; wrappers are looked
            through). Its episodes begin with :meth:`begin_episode`.
        strain_counts_per_n: strain gauge counts per newton.
        idle_current: current reading of a free motor, firmware units.

    Attributes:
        env: the unwrapped environment (hold :attr:`lock` while touching it from another
            thread).
        lock: guards the env.
        outcome: the episode's end info (``info`` of the env's last step: ``outcome``,
            ``is_success``, ...) once it has ended, else ``None``.
        steps: control steps taken in this episode.
    """

    def __init__(
        self,
        env: Any,
        *,
        strain_counts_per_n: float = STRAIN_COUNTS_PER_N,
        idle_current: float = IDLE_CURRENT,
    ) -> None:
        unwrapped = getattr(env, "unwrapped", env)
        if not hasattr(unwrapped, "advance"):
            raise ConfigError(
                f"EnvHandPlant needs a MiaGraspEnv (prosthesis_grasp.make_env); got "
                f"{type(unwrapped).__name__}"
            )
        self.env: MiaGraspEnv = unwrapped
        spec = self.env.spec_hand
        if tuple(spec.motor_names) != MOTOR_NAMES:
            raise ConfigError(
                f"the firmware's motors are {list(MOTOR_NAMES)}; hand {spec.name!r} has "
                f"{list(spec.motor_names)}"
            )
        self.spec = spec
        self.strain_counts_per_n = check_positive("strain_counts_per_n", strain_counts_per_n)
        self.idle_current = check_range("idle_current", idle_current, 0.0, 1024.0)
        self.lock = threading.RLock()
        self._max_speed = np.array([m.max_speed for m in spec.motors])  # rad/s at speed 90
        self._low = np.array([m.range[0] for m in spec.motors])
        self._high = np.array([m.range[1] for m in spec.motors])
        servos = spec.servo_couplings()
        self._primary_servo = np.array(
            [next(i for i, c in enumerate(servos) if c.motor == m) for m in MOTOR_NAMES]
        )
        self._servo_motor = np.array([MOTOR_NAMES.index(c.motor) for c in servos])
        self._nominal_force: dict[int, NDArray[np.float64]] = {}
        self._render: tuple[mujoco.MjModel, mujoco.MjData] | None = None
        shape = self.env.action_space.shape
        self._n_actions = int(shape[0]) if shape else 3
        self.outcome: dict[str, Any] | None = None
        self.steps = 0
        self._clear_commands()
        self._ready = False

    # ------------------------------------------------------------------ episodes

    def begin_episode(
        self, seed: int | None = None, options: Mapping[str, Any] | None = None
    ) -> tuple[dict[str, NDArray[Any]], dict[str, Any]]:
        """Reset the env (``env.reset(seed=seed, options=options)``): a new episode, the hand
        open at its start pose, every command forgotten. Returns the env's reset output."""
        with self.lock:
            # Not ready while the env resets: the firmware's thread reads the open pose and
            # steps nothing, without waiting on the lock for the reset (a first reset on an
            # object synthesises its grasps, 1-5 s).
            self._ready = False
        env = self.env
        obs, info = env.reset(seed=seed, options=dict(options) if options else None)
        with self.lock:
            model = env.model
            key = id(model)
            if key not in self._nominal_force:
                self._nominal_force[key] = model.actuator_forcerange.copy()
            model.actuator_forcerange[:] = self._nominal_force[key]
            self._clear_commands()
            self.outcome = None
            self.steps = 0
            self._remainder = 0.0
            self._index_sign = 1.0
            self._ready = True
            return obs, info

    def _clear_commands(self) -> None:
        self._goal = np.zeros(3)  # motor angle goals, rad (the open pose)
        self._speed_limit = np.full(3, float(MAX_SPEED_UNITS))  # speed units
        self._velocity = np.zeros(3)  # speed units, velocity mode
        self._velocity_mode = np.zeros(3, bool)
        self._force_fraction = np.ones(3)
        self._remainder = 0.0

    @property
    def ready(self) -> bool:
        """Whether an episode has begun (:meth:`begin_episode`)."""
        return self._ready

    @property
    def time(self) -> float:
        """Episode time, s."""
        with self.lock:
            return self.env.episode_time if self._ready else 0.0

    @property
    def goal_time(self) -> float:
        """Episode time at which the approach reaches its goal, s."""
        with self.lock:
            return self.env.goal_time if self._ready else 0.0

    # ------------------------------------------------------------------ HandPlant

    def reset(self) -> None:
        """Forget every command (the open pose, full speed and force); the episode goes on."""
        with self.lock:
            self._clear_commands()
            if self._ready:
                model = self.env.model
                model.actuator_forcerange[:] = self._nominal_force[id(model)]

    def set_position_target(self, motor: str, position: float, speed: float = 90.0) -> None:
        """Drive ``motor`` to ``position`` (motor units, clamped to its command range) at up to
        ``speed`` (speed units)."""
        i = motor_index(motor)
        low, high = POSITION_LIMITS_UNITS[i]
        units = np.zeros(3)
        units[i] = np.clip(float(position), low, high)
        rad = float(units_to_rad(units)[i])
        speed = check_range("speed", abs(speed), 0.0, MAX_SPEED_UNITS)
        with self.lock:
            self._goal[i] = np.clip(rad, self._low[i], self._high[i])
            self._speed_limit[i] = speed
            self._velocity_mode[i] = False

    def set_velocity_target(self, motor: str, speed: float) -> None:
        """Run ``motor`` at ``speed`` (speed units, |speed| <= 90)."""
        i = motor_index(motor)
        speed = check_range("speed", speed, -MAX_SPEED_UNITS, MAX_SPEED_UNITS)
        with self.lock:
            self._velocity[i] = speed
            self._velocity_mode[i] = True

    def set_force_limit(self, motor: str, fraction: float) -> None:
        """Scale the torque limits of ``motor``'s servos to ``fraction`` (0..1) of nominal."""
        i = motor_index(motor)
        fraction = check_range("force fraction", fraction, 0.0, 1.0)
        with self.lock:
            self._force_fraction[i] = fraction
            if self._ready:
                model = self.env.model
                scale = self._force_fraction[self._servo_motor][:, None]
                model.actuator_forcerange[:] = self._nominal_force[id(model)] * scale

    def action(self) -> NDArray[np.float64]:
        """The env action of the current commands: per motor, the velocity (fraction of its top
        speed) that reaches its position goal within one control period, no faster than its
        commanded speed; a velocity command's own fraction in velocity mode."""
        with self.lock:
            dt = self.env.control_dt
            limit = self._speed_limit / MAX_SPEED_UNITS
            error = (self._goal - self.env.motors.positions) / (self._max_speed * dt)
            fraction = np.where(
                self._velocity_mode,
                self._velocity / MAX_SPEED_UNITS,
                np.clip(error, -limit, limit),
            )
            return np.clip(fraction, -1.0, 1.0)

    def step(self, dt: float) -> None:
        """Advance by ``dt`` s in whole control steps of the env (the remainder carried to the
        next call); nothing moves before :meth:`begin_episode` or after the episode's end."""
        dt = check_positive("dt", dt, unit="s", allow_zero=True)
        with self.lock:
            if not self._ready or self.outcome is not None:
                return
            env = self.env
            total = self._remainder + dt
            n = int(np.floor(total / env.control_dt + 1e-9))
            self._remainder = total - n * env.control_dt
        # The lock is taken per control step, not for the whole catch-up: the loop's camera
        # snapshot waits one step at most.
        for _ in range(n):
            with self.lock:
                if self.outcome is not None:
                    return
                action = self.action()
                n_actions = self._n_actions
                if n_actions > len(action):  # the wrist correction stays still
                    action = np.concatenate([action, np.zeros(n_actions - len(action))])
                _, terminated, info = env.advance(action)
                self.steps += 1
                if terminated:
                    self.outcome = info
                    logger.info(
                        "episode ended after %d control steps (%.2f s): %s",
                        self.steps,
                        env.episode_time,
                        info.get("outcome"),
                    )

    def _signed_joint_rad(self) -> NDArray[np.float64]:
        env = self.env
        assert env.data is not None
        index = float(env.motors.positions[2])
        if abs(index) > _SIGN_EPS:
            self._index_sign = 1.0 if index > 0.0 else -1.0
        q = env.data.qpos[env.scene.motor_joint_qpos].copy()
        q[2] = self._index_sign * abs(q[2])
        return q

    def positions(self) -> NDArray[np.float64]:
        """Motor positions, motor units (thumb, mrl, index), from the joints."""
        with self.lock:
            if not self._ready:
                return rad_to_units(np.zeros(3))
            return rad_to_units(self._signed_joint_rad())

    def speeds(self) -> NDArray[np.float64]:
        """Motor speeds, speed units, from the joint speeds."""
        with self.lock:
            if not self._ready:
                return np.zeros(3)
            env = self.env
            assert env.data is not None
            q = self._signed_joint_rad()
            omega = env.data.qvel[env.scene.motor_joint_dof].copy()
            omega[2] *= self._index_sign
            return rad_s_to_speed_units(omega, rad_to_units(q))

    def currents(self) -> NDArray[np.float64]:
        """Motor currents, 0-1024: idle plus the primary servo's force over its nominal limit,
        scaled to the rest of the range."""
        with self.lock:
            if not self._ready:
                return np.full(3, self.idle_current)
            env = self.env
            assert env.data is not None
            force = np.abs(env.data.actuator_force[self._primary_servo])
            limit = self._nominal_force[id(env.model)][self._primary_servo, 1]
        idle = self.idle_current
        return np.clip(idle + (1024.0 - idle) * force / limit, 0.0, 1024.0)

    def contact_forces(self) -> NDArray[np.float64]:
        """Contact force on each finger group from the object and the table, N, shape (3, 2):
        rows (thumb, mrl, index), columns (normal, tangential magnitude)."""
        out = np.zeros((3, 2))
        with self.lock:
            if not self._ready:
                return out
            env = self.env
            data, scene = env.data, env.scene
            assert data is not None
            n = data.ncon
            if n == 0:
                return out
            row = {scene.group_codes[name]: g for g, name in enumerate(MOTOR_NAMES)}
            codes = scene.geom_code
            wrench = np.zeros(6)
            for k, (g1, g2) in enumerate(data.contact.geom[:n].tolist()):
                c1, c2 = int(codes[g1]), int(codes[g2])
                group = row.get(c1, row.get(c2))
                other = c2 if c1 in row else c1
                if group is None or other in row or other == 1:  # hand on hand, or the palm
                    continue
                mujoco.mj_contactForce(scene.model, data, k, wrench)
                out[group, 0] += abs(wrench[0])
                out[group, 1] += float(np.hypot(wrench[1], wrench[2]))
        return out

    def strain_gauges(self) -> NDArray[np.float64]:
        """Strain gauge counts, (thumb, mrl, index) x (normal, tangential)."""
        return self.contact_forces() * self.strain_counts_per_n

    # ------------------------------------------------------------------ camera

    def snapshot(self) -> tuple[mujoco.MjModel, mujoco.MjData]:
        """The current model and a copy of its state (``mj_copyData``: positions, kinematics and
        cameras as the env's observation sees them), for rendering outside the lock (the copy is
        overwritten by the next call).

        Raises:
            ConfigError: before :meth:`begin_episode`.
        """
        with self.lock:
            if not self._ready:
                raise ConfigError("snapshot() before begin_episode(): begin an episode first")
            env = self.env
            model, data = env.model, env.data
            assert data is not None
            if self._render is None or self._render[0] is not model:
                self._render = (model, mujoco.MjData(model))
            render = self._render[1]
            # The whole state, kinematics as the env's own observation reads them (12 us; the
            # env observes after mj_step without a further mj_forward).
            mujoco.mj_copyData(render, model, data)
        return model, render
