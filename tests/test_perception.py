"""Tests of the wrist camera, the depth backends and the perception pipeline on inline scenes."""

from __future__ import annotations

import os
import re

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco
import numpy as np
import pytest
from dm_control import mjcf
from scipy.spatial.transform import Rotation

from prosthesis_grasp.errors import ConfigError, UnknownNameError
from prosthesis_grasp.perception import (
    CAMERA_PRESETS,
    NO_NOISE,
    CameraSpec,
    Intrinsics,
    NoiseConfig,
    PerceptionConfig,
    PerceptionPipeline,
    PerceptionStateError,
    add_camera,
    camera_mount_pose,
    camera_preset,
    depth_to_points,
    disparity_to_depth,
    intrinsics_from_model,
    make_depth_backend,
)
from prosthesis_grasp.perception.cloud import image_to_frame
from prosthesis_grasp.perception.noise import apply_depth_noise
from prosthesis_grasp.perception.processing import (
    crop_box,
    crop_sphere,
    downsample,
    pad_points,
    remove_below_height,
)
from prosthesis_grasp.transforms import Pose, quat_from_scipy

BOX_POS = np.array([0.05, -0.03, 0.04])  # m, box centre in world
BOX_HALF = np.array([0.06, 0.04, 0.04])  # m, half sizes of the visual box
BOX_YAW = 0.5  # rad about world z
# A test camera with an off-centre principal point and non-square pixels.
TEST_CAMERA = CameraSpec(
    name="test",
    sensor=Intrinsics(width=320, height=240, fx=260.0, fy=240.0, cx=170.0, cy=110.0),
    near=0.05,
    far=3.0,
    depth_accuracy=0.01,
    noise_exponent=2.0,
)


def build_scene(spec: CameraSpec = TEST_CAMERA, finger: bool = False) -> mujoco.MjModel:
    """A floor, a yawed box (visual group 2, larger collision twin group 3) and a mocap hand.

    The camera looks along the hand's +x with the hand's +z as image up.
    """
    root = mjcf.RootElement(model="perception_test")
    root.compiler.angle = "radian"
    root.worldbody.add("geom", name="floor", type="plane", size=[2, 2, 0.1])
    box = root.worldbody.add("body", name="box", pos=BOX_POS.tolist(), euler=[0, 0, BOX_YAW])
    box.add("geom", name="box_visual", type="box", size=BOX_HALF.tolist(), group=2)
    box.add("geom", name="box_collision", type="box", size=(BOX_HALF + 0.02).tolist(), group=3)
    hand = root.worldbody.add("body", name="hand", mocap=True, pos=[0, 0, 0.6])
    hand.add(
        "geom",
        name="palm",
        type="box",
        size=[0.01, 0.03, 0.01],
        pos=[-0.05, 0, 0],
        group=2,
        contype=0,
        conaffinity=0,
    )
    if finger:
        # A finger in front of the lens, 0.1 m ahead along the view axis.
        hand.add(
            "geom",
            name="finger",
            type="box",
            size=[0.005, 0.2, 0.2],
            pos=[0.1, 0, 0],
            group=2,
            contype=0,
            conaffinity=0,
        )
    add_camera(hand, spec, camera_mount_pose([0, 0, 0], forward=[1, 0, 0], up=[0, 0, 1]), "cam")
    return mujoco.MjModel.from_xml_string(root.to_xml_string())


def look_down(model: mujoco.MjModel, data: mujoco.MjData, height: float, tilt: float = 0.0):
    """Put the hand at ``height`` (m) with its +x (the view axis) pointing down, tilted about y."""
    rot = Rotation.from_euler("y", np.pi / 2 - tilt)  # hand +x -> world -z when tilt is 0
    data.mocap_pos[0] = [0.0, 0.0, height]
    data.mocap_quat[0] = quat_from_scipy(rot)
    mujoco.mj_forward(model, data)


def surface_distance(points: np.ndarray) -> np.ndarray:
    """Distance (m) of world points to the nearest of the floor and the box's visual surface."""
    local = (points - BOX_POS) @ Rotation.from_euler("z", BOX_YAW).as_matrix()
    q = np.abs(local) - BOX_HALF
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
    inside = np.minimum(q.max(axis=1), 0.0)
    return np.minimum(np.abs(points[:, 2]), np.abs(outside + inside))


