"""What touches what after a control step: the finger groups on the object, the hand on the table.

:class:`ContactReader` reads MuJoCo's contact list of one scene into :class:`Contacts`, the
facts the episode's judge (:mod:`prosthesis_grasp.envs.outcome`) and observations use.
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np

from prosthesis_grasp.envs.scene import FIRST_FINGER_CODE, GEOM_CODES, CompiledScene

__all__ = ["ContactReader", "Contacts"]


class Contacts(NamedTuple):
    """The contacts of one step.

    Attributes:
        groups: the finger groups (``thumb``, ``index``, ``mrl``) touching the object.
        palm: whether the palm touches the object.
        grasp: the thumb and at least one other finger group touch the object.
        table_force: the largest normal force (N) of a hand-table contact (0 without one).
        giver: whether the hand (palm or a finger) touches the giver's hand (handover task).
    """

    groups: set[str]
    palm: bool
    grasp: bool
    table_force: float
    giver: bool = False


class ContactReader:
    """Reads the contacts of one compiled scene at a time (:meth:`reset` onto a scene first)."""

    def __init__(self) -> None:
        self._scene: CompiledScene | None = None
        # The geoms' codes as a Python list: fast to index one by one in read().
        self._geom_codes: list[int] = []

    def reset(self, scene: CompiledScene) -> None:
        """Read ``scene``'s contacts from now on."""
        self._scene = scene
        self._geom_codes = scene.geom_code.tolist()

    def read(self, data: mujoco.MjData) -> Contacts:
        """Which finger groups touch the object, and the largest hand-table contact force."""
        scene = self._scene
        assert scene is not None, "ContactReader.read() before reset()"
        n = data.ncon
        touching: set[int] = set()
        table_force = 0.0
        obj, palm, table = GEOM_CODES["object"], GEOM_CODES["palm"], GEOM_CODES["table"]
        giver, finger = GEOM_CODES["giver"], FIRST_FINGER_CODE
        giver_touched = False
        if n:
            # One pass over the contacts in Python on the geoms' codes as a list: a step has a
            # few dozen contacts at most, where the 24 numpy calls of the vectorised version
            # cost more. Same tests: an object contact's other geom counts when it is the palm
            # or a finger; a table contact counts when its other geom is the palm or a finger.
            # Measured with 7 contacts: 6 us per step, 39 us vectorised (bench/env.py).
            codes = self._geom_codes
            hand_table: list[int] = []
            for i, (g1, g2) in enumerate(data.contact.geom[:n].tolist()):
                c1, c2 = codes[g1], codes[g2]
                if c1 == obj or c2 == obj:
                    other = c1 if c2 == obj else c2
                    if other >= palm and other != table and other != obj:
                        touching.add(other)
                if (c1 == table and (c2 >= finger or c2 == palm)) or (
                    c2 == table and (c1 >= finger or c1 == palm)
                ):
                    hand_table.append(i)
                elif (c1 == giver and (c2 == palm or c2 >= finger)) or (
                    c2 == giver and (c1 == palm or c1 >= finger)
                ):
                    # The giver's palm against the hand (its object contacts are excluded).
                    giver_touched = True
            if hand_table:
                wrench = np.zeros(6)
                for i in hand_table:
                    mujoco.mj_contactForce(scene.model, data, i, wrench)
                    table_force = max(table_force, abs(wrench[0]))
        groups = {g for g, code in scene.group_codes.items() if code in touching}
        return Contacts(
            groups,
            palm in touching,
            "thumb" in groups and len(groups) >= 2,
            table_force,
            giver_touched,
        )
