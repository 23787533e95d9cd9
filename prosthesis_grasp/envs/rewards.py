"""Reward terms and the episode outcome taxonomy of the grasp environment.

Rewards are DexPoint-style shaped terms (Qin et al., CoRL 2022: reach, contact, lift, control
penalty; its ablation finds the contact term essential), weighted by :class:`RewardConfig`; each
term is reported in ``info["reward_terms"]``. The sparse variant pays 1 on success and nothing
else.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from enum import StrEnum

from prosthesis_grasp._checks import check_positive

__all__ = ["OUTCOMES", "Outcome", "RewardConfig", "SuccessConfig"]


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

    Attributes:
        reach: weight of ``-mean fingertip distance to the object centre`` (m, clipped at
            ``reach_clip``), paid from ``reach_phase`` of the approach on: the hand's pose is the
            user's, the fingers' are the policy's.
        reach_clip: largest distance the reach term counts (m).
        reach_phase: approach phase from which the reach term is paid.
        contact_any: paid per step while any finger touches the object.
        contact_grasp: paid per step while the thumb and another finger group touch it.
        lift: weight of ``clip(lift / lift_height, 0, 1)`` while gripped.
        control: weight of ``-|action|^2`` (normalised actions).
        success: bonus on success.
        failure: penalty on a terminal failure (table collision, push, drop, unstable).
    """

    reach: float = 0.5
    reach_clip: float = 0.2
    reach_phase: float = 0.7
    contact_any: float = 0.1
    contact_grasp: float = 0.5
    lift: float = 1.0
    control: float = 0.01
    success: float = 10.0
    failure: float = 1.0

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            check_positive(f"reward weight {name}", value, allow_zero=True)