@pytest.fixture(scope="module")
def scene() -> mujoco.MjModel:
    return build_scene()


# --- camera spec, intrinsics and presets -------------------------------------------------------


def test_presets_carry_table_4_2_figures() -> None:
    d415, pico = CAMERA_PRESETS["realsense_d415"], CAMERA_PRESETS["picoflexx"]
    assert (d415.sensor.width, d415.sensor.height) == (1280, 720)
    assert np.rad2deg([d415.sensor.fov_x, d415.sensor.fov_y]) == pytest.approx([65.0, 40.0])
    assert (d415.near, d415.far) == (0.45, 3.0)
    assert (pico.sensor.width, pico.sensor.height) == (224, 171)
    assert np.rad2deg([pico.sensor.fov_x, pico.sensor.fov_y]) == pytest.approx([62.0, 45.0])
    assert (pico.near, pico.far) == (0.1, 4.0)
    # The render size is apart from the sensor's, and keeps the field of view.
    r = d415.render_intrinsics
    assert (r.width, r.height) == (64, 48)
    assert [r.fov_x, r.fov_y] == pytest.approx([d415.sensor.fov_x, d415.sensor.fov_y])
    # Depth error: 1 % at 1 m for the D415, growing with the square of the distance (stereo).
    assert d415.depth_sigma(1.0) == pytest.approx(0.01)
    assert d415.depth_sigma(2.0) == pytest.approx(0.04)
    assert pico.depth_sigma(2.0) == pytest.approx(0.04)  # ToF: linear, 2 % at 1 m


def test_scaled_intrinsics_keep_pixel_edges() -> None:
    k = Intrinsics(640, 480, 500.0, 510.0, 300.0, 250.0)
    s = k.scaled(64, 48)
    # The left edge of pixel 0 (u = -0.5) maps to the same ray at both sizes.
    assert (-0.5 - s.cx) / s.fx == pytest.approx((-0.5 - k.cx) / k.fx)
    assert (47.5 - s.cy) / s.fy == pytest.approx((479.5 - k.cy) / k.fy)
    assert s.scaled(640, 480) == pytest.approx(k) or np.allclose(
        [s.scaled(640, 480).fx, s.scaled(640, 480).cx], [k.fx, k.cx]
    )


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"fx": -1.0}, r"focal length fx must be finite and positive px; got -1.0"),
        ({"fy": float("nan")}, r"focal length fy must be finite and positive px; got nan"),
        ({"cx": 700.0}, r"principal point cx must lie in \[-0.5, 639.5\] px .* got 700.0"),
        ({"width": 0}, r"image width must be an integer in \[1, 16384\] px; got 0"),
        ({"height": 2.5}, r"image height must be an integer in \[1, 16384\] px; got 2.5"),
    ],
)
def test_bad_intrinsics_raise(kwargs: dict, message: str) -> None:
    args = {"width": 640, "height": 480, "fx": 500.0, "fy": 500.0, "cx": 320.0, "cy": 240.0}
    args.update(kwargs)
    with pytest.raises(ConfigError, match=message):
        Intrinsics(**args)


def test_bad_fov_and_ranges_raise() -> None:
    with pytest.raises(ConfigError, match=r"field of view fov_x must lie in \(0, pi\) rad"):
        Intrinsics.from_fov(64, 48, 3.2, 1.0)
    with pytest.raises(ConfigError, match=r"0 < near < far .* got near=2.0 m, far=1.0 m"):
        camera_preset("realsense_d415", near=2.0, far=1.0)
    with pytest.raises(ConfigError, match=r"got near=-0.1 m"):
        camera_preset("picoflexx", near=-0.1)
    with pytest.raises(ConfigError, match=r"image width must be an integer"):
        camera_preset("picoflexx", render_width=0)
    with pytest.raises(UnknownNameError, match=r"no camera preset 'kinect'; .*picoflexx, "):
        camera_preset("kinect")


