"""Scene assembly for the grasp environment: table, free-floating hand with wrist camera, object.

A scene is assembled with ``dm_control.mjcf`` and compiled once per (object, scale), then cached:
a reset only writes state (``qpos``, mocap pose, masses, frictions), never recompiles. Everything
an episode needs by index (bodies, geoms, qpos addresses, finger groups) is looked up once here.

Contact physics is chosen here rather than inherited from MuJoCo's combination rules:

- Object-table friction. MuJoCo gives a contact the larger friction of its two geoms (unless
  their ``priority`` differs), so against the object's 0.8 the table's own 0.5 would never
  apply. Each object collision geom gets an explicit ``<contact><pair>`` with an invisible
  plane on the table top whose sliding friction is :data:`DEFAULT_TABLE_FRICTION` (or
  ``build_scene(table_friction=)``) and whose other parameters are what MuJoCo's own rule
  gives the table top and the geom (see :func:`_table_pair`).
- Arm impedance. The hand hangs on a weld to the mocap body; by default the weld is stiff
  (:data:`~prosthesis_grasp.hands.scene.WELD_SOLREF`, about 10^5 N/m). With
  ``build_scene(arm=ArmImpedance())`` the weld becomes a spring-damper of a human arm's endpoint
  stiffness, so a push on the hand moves it by force / stiffness (:class:`ArmImpedance`).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import mujoco
import numpy as np
import numpy.typing as npt
from dm_control import mjcf
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_range
from prosthesis_grasp.errors import ConfigError, ModelError
from prosthesis_grasp.hands import HandSpec, hand_scene
from prosthesis_grasp.hands.scene import add_sky
from prosthesis_grasp.objects import ObjectSpec
from prosthesis_grasp.perception import CameraSpec, add_camera
from prosthesis_grasp.transforms import Pose

__all__ = [
    "DEFAULT_TABLE_FRICTION",
    "FIRST_FINGER_CODE",
    "GEOM_CODES",
    "GIVER_PALM_HALF",
    "TABLE_HEIGHT",
    "ArmImpedance",
    "CompiledScene",
    "build_scene",
]

logger = logging.getLogger(__name__)

#: Height of the table top (m, world z). The table is a box whose top face is this plane.
TABLE_HEIGHT = 0.0
#: Table half extents (m): 1.0 x 1.0 m top, 4 cm thick; large enough for any dome start.
TABLE_HALF = (0.5, 0.5, 0.02)
#: Contact codes of geoms, for vectorised contact bookkeeping.
GEOM_CODES = {"giver": -1, "other": 0, "palm": 1, "object": 2, "table": 3}
#: Contact code of the first finger group; the others follow (``CompiledScene.group_codes``).
#: The giver's hand (handover task) is negative so that no test for a hand geom (the palm's
#: code or a finger's) counts it.
FIRST_FINGER_CODE = 4
#: Name of the wrist camera in the compiled model (the hand's prefix is added).
CAMERA_NAME = "wrist_camera"
#: Name of the table's collision geom.
TABLE_GEOM = "table_top"
#: Name of the plane on the table top that carries the object-table contact pairs.
TABLE_PLANE = "table_contact"
#: Name of the weld between the mocap body and the hand (``hands.scene.hand_scene``).
WELD_NAME = "hand_weld"
#: Names of the giver's hand (a mocap body, handover task), its palm geom and its hold on the
#: object (a weld, active while the giver holds).
GIVER_BODY = "giver"
GIVER_PALM = "giver_palm"
GIVER_WELD = "giver_hold"
#: Half extents (m) of the giver's palm, a box under the object: 90 x 100 mm, 30 mm thick, about
#: an adult's hand breadth at the metacarpals (87 mm, British men, 50th percentile), palm length
#: and hand thickness (33 mm) (S. Pheasant & C. Haslegrave, "Bodyspace", 3rd ed., 2006, hand
#: dimensions table; rounded).
GIVER_PALM_HALF = (0.045, 0.05, 0.015)
#: Gap (m) between the giver's palm and the object's base: the object hangs on the weld, and the
#: two never touch (their contacts are excluded).
GIVER_GAP = 0.0005

#: Sliding friction of household objects (plastic, glass, ceramic, cardboard) on a wooden or
#: laminate table top. Handbook tables give few object-on-table pairs; the nearest are wood or
#: metal on wood, static 0.5 and kinetic 0.3 (S. A. Hill, "How and Why", "Coefficients of
#: Friction", 2022), cast iron on oak, static 0.49, and glass on metal, static 0.5-0.7
#: ("Physics Fundamentals", eCampusOntario, Appendix A, Table A.1). MuJoCo has one coefficient
#: for sticking and sliding; for such engines the mean of the static and kinetic figures is
#: the usual choice (I. Millington, "Game Physics Engine Development", 2nd ed., 2010,
#: Appendix B), 0.4 for the wood figures. Tabulated coefficients depend on the surfaces' finish
#: and state (P. J. Blau, "The significance and use of the friction coefficient", Tribology
#: International 34:585-591, 2001), which is why an environment should randomise it
#: (``CompiledScene.default_table_friction``).
DEFAULT_TABLE_FRICTION = 0.4
#: Accepted range of ``build_scene(table_friction=)``: from a glossy, almost greasy top to a
#: rubber mat.
TABLE_FRICTION_RANGE = (0.05, 1.5)

#: Impedance (MuJoCo ``solimp`` dmin = dmax) of a compliant arm's weld. A soft constraint of
#: impedance d rejects a fraction d of any applied force instantly and responds to the rest as
#: mass / (1 - d); a small d makes the weld a plain spring-damper on the hand's own mass
#: (measured: a 0.5 kg body on a 300 N/m, 15 N s/m weld overshoots a force step by 8.4 % at
#: d = 0.01, as a mass-spring-damper does (8.8 %), and by 54 % at d = 0.9).
ARM_IMPEDANCE = 0.01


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
        table_geom: id of the table top's box, the hand's contacts' table geom.
        table_contact_geom: id of the geom of object-table contacts: the invisible plane on the
            table top that carries ``table_pairs`` (the box with ``table_friction=None``).
        table_pairs: ids of the explicit object-table contact pairs (``model.pair_*``), one per
            object collision geom, in ``object_geoms`` order; empty if the scene was built with
            ``table_friction=None`` (MuJoCo's maximum rule).
        default_table_friction: ``model.pair_friction`` of ``table_pairs`` as compiled
            (n x 5: sliding along two tangents, torsional, rolling twice); a reset scales
            columns 0-1.
        weld: id of the mocap-hand weld (``model.eq_*``).
        arm: the arm impedance the weld realises, or ``None`` for the stiff weld.
        hand_mass: the hand's mass (kg, its root's subtree).
        giver_mocap: index of the giver's mocap body in ``data.mocap_*`` (-1: no giver).
        giver_weld: id of the giver's weld on the object (-1: no giver).
        giver_geoms: ids of the giver's collision geoms (empty without a giver).
        giver_solref: the giver's weld's ``solref`` as compiled (a release scales it down).
        giver_hold: the hold's stiffness (N/m), damping (N s/m) and rotational stiffness
            (N m/rad) after :func:`_apply_giver_hold`'s caps (zeros without a giver).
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
    table_geom: int
    table_contact_geom: int
    table_pairs: NDArray[np.int64]
    default_table_friction: NDArray[np.float64]
    weld: int
    arm: ArmImpedance | None
    hand_mass: float
    giver_mocap: int = -1
    giver_weld: int = -1
    giver_geoms: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    giver_solref: NDArray[np.float64] = field(default_factory=lambda: np.zeros(2))
    giver_hold: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class ArmImpedance:
    """Endpoint impedance of the simulated user's arm, seen at the hand's root (palm frame).

    A human hand held in posture behaves, for small pushes, as a spring-damper about the
    position the arm aims at: stiffness of hundreds of N/m in the horizontal plane
    (Mussa-Ivaldi, Hogan & Bizzi, "Neural, mechanical, and geometric factors subserving arm
    posture in humans", J Neurosci 5(10):2732-2743, 1985; the default is an assumption within
    that magnitude), with damping proportional to stiffness, B = 0.05 s x K (the limb model of
    Selen, Franklin & Wolpert, "Impedance control reduces instability that arises from motor
    noise", J Neurosci 29(40):12606-12616, 2009, Table 1). The rotational stiffness stands for
    the wrist and forearm held actively: a few times the passive wrist stiffness, which is of the
    order of 1 N m/rad (Formica et al., "The passive stiffness of the wrist and forearm",
    J Neurophysiol, 2012; an assumption, the figure not re-read). The stiffness is isotropic
    here; a real arm's is an ellipse whose size, shape and orientation change with posture
    (same 1985 source).

    The arm also carries the hand's weight (gravity compensation on the hand's bodies), as a
    person's feedforward does: the spring acts on perturbations only, and an object held in the
    hand sags it by its weight / stiffness.

    Attributes:
        stiffness: translational stiffness (N/m), isotropic.
        damping: translational damping (N s/m).
        rotational_stiffness: rotational stiffness about any axis (N m/rad).
    """

    stiffness: float = 300.0
    damping: float = 15.0
    rotational_stiffness: float = 2.0

    #: Accepted ranges (closed): from a relaxed arm to a co-contracted one, and what the 2 ms
    #: step integrates stably with the Mia's 0.48 kg.
    STIFFNESS_RANGE = (20.0, 5000.0)
    DAMPING_RANGE = (0.0, 200.0)
    ROTATIONAL_STIFFNESS_RANGE = (0.1, 20.0)

    def __post_init__(self) -> None:
        check_range("arm stiffness", self.stiffness, *self.STIFFNESS_RANGE, unit="N/m")
        check_range("arm damping", self.damping, *self.DAMPING_RANGE, unit="N s/m")
        check_range(
            "arm rotational stiffness",
            self.rotational_stiffness,
            *self.ROTATIONAL_STIFFNESS_RANGE,
            unit="N m/rad",
        )

    @property
    def rotational_damping(self) -> float:
        """Rotational damping (N m s/rad). MuJoCo's weld has one ``solref`` for all six rows,
        so the rotational damping is tied to the translational ratio:
        ``damping * rotational_stiffness / stiffness``."""
        return self.damping * self.rotational_stiffness / self.stiffness

    def equilibrium_lead(
        self,
        velocity: npt.ArrayLike,
        acceleration: npt.ArrayLike,
        angular_velocity: npt.ArrayLike,
        mass: float,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """How far the arm's equilibrium (the mocap pose) must lead the hand's intended path.

        The weld's damping acts on the hand's own velocity (a mocap body has none), so a hand
        pulled along a path trails it by ``(B v + m a) / K``: 28 mm at the peak of a 0.3 m,
        1 s minimum-jerk reach with the defaults. Driving the mocap body at
        ``path + lead`` (the equilibrium-point trajectory of a human arm) makes the hand follow
        the path in free space (0.5 mm peak error measured on that reach) while a contact still
        pushes it back by force / stiffness. The rotational lead is the damping term
        ``(B / K) omega`` (rotational damping over rotational stiffness is ``B / K``, see
        :attr:`rotational_damping`); the inertial term ``I alpha / K_rot`` is left out, under
        2 mrad for the Mia at human speeds.

        Args:
            velocity: the path's linear velocity (m/s, world frame).
            acceleration: its linear acceleration (m/s^2).
            angular_velocity: its angular velocity (rad/s, world frame).
            mass: the hand's mass (kg; ``CompiledScene.hand_mass``).

        Returns:
            The position offset (m) to add to the path and the rotation vector (rad, world
            frame) to apply before the path's orientation.
        """
        v = np.asarray(velocity, dtype=np.float64)
        a = np.asarray(acceleration, dtype=np.float64)
        w = np.asarray(angular_velocity, dtype=np.float64)
        position = (self.damping * v + mass * a) / self.stiffness
        rotation = (self.damping / self.stiffness) * w
        return position, rotation

    def weld_parameters(
        self, inv_mass: float, inv_inertia: float
    ) -> tuple[tuple[float, float], tuple[float, ...], float]:
        """The weld's ``solref``, ``solimp`` and ``torquescale`` that realise this impedance.

        Derivation (MuJoCo's soft constraints, "Computation: Soft constraints"). A weld row with
        residual ``r`` (m), velocity ``v`` and impedance ``d`` (``solimp`` dmin = dmax = d) gets the
        reference acceleration ``a_ref = -(b v + k d r)`` and the regulariser
        ``R = (1 - d) / d * A``, where ``A`` is MuJoCo's diagonal estimate of the row's inverse
        mass (``body_invweight0`` of the hand's root: ``inv_mass`` for the three translation rows,
        ``inv_inertia`` for the rotation rows; the mocap body adds nothing). With the negative
        ``solref = (-s, -beta)`` MuJoCo sets ``k = s / d**2`` and ``b = beta / d``. In a steady
        state under an external force ``F`` the constraint force cancels ``F`` and
        ``a_ref = -R F``, so ``F = k d r / R = s r / ((1 - d) A)``: the stiffness is
        ``K = s / ((1 - d) A)``, and by the same step the damping ``B = beta / ((1 - d) A)``.
        Hence ``s = K (1 - d) A`` and ``beta = B (1 - d) A``: MuJoCo's solref is stiffness and
        damping per unit of the hand's effective mass (times ``1 - d``).

        The rotation rows carry the residual ``torquescale * sin(theta / 2)`` about the error
        axis, with the Jacobian scaled by ``torquescale / 2``; the same steps give the rotational
        stiffness ``K_rot = s * torquescale**2 / (4 (1 - d) A_rot)``, so
        ``torquescale = 2 sqrt(K_rot A_rot / (K A))``, independent of ``d``, and the rotational
        damping ``B * K_rot / K`` (:attr:`rotational_damping`).

        ``d`` is :data:`ARM_IMPEDANCE` (0.01): a soft constraint answers an applied force as a
        body of mass ``m / (1 - d)``, so a small ``d`` keeps the hand's own inertia.

        Args:
            inv_mass: MuJoCo's translational inverse mass estimate of the hand (1/kg).
            inv_inertia: its rotational inverse inertia estimate (1/(kg m^2)).
        """
        return weld_softness(
            self.stiffness, self.damping, self.rotational_stiffness, inv_mass, inv_inertia
        )


def weld_softness(
    stiffness: float,
    damping: float,
    rotational_stiffness: float,
    inv_mass: float,
    inv_inertia: float,
) -> tuple[tuple[float, float], tuple[float, ...], float]:
    """A weld's ``solref``, ``solimp`` and ``torquescale`` for a spring-damper of these
    figures (N/m, N s/m, N m/rad) on a body of MuJoCo's inverse-mass estimates ``inv_mass`` and
    ``inv_inertia``; the derivation is :meth:`ArmImpedance.weld_parameters`'. With the impedance
    :data:`ARM_IMPEDANCE` the weld's force is this spring-damper's whatever the body's true
    inertia (the estimates only cancel out)."""
    d = ARM_IMPEDANCE
    s = stiffness * (1.0 - d) * inv_mass
    beta = damping * (1.0 - d) * inv_mass
    torquescale = 2.0 * float(np.sqrt(rotational_stiffness * inv_inertia / (stiffness * inv_mass)))
    solimp = (d, d, 0.001, 0.5, 2.0)
    return (-s, -beta), solimp, torquescale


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
    # Visible in group 0 and colliding; condim 3 is enough for a support. Its friction 0.5 acts
    # only where MuJoCo's maximum rule picks it, i.e. nowhere: the hand's geoms (rubber, 1.0)
    # win on hand-table contacts, as rubber fingertips on wood should, and object-table contacts
    # take theirs from the explicit pairs of build_scene (table_friction).
    table.add(
        "geom",
        name=TABLE_GEOM,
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
    table_friction: float | None = DEFAULT_TABLE_FRICTION,
    arm: ArmImpedance | None = None,
    giver: ArmImpedance | None = None,
) -> CompiledScene:
    """Assemble and compile table + hand (mocap weld, wrist camera) + object (free joint).

    Args:
        spec: the hand; its ``wrist_camera`` mount carries the camera.
        obj: the object (already scaled).
        camera: the wrist camera.
        name: the arena's model name.
        table_friction: sliding friction of object-table contacts (default
            :data:`DEFAULT_TABLE_FRICTION`, sourced there); ``None`` leaves them to MuJoCo's
            maximum rule (the object's friction), for comparisons.
        arm: the arm's endpoint impedance, realised by the weld; ``None`` keeps the stiff weld
            of :func:`~prosthesis_grasp.hands.scene.hand_scene`.
        giver: add the giver's hand of the handover task, holding the object with this
            endpoint impedance (:func:`_add_giver`, :func:`_apply_giver_hold`).

    Raises:
        ConfigError: ``table_friction`` outside :data:`TABLE_FRICTION_RANGE`, or an ``arm``
            too stiff for the model's time step with this hand.
    """
    if table_friction is not None:
        table_friction = check_range("table friction", table_friction, *TABLE_FRICTION_RANGE)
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
    # Compiled through MjSpec (the same parser and compiler as MjModel.from_xml_string), whose
    # elements carry their resolved defaults, so that pairs and gravity compensation are added
    # to the parsed scene without a second compile.
    mj_spec = mujoco.MjSpec.from_string(arena.to_xml_string(), assets=arena.get_assets())
    object_prefix = f"{obj.name}/"
    if table_friction is not None:
        table_spec = mj_spec.geom(TABLE_GEOM)
        hulls = [
            g
            for g in mj_spec.geoms
            if g.name.startswith(object_prefix) and (g.contype or g.conaffinity)
        ]
        _add_table_plane(mj_spec)
        mj_spec.add_exclude(bodyname1="table", bodyname2=f"{obj.name}/object")
        for geom in hulls:
            _table_pair(mj_spec, table_spec, geom, table_friction)
    if arm is not None:
        for body in mj_spec.bodies:
            if body.name.startswith(scene.prefix):
                body.gravcomp = 1.0
    if giver is not None:
        _add_giver(mj_spec, f"{obj.name}/object")
    model = mj_spec.compile()

    prefix = scene.prefix
    geom_code = np.zeros(model.ngeom, dtype=np.int64)
    group_codes = {group: FIRST_FINGER_CODE + i for i, group in enumerate(spec.finger_links)}
    body_code = {model.body(prefix + spec.links[0].name).id: GEOM_CODES["palm"]}
    for group, links in spec.finger_links.items():
        for link in links:
            body_code[model.body(prefix + link).id] = group_codes[group]
    object_body = model.body(f"{obj.name}/object").id
    table_body = model.body("table").id
    giver_body = model.body(GIVER_BODY).id if giver is not None else -1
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
        elif body == giver_body:
            geom_code[g] = GEOM_CODES["giver"]
    if table_friction is not None:
        geom_code[model.geom(TABLE_PLANE).id] = GEOM_CODES["table"]
    object_geoms = np.flatnonzero(geom_code == GEOM_CODES["object"])
    primary = [spec.primary_joint(m) for m in spec.motor_names]
    hand_root = model.body(prefix + spec.links[0].name).id
    hand_free_qpos = _free_joint_qpos(model, hand_root)
    weld = int(model.equality(WELD_NAME).id)
    table_geom = int(model.geom(TABLE_GEOM).id)
    if arm is not None:
        _apply_arm(model, weld, hand_root, arm)
    giver_hold = (0.0, 0.0, 0.0)
    if giver is not None:
        giver_hold = _apply_giver_hold(
            model, int(model.equality(GIVER_WELD).id), object_body, giver
        )
    # The compiler may store either geom first; key each pair by its object geom.
    plane = int(model.geom(TABLE_PLANE).id) if table_friction is not None else -1
    pair_of_geom = {
        int(model.pair_geom1[p] + model.pair_geom2[p]) - plane: p for p in range(model.npair)
    }
    table_pairs = np.array(
        [pair_of_geom[int(g)] for g in object_geoms if int(g) in pair_of_geom], dtype=np.int64
    )
    if table_friction is not None and len(table_pairs) != len(object_geoms):
        raise ModelError(
            f"object {obj.name!r}: {len(object_geoms)} collision geoms but "
            f"{len(table_pairs)} table contact pairs; the object's collision geoms must be named "
            f"under {object_prefix!r}"
        )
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
        table_geom=table_geom,
        table_contact_geom=plane if plane >= 0 else table_geom,
        table_pairs=table_pairs,
        default_table_friction=model.pair_friction[table_pairs].copy(),
        weld=weld,
        arm=arm,
        hand_mass=float(model.body_subtreemass[hand_root]),
        giver_mocap=int(model.body_mocapid[giver_body]) if giver is not None else -1,
        giver_weld=int(model.equality(GIVER_WELD).id) if giver is not None else -1,
        giver_geoms=np.flatnonzero(geom_code == GEOM_CODES["giver"]),
        giver_solref=(
            model.eq_solref[model.equality(GIVER_WELD).id].copy()
            if giver is not None
            else np.zeros(2)
        ),
        giver_hold=giver_hold,
    )


def _add_giver(mj_spec: mujoco.MjSpec, object_body: str) -> None:
    """The giver's hand: a mocap body whose frame is the object's while it holds it (a weld with
    the identity relative pose), with a palm-sized box under the object's base.

    The weld's softness is set after compiling (:func:`_apply_giver_hold`). The object gets
    gravity compensation, switched on while the giver holds it (``model.body_gravcomp``; MuJoCo
    only computes it for models compiled with some): the giver carries its weight, as the
    user's arm carries the hand's. The palm's contacts with the object are excluded (the weld
    holds it); its contacts with the prosthesis are what the task's ``giver_contact`` outcome
    counts.
    """
    body = mj_spec.worldbody.add_body(name=GIVER_BODY, mocap=True, pos=[0.0, 0.0, 0.0])
    half = GIVER_PALM_HALF
    body.add_geom(
        name=GIVER_PALM,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=list(half),
        pos=[0.0, 0.0, -half[2] - GIVER_GAP],
        rgba=[0.85, 0.68, 0.58, 1.0],
        friction=[1.0, 0.005, 0.0001],
    )
    weld = mj_spec.add_equality(
        type=mujoco.mjtEq.mjEQ_WELD,
        name=GIVER_WELD,
        name1=GIVER_BODY,
        name2=object_body,
        objtype=mujoco.mjtObj.mjOBJ_BODY,
    )
    # Weld data: anchor (3), relative pose (position 3, quaternion 4), torque scale.
    weld.data[0:11] = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    mj_spec.add_exclude(bodyname1=GIVER_BODY, bodyname2=object_body)
    mj_spec.body(object_body).gravcomp = 1.0


def _apply_giver_hold(
    model: mujoco.MjModel, weld: int, object_body: int, hold: ArmImpedance
) -> tuple[float, float, float]:
    """Make the giver's weld on the object the spring-damper ``hold``, within what the time step
    integrates stably for this object; returns the stiffness, damping and rotational stiffness
    it got.

    A stiff hold fixes the object in space while the prosthesis closes on it, so its fingers
    press it off-centre with their full torque, and the object shoots out of the grip when the
    giver lets go (measured: an 80 g, 28 mm cylinder spun up to 300 rad/s within 30 ms of the
    release and the simulation diverged). A human giver's hand yields to the receiver's grip:
    the hold is an arm's endpoint impedance (:class:`ArmImpedance`, whose figures and sources
    apply), so the closing grip centres the object before the release.

    MuJoCo applies a soft constraint's spring and damper explicitly, so a light object (the
    catalog's lightest is 7 g) or a small inertia (2e-7 kg m^2 about a thin cylinder's axis)
    makes a human arm's figures unstable at the 2 ms step. Each figure is capped where
    ``omega x step`` or ``damping / inertia x step`` reaches :data:`GIVER_STEP_LIMIT`: the
    translational stiffness and damping by the object's mass, the rotational stiffness by its
    smallest principal inertia (the rotational damping is ``damping x rotational stiffness /
    stiffness``, as MuJoCo's one ``solref`` per weld ties it). Light and thin objects are
    therefore held more loosely than the arm's figures; the rotational hold of a thin cylinder
    is a few hundredths of N m/rad.

    The weld acts at the object's centre of mass (its anchor, and the same point in the giver's
    frame), so that the translational spring, which carries the object along the path, exerts
    no torque on it: anchored at the base, a 28 x 80 mm cylinder, loosely held in rotation,
    tilted at up to 4.6 rad/s during the transport and the simulation diverged.
    """
    dt = float(model.opt.timestep)
    mass = float(model.body_mass[object_body])
    inertia = float(model.body_inertia[object_body].min())
    limit = GIVER_STEP_LIMIT
    stiffness = min(hold.stiffness, (limit / dt) ** 2 * mass)
    damping = min(hold.damping, limit * mass / dt)
    rotational = min(hold.rotational_stiffness, (limit / dt) ** 2 * inertia)
    if damping > 0.0:
        rotational = min(rotational, limit * inertia * stiffness / (damping * dt))
    inv_mass, inv_inertia = (float(v) for v in model.body_invweight0[object_body])
    solref, solimp, torquescale = weld_softness(
        stiffness, damping, rotational, inv_mass, inv_inertia
    )
    model.eq_solref[weld] = solref
    model.eq_solimp[weld] = solimp
    model.eq_data[weld, WELD_TORQUESCALE_INDEX] = torquescale
    centre = model.body_ipos[object_body]
    model.eq_data[weld, 0:3] = centre  # the anchor on the object
    model.eq_data[weld, 3:6] = centre  # where it sits in the giver's frame
    logger.debug(
        "giver hold on body %d: %.3g N/m, %.3g N s/m, %.3g N m/rad",
        object_body,
        stiffness,
        damping,
        rotational,
    )
    return stiffness, damping, rotational


def _table_pair(
    mj_spec: mujoco.MjSpec, table: mujoco.MjsGeom, geom: mujoco.MjsGeom, friction: float
) -> None:
    """Add the explicit contact pair (table plane, object collision geom) with ``friction``.

    Explicit pairs rather than geom priorities: a higher-priority table would impose all of its
    contact parameters, its condim 3 included, on every object, and balls would lose the rolling
    friction (condim 6) that keeps them in place; it would also take the rubber's friction away
    from hand-table contacts. A pair sets the friction of exactly the object-table contacts and
    keeps everything else as MuJoCo's rule for the table top and the geom gives it (condim,
    torsional and rolling friction by maximum; solref and solimp mixed by solmix). One pair per
    object collision geom, since MuJoCo tests a listed geom pair only as the pair.

    The pairs' table side is :func:`_add_table_plane`'s plane on the table top, not the box:
    MuJoCo tests an explicit pair every step after a bounding-sphere check only, which a 1 m
    box passes against every hull (measured: a 25-hull mug's physics step 45 -> 65 us with box
    pairs), while a plane's check is the hull's height over it. The box stays for the hand, and
    the (table, object) body pair is excluded from MuJoCo's own contacts.
    """
    w_table, w_geom = float(table.solmix), float(geom.solmix)
    mix = 0.5 if w_table + w_geom <= 0.0 else w_table / (w_table + w_geom)
    t_fr, g_fr = np.asarray(table.friction), np.asarray(geom.friction)
    spin = max(float(t_fr[1]), float(g_fr[1]))
    roll = max(float(t_fr[2]), float(g_fr[2]))
    mj_spec.add_pair(
        geomname1=TABLE_PLANE,
        geomname2=geom.name,
        condim=max(int(table.condim), int(geom.condim)),
        friction=[friction, friction, spin, roll, roll],
        solref=list(mix * np.asarray(table.solref) + (1.0 - mix) * np.asarray(geom.solref)),
        solimp=list(mix * np.asarray(table.solimp) + (1.0 - mix) * np.asarray(geom.solimp)),
        margin=max(float(table.margin), float(geom.margin)),
        gap=max(float(table.gap), float(geom.gap)),
    )


def _add_table_plane(mj_spec: mujoco.MjSpec) -> None:
    """An invisible plane on the table top (geom group 3, which cameras do not render), without
    contacts of its own: only the explicit object-table pairs use it. A plane is infinite for
    collisions; nothing reaches below the table top, so this equals the box's top face."""
    table = mj_spec.body("table")
    table.add_geom(
        name=TABLE_PLANE,
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[TABLE_HALF[0], TABLE_HALF[1], 0.05],
        pos=[0.0, 0.0, 0.0],
        contype=0,
        conaffinity=0,
        group=3,
        rgba=[0.0, 0.0, 0.0, 0.0],
    )


