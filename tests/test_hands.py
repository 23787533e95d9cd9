"""Tests of the hand models: kinematics against the reference URDF, datasheet physics, mirroring,
actuation, the generated model folder, and errors."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import mujoco
import numpy as np
import pytest

from prosthesis_grasp.errors import ConfigError, ModelError, UnknownNameError
from prosthesis_grasp.hands import (
    HANDS,
    MotorModel,
    build_xml,
    from_urdf,
    get_hand,
    hand_scene,
    mia_left,
    mia_right,
    tripod_hand,
)
from prosthesis_grasp.hands.export import model_folder_files
from prosthesis_grasp.hands.measure import closing_time, grip_force
from prosthesis_grasp.hands.mia import (
    MIA_MASS_KG,
    MRL_MAX_SPEED,
    THUMB_MAX_SPEED,
    THUMB_OPP_GAIN,
    THUMB_OPP_OFFSET,
)

ROOT = Path(__file__).resolve().parents[1]
MODEL_DIR = ROOT / "models" / "mia_hand"
#: The project's own three-digit test hand, a ROS package (tests/data/pg_test_hand/README.md).
TEST_PACKAGE = Path(__file__).resolve().parent / "data" / "pg_test_hand"
TEST_URDF = TEST_PACKAGE / "urdf" / "pg_test_hand.urdf"
TIPS = ("index_tip", "middle_tip", "ring_tip", "little_tip", "thumb_tip")

Vec3 = tuple[float, float, float]
#: A kinematic tree as facts: child link -> (parent link, joint name or None for a fixed joint,
#: origin xyz (m), origin rpy (rad), joint axis in the child frame or None).
Tree = dict[str, tuple[str, str | None, Vec3, Vec3, Vec3 | None]]

# Prensilia's Mia hand description, as facts (Prensilia ``mia_hand_description`` v1.0.2,
# ``urdf/mia_hand.urdf``, BSD): joint origins and axes, and the fingertip collision spheres'
# centres in their links. Every revolute joint turns about its local z axis.
_Z: Vec3 = (0.0, 0.0, 1.0)
PRENSILIA_TREE: Tree = {
    "index_fle": (
        "palm",
        "j_index_fle",
        (0.026305504, 0.11021702, -0.021520771),
        (-0.596919358, 1.415553689, -0.749806523),
        _Z,
    ),
    "index_sensor": (
        "index_fle",
        None,
        (-0.000399255, 0.024237007, -0.000183955),
        (0.000630725, -0.000209123, 0.172082633),
        None,
    ),
    "middle_fle": (
        "palm",
        "j_mrl_fle",
        (0.00514942, 0.113555029, -0.024345273),
        (-1.570794106, 1.483529925, -1.570793986),
        _Z,
    ),
    "middle_sensor": (
        "middle_fle",
        None,
        (0.000444004, 0.025497464, 5.81e-07),
        (1.8e-08, 2.07e-07, -3e-08),
        None,
    ),
    "ring_fle": (
        "palm",
        "j_ring_fle",
        (-0.012250358, 0.112028912, -0.023936352),
        (1.150808096, 1.681244493, 1.321779966),
        _Z,
    ),
    "little_fle": (
        "palm",
        "j_little_fle",
        (-0.027859999, 0.107325219, -0.020605115),
        (1.278342605, 1.775918841, 1.627186179),
        _Z,
    ),
    "thumb_opp": (
        "palm",
        "j_thumb_opp",
        (0.013073999, 0.068108179, -0.001949422),
        (1.43719089, 0.369162768, 0.318591952),
        _Z,
    ),
    "thumb_sensor": (
        "thumb_opp",
        None,
        (-5.942e-06, 0.008997655, 2.453e-06),
        (-1.56e-07, 4.8e-08, -6e-08),
        None,
    ),
    "thumb_fle": (
        "thumb_sensor",
        "j_thumb_fle",
        (-2.7433e-05, 0.008989773, -1.0513e-05),
        (-1.570600271, -1.132572651, 1.570515633),
        _Z,
    ),
}
#: Fingertip sphere centres (link, position in the link, m) [Prensilia URDF, collision_*_tip].
PRENSILIA_TIPS: dict[str, tuple[str, Vec3]] = {
    "index_tip": ("index_sensor", (-0.010449275, 0.059659205, 0.000670571)),
    "middle_tip": ("middle_sensor", (-0.020539736, 0.056403738, 0.000735376)),
    "ring_tip": ("ring_fle", (-0.018231211, 0.076642096, -0.000189718)),
    "little_tip": ("little_fle", (-0.016595591, 0.064731956, -0.000363789)),
    "thumb_tip": ("thumb_fle", (0.015702197, 0.069963992, -0.00075978)),
}
#: Joint limits (lower, upper rad), effort (N m), velocity (rad/s), damping (N m s/rad)
#: [Prensilia URDF]. j_index_fle is signed there; ring and little mimic j_mrl_fle 1:1.
PRENSILIA_JOINTS: dict[str, tuple[tuple[float, float], float, float, float]] = {
    "j_index_fle": ((-1.399999976, 1.399999976), 1.75, 3.140000105, 0.1),
    "j_mrl_fle": ((0.0, 1.396260023), 1.75, 3.140000105, 0.1),
    "j_ring_fle": ((0.0, 1.396260023), 1.75, 3.140000105, 0.1),
    "j_little_fle": ((0.0, 1.396260023), 1.75, 3.140000105, 0.1),
    "j_thumb_opp": ((-0.628318548, 0.0), 3.5, 4.0, 0.2),
    "j_thumb_fle": ((0.0, 1.134500027), 3.5, 1.570000052, 0.1),
}
#: Link masses (kg) [Prensilia URDF]; they sum to 0.444 kg.
PRENSILIA_MASSES: dict[str, float] = {
    "palm": 0.273999989,
    "index_fle": 0.0113,
    "index_sensor": 0.0132,
    "middle_fle": 0.0123,
    "middle_sensor": 0.0132,
    "ring_fle": 0.0263,
    "little_fle": 0.0207,
    "thumb_opp": 0.013,
    "thumb_sensor": 0.000643,
    "thumb_fle": 0.0592,
}

# The test hand's figures as written in tests/data/pg_test_hand/urdf/pg_test_hand.urdf.
_X: Vec3 = (1.0, 0.0, 0.0)
TEST_HAND_TREE: Tree = {
    "digit_a": ("palm", "j_a_fle", (0.025, 0.1, 0.0), (0.1, -0.2, 0.05), _X),  # axis "2 0 0"
    "digit_b": ("palm", "j_b_fle", (-0.025, 0.1, 0.0), (-0.1, -0.2, -0.05), _X),
    "thumb_base": ("palm", "j_thumb_opp", (0.04, 0.03, 0.01), (0.0, 0.4, 0.2), (0.0, 1.0, 0.0)),
    "thumb_sensor": ("thumb_base", None, (0.01, 0.01, 0.0), (0.05, 0.0, -0.1), None),
    "thumb_fle": ("thumb_sensor", "j_thumb_fle", (0.0, 0.012, 0.0), (0.0, 0.0, -0.5), _X),
}
TEST_HAND_TIPS: dict[str, tuple[str, Vec3]] = {
    "a_tip": ("digit_a", (0.0, 0.04, 0.002)),
    "b_tip": ("digit_b", (0.0, 0.04, 0.002)),
    "thumb_tip": ("thumb_fle", (0.0, 0.045, 0.0)),
}


def _rotation(axis: Vec3, angle: float) -> np.ndarray:
    """Rotation by ``angle`` about the unit ``axis`` (Rodrigues)."""
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


def _urdf_rpy(rpy: Vec3) -> np.ndarray:
    """URDF's rpy: roll about the fixed x axis, then pitch about fixed y, then yaw about fixed z."""
    roll, pitch, yaw = rpy
    return _rotation(_Z, yaw) @ _rotation((0.0, 1.0, 0.0), pitch) @ _rotation(_X, roll)


