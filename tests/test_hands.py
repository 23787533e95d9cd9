"""Tests of the hand models: kinematics against the reference URDF, datasheet physics, mirroring,
actuation, the generated model folder, and errors."""

from __future__ import annotations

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
REFERENCE = ROOT.parent / "shared" / "reference" / "mia_hand_description"
REFERENCE_URDF = REFERENCE / "urdf" / "mia_hand.urdf"
needs_reference = pytest.mark.skipif(
    not REFERENCE_URDF.is_file(),
    reason=f"reference URDF not found at {REFERENCE_URDF} (../shared beside the project root)",
)
TIPS = ("index_tip", "middle_tip", "ring_tip", "little_tip", "thumb_tip")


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
@needs_reference
def test_tip_sites_match_reference_urdf_within_1mm() -> None:
    ours = mia_right()
    reference = from_urdf(REFERENCE_URDF, balance_inertia=True)
    m1, d1 = compiled(ours)
    m2, d2 = compiled(reference)
    rng = np.random.default_rng(20)
    worst = 0.0
    for _ in range(20):
        angles = random_joint_angles(ours, rng)
        set_joints(m1, d1, angles)
        set_joints(m2, d2, angles)
        for tip in TIPS:
            error = np.linalg.norm(d1.site(tip).xpos - d2.site(tip).xpos)
            worst = max(worst, error)
    assert worst < 1e-3, f"worst fingertip error {worst * 1000:.3f} mm"


@needs_reference
def test_reference_urdf_import_resolves_packages_and_mimics() -> None:
    spec = from_urdf(REFERENCE_URDF, balance_inertia=True)
    assert spec.motor_names == ("j_index_fle", "j_mrl_fle", "j_thumb_opp", "j_thumb_fle")
    mimics = {c.joint: c.mimic_of for c in spec.couplings if c.mechanism == "mimic"}
    assert mimics == {"j_ring_fle": "j_mrl_fle", "j_little_fle": "j_mrl_fle"}
    # Every <visual> mesh of the file, resolved through package://mia_hand_description.
    import xml.etree.ElementTree as ET

    expected = len(ET.parse(REFERENCE_URDF).getroot().findall("link/visual/geometry/mesh"))
    visuals = [g for link in spec.links for g in link.geoms if g.role == "visual"]
    assert expected == 14 and len(visuals) == expected
    palm_meshes = [spec.meshes[g.mesh] for g in spec.link("palm").geoms if g.mesh]
    extent = np.ptp(np.vstack([v for v, _ in palm_meshes]), axis=0)
    # The palm visuals (dorsum, palm, wrist) span a hand-sized box, not millimetre or km units.
    assert np.all(extent > 0.02) and np.all(extent < 0.3), extent
    # Link masses sum to about 0.444 kg (docs/MIA_HAND.md).
    assert spec.total_mass == pytest.approx(0.444, abs=0.001)


@needs_reference
def test_reference_urdf_unphysical_inertia_is_reported() -> None:
    with pytest.raises(
        ModelError,
        match=r"link 'index_fle' has an unphysical inertia.*"
        r"balance_inertia=True",
    ):
        from_urdf(REFERENCE_URDF)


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


def test_demo_writes_report_video_and_picture(tmp_path: Path) -> None:
    from prosthesis_grasp.demo import run_demo

    # Two workers: the demo's own path (spawned processes, each with its env and renderer).
    picture, report, video = run_demo(tmp_path, episodes=1, seeds=1, video=True, workers=2)
    assert picture.stat().st_size > 10_000
    import matplotlib.image

    image = matplotlib.image.imread(picture)
    assert image.std() > 0.05  # a real picture, not a blank canvas
    text = report.read_text()
    assert "| rule_based | seen | 1 |" in text and "| close_at_goal | unseen | 1 |" in text
    assert video.suffix == ".gif" and video.stat().st_size > 10_000
    assert (tmp_path / "rule_based" / "seen" / "eval.json").is_file()
    # Rows in the order of the agents and splits, whichever worker finished first.
    rows = [line for line in text.splitlines() if line.startswith("| ") and "|---" not in line]
    names = [tuple(cell.strip() for cell in row.split("|")[1:3]) for row in rows[1:]]
    assert names[-4:] == [
        ("rule_based", "seen"),
        ("rule_based", "unseen"),
        ("close_at_goal", "seen"),
        ("close_at_goal", "unseen"),
    ]
    with pytest.raises(ConfigError, match=r"workers must be a positive integer; got 0"):
        run_demo(tmp_path, episodes=1, workers=0)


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
