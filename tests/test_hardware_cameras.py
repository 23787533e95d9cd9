"""Tests of the bridge's depth cameras (frames, RealSense, recordings) and its real-camera
perception."""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

import prosthesis_grasp
from prosthesis_grasp.errors import ConfigError, DataFormatError, HardwareError
from prosthesis_grasp.hands import get_hand, hand_scene
from prosthesis_grasp.hands.spec import Mount
from prosthesis_grasp.hardware.cameras import (
    CameraOption,
    DepthCamera,
    DepthFrame,
    DepthRecorder,
    RealSenseDepthCamera,
    ReplayCamera,
    ReplayEndedError,
    frame_path,
    open_depth_camera,
    parse_camera_option,
)
from prosthesis_grasp.hardware.real_perception import (
    RealPerception,
    decimate,
    decimation_step,
    perception_for_camera,
)
from prosthesis_grasp.perception import (
    NO_NOISE,
    Intrinsics,
    MissingExtraError,
    PerceptionConfig,
    PerceptionPipeline,
    add_camera,
    camera_preset,
)
from prosthesis_grasp.perception.cloud import depth_to_points, image_to_frame
from prosthesis_grasp.transforms import Pose, matrix_to_quat

K = Intrinsics(8, 6, 7.0, 7.5, 3.5, 2.5)
MOUNT = Mount("palm", Pose((0.01, 0.02, 0.03), (0.9, 0.1, -0.2, 0.3)))


def random_frames(n: int, seed: int = 0) -> list[DepthFrame]:
    rng = np.random.default_rng(seed)
    frames = []
    for i in range(n):
        depth = rng.uniform(0.1, 2.0, K.shape).astype(np.float32)
        depth[rng.random(K.shape) < 0.2] = 0.0  # no data
        frames.append(DepthFrame(depth, K, 10.0 + 0.02 * i))
    return frames


def record(directory: Path, frames: list[DepthFrame]) -> Path:
    with DepthRecorder(directory, camera_name="picoflexx", mount=MOUNT, hand="mia_right") as rec:
        for frame in frames:
            rec.write(frame)
    return directory


# ---------------------------------------------------------------------------------- frames


def test_depth_frame_checks_and_converts() -> None:
    frame = DepthFrame(np.full(K.shape, 0.5), K, 1)
    assert frame.depth.dtype == np.float32 and not frame.depth.flags.writeable
    assert isinstance(frame.timestamp, float)
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "depth image must have shape (6, 8) (height, width) for its intrinsics; got (8, 6)"
        ),
    ):
        DepthFrame(np.zeros((8, 6)), K, 0.0)
    bad = np.zeros(K.shape)
    bad[0, 0] = -0.1
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "depth values must be finite and >= 0 m (0 for no data); got values in "
            "[-0.10000000149011612, 0.0] m"
        ),
    ):
        DepthFrame(bad, K, 0.0)
    bad[0, 0] = np.nan
    with pytest.raises(ConfigError, match=r"depth values must be finite and >= 0 m"):
        DepthFrame(bad, K, 0.0)
    bad[0, 0] = np.inf
    with pytest.raises(ConfigError, match=r"got values in \[0.0, inf\] m"):
        DepthFrame(bad, K, 0.0)


# ---------------------------------------------------------------------------------- recordings


def test_record_then_replay_is_bit_for_bit(tmp_path: Path) -> None:
    frames = random_frames(5)
    directory = record(tmp_path / "rec", frames)
    meta = json.loads((directory / "camera.json").read_text())
    assert meta["frame_count"] == 5 and meta["camera"] == "picoflexx"
    assert meta["depth_units"] == "m" and meta["depth_dtype"] == "float32"
    camera = ReplayCamera(directory)
    assert isinstance(camera, DepthCamera)
    assert camera.intrinsics == K and camera.camera_name == "picoflexx"
    assert camera.hand == "mia_right" and camera.mount.link == "palm"
    assert np.array_equal(camera.mount.pose.pos, MOUNT.pose.pos)
    assert np.array_equal(camera.mount.pose.quat, MOUNT.pose.quat)
    with camera:
        for frame in frames:
            back = camera.read()
            assert back.depth.dtype == np.float32
            assert back.depth.tobytes() == frame.depth.tobytes()
            assert back.timestamp == frame.timestamp  # float64 stored, exact
            assert back.intrinsics == frame.intrinsics
        with pytest.raises(
            ReplayEndedError,
            match=re.escape(
                f"replay {str(directory)!r}: all 5 frames played (give loop=True to start again "
                "from the first)"
            ),
        ):
            camera.read()
    with pytest.raises(HardwareError, match=r"replay camera is not started; call start\(\) first"):
        camera.read()


