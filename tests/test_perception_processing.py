"""Tests of crop, table removal, downsampling, padding, fusion, real depth and PLY files."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from prosthesis_grasp.errors import ConfigError, DataFormatError, UnknownNameError
from prosthesis_grasp.perception import (
    Intrinsics,
    MissingExtraError,
    RealSenseCamera,
    fuse,
    process_depth_image,
    read_ply,
    write_ply,
)
from prosthesis_grasp.perception.fusion import PointMemory
from prosthesis_grasp.perception.processing import (
    crop_box,
    crop_sphere,
    downsample,
    pad_points,
    remove_plane_ransac,
    voxel_downsample,
)
from prosthesis_grasp.transforms import Pose


def table_and_box(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A 0.6 m square table top at z = 0.1 and a small box's points above it; the box mask."""
    table = np.column_stack([rng.uniform(-0.3, 0.3, (2000, 2)), np.full(2000, 0.1)])
    box = rng.uniform([-0.03, -0.03, 0.12], [0.03, 0.03, 0.2], (300, 3))
    return np.concatenate([table, box]), np.r_[np.zeros(2000, bool), np.ones(300, bool)]


def test_crop_box_and_sphere() -> None:
    points = np.array([[0.0, 0.0, 0.0], [0.2, 0.0, 0.0], [0.0, 0.0, 0.6]])
    assert list(crop_box(points, [-0.1, -0.1, -0.1], [0.1, 0.1, 0.7])) == [True, False, True]
    assert list(crop_sphere(points, [0.0, 0.0, 0.0], 0.3)) == [True, True, False]
    with pytest.raises(ConfigError, match=r"low corner must not exceed the high corner"):
        crop_box(points, [0, 0, 1], [1, 1, 0])


def test_voxel_downsample_gives_centroids() -> None:
    points = np.array([[0.001, 0.001, 0.001], [0.003, 0.003, 0.003], [0.021, 0.0, 0.0]])
    centroids = voxel_downsample(points, 0.01)
    assert centroids == pytest.approx(np.array([[0.002, 0.002, 0.002], [0.021, 0.0, 0.0]]))


def test_downsample_methods() -> None:
    rng = np.random.default_rng(0)
    points = rng.uniform(-1, 1, (2000, 3))
    for method in ("random", "voxel", "fps"):
        out = downsample(points, 100, np.random.default_rng(1), method=method, voxel_size=0.05)
        again = downsample(points, 100, np.random.default_rng(1), method=method, voxel_size=0.05)
        assert out.shape == (100, 3) and np.array_equal(out, again)
    rand = downsample(points, 100, np.random.default_rng(1), method="random")
    assert len(np.unique(rand, axis=0)) == 100  # without replacement
    fps = downsample(points, 100, np.random.default_rng(1), method="fps")

    def min_gap(p: np.ndarray) -> float:
        d = np.linalg.norm(p[:, None] - p[None], axis=2)
        return float(np.min(d[np.triu_indices(len(p), 1)]))

    assert min_gap(fps) > 2.0 * min_gap(rand)  # farthest point sampling spreads the points
    small = points[:10]
    assert np.array_equal(downsample(small, 100, rng), small)
    with pytest.raises(UnknownNameError, match=r"no downsampling method 'grid'; .*fps, random"):
        downsample(points, 10, rng, method="grid")


def test_padding_modes() -> None:
    rng = np.random.default_rng(0)
    points = np.arange(12.0).reshape(4, 3)
    padded, filled = pad_points(points, 10, rng, mode="repeat")
    assert padded.shape == (10, 3) and filled.all()
    assert all(any(np.array_equal(row, p) for p in points) for row in padded)
    zeros, filled = pad_points(points, 10, rng, mode="zeros")
    assert np.all(zeros[4:] == 0) and list(filled) == [True] * 4 + [False] * 6
    empty, filled = pad_points(np.empty((0, 3)), 5, rng)
    assert np.all(empty == 0) and not filled.any()
    with pytest.raises(ConfigError, match=r"cannot pad 4 points to 3; downsample to at most 3"):
        pad_points(points, 3, rng)


def test_ransac_removes_the_table_deterministically() -> None:
    points, is_box = table_and_box(np.random.default_rng(0))
    keep, plane = remove_plane_ransac(points, distance_threshold=0.005, seed=3)
    assert np.array_equal(keep, is_box)
    normal = plane[:3] / np.linalg.norm(plane[:3])
    assert abs(normal[2]) == pytest.approx(1.0, abs=1e-6)
    assert -plane[3] / plane[2] == pytest.approx(0.1, abs=1e-6)
    again, _ = remove_plane_ransac(points, distance_threshold=0.005, seed=3)
    assert np.array_equal(keep, again)