def forward_kinematics(
    tree: Tree, tips: dict[str, tuple[str, Vec3]], angles: dict[str, float]
) -> dict[str, np.ndarray]:
    """Tip positions in the root link's frame (m), computed from the facts alone (the test's
    own implementation of URDF kinematics, independent of the importer and of MuJoCo)."""

    def pose(link: str) -> tuple[np.ndarray, np.ndarray]:
        if link not in tree:  # the root
            return np.eye(3), np.zeros(3)
        parent, joint, xyz, rpy, axis = tree[link]
        r_parent, p_parent = pose(parent)
        r = r_parent @ _urdf_rpy(rpy)
        if joint is not None:
            assert axis is not None
            r = r @ _rotation(axis, angles[joint])
        return r, p_parent + r_parent @ np.asarray(xyz)

    out = {}
    for name, (link, local) in tips.items():
        r, p = pose(link)
        out[name] = p + r @ np.asarray(local)
    return out


def sites_in_root(model, data, spec, names) -> dict[str, np.ndarray]:
    """Site positions in the hand's root body frame (m)."""
    root = model.body(spec.links[0].name).id
    r, p = data.xmat[root].reshape(3, 3), data.xpos[root]
    return {n: r.T @ (data.site(n).xpos - p) for n in names}


def compiled(spec):
    built = build_xml(spec)
    model = mujoco.MjModel.from_xml_string(built.xml, built.assets)
    return model, mujoco.MjData(model)