def test_a_looped_replay_starts_again_with_increasing_timestamps(tmp_path: Path) -> None:
    frames = random_frames(3)
    with ReplayCamera(record(tmp_path / "rec", frames), loop=True) as camera:
        got = [camera.read() for _ in range(7)]
    assert camera.position == 7
    for i, frame in enumerate(got):
        assert np.array_equal(frame.depth, frames[i % 3].depth)
    stamps = np.array([f.timestamp for f in got])
    # The lap is the span plus one period: 0.04 + 0.02 s.
    assert stamps == pytest.approx(10.0 + 0.02 * np.arange(7), abs=1e-9)


def test_the_recorder_refuses_bad_input(tmp_path: Path) -> None:
    full = tmp_path / "full"
    full.mkdir()
    (full / "x.txt").write_text("x")
    with pytest.raises(
        ConfigError,
        match=re.escape(f"recording directory {str(full)!r} must be new or empty; it holds files"),
    ):
        DepthRecorder(full, camera_name="picoflexx", mount=MOUNT)
    rec = DepthRecorder(tmp_path / "rec", camera_name="picoflexx", mount=MOUNT)
    rec.write(random_frames(1)[0])
    other = Intrinsics(8, 6, 9.0, 9.0, 3.5, 2.5)
    with pytest.raises(
        ConfigError,
        match=re.escape(
            f"every frame of a recording must have the first frame's intrinsics {K}; frame 1 has "
            f"{other}"
        ),
    ):
        rec.write(DepthFrame(np.zeros(K.shape), other, 11.0))
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "frame timestamps of a recording must not decrease; frame 1 has 9.0 s after 10.0 s"
        ),
    ):
        rec.write(DepthFrame(np.zeros(K.shape), K, 9.0))
    rec.close()
    with pytest.raises(ConfigError, match=r"is closed; open a new one"):
        rec.write(random_frames(1)[0])


def test_an_empty_recorder_writes_nothing(tmp_path: Path, caplog) -> None:
    DepthRecorder(tmp_path / "rec", camera_name="picoflexx", mount=MOUNT).close()
    assert not (tmp_path / "rec" / "camera.json").exists()
    assert "no frame recorded" in caplog.text


