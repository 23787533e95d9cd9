"""Who labels the states of an imitation: a scripted baseline, or a trained privileged teacher.

The warm start (:mod:`~prosthesis_grasp.training.warmstart`) fits a policy to the actions of a
labeller on the states the training envs visit, first the labeller's own, then (DAgger) the
policy's. A labeller gives one action per env for the envs' current states:

- :class:`BaselineLabeller`: a scripted baseline (``close_at_goal``, ``rule_based``) per env,
  reading the env's own observation; the point-cloud config's warm start.
- :class:`TeacherLabeller`: a policy trained on the privileged observation (the teacher
  configs), reading each env's :meth:`~prosthesis_grasp.envs.mia_grasp.MiaGraspEnv.
  privileged_observation`, the true state without noise, whatever the envs' own observation
  is. Distilling it into a point-cloud student by DAgger with the teacher as labeller is the
  teacher-student scheme's second stage (Chen et al., "Learning by cheating", CoRL 2019;
  Chen et al., "A system for general in-hand object re-orientation", CoRL 2021).
"""

from __future__ import annotations

import inspect
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp.errors import ConfigError

__all__ = ["BaselineLabeller", "Labeller", "TeacherLabeller"]


class Labeller(Protocol):
    """One action per env of a vector env, for the envs' current states."""

    #: A label for logs and ``warm_start.json``.
    name: str

    def label(
        self, venv: Any, raw_obs: Mapping[str, NDArray[Any]], policy_drives: bool
    ) -> NDArray[np.float32]:
        """The labels (``(n_envs, action_dim)``) of ``venv``'s current states; ``raw_obs`` is
        the envs' observation before any normalisation; ``policy_drives``: whether the policy
        being fitted, not the labeller, chose the actions that led there (DAgger's rounds)."""
        ...


class BaselineLabeller:
    """A scripted baseline per env of ``venv``.

    Arguments:
        venv: the training envs (remote or local).
        baseline: ``close_at_goal`` or ``rule_based``.
        env_id, env_kwargs: the training envs' (the baselines read the hand spec, control rate
            and action kind from a probe env built so).

    Raises:
        ConfigError: the probe env's actions are not the training envs'.
    """

    def __init__(
        self, venv: Any, baseline: str, env_id: str, env_kwargs: Mapping[str, Any]
    ) -> None:
        from prosthesis_grasp.policies.baselines import make_baseline
        from prosthesis_grasp.training.vec import make_single_env

        probe = make_single_env(env_id, env_kwargs)
        try:
            if probe.action_space.shape != venv.action_space.shape:
                raise ConfigError(
                    f"warm start: the probe env's actions have shape {probe.action_space.shape}, "
                    f"the training envs' {venv.action_space.shape}; env {env_id!r} with "
                    f"{dict(env_kwargs)}"
                )
            # One baseline per training env keeps each one's per-episode state apart.
            self.agents = [make_baseline(baseline, probe) for _ in range(venv.num_envs)]
        finally:
            probe.close()
        self.name = baseline

    def label(
        self, venv: Any, raw_obs: Mapping[str, NDArray[Any]], policy_drives: bool
    ) -> NDArray[np.float32]:
        self._tell_grips(venv)
        if policy_drives:
            self._tell_targets(venv)
        return np.stack(
            [
                agent.predict({k: v[i] for k, v in raw_obs.items()})[0]
                for i, agent in enumerate(self.agents)
            ]
        ).astype(np.float32)

    def _tell_grips(self, venv: Any) -> None:
        """Give each baseline the grip its env's user selected this episode: the baselines
        were built on a probe env, not on the (possibly remote) envs they label, and a
        precision grip changes what they do (``approach="v2_grip"``)."""
        if not hasattr(self.agents[0], "user_grip"):
            return
        for agent, grip in zip(self.agents, venv.get_attr("grip"), strict=True):
            agent.user_grip = grip

    def _tell_targets(self, venv: Any) -> None:
        """Give each baseline on position actions its env's motor targets: a baseline sends
        the targets it commanded last plus one period of its velocities, and in DAgger's
        rounds the policy, not the baseline, moved them (unsynchronised, a baseline's labels
        would ramp from where it alone would be, not from where the policy left the motors)."""
        if not getattr(self.agents[0], "position_actions", False):
            return
        for agent, target in zip(self.agents, venv.get_attr("motor_targets"), strict=True):
            agent.commanded = np.asarray(target, dtype=float).copy()


class TeacherLabeller:
    """A trained privileged teacher's deterministic actions on the true state of each env.

    Arguments:
        teacher: the teacher's run directory or model file (``prosthesis-grasp train --config
            teacher_bc``; :func:`~prosthesis_grasp.policies.loading.load_policy` loads it).
        venv: the student's training envs.
        env_kwargs: the student's env settings (their action kind and control rate must be
            the teacher's).

    Raises:
        ConfigError: a teacher not trained on the privileged observation, or on other actions
            (kind, control rate or shape) than the student's.
        PolicyNotFoundError: nothing loadable at ``teacher``.
    """

    def __init__(self, teacher: str | Path, venv: Any, env_kwargs: Mapping[str, Any]) -> None:
        from prosthesis_grasp.envs import MiaGraspEnv
        from prosthesis_grasp.policies.loading import load_policy

        self.policy = load_policy(teacher)
        self.name = f"teacher {self.policy.name}"
        taught = dict(self.policy.config.env_kwargs)
        where = f"teacher {str(teacher)!r}"
        if taught.get("observation", "camera") != "privileged":
            raise ConfigError(
                f"{where} was trained on observation={taught.get('observation', 'camera')!r}; "
                "a teacher labels from the privileged state: train it with observation="
                "'privileged' (`prosthesis-grasp train --config teacher_bc`)"
            )
        # Unset keys take the env's own defaults.
        defaults = inspect.signature(MiaGraspEnv.__init__).parameters
        for key in ("action", "control_hz", "wrist_correction"):
            default = defaults[key].default
            theirs, ours = taught.get(key, default), env_kwargs.get(key, default)
            if theirs != ours:
                raise ConfigError(
                    f"{where} was trained with {key}={theirs!r}, the student's envs have "
                    f"{key}={ours!r}; its labels would be actions of another kind: set the "
                    f"student's env_kwargs {key}: {theirs!r}"
                )
        shape = tuple(self.policy.model.action_space.shape)
        if shape != tuple(venv.action_space.shape):
            raise ConfigError(
                f"{where} acts with shape {shape}, the student's envs take "
                f"{tuple(venv.action_space.shape)}"
            )

    def label(
        self, venv: Any, raw_obs: Mapping[str, NDArray[Any]], policy_drives: bool
    ) -> NDArray[np.float32]:
        states = venv.env_method("privileged_observation")
        batch = {key: np.stack([state[key] for state in states]) for key in states[0]}
        action, _ = self.policy.predict(batch, deterministic=True)
        return np.asarray(action, dtype=np.float32)