def set_joints(model, data, angles: dict[str, float], prefix: str = "") -> None:
    for name, value in angles.items():
        data.qpos[model.joint(prefix + name).qposadr[0]] = value
    mujoco.mj_forward(model, data)


def random_joint_angles(spec, rng) -> dict[str, float]:
    """Uniform joint angles within each joint's range, mimic joints following their leader."""
    angles = {j.name: float(rng.uniform(*j.range)) for j in spec.joints}
    for c in spec.couplings:
        if c.mechanism == "mimic":
            angles[c.joint] = c.gain * angles[str(c.mimic_of)] + c.offset
    return angles


# --------------------------------------------------------------------------- scenes step cleanly
SCENE_FILES = sorted(MODEL_DIR.glob("scene*.xml"))


@pytest.mark.parametrize("path", SCENE_FILES, ids=lambda p: p.name)
def test_model_folder_scene_steps_one_second_without_warning(path: Path) -> None:
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    rng = np.random.default_rng(0)
    low, high = model.actuator_ctrlrange.T
    for step in range(int(1.0 / model.opt.timestep)):
        if step % 50 == 0:
            data.ctrl[:] = rng.uniform(low, high)
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning), [w.number for w in data.warning]
    assert np.all(np.isfinite(data.qpos))


def test_model_folder_has_menagerie_files() -> None:
    for name in (
        "right_hand.xml",
        "left_hand.xml",
        "scene.xml",
        "README.md",
        "LICENSE",
        "CHANGELOG.md",
    ):
        assert (MODEL_DIR / name).is_file(), name
    assert SCENE_FILES, "no scene*.xml"


def test_model_folder_matches_the_specs() -> None:
    """models/mia_hand is generated; regenerate with `prosthesis-grasp hands export`."""
    for rel, data in model_folder_files().items():
        path = MODEL_DIR / rel
        assert path.is_file(), f"{rel} missing: run prosthesis-grasp hands export"
        assert path.read_bytes() == data, f"{rel} is stale: run prosthesis-grasp hands export"


@pytest.mark.parametrize("name", sorted(HANDS))
def test_free_floating_hand_steps_one_second_under_random_commands(name: str) -> None:
    spec = get_hand(name)
    scene = hand_scene(spec)
    model = scene.compile()
    data = mujoco.MjData(model)
    motors = MotorModel(spec)
    rng = np.random.default_rng(1)
    dt = model.opt.timestep
    for step in range(int(1.0 / dt)):
        if step % 25 == 0:
            command = rng.uniform(-1.0, 1.0, motors.num_motors)
        motors.step_velocity(command, dt)
        data.ctrl[:] = motors.servo_targets()
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning), [w.number for w in data.warning]
    # The weld holds the hand at the mocap pose: gravity sags it by well under a millimetre.
    sag = np.linalg.norm(data.body(scene.prefix + spec.links[0].name).xpos - data.mocap_pos[0])
    assert sag < 1e-3, sag


# --------------------------------------------------------------------------- against the URDF
def test_tip_sites_match_prensilia_urdf_kinematics_within_1um() -> None:
    """The Mia model's fingertip sites against forward kinematics of Prensilia's figures."""
    spec = mia_right()
    model, data = compiled(spec)
    rng = np.random.default_rng(20)
    worst = 0.0
    for _ in range(20):
        angles = random_joint_angles(spec, rng)
        set_joints(model, data, angles)
        expected = forward_kinematics(PRENSILIA_TREE, PRENSILIA_TIPS, angles)
        ours = sites_in_root(model, data, spec, TIPS)
        worst = max(worst, max(float(np.linalg.norm(ours[t] - expected[t])) for t in TIPS))
    assert worst < 1e-6, f"worst fingertip error {worst * 1000:.6f} mm"