#: Largest natural frequency x time step accepted for the compliant weld (an explicit spring
#: integrates stably well below 2; half of one keeps the response close to the continuous one).
MAX_OMEGA_DT = 0.5
#: The giver's hold: the largest natural frequency x time step, and damping / inertia x time
#: step, it is given. Below :data:`MAX_OMEGA_DT`, to leave the margin of the environment's mass
#: randomisation (the object may be 20 % lighter than compiled).
GIVER_STEP_LIMIT = 0.4


def _apply_arm(model: mujoco.MjModel, weld: int, hand_root: int, arm: ArmImpedance) -> None:
    """Write the weld parameters of ``arm`` into the compiled ``model`` (the mapping needs the
    compiled inverse-mass estimates, which no weld parameter changes)."""
    inv_mass, inv_inertia = (float(v) for v in model.body_invweight0[hand_root])
    dt = float(model.opt.timestep)
    for what, omega in (
        ("stiffness", np.sqrt(arm.stiffness * inv_mass)),
        ("rotational stiffness", np.sqrt(arm.rotational_stiffness * inv_inertia)),
    ):
        if omega * dt > MAX_OMEGA_DT:
            raise ConfigError(
                f"arm {what} too high for this hand and time step: natural frequency "
                f"{omega:.0f} rad/s x step {dt * 1e3:g} ms = {omega * dt:.2f} > {MAX_OMEGA_DT}; "
                f"lower the {what} or the time step"
            )
    solref, solimp, torquescale = arm.weld_parameters(inv_mass, inv_inertia)
    model.eq_solref[weld] = solref
    model.eq_solimp[weld] = solimp
    model.eq_data[weld, WELD_TORQUESCALE_INDEX] = torquescale
    logger.debug(
        "arm %s: weld solref %s, torquescale %.3f (inverse mass %.3g, inertia %.3g)",
        arm,
        solref,
        torquescale,
        inv_mass,
        inv_inertia,
    )


#: Index of a weld's torquescale in ``model.eq_data`` (anchor 3, relative pose 7, torquescale).
WELD_TORQUESCALE_INDEX = 10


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