def test_camera_mount_pose_axes() -> None:
    pose = camera_mount_pose([0.01, 0.02, 0.03], forward=[1, 0, 0], up=[0, 0, 1])
    rot = pose.rotation
    assert np.allclose(-rot[:, 2], [1, 0, 0])  # looks along -z
    assert np.allclose(rot[:, 1], [0, 0, 1])  # +y up
    with pytest.raises(ConfigError, match=r"must not be parallel to forward"):
        camera_mount_pose([0, 0, 0], forward=[0, 0, 1], up=[0, 0, 2])


def test_model_intrinsics_match_spec(scene: mujoco.MjModel) -> None:
    k = intrinsics_from_model(scene, "cam", 64, 48)
    expected = TEST_CAMERA.render_intrinsics
    assert [k.fx, k.fy, k.cx, k.cy] == pytest.approx(
        [expected.fx, expected.fy, expected.cx, expected.cy]
    )
    with pytest.raises(UnknownNameError, match=r"no camera 'nope'; cameras are: cam"):
        intrinsics_from_model(scene, "nope", 64, 48)


def test_disparity_to_depth_eq_5_5() -> None:
    depth = disparity_to_depth([10.0, 0.0, 50.0], focal=500.0, baseline=0.055)
    assert depth == pytest.approx([2.75, 0.0, 0.55])
    with pytest.raises(ConfigError, match=r"stereo baseline must be finite and positive"):
        disparity_to_depth([1.0], 500.0, 0.0)


def test_depth_to_points_eq_5_6() -> None:
    k = Intrinsics(4, 3, 2.0, 4.0, 1.5, 1.0)
    depth = np.zeros((3, 4))
    depth[2, 3] = 2.0  # pixel u = 3, v = 2
    depth[0, 0] = 5.0  # beyond far: dropped
    points = depth_to_points(depth, k, far=4.0)
    assert points == pytest.approx(np.array([[2.0 * 1.5 / 2.0, 2.0 * 1.0 / 4.0, 2.0]]))
    with pytest.raises(ConfigError, match=r"depth image must have shape \(3, 4\) .* got \(4, 3\)"):
        depth_to_points(np.zeros((4, 3)), k)


# --- depth backends ---------------------------------------------------------------------------


@pytest.mark.parametrize("backend", ["raycast", "gl"])
def test_plane_and_box_back_project_within_1_mm(scene: mujoco.MjModel, backend: str) -> None:
    data = mujoco.MjData(scene)
    look_down(scene, data, 0.5, tilt=0.3)
    k = TEST_CAMERA.render_intrinsics
    config = PerceptionConfig(
        camera=TEST_CAMERA,
        backend=backend,
        noise=NO_NOISE,
        frame="world",
        n_observed=k.width * k.height,
        n_imagined=0,
        workspace_radius=None,
        padding="zeros",
    )
    pipe = PerceptionPipeline(scene, "cam", config)
    pipe.reset(0)
    cloud = pipe.observe(scene, data)
    points = cloud[cloud[:, 3] == 1.0, :3].astype(np.float64)
    assert len(points) > 0.9 * k.width * k.height
    # float32 output carries ~1e-7 m; the 1 mm bound is the acceptance figure.
    assert np.max(surface_distance(points)) < 1e-3
    on_box = points[:, 2] > 0.01
    assert on_box.sum() > 50  # the box is in view, not only the floor
    pipe.close()


def test_backends_agree(scene: mujoco.MjModel) -> None:
    data = mujoco.MjData(scene)
    look_down(scene, data, 0.45, tilt=0.25)
    k = intrinsics_from_model(scene, "cam", 64, 48)
    ray = make_depth_backend("raycast", scene, "cam", k).render(data).copy()
    gl_backend = make_depth_backend("gl", scene, "cam", k)
    gl = gl_backend.render(data).copy()
    gl_backend.close()
    close = np.abs(ray - gl) < 2e-3
    assert close.mean() >= 0.997
    assert np.all(ray > 0.0) and np.all(gl > 0.0)