def test_joints_and_masses_match_prensilia_urdf_figures() -> None:
    spec = mia_right()
    for name, (limits, effort, velocity, damping) in PRENSILIA_JOINTS.items():
        joint = spec.joint(name)
        # The index finger flexes by |q| of the signed motor, so its joint spans 0 .. upper.
        low = 0.0 if name == "j_index_fle" else limits[0]
        assert joint.range == pytest.approx((low, limits[1]), abs=1e-9), name
        assert joint.effort == pytest.approx(effort, rel=1e-9), name
        assert joint.velocity == pytest.approx(velocity, rel=1e-9), name
        assert joint.damping == pytest.approx(damping, rel=1e-9), name
        assert joint.axis == pytest.approx(_Z, abs=1e-12), name
    # The signed index motor spans +-255 units = +-1.396 rad (255 * 7.0074 / 1280, the driver's
    # transmission, docs/MIA_HAND.md), inside the URDF's +-1.4 rad.
    assert spec.motor("index").range == pytest.approx((-1.39601, 1.39601), abs=1e-5)
    mimics = {c.joint: c.mimic_of for c in spec.couplings if c.mechanism == "mimic"}
    assert mimics == {"j_ring_fle": "j_mrl_fle", "j_little_fle": "j_mrl_fle"}
    # Link masses sum to about 0.444 kg (docs/MIA_HAND.md); the palm takes the rest of 480 g.
    assert sum(PRENSILIA_MASSES.values()) == pytest.approx(0.444, abs=0.001)
    for link in spec.links[1:]:
        assert link.inertial.mass == pytest.approx(PRENSILIA_MASSES[link.name], rel=1e-9)
    palm = spec.link("palm").inertial.mass
    assert palm == pytest.approx(MIA_MASS_KG - 0.444 + PRENSILIA_MASSES["palm"], abs=0.001)


def test_urdf_import_resolves_packages_meshes_and_mimics() -> None:
    spec = from_urdf(TEST_URDF, balance_inertia=True)
    assert spec.name == "pg_test_hand"
    assert spec.motor_names == ("j_a_fle", "j_thumb_opp", "j_thumb_fle")
    mimic = [c for c in spec.couplings if c.mechanism == "mimic"]
    assert [(c.joint, c.mimic_of, c.motor) for c in mimic] == [("j_b_fle", "j_a_fle", "j_a_fle")]
    assert mimic[0].gain == pytest.approx(0.8) and mimic[0].offset == pytest.approx(0.05)
    # Limits, effort, velocity and damping as written; a motor per actuated joint.
    a = spec.joint("j_a_fle")
    assert a.range == pytest.approx((0.0, 1.5)) and a.effort == pytest.approx(1.2)
    assert a.velocity == pytest.approx(3.0) and a.damping == pytest.approx(0.1)
    assert a.axis == pytest.approx((1.0, 0.0, 0.0))  # "2 0 0", normalised
    assert spec.joint("j_thumb_opp").axis == pytest.approx((0.0, 1.0, 0.0))
    assert spec.joint("j_thumb_fle").axis == pytest.approx((1.0, 0.0, 0.0))  # URDF's default x
    assert spec.joint("j_thumb_fle").damping == pytest.approx(0.0)  # no <dynamics>
    assert spec.motor("j_thumb_opp").range == pytest.approx((-0.6, 0.0))
    assert spec.motor("j_thumb_fle").max_speed == pytest.approx(1.6)
    # The fixed frame stays a jointless link; tips come from the collision_<finger>_tip spheres.
    assert spec.link("thumb_sensor").joint is None
    assert spec.link("thumb_sensor").parent == "thumb_base"
    assert {t.name: t.link for t in spec.tip_sites} == {
        "a_tip": "digit_a",
        "b_tip": "digit_b",
        "thumb_tip": "thumb_fle",
    }
    # Visuals: package:// STL (scaled from mm), a relative OBJ path, a package:// STL twice
    # (once scaled), and a primitive box.
    visuals = {g.name: g for link in spec.links for g in link.geoms if g.role == "visual"}
    assert sorted(visuals) == [
        "digit_a_visual_0",
        "digit_b_visual_0",
        "palm_visual_0",
        "palm_visual_1",
        "thumb_fle_visual_0",
    ]
    assert visuals["palm_visual_1"].kind == "box"
    assert visuals["palm_visual_1"].size == pytest.approx((0.025, 0.005, 0.015))  # half extents
    extent = {n: np.ptp(spec.meshes[n][0], axis=0) for n in spec.meshes}
    np.testing.assert_allclose(extent["palm_visual_0"], [0.08, 0.1, 0.03], atol=1e-9)
    np.testing.assert_allclose(extent["digit_a_visual_0"], [0.014, 0.04, 0.014], atol=1e-9)
    np.testing.assert_allclose(extent["digit_b_visual_0"], [0.014, 0.04, 0.014], atol=1e-9)
    np.testing.assert_allclose(extent["thumb_fle_visual_0"], [0.014, 0.044, 0.014], atol=1e-9)
    # Collision primitives in MJCF half sizes: a 40 mm cylinder of radius 7 mm, a 80 x 100 x 30
    # mm box.
    cylinder = spec.link("digit_a").geoms[0]
    assert cylinder.kind == "cylinder" and cylinder.size == pytest.approx((0.007, 0.02))
    box = spec.link("palm").geoms[0]
    assert box.kind == "box" and box.size == pytest.approx((0.04, 0.05, 0.015))
    assert spec.total_mass == pytest.approx(0.382, abs=1e-9)
    # The palm's inertia is given in a frame turned 0.3 rad about z: rotated into the link frame.
    ixx, iyy, izz, ixy, ixz, iyz = spec.link("palm").inertial.inertia
    c, s = np.cos(0.3), np.sin(0.3)
    assert ixx == pytest.approx(3e-4 * c * c + 2e-4 * s * s, rel=1e-9)
    assert iyy == pytest.approx(3e-4 * s * s + 2e-4 * c * c, rel=1e-9)
    assert ixy == pytest.approx((3e-4 - 2e-4) * c * s, rel=1e-9)
    assert (izz, ixz, iyz) == pytest.approx((4e-4, 0.0, 0.0), abs=1e-15)
    assert spec.link("palm").inertial.com == pytest.approx((0.0, 0.05, -0.005))


