"""Tests of trajectory files: the versioned .npz schema and CSV replay with validation."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import trimesh

from prosthesis_grasp.errors import ConfigError, DataFormatError, UnknownNameError
from prosthesis_grasp.trajectories import TrajectoryConfig, sample_trajectories
from prosthesis_grasp.trajectories.io import (
    SCHEMA_VERSION,
    load_trajectories,
    save_trajectories,
)
from prosthesis_grasp.trajectories.replay import (
    CsvColumnError,
    CsvValueError,
    JumpError,
    NonMonotonicTimeError,
    NonUnitQuaternionError,
    PositionJumpError,
    RotationJumpError,
    TooFewSamplesError,
    load_csv_trajectory,
)
from prosthesis_grasp.transforms import Pose, quat_from_rpy

HEADER = "time,x,y,z,qw,qx,qy,qz"


def sampled(n: int = 3):
    mesh = trimesh.creation.box(extents=(0.06, 0.06, 0.1))
    mesh.apply_translation([0.0, 0.0, 0.05])
    frame = Pose([0.0, 0.01, 0.07], quat_from_rpy([0.1, 0.2, 0.3]))
    config = TrajectoryConfig(retreat_distance=0.05)
    return sample_trajectories(mesh, n, config, 21, tool_frame=frame)


# --- .npz ------------------------------------------------------------------------------------


def test_npz_round_trip_is_exact(tmp_path):
    items = sampled()
    path = save_trajectories(tmp_path / "set", items, {"object": "box", "seed": 21})
    assert path.name == "set.npz"
    loaded = load_trajectories(path)
    assert len(loaded) == 3
    assert loaded.metadata == {"object": "box", "seed": 21}
    for a, b in zip(items, loaded.trajectories, strict=True):
        assert a.equals(b)
        assert np.array_equal(a.tool_positions, b.tool_positions)
    # Saving what was loaded gives the same arrays again.
    again = load_trajectories(save_trajectories(tmp_path / "again.npz", loaded.trajectories))
    assert all(a.equals(b) for a, b in zip(items, again.trajectories, strict=True))


def _rewrite(path: Path, out: Path, **changes) -> Path:
    with np.load(path) as npz:
        data = {k: npz[k] for k in npz.files}
    for key, value in changes.items():
        if value is None:
            del data[key]
        else:
            data[key] = value
    np.savez(out, **data)
    return out


def test_npz_rejects_other_versions_and_broken_files(tmp_path):
    path = save_trajectories(tmp_path / "ok.npz", sampled(1))
    newer = _rewrite(path, tmp_path / "v2.npz", schema_version=np.array(SCHEMA_VERSION + 1))
    with pytest.raises(DataFormatError, match="schema version 2 is not supported; this library"):
        load_trajectories(newer)
    other = _rewrite(path, tmp_path / "other.npz", schema=np.array("something.else"))
    with pytest.raises(DataFormatError, match=r"schema is 'something\.else'; expected"):
        load_trajectories(other)
    missing = _rewrite(path, tmp_path / "missing.npz", velocities=None)
    with pytest.raises(DataFormatError, match="not a trajectory file; missing entries velocities"):
        load_trajectories(missing)
    with np.load(path) as npz:
        short = npz["positions"][:-1]
    broken = _rewrite(path, tmp_path / "short.npz", positions=short)
    with pytest.raises(DataFormatError, match="inconsistent array shapes"):
        load_trajectories(broken)
    garbage = tmp_path / "garbage.npz"
    garbage.write_text("not a zip", encoding="utf-8")
    with pytest.raises(DataFormatError, match=r"garbage\.npz: not a readable \.npz file"):
        load_trajectories(garbage)
    with pytest.raises(DataFormatError, match=r"nothing\.npz: no such trajectory file"):
        load_trajectories(tmp_path / "nothing.npz")


def test_npz_rejects_bad_input(tmp_path):
    with pytest.raises(ConfigError, match="non-empty sequence of Trajectory; got 0 items"):
        save_trajectories(tmp_path / "x.npz", [])
    with pytest.raises(ConfigError, match="metadata must be JSON-compatible"):
        save_trajectories(tmp_path / "x.npz", sampled(1), {"bad": object()})


# --- CSV replay ------------------------------------------------------------------------------


def write_csv(path: Path, rows: np.ndarray, header: str | None = HEADER) -> Path:
    lines = [] if header is None else [header]
    lines += [",".join(repr(float(v)) for v in row) for row in rows]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def mocap_rows(rate: float = 100.0, duration: float = 2.0, t0: float = 5.0) -> np.ndarray:
    """A straight line at constant velocity while turning about world z at a constant rate."""
    t = np.arange(int(duration * rate) + 1) / rate
    p = np.array([0.4, -0.1, 0.3]) + t[:, None] * np.array([-0.1, 0.05, -0.08])
    half = 0.5 * 0.8 * t  # 0.8 rad/s
    q = np.stack([np.cos(half), 0 * t, 0 * t, np.sin(half)], axis=1)
    return np.column_stack([t + t0, p, q])


def test_csv_replay_resamples_a_known_motion(tmp_path):
    path = write_csv(tmp_path / "mocap.csv", mocap_rows())
    traj = load_csv_trajectory(path, control_rate=20.0)
    assert traj.times[0] == 0.0 and traj.times[-1] == pytest.approx(2.0)
    np.testing.assert_allclose(np.diff(traj.times), 0.05, atol=1e-12)
    t = traj.times
    expected_p = np.array([0.4, -0.1, 0.3]) + t[:, None] * np.array([-0.1, 0.05, -0.08])
    np.testing.assert_allclose(traj.positions, expected_p, atol=1e-12)
    np.testing.assert_allclose(
        traj.velocities, np.tile([-0.1, 0.05, -0.08], (len(t), 1)), atol=1e-9
    )
    expected_q = np.stack([np.cos(0.4 * t), 0 * t, 0 * t, np.sin(0.4 * t)], axis=1)
    np.testing.assert_allclose(
        np.abs(np.sum(traj.quaternions * expected_q, axis=1)), 1.0, atol=1e-12
    )
    np.testing.assert_allclose(
        traj.angular_velocities, np.tile([0.0, 0.0, 0.8], (len(t), 1)), atol=1e-9
    )
    assert traj.metadata["recorded_samples"] == 201


def test_csv_without_header_comments_and_tool_frame(tmp_path):
    rows = mocap_rows(rate=50.0, duration=1.0)
    text = "# exported by a motion-capture system\n" + "\n".join(
        ",".join(repr(float(v)) for v in row) for row in rows
    )
    path = tmp_path / "tool.csv"
    path.write_text(text + "\n\n", encoding="utf-8")
    frame = Pose([0.0, 0.0, 0.08], quat_from_rpy([0.0, 0.3, 0.0]))
    traj = load_csv_trajectory(path, recorded_frame="tool", tool_frame=frame)
    direct = load_csv_trajectory(path)
    np.testing.assert_allclose(traj.tool_positions, direct.positions, atol=1e-12)
    assert np.abs(traj.positions - direct.positions).max() > 0.05
    # Root velocity is the derivative of the root positions (rigid offset from the tool).
    numeric = np.gradient(traj.positions, traj.times, axis=0)
    np.testing.assert_allclose(traj.velocities[1:-1], numeric[1:-1], atol=2e-3)


def _bad(tmp_path: Path, rows: np.ndarray, **kwargs):
    return load_csv_trajectory(write_csv(tmp_path / "bad.csv", rows), **kwargs)


def test_each_bad_csv_gives_its_own_error(tmp_path):
    rows = mocap_rows(duration=0.5)
    path = tmp_path / "cols.csv"
    path.write_text(HEADER + "\n0.0,1,2,3,1,0,0\n", encoding="utf-8")
    with pytest.raises(CsvColumnError, match="line 2: 7 columns; expected 8"):
        load_csv_trajectory(path)
    path.write_text("t,x,y,z,qx,qy,qz,qw\n0,0,0,0,1,0,0,0\n", encoding="utf-8")
    with pytest.raises(CsvColumnError, match="line 1: header 't,x,y,z,qx,qy,qz,qw'; expected"):
        load_csv_trajectory(path)
    path.write_text(HEADER + "\n0,0,0,0,1,0,0,0\n0.1,0,zero,0,1,0,0,0\n", encoding="utf-8")
    with pytest.raises(
        CsvValueError, match=re.escape("line 3: '0.1,0,zero,0,1,0,0,0' is not numeric")
    ):
        load_csv_trajectory(path)
    path.write_text(HEADER + "\n0,0,0,0,1,0,0,0\n0.1,0,nan,0,1,0,0,0\n", encoding="utf-8")
    with pytest.raises(CsvValueError, match=r"line 3: .* holds a non-finite value"):
        load_csv_trajectory(path)
    with pytest.raises(TooFewSamplesError, match="1 samples; a trajectory needs >= 2"):
        _bad(tmp_path, rows[:1])
    swapped = rows.copy()
    swapped[[10, 11], 0] = swapped[[11, 10], 0]
    with pytest.raises(NonMonotonicTimeError, match=r"line 13: time 5\.1 s does not increase"):
        _bad(tmp_path, swapped)
    scaled = rows.copy()
    scaled[20, 4:] *= 1.01
    with pytest.raises(
        NonUnitQuaternionError, match=r"line 22: quaternion norm 1\.01.*within 0\.001"
    ):
        _bad(tmp_path, scaled)
    jumped = rows.copy()
    jumped[30:, 1] += 0.2  # 0.2 m in 10 ms = 20 m/s
    with pytest.raises(
        PositionJumpError,
        match=r"line 32: position jumps at 19\.9 m/s from line 31; the limit is 3 m/s",
    ):
        _bad(tmp_path, jumped)
    flipped = rows.copy()
    flipped[40:, 4:] = [0.0, 1.0, 0.0, 0.0]  # a half turn in one step
    with pytest.raises(
        RotationJumpError,
        match=r"line 42: orientation turns at 314 rad/s from line 41; the limit is 12\.5664 rad/s",
    ):
        _bad(tmp_path, flipped)
    assert issubclass(PositionJumpError, JumpError) and issubclass(JumpError, DataFormatError)
    with pytest.raises(PositionJumpError, match=re.escape("the limit is 0.01 m/s")):
        _bad(tmp_path, rows, max_speed=0.01)
    with pytest.raises(DataFormatError, match=r"absent\.csv: no such trajectory file"):
        load_csv_trajectory(tmp_path / "absent.csv")
    with pytest.raises(UnknownNameError, match="no recorded frame 'palm'; recorded frames are"):
        _bad(tmp_path, rows, recorded_frame="palm")


def test_csv_shorter_than_a_control_period(tmp_path):
    rows = mocap_rows(duration=0.02)
    with pytest.raises(TooFewSamplesError, match=r"lasts 0\.02 s, shorter than one control period"):
        _bad(tmp_path, rows, control_rate=20.0)


def test_shipped_example_set_loads():
    path = Path(__file__).resolve().parents[1] / "trajectories" / "cylinder_example.npz"
    loaded = load_trajectories(path)
    assert len(loaded) >= 10
    assert loaded.metadata["object"].startswith("cylinder:")
    config = TrajectoryConfig.from_dict(loaded.metadata["config"])
    for traj in loaded.trajectories:
        np.testing.assert_allclose(np.linalg.norm(traj.quaternions, axis=1), 1.0, atol=1e-12)
        assert traj.events["goal"] <= config.duration_range[1] + 1e-9
    assert json.dumps(loaded.metadata)