@pytest.mark.parametrize("backend", ["raycast", "gl"])
def test_camera_sees_visual_group_not_collision(scene: mujoco.MjModel, backend: str) -> None:
    data = mujoco.MjData(scene)
    look_down(scene, data, 0.5)
    k = intrinsics_from_model(scene, "cam", 64, 48)
    visual = make_depth_backend(backend, scene, "cam", k, geom_groups=(0, 2)).render(data).copy()
    collision = make_depth_backend(backend, scene, "cam", k, geom_groups=(0, 3)).render(data)
    # Straight down from 0.5 m: the visual box top is at 0.08 m, the collision twin's at 0.10 m.
    assert np.min(visual) == pytest.approx(0.5 - 0.08, abs=1e-4)
    assert np.min(collision) == pytest.approx(0.5 - 0.10, abs=1e-4)


@pytest.mark.parametrize("backend", ["raycast", "gl"])
def test_hidden_hand_geoms_are_not_seen_and_model_is_restored(backend: str) -> None:
    model = build_scene(finger=True)
    data = mujoco.MjData(model)
    look_down(model, data, 0.5)
    groups = model.geom_group.copy()
    base = {
        "camera": TEST_CAMERA,
        "backend": backend,
        "noise": NO_NOISE,
        "n_imagined": 0,
        "frame": "world",
        "n_observed": 3072,
        "padding": "zeros",
        "workspace_radius": None,
    }
    seen = PerceptionPipeline(model, "cam", PerceptionConfig(**base), hand_bodies=["hand"])
    hidden = PerceptionPipeline(
        model, "cam", PerceptionConfig(**base, see_hand=False), hand_bodies=["hand"]
    )
    for pipe in (seen, hidden):
        pipe.reset(0)
    cloud_seen = seen.observe(model, data)
    z_seen = cloud_seen[cloud_seen[:, 3] == 1.0, 2]
    z_hidden = hidden.observe(model, data)[:, 2]
    # The finger's face is 0.095 m ahead of the lens, which is 0.5 m above the floor.
    assert len(z_seen) == 3072
    assert np.all(z_seen == pytest.approx(0.405, abs=1e-3))
    assert np.max(z_hidden) < 0.1  # the floor and the box, seen through the finger
    assert np.array_equal(model.geom_group, groups)
    seen.close()
    hidden.close()


def test_unknown_backend_and_bad_groups(scene: mujoco.MjModel) -> None:
    k = intrinsics_from_model(scene, "cam", 8, 6)
    with pytest.raises(UnknownNameError, match=r"no depth backend 'vulkan'; .*gl, raycast"):
        make_depth_backend("vulkan", scene, "cam", k)
    with pytest.raises(ConfigError, match=r"geom groups must be a non-empty set .* got \[7\]"):
        make_depth_backend("raycast", scene, "cam", k, geom_groups=(7,))


# --- noise, clipping, mount ------------------------------------------------------------------


def test_depth_noise_matches_configured_sigma() -> None:
    rng = np.random.default_rng(3)
    spec = camera_preset("realsense_d415")
    for z, scale in ((1.0, 1.0), (2.0, 0.5)):
        depth = np.full((200, 200), z)
        apply_depth_noise(depth, spec, NoiseConfig(depth_noise_scale=scale), rng)
        sigma = spec.depth_accuracy * z**2 * scale  # 1 % at 1 m, grows as Z^2
        assert np.std(depth - z) == pytest.approx(sigma, rel=0.03)
        assert abs(np.mean(depth - z)) < 3.0 * sigma / 200.0 * 1.5


def test_dropout_and_range_clipping() -> None:
    rng = np.random.default_rng(4)
    spec = camera_preset("realsense_d415")
    depth = np.linspace(0.1, 4.0, 40_000).reshape(200, 200)
    apply_depth_noise(depth, spec, NoiseConfig(depth_noise_scale=0.0, dropout=0.2), rng)
    kept = depth[depth > 0.0]
    assert kept.min() >= 0.45 and kept.max() <= 3.0  # the D415 sees nothing under 0.45 m
    in_range = (np.linspace(0.1, 4.0, 40_000) >= 0.45) & (np.linspace(0.1, 4.0, 40_000) <= 3.0)
    assert (depth > 0).sum() / in_range.sum() == pytest.approx(0.8, abs=0.02)