def test_urdf_import_forward_kinematics_matches_the_urdf_figures() -> None:
    """The imported model's tips against the test's own URDF kinematics (origins, rpy, axes,
    fixed frames, the mimic joint's multiplier and offset)."""
    spec = from_urdf(TEST_URDF, balance_inertia=True)
    model, data = compiled(spec)
    rng = np.random.default_rng(21)
    for _ in range(20):
        angles = random_joint_angles(spec, rng)
        assert angles["j_b_fle"] == pytest.approx(0.8 * angles["j_a_fle"] + 0.05)
        set_joints(model, data, angles)
        expected = forward_kinematics(TEST_HAND_TREE, TEST_HAND_TIPS, angles)
        ours = sites_in_root(model, data, spec, TEST_HAND_TIPS)
        for tip in TEST_HAND_TIPS:
            np.testing.assert_allclose(ours[tip], expected[tip], atol=1e-9, err_msg=tip)


def test_urdf_import_finds_packages_in_given_folders(tmp_path: Path) -> None:
    """``package_dirs`` may name the parent of package folders (a workspace's ``src``)."""
    workspace = tmp_path / "ws" / "src"
    shutil.copytree(TEST_PACKAGE, workspace / "pg_test_hand")
    elsewhere = tmp_path / "elsewhere"
    (elsewhere / "urdf").mkdir(parents=True)
    (elsewhere / "meshes").mkdir()
    shutil.copy(TEST_URDF, elsewhere / "urdf" / "hand.urdf")
    shutil.copy(TEST_PACKAGE / "meshes" / "digit.obj", elsewhere / "meshes" / "digit.obj")
    with pytest.raises(ModelError, match=re.escape("ROS package 'pg_test_hand' not found")):
        from_urdf(elsewhere / "urdf" / "hand.urdf", balance_inertia=True)
    spec = from_urdf(
        elsewhere / "urdf" / "hand.urdf", package_dirs=[workspace], balance_inertia=True
    )
    assert len(spec.meshes) == 4


def test_urdf_unphysical_inertia_is_reported() -> None:
    with pytest.raises(
        ModelError,
        match=re.escape(
            "URDF link 'digit_b' has an unphysical inertia (principal moments "
            "[5e-07, 2e-06, 3e-06] break the triangle inequality); pass balance_inertia=True "
            "to raise the smaller moments"
        ),
    ):
        from_urdf(TEST_URDF)
    # Repaired: the smaller moments rise by half the deficit (0.25e-6 each, plus 1e-10).
    repaired = from_urdf(TEST_URDF, balance_inertia=True).link("digit_b").inertial.inertia
    assert repaired[:3] == pytest.approx((3e-6, 0.75e-6 + 1e-10, 2.25e-6 + 1e-10), rel=1e-9)