def test_bad_replay_directories_name_the_file_and_what_was_expected(tmp_path: Path) -> None:
    layout = (
        "a recording holds camera.json, timestamps.npy and frames/000000.npy, ... (written by "
        "DepthRecorder)"
    )
    missing = tmp_path / "nowhere"
    with pytest.raises(
        ConfigError, match=re.escape(f"replay directory {str(missing)!r} does not exist; {layout}")
    ):
        ReplayCamera(missing)
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(
        DataFormatError, match=re.escape(f"{empty / 'camera.json'}: missing; {layout}")
    ):
        ReplayCamera(empty)

    good = record(tmp_path / "good", random_frames(3))
    meta_path = good / "camera.json"
    meta = json.loads(meta_path.read_text())

    # A frame of the wrong shape.
    np.save(frame_path(good, 1), np.zeros((6, 7), dtype=np.float32))
    with pytest.raises(
        DataFormatError,
        match=re.escape(
            f"{frame_path(good, 1)}: holds a float32 array of shape (6, 7); expected a float32 "
            ".npy array of shape (6, 8) (height, width), depth in m"
        ),
    ):
        ReplayCamera(good)
    # A frame of the wrong type (uint16 millimetres are not this format).
    np.save(frame_path(good, 1), np.zeros((6, 8), dtype=np.uint16))
    with pytest.raises(DataFormatError, match=r"000001.npy: holds a uint16 array of shape"):
        ReplayCamera(good)
    # A missing frame.
    frame_path(good, 1).unlink()
    with pytest.raises(
        DataFormatError,
        match=re.escape(
            f"{frame_path(good, 1)}: missing; expected a float32 .npy array of shape (6, 8)"
        ),
    ):
        ReplayCamera(good)
    np.save(frame_path(good, 1), np.zeros((6, 8), dtype=np.float32))

    # camera.json with keys missing.
    broken = {k: v for k, v in meta.items() if k not in ("intrinsics", "frame_count")}
    meta_path.write_text(json.dumps(broken))
    with pytest.raises(
        DataFormatError,
        match=re.escape(
            f"{meta_path}: missing key(s) intrinsics, frame_count; camera.json must hold: "
            "version, camera, intrinsics, mount, depth_units, depth_dtype, frame_count"
        ),
    ):
        ReplayCamera(good)
    # Intrinsics without a key, and out of range.
    meta_path.write_text(json.dumps({**meta, "intrinsics": {"width": 8}}))
    with pytest.raises(
        DataFormatError,
        match=re.escape(
            f"{meta_path}: 'intrinsics' must be an object with keys width, height, fx, fy, cx, cy; "
            "got {'width': 8}"
        ),
    ):
        ReplayCamera(good)
    meta_path.write_text(json.dumps({**meta, "intrinsics": {**meta["intrinsics"], "fx": -1.0}}))
    with pytest.raises(
        DataFormatError,
        match=re.escape(
            f"{meta_path}: bad 'intrinsics': focal length fx must be finite and positive px; got "
            "-1.0"
        ),
    ):
        ReplayCamera(good)
    meta_path.write_text(json.dumps({**meta, "mount": {"link": "palm", "pos": [0, 0]}}))
    with pytest.raises(DataFormatError, match=re.escape(f"{meta_path}: 'mount' must be an object")):
        ReplayCamera(good)
    meta_path.write_text(json.dumps({**meta, "frame_count": 0}))
    with pytest.raises(
        DataFormatError,
        match=re.escape(f"{meta_path}: 'frame_count' must be an integer >= 1; got 0"),
    ):
        ReplayCamera(good)
    meta_path.write_text(json.dumps({**meta, "depth_units": "mm"}))
    with pytest.raises(
        DataFormatError,
        match=re.escape(
            f"{meta_path}: depth_units 'mm' and depth_dtype 'float32'; expected 'm' and 'float32'"
        ),
    ):
        ReplayCamera(good)
    meta_path.write_text("{not json")
    with pytest.raises(DataFormatError, match=re.escape(f"{meta_path}: is not valid JSON")):
        ReplayCamera(good)

    # Timestamps of the wrong length.
    meta_path.write_text(json.dumps(meta))
    np.save(good / "timestamps.npy", np.zeros(2))
    with pytest.raises(
        DataFormatError,
        match=re.escape(
            f"{good / 'timestamps.npy'}: holds a float64 array of shape (2,); expected a float64 "
            ".npy array of shape (3,), non-decreasing s"
        ),
    ):
        ReplayCamera(good)
    np.save(good / "timestamps.npy", np.array([0.0, 1.0, 0.5]))
    with pytest.raises(DataFormatError, match=r"holds non-finite or decreasing timestamps"):
        ReplayCamera(good)
    np.save(good / "timestamps.npy", np.array([0.0, 1.0, 2.0]))
    ReplayCamera(good)  # repaired

    # A frame whose header is right but whose data is not a depth (found when played).
    bad = np.zeros((6, 8), dtype=np.float32)
    bad[2, 2] = -1.0
    np.save(frame_path(good, 0), bad)
    with (
        ReplayCamera(good) as camera,
        pytest.raises(
            DataFormatError,
            match=re.escape(f"{frame_path(good, 0)}: depth values must be finite and >= 0 m"),
        ),
    ):
        camera.read()