def test_flying_pixels_only_at_edges() -> None:
    rng = np.random.default_rng(5)
    depth = np.full((20, 20), 1.0)
    depth[:, 10:] = 2.0
    before = depth.copy()
    apply_depth_noise(
        depth,
        camera_preset("picoflexx"),
        NoiseConfig(depth_noise_scale=0.0, flying_pixels=1.0),
        rng,
    )
    changed = depth != before
    assert changed.any()
    assert np.all(np.flatnonzero(changed.any(axis=0)) == [9])  # the nearer side of the edge
    assert np.all((depth[:, 9] > 1.0) & (depth[:, 9] < 2.0))


def test_d415_range_clipping_in_scene() -> None:
    spec = camera_preset("realsense_d415")
    model = build_scene(spec)
    data = mujoco.MjData(model)
    look_down(model, data, 0.5)  # box top at 0.42 m (< 0.45 m), floor at 0.5 m
    config = PerceptionConfig(
        camera=spec,
        noise=NO_NOISE,
        frame="world",
        n_imagined=0,
        n_observed=3072,
        padding="zeros",
        workspace_radius=None,
    )
    pipe = PerceptionPipeline(model, "cam", config)
    pipe.reset(0)
    cloud = pipe.observe(model, data)
    points = cloud[cloud[:, 3] == 1.0, :3]
    assert len(points) > 1000
    assert np.max(surface_distance(points)) < 1e-3
    # The box top (0.42 m away) is too near to see; its sides below 0.05 m are far enough.
    assert np.max(points[:, 2]) <= 0.05 + 1e-3
    assert np.all(0.5 - points[:, 2] >= 0.45 - 1e-3)


def test_mount_perturbation_shifts_the_observed_plane() -> None:
    model = build_scene()
    data = mujoco.MjData(model)
    look_down(model, data, 1.2)
    config = PerceptionConfig(
        camera=TEST_CAMERA,
        noise=NoiseConfig(depth_noise_scale=0.0, mount_translation=0.01),
        frame="world",
        n_imagined=0,
        workspace_radius=None,
    )
    pipe = PerceptionPipeline(model, "cam", config)
    pipe.reset(11)
    t, r = pipe.mount_offset
    assert np.allclose(r, np.eye(3)) and np.linalg.norm(t) > 0
    points = pipe.observe(model, data)[:, :3].astype(np.float64)
    floor = points[np.abs(points[:, 2] - np.median(points[:, 2])) < 2e-3]
    # The camera looks down its -z: a true camera higher by t_z sees the floor t_z farther,
    # which the nominal mount places t_z lower.
    assert np.median(floor[:, 2]) == pytest.approx(-t[2], abs=2e-4)


# --- pipeline behaviour -----------------------------------------------------------------------


def noisy_config(**overrides) -> PerceptionConfig:
    base = {
        "camera": TEST_CAMERA,
        "noise": NoiseConfig(
            dropout=0.1, flying_pixels=0.5, mount_translation=0.005, mount_rotation=0.01
        ),
        "n_imagined": 16,
        "n_observed": 256,
    }
    base.update(overrides)
    return PerceptionConfig(**base)


def test_same_seed_same_cloud(scene: mujoco.MjModel) -> None:
    data = mujoco.MjData(scene)
    look_down(scene, data, 0.5, tilt=0.2)
    clouds = []
    for seed in (7, 7, 8):
        pipe = PerceptionPipeline(scene, "cam", noisy_config(), hand_bodies=["hand"])
        pipe.reset(np.random.default_rng(seed))
        clouds.append(np.stack([pipe.observe(scene, data) for _ in range(2)]))
    assert np.array_equal(clouds[0], clouds[1])
    assert not np.array_equal(clouds[0], clouds[2])
    assert not np.array_equal(clouds[0][0], clouds[0][1])  # fresh noise every frame