def test_from_urdf_bad_inputs(tmp_path: Path) -> None:
    with pytest.raises(ModelError, match=r"URDF file .*missing.urdf does not exist"):
        from_urdf(tmp_path / "missing.urdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot><link name='a'>")
    with pytest.raises(ModelError, match="is not valid XML"):
        from_urdf(bad)
    inertial = "<inertial><mass value='0.1'/><inertia ixx='1e-5' iyy='1e-5' izz='1e-5'/></inertial>"
    unknown = tmp_path / "unknown.urdf"
    unknown.write_text(
        f"<robot name='r'><link name='a'>{inertial}</link>"
        "<joint name='j' type='revolute'><parent link='a'/><child link='b'/></joint></robot>"
    )
    with pytest.raises(ModelError, match="joint 'j' names unknown link 'b'; links are: a"):
        from_urdf(unknown)
    prismatic = tmp_path / "prismatic.urdf"
    prismatic.write_text(
        f"<robot name='r'><link name='a'>{inertial}</link><link name='b'>{inertial}</link>"
        "<joint name='j' type='prismatic'><parent link='a'/><child link='b'/></joint></robot>"
    )
    with pytest.raises(ModelError, match="type 'prismatic'; supported: revolute, continuous"):
        from_urdf(prismatic)
    mesh = tmp_path / "mesh.urdf"
    mesh.write_text(
        f"<robot name='r'><link name='a'>{inertial}<visual><geometry>"
        "<mesh filename='package://nowhere_pkg/m.stl'/></geometry></visual></link>"
        f"<link name='b'>{inertial}</link>"
        "<joint name='j' type='revolute'><parent link='a'/><child link='b'/>"
        "<limit lower='0' upper='1' effort='1' velocity='1'/></joint></robot>"
    )
    with pytest.raises(ModelError, match="ROS package 'nowhere_pkg' not found"):
        from_urdf(mesh)
    zero_axis = tmp_path / "zero_axis.urdf"
    zero_axis.write_text(
        f"<robot name='r'><link name='a'>{inertial}</link><link name='b'>{inertial}</link>"
        "<joint name='j' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 0'/>"
        "<limit lower='0' upper='1' effort='1' velocity='1'/></joint></robot>"
    )
    with pytest.raises(
        ModelError,
        match=re.escape(
            "URDF joint 'j' has axis [0.0, 0.0, 0.0]; expected three finite numbers, not all zero"
        ),
    ):
        from_urdf(zero_axis)


# --------------------------------------------------------------------------- datasheet physics
def test_total_mass_within_5_percent_of_480_g() -> None:
    for spec in (mia_right(), mia_left()):
        model, _ = compiled(spec)
        mass = model.body_subtreemass[model.body("palm").id]
        assert mass == pytest.approx(MIA_MASS_KG, rel=0.05)


@pytest.mark.parametrize("preset", [p for p in mia_right().presets if p != "open"])
def test_closing_time_within_20_percent_of_motor_speed_figures(preset: str) -> None:
    measured, predicted = closing_time(mia_right(), preset)
    # Datasheet-derived speeds: MRL 4.6 rad/s and thumb 2.3 rad/s (docs/MIA_HAND.md).
    assert pytest.approx(4.6, abs=0.01) == MRL_MAX_SPEED
    assert pytest.approx(2.3, abs=0.01) == THUMB_MAX_SPEED
    assert measured == pytest.approx(predicted, rel=0.2)


def test_presets_reachable_without_self_contact() -> None:
    spec = mia_right()
    model, data = compiled(spec)
    motors = MotorModel(spec)
    for preset in spec.presets:
        set_joints(model, data, motors.joint_targets(motors.preset_positions(preset)))
        assert data.ncon == 0, preset


def test_cylindrical_grip_force_against_70_N_spec() -> None:
    """Seed 004 Table 4.1: grasp force 70 N; the URDF's efforts give the model's."""
    for diameter in (0.06, 0.065, 0.07):
        grip = grip_force(mia_right(), "cylindrical", diameter=diameter)
        assert grip.grip_force == pytest.approx(70.0, rel=0.2), grip
        assert grip.by_group["index"] > 0 and grip.by_group["mrl"] > 0


def test_thumb_opposition_follows_published_law_at_10_points() -> None:
    spec = mia_right()
    scene = hand_scene(spec, free_floating=False, floor=False)
    model = scene.compile()
    data = mujoco.MjData(model)
    motors = MotorModel(spec)
    opp = spec.joint("j_thumb_opp")
    adr = model.joint(scene.prefix + "j_thumb_opp").qposadr[0]
    index_adr = model.joint(scene.prefix + "j_index_fle").qposadr[0]
    low, high = spec.motor("index").range
    for q_index in np.linspace(low, high, 10):
        law = np.clip(
            THUMB_OPP_GAIN * q_index + THUMB_OPP_OFFSET, opp.range[0] + 0.02, opp.range[1] - 0.02
        )
        assert motors.joint_targets([0.0, 0.0, q_index])["j_thumb_opp"] == pytest.approx(law)
        motors.set_position_targets([0.0, 0.0, q_index])
        for _ in range(400):  # 0.8 s: enough for any index move at 4.6 rad/s
            motors.step(model.opt.timestep)
            data.ctrl[:] = motors.servo_targets()
            mujoco.mj_step(model, data)
        assert data.qpos[adr] == pytest.approx(law, abs=0.01)
        # The index finger flexes by |q| whatever the sign.
        assert data.qpos[index_adr] == pytest.approx(abs(q_index), abs=0.01)


