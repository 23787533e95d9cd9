"""The user's EMG commands and the episode events a virtual user reacts to."""

from __future__ import annotations

import enum

__all__ = ["AUTONOMY_MODES", "Command", "EpisodeEvent"]

#: Seed 004 chapter 4, Figure 4.1: ``confirm`` (the user confirms the closing with EMG) and
#: ``autonomous`` (the policy closes by itself); in both the user initiates and may cancel.
AUTONOMY_MODES = ("autonomous", "confirm")


class Command(enum.IntEnum):
    """A command decoded from the two channels (value = flexor bit + 2 * extensor bit).

    ``COCONTRACT`` (flexor and extensor together) starts the autonomous module, ``FLEX`` confirms
    or forces the closing, ``EXTEND`` cancels or opens (seed 004 chapter 4).
    """

    REST = 0
    FLEX = 1
    EXTEND = 2
    COCONTRACT = 3


class EpisodeEvent(enum.Enum):
    """Events the environment reports to the trigger (and through it to a virtual user)."""

    APPROACH_STARTED = "approach_started"
    NEAR_GOAL = "near_goal"
    GRASP_CLOSED = "grasp_closed"
    LIFT_DONE = "lift_done"