def test_camera_options() -> None:
    assert parse_camera_option("sim") == CameraOption("sim")
    assert parse_camera_option("realsense") == CameraOption("realsense")
    assert parse_camera_option("replay:/data/rec") == CameraOption("replay", Path("/data/rec"))
    with pytest.raises(
        ConfigError, match=re.escape("camera must be sim, realsense or replay:DIR; got 'kinect'")
    ):
        parse_camera_option("kinect")
    with pytest.raises(ConfigError, match=re.escape("camera 'replay:' needs a directory")):
        parse_camera_option("replay:")
    with pytest.raises(ConfigError, match=r"camera 'sim' has no device to open here"):
        open_depth_camera("sim")


# ---------------------------------------------------------------------------------- RealSense


def test_realsense_without_the_extra_gives_the_extra_message(monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "pyrealsense2", None)
    message = (
        "the RealSense adaptor needs pyrealsense2, which is not installed; install the optional "
        "extra 'realsense': pip install 'prosthesis_grasp[realsense]'"
    )
    with pytest.raises(MissingExtraError, match=re.escape(message)):
        RealSenseDepthCamera()
    with pytest.raises(MissingExtraError, match=re.escape(message)):
        open_depth_camera("realsense")


def test_realsense_depth_camera_applies_the_scale_and_reads_the_intrinsics(fake_realsense) -> None:
    """Against a stand-in of the pyrealsense2 API (the package is not installed here)."""
    raw = np.arange(48 * 64, dtype=np.uint16).reshape(48, 64)
    fake_realsense(raw)
    with pytest.raises(HardwareError, match=r"RealSense camera is not streaming"):
        RealSenseDepthCamera().read()
    with RealSenseDepthCamera(64, 48, 30) as camera:
        assert isinstance(camera, DepthCamera) and camera.camera_name == "realsense_d415"
        frame = camera.read(0.5)
        with pytest.raises(HardwareError, match=r"no RealSense frame within 5 ms"):
            camera.read(0.005)
    assert frame.intrinsics == Intrinsics(64, 48, 60.0, 61.0, 31.0, 24.0)
    assert frame.depth.dtype == np.float32
    assert frame.depth == pytest.approx(raw * 0.00025, rel=1e-6)


# ---------------------------------------------------------------------------------- geometry


def _tilted_plane_scene(spec, camera, distance: float, normal_cam: np.ndarray):
    """A hand fixed at the origin with its wrist camera, and a large thin box whose near face
    is the plane through (0, 0, -distance) with normal ``normal_cam`` in the MuJoCo camera
    frame; returns the model, its data and the plane in the hand frame (point, normal)."""
    mount = spec.mounts["wrist_camera"]
    n = normal_cam / np.linalg.norm(normal_cam)
    x = np.array([1.0, 0.0, 0.0])
    x -= (x @ n) * n
    x /= np.linalg.norm(x)
    box_rot_cam = np.column_stack([x, np.cross(n, x), n])
    point_cam = np.array([0.0, 0.0, -distance])
    # The plane in the palm frame from the mount pose alone (no image-frame convention).
    r_mount = mount.pose.rotation
    point_hand = mount.pose.pos + r_mount @ point_cam
    normal_hand = r_mount @ n
    # The palm's world pose in a hand fixed at the origin (the root link's own pose).
    scene = hand_scene(spec, pose=Pose(), free_floating=False, floor=False)
    add_camera(scene.hand.find("body", mount.link), camera, mount.pose, name="wrist_camera")
    probe = scene.compile()
    data = mujoco.MjData(probe)
    mujoco.mj_forward(probe, data)
    palm = probe.body(scene.prefix + "palm").id
    palm_pos, palm_rot = data.xpos[palm].copy(), data.xmat[palm].reshape(3, 3).copy()
    half = 0.005
    centre_hand = point_hand - normal_hand * half
    scene.arena.worldbody.add(
        "geom",
        name="wall",
        type="box",
        size=(2.0, 2.0, half),
        pos=palm_pos + palm_rot @ centre_hand,
        quat=matrix_to_quat(palm_rot @ r_mount @ box_rot_cam),
    )
    model = scene.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data, scene.prefix, point_hand, normal_hand