def test_ring_and_little_follow_mrl_one_to_one() -> None:
    spec = mia_right()
    scene = hand_scene(spec, free_floating=False, floor=False)
    model = scene.compile()
    data = mujoco.MjData(model)
    motors = MotorModel(spec)
    motors.set_position_targets({"thumb": 0.0, "mrl": 0.9, "index": 0.0})
    for _ in range(400):
        motors.step(model.opt.timestep)
        data.ctrl[:] = motors.servo_targets()
        mujoco.mj_step(model, data)
    q = {
        n: data.qpos[model.joint(scene.prefix + n).qposadr[0]]
        for n in ("j_mrl_fle", "j_ring_fle", "j_little_fle")
    }
    assert q["j_mrl_fle"] == pytest.approx(0.9, abs=0.01)
    assert q["j_ring_fle"] == pytest.approx(q["j_mrl_fle"], abs=0.005)
    assert q["j_little_fle"] == pytest.approx(q["j_mrl_fle"], abs=0.005)


def test_max_aperture_matches_forward_kinematics() -> None:
    spec = mia_right()
    model, data = compiled(spec)
    best = 0.0
    for opp in np.linspace(*spec.joint("j_thumb_opp").range, 9):
        set_joints(model, data, {"j_thumb_opp": opp})
        tips = {n: data.site(n).xpos for n in ("thumb_tip", "index_tip")}
        radii = 0.010514782 + 0.006627175  # fingertip sphere radii [URDF]
        best = max(best, np.linalg.norm(tips["thumb_tip"] - tips["index_tip"]) - radii)
    assert spec.max_aperture == pytest.approx(best, abs=0.005)


# --------------------------------------------------------------------------- mirroring
def test_left_hand_tips_mirror_right_hand() -> None:
    right, left = mia_right(), mia_left()
    m_r, d_r = compiled(right)
    m_l, d_l = compiled(left)
    rng = np.random.default_rng(7)
    mirror = np.array([-1.0, 1.0, 1.0])
    for _ in range(20):
        angles = random_joint_angles(right, rng)
        set_joints(m_r, d_r, angles)
        set_joints(m_l, d_l, angles)
        for tip in TIPS:
            np.testing.assert_allclose(d_l.site(tip).xpos, mirror * d_r.site(tip).xpos, atol=1e-9)
    # Flexion still closes the fingers towards the palmar side (+z) on the left hand.
    set_joints(m_l, d_l, {"j_mrl_fle": 1.2})
    assert d_l.site("middle_tip").xpos[2] > 0.04
    assert left.grasp_site.pose.rotation[:, 0] @ np.array([1.0, 0.0, 0.0]) > 0.99  # to little


# --------------------------------------------------------------------------- motor model
def test_motor_model_speed_limit_and_units_round_trip() -> None:
    spec = mia_right()
    motors = MotorModel(spec)
    motors.set_preset("cylindrical")
    motors.step(0.01)
    speeds = np.array([m.max_speed for m in spec.motors])
    assert np.all(np.abs(motors.positions) <= speeds * 0.01 + 1e-12)
    units = motors.to_motor_units([1.0, 1.0, -1.0])
    motors.set_position_targets(units, units="motor")
    np.testing.assert_allclose(motors.targets, [1.0, 1.0, -1.0])
    # 255 units give the published full ranges (docs/MIA_HAND.md): MRL 1.396 rad, thumb 1.1345 rad.
    motors.set_position_targets([255.0, 255.0, 0.0], units="motor")
    np.testing.assert_allclose(motors.targets[:2], [1.1345, 1.396], atol=2e-3)


