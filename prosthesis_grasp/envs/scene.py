"""Scene assembly for the grasp environment: table, free-floating hand with wrist camera, object.

A scene is assembled with ``dm_control.mjcf`` and compiled once per (object, scale), then cached:
a reset only writes state (``qpos``, mocap pose, masses, frictions), never recompiles. Everything
an episode needs by index (bodies, geoms, qpos addresses, finger groups) is looked up once here.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from dm_control import mjcf
from numpy.typing import NDArray

from prosthesis_grasp.errors import ModelError
from prosthesis_grasp.hands import HandSpec, hand_scene
from prosthesis_grasp.hands.scene import add_sky
from prosthesis_grasp.objects import ObjectSpec
from prosthesis_grasp.perception import CameraSpec, add_camera
from prosthesis_grasp.transforms import Pose

__all__ = ["GEOM_CODES", "TABLE_HEIGHT", "CompiledScene", "build_scene"]

#: Height of the table top (m, world z). The table is a box whose top face is this plane.
TABLE_HEIGHT = 0.0
#: Table half extents (m): 1.0 x 1.0 m top, 4 cm thick; large enough for any dome start.
TABLE_HALF = (0.5, 0.5, 0.02)
#: Contact codes of geoms, for vectorised contact bookkeeping.
GEOM_CODES = {"other": 0, "palm": 1, "object": 2, "table": 3}
#: Name of the wrist camera in the compiled model (the hand's prefix is added).
CAMERA_NAME = "wrist_camera"


@dataclass
class CompiledScene:
    """A compiled scene and the indices an episode uses.

    Attributes:
        model: the compiled model (shared by episodes of this object and scale).
        prefix: the hand's name prefix in the model (``mia_right/``).
        camera: the wrist camera's full name.
        mocap_id: index of the hand's mocap body in ``data.mocap_*``.
        hand_root_qpos: qpos address of the hand's free joint (7 values).
        object_qpos: qpos address of the object's free joint (7 values).
        object_body: body id of the object.
        geom_code: per-geom code (:data:`GEOM_CODES`, finger groups from 4 upwards).
        group_codes: finger group name -> its code in ``geom_code``.
        hand_bodies: the hand's body names (for the imagined cloud).
        motor_joint_qpos: qpos address of each motor's primary joint (motor order).
        motor_joint_dof: dof address of each motor's primary joint (motor order).
        tip_sites: site ids of the fingertips.
        default_mass: the object's mass as compiled (kg).
        default_friction: the object's collision geoms' friction as compiled.
        object_geoms: ids of the object's collision geoms.
    """

    model: mujoco.MjModel
    prefix: str
    camera: str
    mocap_id: int
    hand_root_qpos: int
    object_qpos: int
    object_body: int
    geom_code: NDArray[np.int64]
    group_codes: dict[str, int]
    hand_bodies: tuple[str, ...]
    motor_joint_qpos: NDArray[np.int64]
    motor_joint_dof: NDArray[np.int64]
    tip_sites: NDArray[np.int64]
    default_mass: float
    default_friction: NDArray[np.float64]
    object_geoms: NDArray[np.int64]


def _add_table(arena: mjcf.RootElement) -> None:
    add_sky(arena)
    arena.asset.add(
        "texture",
        name="wood",
        type="2d",
        builtin="flat",
        rgb1=(0.55, 0.45, 0.35),
        width=64,
        height=64,
    )
    material = arena.asset.add("material", name="table", texture="wood", reflectance=0.05)
    table = arena.worldbody.add("body", name="table", pos=(0.0, 0.0, TABLE_HEIGHT))
    # Visible in group 0 and colliding; friction of a wooden table top under plastic or glass,
    # about 0.5 (an assumption within the usual 0.3-0.6 range); condim 3 is enough for a support.
    table.add(
        "geom",
        name="table_top",
        type="box",
        size=TABLE_HALF,
        pos=(0.0, 0.0, -TABLE_HALF[2]),
        material=material,
        friction=(0.5, 0.005, 0.0001),
        condim=3,
        solref=(0.005, 1.0),
    )
    for sx in (-1, 1):
        for sy in (-1, 1):
            table.add(
                "geom",
                type="cylinder",
                size=(0.02, 0.35),
                contype=0,
                conaffinity=0,
                pos=(sx * 0.45, sy * 0.45, -0.39),
                rgba=(0.3, 0.25, 0.2, 1.0),
            )
    arena.worldbody.add(
        "geom",
        name="floor",
        type="plane",
        size=(3.0, 3.0, 0.05),
        pos=(0.0, 0.0, -0.74),
        rgba=(0.35, 0.4, 0.45, 1.0),
        contype=0,
        conaffinity=0,
    )


def build_scene(
    spec: HandSpec,
    obj: ObjectSpec,
    camera: CameraSpec,
    *,
    name: str = "mia_grasp",
) -> CompiledScene:
    """Assemble and compile table + hand (mocap weld, wrist camera) + object (free joint).

    Args:
        spec: the hand; its ``wrist_camera`` mount carries the camera.
        obj: the object (already scaled).
        camera: the wrist camera.
        name: the arena's model name.
    """
    scene = hand_scene(spec, pose=Pose((0.0, 0.0, 0.5)), free_floating=True, floor=False, name=name)
    arena = scene.arena
    arena.visual.headlight.ambient = (0.35, 0.35, 0.35)
    arena.visual.headlight.diffuse = (0.55, 0.55, 0.55)
    getattr(arena.visual, "global").offwidth = 640
    getattr(arena.visual, "global").offheight = 480
    arena.worldbody.add(
        "light",
        pos=(0.3, -0.5, 1.5),
        dir=(-0.2, 0.3, -1.0),
        directional=True,
        diffuse=(0.5, 0.5, 0.5),
    )
    # A fixed scene camera for rgb_array renders, looking at the table centre.
    arena.worldbody.add(
        "camera", name="scene", pos=(0.5, -0.5, 0.42), xyaxes=(0.707, 0.707, 0.0, -0.35, 0.35, 0.87)
    )
    _add_table(arena)
    mount = spec.mounts["wrist_camera"]
    add_camera(scene.hand.find("body", mount.link), camera, mount.pose, name=CAMERA_NAME)
    object_frame = arena.attach(obj.mjcf_model())
    object_frame.pos = (0.0, 0.0, TABLE_HEIGHT)
    object_frame.add("freejoint", name="object_free")
    model = scene.compile()

    prefix = scene.prefix
    geom_code = np.zeros(model.ngeom, dtype=np.int64)
    group_codes = {group: 4 + i for i, group in enumerate(spec.finger_links)}
    body_code = {model.body(prefix + spec.links[0].name).id: GEOM_CODES["palm"]}
    for group, links in spec.finger_links.items():
        for link in links:
            body_code[model.body(prefix + link).id] = group_codes[group]
    object_body = model.body(f"{obj.name}/object").id
    table_body = model.body("table").id
    for g in range(model.ngeom):
        body = int(model.geom_bodyid[g])
        if model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0:
            continue  # visual only
        if body in body_code:
            geom_code[g] = body_code[body]
        elif body == object_body:
            geom_code[g] = GEOM_CODES["object"]
        elif body == table_body:
            geom_code[g] = GEOM_CODES["table"]
    object_geoms = np.flatnonzero(geom_code == GEOM_CODES["object"])
    primary = [spec.primary_joint(m) for m in spec.motor_names]
    hand_free_qpos = _free_joint_qpos(model, model.body(prefix + spec.links[0].name).id)
    return CompiledScene(
        model=model,
        prefix=prefix,
        camera=prefix + CAMERA_NAME,
        mocap_id=int(model.body("hand_mocap").mocapid[0]),
        hand_root_qpos=hand_free_qpos,
        object_qpos=_free_joint_qpos(model, object_body),
        object_body=object_body,
        geom_code=geom_code,
        group_codes=group_codes,
        hand_bodies=tuple(prefix + link.name for link in spec.links),
        motor_joint_qpos=np.array([model.joint(prefix + j).qposadr[0] for j in primary]),
        motor_joint_dof=np.array([model.joint(prefix + j).dofadr[0] for j in primary]),
        tip_sites=np.array([model.site(prefix + s.name).id for s in spec.tip_sites]),
        default_mass=float(model.body_mass[object_body]),
        default_friction=model.geom_friction[object_geoms].copy(),
        object_geoms=object_geoms,
    )


def _free_joint_qpos(model: mujoco.MjModel, body: int) -> int:
    """qpos address of the free joint that moves ``body`` (on it or on its root ancestor).

    dm_control names a free joint added to an attachment frame unpredictably (a trailing
    ``/``), so the joint is found by structure, never by name.
    """
    candidate = body
    while candidate > 0:
        adr = model.body_jntadr[candidate]
        if adr >= 0 and model.jnt_type[adr] == mujoco.mjtJoint.mjJNT_FREE:
            return int(model.jnt_qposadr[adr])
        candidate = int(model.body_parentid[candidate])
    raise ModelError(f"body {model.body(body).name!r} is not moved by a free joint")