def test_a_plane_in_front_of_the_camera_lands_where_the_simulation_sees_it() -> None:
    """A tilted plane (depth varies along both image axes, so a flipped axis shows) rendered by
    MuJoCo and back-projected by the simulated pipeline, against the same plane as a synthetic
    depth image through RealPerception: point for point within 1e-6 m, and on the plane placed
    by the mount pose alone within 1e-6 m."""
    spec = get_hand("mia_right")
    camera = camera_preset("picoflexx")
    distance = 0.35
    normal_cam = np.array([0.25, 0.35, 1.0])  # tilted towards +x (right) and +y (up)
    model, data, prefix, point_hand, normal_hand = _tilted_plane_scene(
        spec, camera, distance, normal_cam
    )
    k = camera.render_intrinsics
    n_pixels = k.width * k.height
    bodies = [prefix + link.name for link in spec.links]
    config = PerceptionConfig(
        camera=camera,
        backend="raycast",
        see_hand=False,
        noise=NO_NOISE,
        workspace_radius=None,
        n_observed=n_pixels,
        n_imagined=0,
    )
    pipeline = PerceptionPipeline(
        model, prefix + "wrist_camera", config, hand_bodies=bodies, hand_body=bodies[0]
    )
    pipeline.reset(0)
    rendered = pipeline.render_depth(data).copy()
    sim_points, sim_filled = pipeline.observed_points(
        data, rendered.copy(), np.random.default_rng(0)
    )
    assert sim_filled.all()

    # The synthetic image: planar depth Z of the plane along each pixel's ray, in the image
    # frame (X right, Y down, Z forward): the MuJoCo camera frame's (x, -y, -z).
    n_img = np.diag([1.0, -1.0, -1.0]) @ (normal_cam / np.linalg.norm(normal_cam))
    rays = k.rays()
    depth = ((n_img @ np.array([0.0, 0.0, distance])) / (rays @ n_img)).reshape(k.shape)
    assert depth.min() > camera.near and depth.max() < camera.far
    assert np.ptp(depth[:, 0] - depth[:, -1]) > 0.0 and np.ptp(depth[0] - depth[-1]) > 0.0
    np.testing.assert_allclose(depth, rendered, atol=1e-6)  # MuJoCo renders the same image

    perception = RealPerception(
        spec,
        camera,
        n_observed=n_pixels,
        n_imagined=0,
        rng=np.random.default_rng(0),
        remove_table=False,
        workspace_radius=None,
    )
    points, filled = perception.observed_points(DepthFrame(depth, pipeline.intrinsics, 0.0))
    assert filled.all()
    # Row-major pixel order on both sides: point for point (float32 depth: ~1e-8 m rounding).
    np.testing.assert_allclose(points, sim_points, atol=1e-6)
    np.testing.assert_allclose((points - point_hand) @ normal_hand, 0.0, atol=1e-6)
    # The image's top-left pixel sees up (+y) and left (-x) of the camera (MuJoCo frame).
    r_mount = spec.mounts["wrist_camera"].pose.rotation
    corner_cam = r_mount.T @ (points[0] - spec.mounts["wrist_camera"].pose.pos)
    assert corner_cam[0] < -0.1 and corner_cam[1] > 0.1 and corner_cam[2] < -0.2