def test_range_closure_drives_each_motor_to_its_range_end_in_the_preset_direction() -> None:
    spec = mia_right()
    motors = MotorModel(spec)
    for preset in ("cylindrical", "pinch", "lateral"):
        closed = motors.range_closure(preset)
        for motor, value, target in zip(
            spec.motors, closed, motors.preset_positions(preset), strict=True
        ):
            low, high = motor.range
            expected = high if target > 0 else (low if target < 0 else 0.0)
            assert value == pytest.approx(expected), (preset, motor.name)
    # The open preset moves no motor.
    np.testing.assert_array_equal(motors.range_closure("open"), np.zeros(motors.num_motors))
    with pytest.raises(UnknownNameError, match="no preset 'fist'"):
        motors.range_closure("fist")


def test_motor_model_errors() -> None:
    motors = MotorModel(mia_right())
    with pytest.raises(
        UnknownNameError,
        match="no preset 'fist'; presets are: cylindrical, "
        "lateral, open, pinch, spherical, tridigital",
    ):
        motors.set_preset("fist")
    with pytest.raises(
        ConfigError,
        match=r"motor 'mrl' position target 2 rad lies outside "
        r"\[0, 1.39601\] rad",
    ):
        motors.set_position_targets([0.0, 2.0, 0.0])
    with pytest.raises(
        ConfigError,
        match=r"motor position target must be finite; got "
        r"\[0.0, nan, 0.0\]",
    ):
        motors.set_position_targets([0.0, float("nan"), 0.0])
    with pytest.raises(
        ConfigError,
        match=r"motor velocity command must have shape \(3,\); "
        r"got shape \(2,\)",
    ):
        motors.step_velocity([0.0, 1.0], 0.01)
    with pytest.raises(
        ConfigError,
        match=r"motor 'index' velocity command must lie in "
        r"\[-1, 1\].*got 1.5",
    ):
        motors.step_velocity([0.0, 0.0, 1.5], 0.01)
    with pytest.raises(ConfigError, match=r"motor velocity command must be finite"):
        motors.step_velocity([0.0, float("inf"), 0.0], 0.01)
    with pytest.raises(UnknownNameError, match="no motor 'ring'; motors are: index, mrl, thumb"):
        motors.set_position_targets({"ring": 0.1})
    with pytest.raises(ConfigError, match=r"dt must be finite and positive; got -0.1"):
        motors.step(-0.1)
    with pytest.raises(
        UnknownNameError, match="no hand 'shadow'; hands are: mia_left, mia_right, tripod_right"
    ):
        get_hand("shadow")


# --------------------------------------------------------------------------- a second hand
def test_tripod_hand_closes_on_its_single_motor() -> None:
    spec = tripod_hand()
    assert spec.motor_names == ("grasp",)
    scene = hand_scene(spec, free_floating=False, floor=False)
    model = scene.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)

    def gap() -> float:
        return float(
            np.linalg.norm(
                data.site(scene.prefix + "thumb_tip").xpos
                - data.site(scene.prefix + "index_tip").xpos
            )
        )

    open_gap = gap()
    motors = MotorModel(spec)
    motors.set_preset("tripod")
    for _ in range(400):
        motors.step(model.opt.timestep)
        data.ctrl[:] = motors.servo_targets()
        mujoco.mj_step(model, data)
    assert gap() < open_gap - 0.03
    assert model.nu == 2  # one motor: a servo for index (middle mimics) and one for the thumb


# --------------------------------------------------------------------------- CLI and demo
def test_cli_hands_show(capsys: pytest.CaptureFixture[str]) -> None:
    from prosthesis_grasp.cli import main

    assert main(["hands", "show", "mia_right"]) == 0
    out = capsys.readouterr().out
    assert "j_thumb_opp    <- index  servo 0.95238 * q -0.0052884" in out
    assert main(["hands", "show", "nope"]) == 2


def test_servo_targets_equal_each_couplings_law() -> None:
    # servo_targets evaluates the couplings as arrays: it must
    # equal Coupling.joint_target coupling by coupling, and hand out copies.
    spec = mia_right()
    motors = MotorModel(spec)
    couplings = spec.servo_couplings()
    rng = np.random.default_rng(0)
    low = np.array([m.range[0] for m in spec.motors])
    high = np.array([m.range[1] for m in spec.motors])
    for positions in rng.uniform(low - 0.2, high + 0.2, (50, len(low))):
        expected = [c.joint_target(positions[spec.motor_names.index(c.motor)]) for c in couplings]
        assert motors.servo_targets(positions).tolist() == expected
    motors.set_position_targets(low)
    motors.step(1.0)  # long enough to reach the targets
    first = motors.servo_targets()
    first[:] = 99.0
    assert motors.servo_targets().tolist() == [
        c.joint_target(low[spec.motor_names.index(c.motor)]) for c in couplings
    ]