def test_fixed_shape_when_the_camera_sees_nothing(scene: mujoco.MjModel) -> None:
    data = mujoco.MjData(scene)
    data.mocap_pos[0] = [0, 0, 0.6]
    data.mocap_quat[0] = quat_from_scipy(Rotation.from_euler("y", -np.pi / 2))  # looks up
    mujoco.mj_forward(scene, data)
    for label_mode, width in (("onehot", 5), ("scalar", 4)):
        pipe = PerceptionPipeline(
            scene, "cam", noisy_config(label_mode=label_mode), hand_bodies=["hand"]
        )
        pipe.reset(0)
        cloud = pipe.observe(scene, data)
        assert cloud.shape == pipe.obs_shape == (256 + 16, width)
        assert cloud.dtype == np.float32
        assert np.all(cloud[:256] == 0.0)  # empty rows: zero points, zero labels
        if label_mode == "onehot":
            assert np.all(cloud[256:, 3:] == [0.0, 1.0])
        else:
            assert np.all(cloud[256:, 3] == -1.0)


def test_hand_frame_output_matches_world_output(scene: mujoco.MjModel) -> None:
    data = mujoco.MjData(scene)
    look_down(scene, data, 0.5, tilt=0.3)
    clouds = {}
    for frame in ("hand", "world"):
        pipe = PerceptionPipeline(scene, "cam", noisy_config(frame=frame), hand_bodies=["hand"])
        pipe.reset(1)
        clouds[frame] = pipe.observe(scene, data).astype(np.float64)
    hand = mujoco.mj_name2id(scene, mujoco.mjtObj.mjOBJ_BODY, "hand")
    pose = Pose(data.xpos[hand], data.xquat[hand])
    assert np.allclose(pose.apply(clouds["hand"][:, :3]), clouds["world"][:, :3], atol=1e-5)


def test_crop_and_table_removal(scene: mujoco.MjModel) -> None:
    data = mujoco.MjData(scene)
    look_down(scene, data, 0.5, tilt=0.1)
    config = PerceptionConfig(
        camera=TEST_CAMERA,
        noise=NO_NOISE,
        frame="world",
        n_imagined=0,
        table_height=0.0,
        table_margin=0.005,
        n_observed=3072,
        padding="zeros",
        workspace_radius=0.48,
    )
    pipe = PerceptionPipeline(scene, "cam", config)
    pipe.reset(0)
    cloud = pipe.observe(scene, data)
    points = cloud[cloud[:, 3] == 1.0, :3].astype(np.float64)
    assert len(points) > 20
    assert np.all(points[:, 2] > 0.005)  # the floor (table) is gone, the box stays
    assert np.all(np.linalg.norm(points - data.mocap_pos[0], axis=1) <= 0.48 + 1e-6)


def test_memory_keeps_the_object_when_too_close_to_see() -> None:
    spec = camera_preset("realsense_d415")
    model = build_scene(spec)
    data = mujoco.MjData(model)
    results = {}
    for frames in (0, 2):
        config = PerceptionConfig(
            camera=spec,
            noise=NO_NOISE,
            frame="hand",
            n_imagined=0,
            table_height=0.0,
            memory_frames=frames,
            padding="zeros",
        )
        pipe = PerceptionPipeline(model, "cam", config)
        pipe.reset(0)
        look_down(model, data, 0.7)  # box top 0.62 m away: seen
        far_cloud = pipe.observe(model, data)
        look_down(model, data, 0.4)  # box top 0.32 m away: under the D415's 0.45 m
        near_cloud = pipe.observe(model, data)
        results[frames] = (far_cloud, near_cloud)
    assert results[0][0][:, 3].sum() > 0 and results[0][1][:, 3].sum() == 0
    near = results[2][1]
    kept = near[near[:, 3] == 1.0, :3].astype(np.float64)
    assert len(kept) > 0
    world = Pose(data.mocap_pos[0], data.mocap_quat[0]).apply(kept)  # world, at the new pose
    assert np.max(surface_distance(world)) < 1e-3