def test_decimation_keeps_each_kept_pixels_point() -> None:
    """A 640 x 480 frame decimated to the 64 x 48 render size: each kept pixel back-projects
    to the point it had in the full frame."""
    full_k = Intrinsics(640, 480, 380.0, 382.0, 318.7, 241.2)
    rng = np.random.default_rng(0)
    frame = DepthFrame(rng.uniform(0.2, 1.0, full_k.shape), full_k, 3.0)
    camera = camera_preset("picoflexx")
    step = decimation_step(full_k, camera.render_width, camera.render_height)
    assert step == 10
    small = decimate(frame, step)
    assert small.intrinsics.shape == (48, 64) and small.timestamp == 3.0
    full_points = depth_to_points(frame.depth, full_k).reshape(480, 640, 3)
    np.testing.assert_allclose(
        depth_to_points(small.depth, small.intrinsics).reshape(48, 64, 3),
        full_points[4::10, 4::10],
        atol=1e-12,
    )
    assert decimate(frame, 1) is frame
    with pytest.raises(ConfigError, match=re.escape("decimation step must be an integer >= 1")):
        decimate(frame, 0)
    # RealPerception decimates a large frame to about the render size.
    perception = RealPerception(
        get_hand("mia_right"),
        camera,
        n_observed=5000,
        n_imagined=0,
        rng=np.random.default_rng(0),
        remove_table=False,
        workspace_radius=None,
        padding="zeros",
    )
    _, filled = perception.observed_points(frame)
    assert filled.sum() == 64 * 48


def test_real_perception_settings_and_draws(tmp_path: Path) -> None:
    spec = get_hand("mia_right")
    camera = camera_preset("picoflexx")
    k = camera.render_intrinsics
    depth = np.full(k.shape, 0.4, dtype=np.float32)
    depth[10:30, 20:40] = 0.3  # an object in front of a wall
    frame = DepthFrame(depth, k, 0.0)
    motors = np.array([0.3, 0.5, -0.2])

    def make(**kw):
        counts = {"n_observed": 128, "n_imagined": 32, **kw}
        return RealPerception(spec, camera, rng=np.random.default_rng(7), **counts)

    a, b = make(), make()
    cloud = a.observe(frame, motors)
    assert np.array_equal(cloud, b.observe(frame, motors))  # same seed, same cloud
    # The wall is the dominant plane: RANSAC removes it and keeps the object at 0.3 m.
    observed = cloud[:128][cloud[:128, 3] == 1.0, :3].astype(np.float64)
    pose = a.image_to_hand()
    depth_seen = pose.inverse().apply(observed)[:, 2]
    assert depth_seen == pytest.approx(0.3, abs=1e-6)
    # A calibrated extrinsic replaces the mount.
    c = make(extrinsic=pose)
    assert np.array_equal(c.observe(frame, motors), cloud)
    with pytest.raises(
        ConfigError, match=re.escape("measured motor angles must have shape (3,); got shape (2,)")
    ):
        a.observe(frame, [0.1, 0.2])
    with pytest.raises(ConfigError, match=re.escape("measured motor angles must be finite")):
        a.observe(frame, [0.1, np.nan, 0.2])
    with pytest.raises(
        ConfigError, match=re.escape("observed point count must be an integer >= 1")
    ):
        make(n_observed=0)
    from dataclasses import replace

    with pytest.raises(
        ConfigError,
        match=re.escape(
            "hand 'mia_right' has no 'wrist_camera' mount (mounts: none); give mount= or extrinsic="
        ),
    ):
        RealPerception(
            replace(spec, mounts={}),
            camera,
            n_observed=8,
            n_imagined=0,
            rng=np.random.default_rng(0),
        )
    # A camera on a finger moves with the finger's joint (forward kinematics every frame).
    on_finger = make(mount=Mount("index_fle", Pose((0.0, 0.02, 0.0))))
    on_finger.set_motor_angles([0.3, 0.5, 0.0])
    straight = on_finger.image_to_hand()
    on_finger.set_motor_angles([0.3, 0.5, 0.8])
    assert np.linalg.norm(on_finger.image_to_hand().pos - straight.pos) > 0.005
    # A replay's recorded mount is the one its perception uses.
    directory = record(tmp_path / "rec", random_frames(1))
    with ReplayCamera(directory) as replay:
        perception = perception_for_camera(
            replay, spec, n_observed=8, n_imagined=0, rng=np.random.default_rng(0)
        )
    assert perception.mount == replay.mount and perception.camera.name == "picoflexx"