def test_fuse_layout_and_labels() -> None:
    observed = np.ones((4, 3))
    filled = np.array([True, True, True, False])
    imagined = np.full((2, 3), 2.0)
    onehot = fuse(observed, filled, imagined)
    assert onehot.shape == (6, 5) and onehot.dtype == np.float32
    assert onehot[:, 3:].tolist() == [[1, 0]] * 3 + [[0, 0]] + [[0, 1]] * 2
    scalar = fuse(observed, filled, imagined, mode="scalar")
    assert scalar[:, 3].tolist() == [1, 1, 1, 0, -1, -1]
    out = np.empty((6, 5), np.float32)
    assert fuse(observed, filled, imagined, out=out) is out
    with pytest.raises(ConfigError, match=r"fused cloud output must have shape \(6, 4\)"):
        fuse(observed, filled, imagined, mode="scalar", out=out)


def test_point_memory_keeps_the_last_frames() -> None:
    memory = PointMemory(2)
    for k in range(3):
        memory.add(np.full((2, 3), float(k)))
    assert len(memory) == 2 and memory.points()[:, 0].tolist() == [1, 1, 2, 2]
    memory.clear()
    assert memory.points().shape == (0, 3)
    with pytest.raises(ConfigError, match=r"memory frames must be an integer >= 1; got 0"):
        PointMemory(0)


def plane_depth(k: Intrinsics, z: float) -> np.ndarray:
    return np.full(k.shape, z)


def test_real_depth_image_processing() -> None:
    k = Intrinsics(80, 60, 70.0, 70.0, 39.5, 29.5)
    raw = np.full(k.shape, 800, dtype=np.uint16)  # 0.8 m at 1 mm per unit
    raw[20:40, 30:50] = 600  # a nearer object
    raw[0, :] = 0  # no data
    extrinsic = Pose([0.0, 0.0, 0.8], [0.0, 1.0, 0.0, 0.0])  # camera looking down at z = 0
    points, filled = process_depth_image(
        raw,
        k,
        np.random.default_rng(0),
        depth_scale=0.001,
        extrinsic=extrinsic,
        n_points=500,
        remove_table=True,
        plane_threshold=0.005,
    )
    assert points.shape == (500, 3) and filled.all()
    assert points[:, 2] == pytest.approx(0.2)  # only the object, 0.2 m above the table
    again, _ = process_depth_image(
        raw,
        k,
        np.random.default_rng(0),
        depth_scale=0.001,
        extrinsic=extrinsic,
        n_points=500,
        remove_table=True,
        plane_threshold=0.005,
    )
    assert np.array_equal(points, again)
    clipped, filled = process_depth_image(
        raw,
        k,
        np.random.default_rng(0),
        depth_scale=0.001,
        near=0.7,
        n_points=5000,
        padding="zeros",
    )
    assert filled.sum() == 80 * 59 - 400 and np.all(clipped[filled, 2] == pytest.approx(0.8))
    with pytest.raises(ConfigError, match=r"depth scale must be finite and positive"):
        process_depth_image(raw, k, np.random.default_rng(0), depth_scale=0.0)


def test_realsense_needs_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pyrealsense2", None)
    with pytest.raises(MissingExtraError, match=r"install the optional extra 'realsense'"):
        RealSenseCamera()


def test_realsense_adaptor_with_a_stand_in_module(fake_realsense) -> None:
    """The adaptor's use of the pyrealsense2 API, against a minimal stand-in of that API."""
    depth = np.full((48, 64), 1000, dtype=np.uint16)
    fake_realsense(depth)
    with RealSenseCamera(64, 48, 30) as camera:
        metres, k = camera.read()
    assert k == Intrinsics(64, 48, 60.0, 61.0, 31.0, 24.0)
    assert metres == pytest.approx(np.full((48, 64), 0.25))


def test_ply_round_trip(tmp_path) -> None:
    rng = np.random.default_rng(0)
    points = rng.normal(size=(50, 3))
    colors = np.zeros((50, 3))
    colors[::2, 0] = 1.0
    path = write_ply(tmp_path / "cloud.ply", points, colors)
    back, back_colors = read_ply(path)
    assert np.array_equal(back, points) and np.array_equal(back_colors, colors)
    plain, none = read_ply(write_ply(tmp_path / "plain.ply", points))
    assert np.array_equal(plain, points) and none is None
    with pytest.raises(DataFormatError, match=r"point cloud file '.*missing.ply' does not exist"):
        read_ply(tmp_path / "missing.ply")
    (tmp_path / "junk.ply").write_text("not a ply\n")
    with pytest.raises(DataFormatError, match=r"holds no points"):
        read_ply(tmp_path / "junk.ply")
    with pytest.raises(
        ConfigError, match=r"PLY points must have shape \('N', 3\); got shape \(4, 2\)"
    ):
        write_ply(tmp_path / "bad.ply", np.zeros((4, 2)))
