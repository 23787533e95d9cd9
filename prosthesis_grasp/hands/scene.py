"""Scenes around a hand: fixed in space, or free-floating behind a mocap body through a weld.

A free-floating hand carries a free joint and is pulled towards a mocap body by a weld equality
constraint, so a trajectory can drive the mocap pose while the hand's contacts stay physical: an
object the hand presses on pushes back, and the weld (not an infinitely stiff kinematic pose)
gives. This is how the environment moves the hand along an approach trajectory.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
from dm_control import mjcf

from prosthesis_grasp.hands.mjcf import SOLVER_OPTIONS, build_mjcf
from prosthesis_grasp.hands.spec import HandSpec
from prosthesis_grasp.transforms import Pose

__all__ = ["WELD_SOLREF", "HandScene", "add_floor_and_light", "add_sky", "hand_scene"]

#: Weld constraint time constant and damping ratio (s, -). 10 ms: stiff enough that the 480 g hand
#: sags well under 1 mm under gravity (tests/test_hands.py), soft enough to stay stable at the
#: 2 ms step and to give way when the hand is pressed on an object.
WELD_SOLREF = (0.01, 1.0)


def add_sky(arena: mjcf.RootElement) -> None:
    """A blue-grey gradient sky behind everything (renders only; no physics)."""
    arena.asset.add(
        "texture",
        name="skybox",
        type="skybox",
        builtin="gradient",
        rgb1=(0.55, 0.65, 0.75),
        rgb2=(0.95, 0.95, 0.95),
        width=256,
        height=256,
    )


def add_floor_and_light(arena: mjcf.RootElement) -> None:
    """A checker floor at z = 0, a sky-ish background, a directional light and a head light."""
    arena.visual.headlight.ambient = (0.3, 0.3, 0.3)
    arena.visual.headlight.diffuse = (0.5, 0.5, 0.5)
    add_sky(arena)
    getattr(arena.visual, "global").offwidth = 640
    getattr(arena.visual, "global").offheight = 480
    grid = arena.asset.add(
        "texture",
        name="grid",
        type="2d",
        builtin="checker",
        rgb1=(0.2, 0.3, 0.4),
        rgb2=(0.1, 0.2, 0.3),
        width=300,
        height=300,
        mark="edge",
        markrgb=(0.2, 0.3, 0.4),
    )
    material = arena.asset.add(
        "material", name="grid", texture=grid, texrepeat=(8, 8), reflectance=0.1
    )
    arena.worldbody.add("light", pos=(0.0, 0.0, 1.5), dir=(0.0, 0.0, -1.0), directional=True)
    arena.worldbody.add("light", pos=(0.5, -0.8, 0.8), dir=(-0.5, 0.8, -0.5), diffuse=(0.4,) * 3)
    arena.worldbody.add(
        "geom", name="floor", type="plane", size=(0.0, 0.0, 0.05), material=material
    )


@dataclass
class HandScene:
    """An arena with a hand attached.

    Attributes:
        arena: the root MJCF element (add objects to it before compiling).
        hand: the attached hand's MJCF model (names inside it gain the prefix ``<hand name>/``).
        mocap: the mocap body the hand follows, or ``None`` for a fixed hand.
    """

    arena: mjcf.RootElement
    hand: mjcf.RootElement
    mocap: mjcf.Element | None

    @property
    def prefix(self) -> str:
        """The prefix of the hand's element names in the compiled model."""
        return f"{self.hand.model}/"

    def compile(self) -> mujoco.MjModel:
        """Compile the scene into an ``MjModel``."""
        return mujoco.MjModel.from_xml_string(self.arena.to_xml_string(), self.arena.get_assets())


def hand_scene(
    spec: HandSpec,
    *,
    pose: Pose | None = None,
    free_floating: bool = True,
    floor: bool = True,
    name: str = "scene",
) -> HandScene:
    """Build an arena holding the hand.

    Args:
        spec: the hand.
        pose: the hand root's initial pose in the world (default: 0.3 m above the floor, palm
            facing down).
        free_floating: attach through a free joint and a weld to a mocap body; otherwise the
            hand is fixed at ``pose``.
        floor: add a floor and lights.
        name: the arena's model name.
    """
    if pose is None:
        # Palm facing the floor (+z_palm down): 180 deg about the palm's y axis.
        pose = Pose((0.0, 0.0, 0.3), (0.0, 0.0, 1.0, 0.0))
    arena = mjcf.RootElement(model=name)
    arena.compiler.angle = "radian"
    arena.option.timestep = spec.timestep
    # The arena owns the options (dm_control keeps the root's): the hand's grasp settings.
    for key, value in SOLVER_OPTIONS.items():
        setattr(arena.option, key, value)
    if floor:
        add_floor_and_light(arena)
    hand = build_mjcf(spec)
    # dm_control copies <option> of attached models only if they agree; the arena owns them.
    frame = arena.attach(hand)
    frame.pos = tuple(pose.pos)
    frame.quat = tuple(pose.quat)
    mocap = None
    if free_floating:
        frame.add("freejoint", name="hand_free")
        mocap = arena.worldbody.add(
            "body", name="hand_mocap", mocap=True, pos=tuple(pose.pos), quat=tuple(pose.quat)
        )
        root = hand.worldbody.body[0]
        arena.equality.add("weld", name="hand_weld", body1=mocap, body2=root, solref=WELD_SOLREF)
    return HandScene(arena=arena, hand=hand, mocap=mocap)