# ---------------------------------------------------------------------------------- the env


@pytest.fixture(scope="module")
def env_frames(tmp_path_factory: pytest.TempPathFactory):
    """Frames of the env's wrist camera early in three approaches (the object in view), recorded,
    and for each the env's side: its observed points of that frame, its imagined points, the
    joint angles, the measured motor angles, the hand pose, the true object points (the pixels
    whose depth changes when the object is moved away, back-projected as the env does) and the
    table plane in the hand frame."""
    env = prosthesis_grasp.make_env("mia_grasp")
    u = env.unwrapped
    directory = tmp_path_factory.mktemp("sim_recording") / "rec"
    spec = u.spec_hand
    records = []
    with DepthRecorder(
        directory,
        camera_name=u.camera_spec.name,
        mount=spec.mounts["wrist_camera"],
        hand=spec.name,
    ) as recorder:
        for seed in (1, 3, 7):
            env.reset(seed=seed)
            pipeline, scene, data = u.pipeline, u.scene, u.data
            for step in range(13):
                if step % 6 == 0:
                    records.append(_env_record(u, pipeline, scene, data, spec))
                    recorder.write(
                        DepthFrame(records[-1]["depth"], pipeline.intrinsics, 0.02 * len(records))
                    )
                env.step(np.zeros(env.action_space.shape))
    n_imagined = u.pipeline.config.n_imagined
    env.close()
    return spec, u.camera_spec, n_imagined, directory, records


def _env_record(u, pipeline, scene, data, spec) -> dict:
    # Poses of the state's own qpos (a step leaves those of its start).
    mujoco.mj_forward(u.model, data)
    depth = pipeline.render_depth(data).astype(np.float32)
    qpos = data.qpos.copy()
    data.qpos[scene.object_qpos + 2] -= 10.0  # the object out of sight
    mujoco.mj_forward(u.model, data)
    bare = pipeline.render_depth(data).copy()
    data.qpos[:] = qpos
    mujoco.mj_forward(u.model, data)
    hand_pos, hand_rot = (a.copy() for a in pipeline.hand_pose(data))
    cam = pipeline.camera_id
    a, b = image_to_frame(data.cam_xpos[cam], data.cam_xmat[cam], hand_pos, hand_rot)
    near = pipeline.config.camera.near
    mask = ((np.abs(depth - bare) > 1e-3) & (depth >= near)).reshape(-1)
    truth = (pipeline.rays[mask] * depth.reshape(-1)[mask, None]) @ a + b
    # The env's observed points of this frame alone (its memory holds earlier frames).
    pipeline.memory.clear()
    sim, filled = pipeline.observed_points(data, depth.astype(np.float64), np.random.default_rng(1))
    joints = {
        j.name: float(data.qpos[u.model.joint(scene.prefix + j.name).qposadr[0]])
        for j in spec.joints
    }
    # What the hand's encoders report: the primary joints' angles, the index motor's sign from
    # its set-point (the joint flexes by |q|).
    primary = np.array([joints[spec.primary_joint(m)] for m in spec.motor_names])
    return {
        "depth": depth,
        "sim": sim[filled].copy(),
        "imagined": pipeline.imagined_points(data).copy(),
        "joints": joints,
        "motors": np.where(u.motors.positions < 0.0, -1.0, 1.0) * primary,
        "object": truth,
        # The table top (world z = 0) in the hand frame: normal and offset (n . p = c).
        "table": (hand_rot.T @ np.array([0.0, 0.0, 1.0]), -hand_pos[2]),
    }