def test_pipeline_state_errors(scene: mujoco.MjModel) -> None:
    data = mujoco.MjData(scene)
    pipe = PerceptionPipeline(scene, "cam", noisy_config(n_imagined=0))
    with pytest.raises(PerceptionStateError, match=r"call reset\(rng\) before observe"):
        pipe.observe(scene, data)
    pipe.reset(0)
    other = build_scene()
    with pytest.raises(PerceptionStateError, match=r"another model"):
        pipe.observe(other, mujoco.MjData(other))
    with pytest.raises(ConfigError, match=r"16 imagined points need the hand's body names"):
        PerceptionPipeline(scene, "cam", noisy_config())
    with pytest.raises(UnknownNameError, match=r"no body 'wrist'; bodies are: world, box, hand"):
        PerceptionPipeline(scene, "cam", noisy_config(), hand_bodies=["wrist"])
    with pytest.raises(UnknownNameError, match=r"no frame 'camera'; frames are: hand, world"):
        PerceptionConfig(frame="camera")
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "workspace box needs both corners or neither; got low=(0, 0, 0), high=None"
        ),
    ):
        PerceptionConfig(workspace_low=(0, 0, 0))
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "workspace box needs both corners or neither; got low=None, high=(1, 1, 1)"
        ),
    ):
        PerceptionConfig(workspace_high=(1, 1, 1))


# --- on the Mia hand (prosthesis_grasp.hands) -------------------------------------------------


def test_mia_hand_wrist_camera_and_imagined_cloud() -> None:
    hands = pytest.importorskip("prosthesis_grasp.hands")
    spec = hands.mia_right()
    scene = hands.hand_scene(spec)
    mount = spec.mounts["wrist_camera"]
    # The Mia's camera looks out of the palm along the approach; flexed fingers and the thumb
    # come into its view within a few cm, so the minimum range is lowered for this check.
    pico = camera_preset("picoflexx", near=0.01)
    add_camera(scene.hand.find("body", mount.link), pico, mount.pose, "wrist_camera")
    model = scene.compile()
    data = mujoco.MjData(model)
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, i) for i in range(model.nbody)]
    links = [n for n in names if n.startswith(scene.prefix) and n != scene.prefix]
    camera = scene.prefix + "wrist_camera"
    base = {"camera": pico, "noise": NO_NOISE, "padding": "zeros"}
    pipes = {
        see: PerceptionPipeline(
            model,
            camera,
            PerceptionConfig(**base, see_hand=see),
            hand_bodies=links,
            hand_body=scene.prefix + "palm",
        )
        for see in (True, False)
    }
    for pipe in pipes.values():
        pipe.reset(0)
    for joint, angle in (
        ("j_mrl_fle", 1.2),
        ("j_ring_fle", 1.2),
        ("j_little_fle", 1.2),
        ("j_index_fle", 1.2),
        ("j_thumb_fle", 0.5),
    ):
        data.qpos[model.joint(scene.prefix + joint).qposadr[0]] = angle
    mujoco.mj_forward(model, data)
    seen = pipes[True].observe(model, data)
    unseen = pipes[False].observe(model, data)
    assert seen.shape == unseen.shape == (512 + 96, 5)
    pipe = pipes[True]
    imagined = pipe.imagined
    assert set(model.geom_group[imagined.geom_ids]) == {2}  # the visual meshes
    on_palm = model.geom_bodyid[imagined.point_geoms] == pipe.hand_body_id
    # The fingers are in view: many observed points lie within 2 cm of imagined finger points,
    # and fewer once the camera no longer sees the hand.
    fingers = seen[512:][~on_palm, :3]

    def near_fingers(cloud: np.ndarray) -> int:
        points = cloud[cloud[:, 3] == 1.0, :3]
        if len(points) == 0:
            return 0
        gaps = np.min(np.linalg.norm(points[:, None] - fingers[None], axis=2), axis=1)
        return int(np.sum(gaps < 0.02))

    # The fingers fill a small corner of the view of a camera looking out of the palm.
    assert near_fingers(seen) > 10
    assert near_fingers(unseen) < near_fingers(seen) / 2
    # Closing the fingers moves their imagined points; the palm's stay put (palm frame).
    before = seen[512:, :3].copy()
    rng = np.random.default_rng(0)
    for j in range(model.njnt):
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE:
            low, high = model.jnt_range[j]
            data.qpos[model.jnt_qposadr[j]] = rng.uniform(low, high)
    mujoco.mj_forward(model, data)
    after = pipe.observe(model, data)[512:, :3]
    assert np.allclose(after[on_palm], before[on_palm], atol=1e-5)
    assert np.max(np.linalg.norm(after[~on_palm] - before[~on_palm], axis=1)) > 0.01


