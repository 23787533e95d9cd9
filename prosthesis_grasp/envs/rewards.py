"""Reward terms and the episode outcome taxonomy of the grasp environment.

Rewards are DexPoint-style shaped terms (Qin et al., CoRL 2022: reach, contact, lift, control
penalty; its ablation finds the contact term essential), weighted by :class:`RewardConfig`; each
term is reported in ``info["reward_terms"]``. The sparse variant pays 1 on success and nothing
else.

Two versions, selected by name (:data:`REWARDS`, the env's ``reward=``):

- ``v2`` (``MiaGrasp-v2`` and ``-v3``, the default): contact is paid only while the thumb and
  another digit touch (a palm or single-finger touch is how a push starts, so it earns nothing); the
  object's speed, spin and tilt cost while no grasp holds it; a push or tip ends the episode
  at once with a penalty as large as the success bonus; the reach term is paid from the goal
  on (paid earlier, closing the fingers early shortens their distance to the object); and a
  success also pays the best per-step reward for every step it leaves, so that succeeding is
  always worth more than going on, whatever its step.
- ``v1`` (``MiaGrasp-v1``, the shipped policy's): contact paid for any touch from the start,
  reach from 0.7 of the approach, a push judged at the episode's end with the common failure
  penalty, a fixed success bonus.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from enum import StrEnum

from prosthesis_grasp._checks import check_choice, check_positive
from prosthesis_grasp.errors import ConfigError

__all__ = ["OUTCOMES", "REWARDS", "Outcome", "RewardConfig", "SuccessConfig", "reward_config"]


class Outcome(StrEnum):
    """How an episode ended (one per episode, in ``info["outcome"]``).

    - ``success``: lifted at least ``SuccessConfig.lift_height`` and held ``hold_time`` with the
      thumb and another finger group on the object.
    - ``miss``: the hand never touched the object.
    - ``drop``: the object was held off the table, then lost.
    - ``push``: the object was displaced or toppled before the grasp closed on it.
    - ``table_collision``: the hand pressed on the table harder than ``table_force``.
    - ``early_close``: the fingers closed before the hand reached the object and never gripped it.
    - ``timeout``: the episode ran out otherwise (touched, but never lifted and held).
    - ``unstable``: the simulation diverged (non-finite state or MuJoCo instability warning).
    - ``cancelled``: the user cancelled the grasp through the EMG trigger.
    - ``giver_contact``: handover task: the hand touched the giver's hand
      (:mod:`~prosthesis_grasp.envs.handover`).
    """

    SUCCESS = "success"
    MISS = "miss"
    DROP = "drop"
    PUSH = "push"
    TABLE_COLLISION = "table_collision"
    EARLY_CLOSE = "early_close"
    TIMEOUT = "timeout"
    UNSTABLE = "unstable"
    CANCELLED = "cancelled"
    GIVER_CONTACT = "giver_contact"


#: Every outcome name, in a fixed order for tables.
OUTCOMES: tuple[str, ...] = tuple(o.value for o in Outcome)


@dataclass(frozen=True)
class SuccessConfig:
    """When an episode counts as a success, and the thresholds of the failure outcomes.

    Attributes:
        lift_height: object lift above its resting height (m) that counts as lifted.
        hold_time: how long (s) it must stay lifted and gripped.
        push_distance: horizontal displacement (m) of the object before the grasp that counts as
            a push.
        push_tilt: tilt (rad) of the object before the grasp that counts as toppling it.
        drop_height: a held object back below this lift (m) without contact is dropped.
        table_force: normal force (N) of a hand-table contact that ends the episode.
        early_close_fraction: closure (fraction of each motor's range, mean over motors) that
            counts as closed.
        early_close_phase: approach phase before which a closed, untouched hand closed early.
    """

    lift_height: float = 0.10
    hold_time: float = 0.5
    push_distance: float = 0.05
    push_tilt: float = 0.5
    drop_height: float = 0.01
    table_force: float = 20.0
    early_close_fraction: float = 0.6
    early_close_phase: float = 0.85

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            check_positive(f"success config {name}", value)


@dataclass(frozen=True)
class RewardConfig:
    """Weights of the shaped reward terms (each term's value is in ``info["reward_terms"]``).

    The defaults are reward v2; :data:`REWARDS` names v1 and v2.

    Attributes:
        reach: weight of ``-mean fingertip distance to the object centre`` (m, clipped at
            ``reach_clip``), paid from ``reach_phase`` of the approach on: the hand's pose is the
            user's, the fingers' are the policy's.
        reach_clip: largest distance the reach term counts (m).
        reach_phase: approach phase from which the reach term is paid.
        contact_any: paid per step while any finger or the palm touches the object.
        contact_grasp: paid per step while the thumb and another finger group touch it.
        lift: weight of ``clip(lift / lift_height, 0, 1)`` while gripped.
        control: weight of ``-|action|^2`` (normalised actions).
        disturbance_speed: cost per m/s of the object's speed while no grasp holds it.
        disturbance_spin: cost per rad/s of the object's angular speed while no grasp holds it.
        disturbance_tilt: cost per rad of the object's tilt while no grasp holds it.
        disturbance_clip: largest disturbance cost of one step (the three summed).
        success: bonus on success.
        success_pays_remaining: a success also pays :attr:`max_step_reward` for every control
            step left until the episode's end, so that no continuation returns more.
        failure: penalty on a terminal failure (table collision, drop, unstable, giver contact).
        push: penalty on a push or tip (outcome ``push``).
        end_on_push: a push or tip before the grasp ends the episode at once (otherwise it is
            judged at the episode's end, and a later grasp may still succeed).
    """

    reach: float = 0.5
    reach_clip: float = 0.2
    reach_phase: float = 1.0
    contact_any: float = 0.0
    contact_grasp: float = 0.5
    lift: float = 1.0
    control: float = 0.01
    disturbance_speed: float = 2.0
    disturbance_spin: float = 0.2
    disturbance_tilt: float = 1.0
    disturbance_clip: float = 1.0
    success: float = 10.0
    success_pays_remaining: bool = True
    failure: float = 1.0
    push: float = 10.0
    end_on_push: bool = True

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if isinstance(value, bool):
                continue
            check_positive(f"reward weight {name}", value, allow_zero=True)
        if self.reach_phase > 1.0:
            raise ConfigError(
                f"reward weight reach_phase is an approach phase in [0, 1]; got {self.reach_phase}"
            )

    @property
    def max_step_reward(self) -> float:
        """The most one step can pay outside the terminal terms: every other term is a cost."""
        return self.contact_any + self.contact_grasp + self.lift

    @property
    def min_step_reward(self) -> float:
        """The least one step can pay outside the terminal terms, with ``n_actions = 6`` (the
        largest action space: motors and wrist correction, each in [-1, 1])."""
        return -(self.reach * self.reach_clip + 6 * self.control + self.disturbance_clip)


#: Reward versions by name: ``v2`` is the default of ``MiaGrasp-v2``, ``-v3`` and the env class,
#: ``v1`` that of ``MiaGrasp-v1`` (the shipped policy's).
REWARDS: dict[str, RewardConfig] = {
    "v1": RewardConfig(
        reach_phase=0.7,
        contact_any=0.1,
        disturbance_speed=0.0,
        disturbance_spin=0.0,
        disturbance_tilt=0.0,
        disturbance_clip=0.0,
        success_pays_remaining=False,
        push=1.0,
        end_on_push=False,
    ),
    "v2": RewardConfig(),
}


def reward_config(reward: RewardConfig | str | None) -> RewardConfig:
    """The reward weights of ``reward``: a :class:`RewardConfig`, a version's name in
    :data:`REWARDS`, or ``None`` for v2.

    Raises:
        UnknownNameError: a name that is not a version, listing the versions.
        ConfigError: anything else.
    """
    if reward is None:
        return REWARDS["v2"]
    if isinstance(reward, RewardConfig):
        return reward
    if isinstance(reward, str):
        return REWARDS[check_choice("reward version", reward, REWARDS)]
    raise ConfigError(
        f"reward must be a RewardConfig or a version name ({', '.join(REWARDS)}); got "
        f"{type(reward).__name__} {reward!r}"
    )