def test_the_imagined_cloud_matches_the_envs(env_frames) -> None:
    """The same local samples as the env's (seed and groups), moved by the hand model's forward
    kinematics: at the env's joint angles, the env's points within 1e-9 m; at the joint angles
    the couplings give for the measured motor angles, within 5 mm (the env's secondary joints
    lag their servo targets)."""
    spec, camera, n_imagined, _, records = env_frames
    perception = RealPerception(
        spec, camera, n_observed=64, n_imagined=n_imagined, rng=np.random.default_rng(0)
    )
    worst = 0.0
    for rec in records:
        perception.set_joint_angles(rec["joints"])
        np.testing.assert_allclose(perception.imagined_points(), rec["imagined"], atol=1e-9)
        perception.set_motor_angles(rec["motors"])
        error = np.linalg.norm(perception.imagined_points() - rec["imagined"], axis=1)
        worst = max(worst, float(error.max()))
    print(f"imagined points from motor angles: worst error {1000 * worst:.2f} mm")
    assert worst < 0.005


def test_replayed_sim_frames_give_the_envs_cloud(env_frames) -> None:
    """Frames of the env's camera, recorded and replayed through RealPerception (RANSAC table
    removal), against the env's own observed points of each frame (known-height removal, depth
    noise). Object points (within 1 cm of the true object surface) lie in the same place:
    measured over these 9 frames, centroids 1.4-7.4 mm apart (asserted < 10 mm), 10th and 90th
    percentiles per axis within 2.1-11.9 mm (asserted < 15 mm); the replayed centroid lies
    0.5-7.9 mm from the true object's (< 10 mm; both removals take the object's lowest 15 mm
    with the table). Off the object, the replayed cloud has no point within 6 cm above the table
    (asserted < 1 %), the env's 0.4-54 % (depth noise and mount error lift table points above
    its 15 mm margin)."""
    from scipy.spatial import cKDTree

    spec, camera, n_imagined, directory, records = env_frames
    n_observed = 512
    perception = RealPerception(
        spec, camera, n_observed=n_observed, n_imagined=n_imagined, rng=np.random.default_rng(0)
    )
    centroid, extent, table_real, table_sim = [], [], [], []
    truth_err = []
    with ReplayCamera(directory) as replay:
        assert replay.camera_name == camera.name and replay.frame_count == len(records)
        for rec in records:
            frame = replay.read()
            assert frame.depth.tobytes() == rec["depth"].tobytes()
            cloud = perception.observe(frame, rec["motors"])
            assert cloud.shape == perception.obs_shape == (n_observed + n_imagined, 5)
            assert cloud.dtype == np.float32
            labels = cloud[:, 3:]
            assert np.all(labels[n_observed:] == np.array([0.0, 1.0], dtype=np.float32))
            assert np.all(labels[:n_observed, 1] == 0.0)
            real = cloud[:n_observed][labels[:n_observed, 0] == 1.0, :3].astype(np.float64)
            tree = cKDTree(rec["object"])
            normal, offset = rec["table"]
            parts = {}
            for name, points in (("real", real), ("sim", rec["sim"])):
                on_object = tree.query(points, distance_upper_bound=0.01)[0] < 0.01
                on_table = ~on_object & (np.abs(points @ normal - offset) < 0.06)
                parts[name] = (points[on_object], float(on_table.mean()))
            obj_real, obj_sim = parts["real"][0], parts["sim"][0]
            table_real.append(parts["real"][1])
            table_sim.append(parts["sim"][1])
            assert len(obj_real) >= 10 and len(obj_sim) >= 10
            centroid.append(float(np.linalg.norm(obj_real.mean(0) - obj_sim.mean(0))))
            truth_err.append(float(np.linalg.norm(obj_real.mean(0) - rec["object"].mean(0))))
            q = [10, 90]
            extent.append(
                float(
                    np.abs(
                        np.percentile(obj_real, q, axis=0) - np.percentile(obj_sim, q, axis=0)
                    ).max()
                )
            )
    print(
        "centroid mm",
        np.round(1000 * np.array(centroid), 1),
        "extent mm",
        np.round(1000 * np.array(extent), 1),
        "table fraction real",
        np.round(table_real, 3),
        "sim",
        np.round(table_sim, 3),
    )
    assert max(centroid) < 0.01
    assert max(extent) < 0.015
    assert max(truth_err) < 0.01
    assert max(table_real) < 0.01