def reference_observed_points(
    pipe: PerceptionPipeline,
    data: mujoco.MjData,
    depth: np.ndarray,
    rng: np.random.Generator,
    past_frames: list[np.ndarray],
) -> tuple[np.ndarray, np.ndarray]:
    """observed_points as the chain of public steps, one pass each (the pipeline fuses them)."""
    cfg = pipe.config
    apply_depth_noise(depth, cfg.camera, cfg.noise, rng)
    flat = depth.reshape(-1)
    valid = flat > 0.0
    a_w, b_w = image_to_frame(data.cam_xpos[pipe.camera_id], data.cam_xmat[pipe.camera_id])
    world = (pipe.rays[valid] * flat[valid, None]) @ a_w + b_w
    hand_pos, hand_rot = pipe.hand_pose(data)
    if cfg.table_height is not None:
        world = world[remove_below_height(world[:, 2], cfg.table_height, cfg.table_margin)]

    def crop(points: np.ndarray) -> np.ndarray:
        keep = np.ones(len(points), dtype=bool)
        if cfg.workspace_radius is not None:
            keep &= crop_sphere(points, hand_pos, cfg.workspace_radius)
        if cfg.workspace_low is not None:
            local = points if cfg.frame == "world" else (points - hand_pos) @ hand_rot
            keep &= crop_box(local, cfg.workspace_low, cfg.workspace_high)
        return points[keep]

    world = crop(world)
    if cfg.memory_frames > 0:
        past = crop(np.concatenate(past_frames)) if past_frames else np.empty((0, 3))
        past_frames.append(downsample(world, cfg.n_observed, rng, method="random"))
        del past_frames[: -cfg.memory_frames]
        world = np.concatenate([world, past])
    points = world if cfg.frame == "world" else (world - hand_pos) @ hand_rot
    chosen = downsample(points, cfg.n_observed, rng, method=cfg.downsample)
    return pad_points(chosen, cfg.n_observed, rng, mode=cfg.padding)


@pytest.mark.parametrize(
    "overrides",
    [
        {},
        {"frame": "world", "memory_frames": 3, "table_height": 0.0},
        {"memory_frames": 2, "table_height": 0.0, "workspace_radius": 0.6},
        {
            "workspace_low": (-0.3, -0.3, -0.3),
            "workspace_high": (0.65, 0.3, 0.3),
            "memory_frames": 2,
        },
        {"frame": "world", "workspace_radius": None, "padding": "zeros", "n_observed": 4096},
    ],
)
def test_observed_points_equal_the_chain_of_public_steps(
    scene: mujoco.MjModel, overrides: dict
) -> None:
    # The pipeline's single pass (one offset computation, one selection, memory and this frame
    # together) must give exactly the points of the step-by-step chain, bit for bit.
    config = noisy_config(**overrides)
    pipe = PerceptionPipeline(scene, "cam", config, hand_bodies=["hand"])
    pipe.reset(0)
    data = mujoco.MjData(scene)
    rng_pipe, rng_ref = np.random.default_rng(7), np.random.default_rng(7)
    past: list[np.ndarray] = []
    counts = []
    for height, tilt in [(0.7, 0.0), (0.55, 0.2), (0.45, 0.35), (0.6, -0.2), (0.5, 0.1)]:
        look_down(scene, data, height, tilt=tilt)
        depth = pipe.render_depth(data).copy()
        points, filled = pipe.observed_points(data, depth.copy(), rng_pipe)
        expected, expected_filled = reference_observed_points(pipe, data, depth, rng_ref, past)
        assert np.array_equal(filled, expected_filled)
        assert points.tobytes() == expected.tobytes()
        counts.append(int(filled.sum()))
    # Frames with points, and (with a crop) frames the crop or the memory changes.
    assert max(counts) > 0, counts
