"""Tests of the ``trajectories`` command, object specs and the 3-D plot."""

from __future__ import annotations

import argparse
import re

import numpy as np
import pytest
import trimesh

from prosthesis_grasp.errors import ConfigError, MeshError, UnknownNameError
from prosthesis_grasp.trajectories.cli import register, resolve_object_mesh
from prosthesis_grasp.trajectories.io import load_trajectories

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def parser() -> argparse.ArgumentParser:
    top = argparse.ArgumentParser(prog="prosthesis-grasp")
    register(top.add_subparsers(dest="command", required=True))
    return top


def run(*argv: str) -> int:
    args = parser().parse_args(list(argv))
    return args.handler(args)


@pytest.mark.parametrize(
    ("spec", "extents"),
    [
        ("cylinder:radius=0.033,height=0.12", (0.066, 0.066, 0.12)),
        ("box:x=0.05,y=0.07,z=0.2", (0.05, 0.07, 0.2)),
        ("sphere:radius=0.04", (0.08, 0.08, 0.08)),
    ],
)
def test_primitives_rest_on_the_table(spec, extents):
    mesh = resolve_object_mesh(spec, table_height=0.7)
    np.testing.assert_allclose(mesh.extents, extents, rtol=2e-2)
    assert mesh.bounds[0, 2] == pytest.approx(0.7)
    np.testing.assert_allclose(mesh.bounds.mean(axis=0)[:2], 0.0, atol=1e-12)
    assert mesh.is_watertight


def test_mesh_files_are_read_and_placed(tmp_path):
    source = trimesh.creation.capsule(height=0.1, radius=0.02)
    source.apply_translation([1.0, 2.0, 3.0])
    path = tmp_path / "capsule.stl"
    source.export(path)
    mesh = resolve_object_mesh(str(path))
    np.testing.assert_allclose(mesh.extents, source.extents, atol=1e-6)
    assert mesh.bounds[0, 2] == pytest.approx(0.0, abs=1e-9)
    bad = tmp_path / "bad.stl"
    bad.write_bytes(b"solid nothing\nendsolid nothing\n")
    with pytest.raises(MeshError, match=re.escape(f"{bad}: not a triangle mesh (no faces found)")):
        resolve_object_mesh(str(bad))


@pytest.mark.parametrize(
    ("spec", "error", "message"),
    [
        ("cone:radius=0.1", UnknownNameError, "no object 'cone:radius=0.1'; give a primitive"),
        ("mug", UnknownNameError, r"\(box, cylinder, sphere, e\.g\. cylinder:radius"),
        ("cylinder:radius=0.03", ConfigError, "cylinder needs radius, height; missing height"),
        ("box:x=0.1,y=0.1,w=0.1", ConfigError, "box parameter 'w=0.1' is not of the form"),
        ("sphere:radius=big", ConfigError, "sphere radius must be a number in m; got 'big'"),
        (
            "sphere:radius=-1",
            ConfigError,
            r"sphere radius must be a positive number of m; got -1\.0",
        ),
        (
            "sphere:radius=inf",
            ConfigError,
            r"sphere radius must be a positive number of m; got inf",
        ),
    ],
)
def test_bad_object_specs(spec, error, message):
    with pytest.raises(error, match=message):
        resolve_object_mesh(spec)


def test_sample_and_plot_commands(tmp_path, capsys):
    out = tmp_path / "set" / "cyl.npz"
    png = tmp_path / "cyl.png"
    code = run(
        "trajectories", "sample", "--object", "cylinder:radius=0.033,height=0.12",
        "-n", "4", "--out", str(out), "--seed", "7", "--table-height", "0.5", "--plot", str(png),
    )  # fmt: skip
    assert code == 0
    assert f"wrote 4 trajectories to {out}" in capsys.readouterr().out
    loaded = load_trajectories(out)
    assert len(loaded) == 4
    assert loaded.metadata["seed"] == 7 and loaded.metadata["table_height"] == 0.5
    for traj in loaded.trajectories:
        assert traj.tool_positions[0, 2] >= 0.5 + 0.10  # min start height above the table
    assert png.read_bytes()[:8] == PNG_MAGIC
    replot = tmp_path / "again.png"
    assert run("trajectories", "plot", str(out), "--out", str(replot), "--max", "2") == 0
    assert "(2 of 4 trajectories)" in capsys.readouterr().out
    assert replot.read_bytes()[:8] == PNG_MAGIC
    # Same seed, same file contents.
    twin = tmp_path / "twin.npz"
    run("trajectories", "sample", "--object", "cylinder:radius=0.033,height=0.12",
        "-n", "4", "--out", str(twin), "--seed", "7", "--table-height", "0.5")  # fmt: skip
    again = load_trajectories(twin)
    assert all(a.equals(b) for a, b in zip(loaded.trajectories, again.trajectories, strict=True))


def test_sample_reads_a_config_file(tmp_path):
    config = tmp_path / "config.yaml"
    config.write_text("profile: constant\ndome_radius: [0.3, 0.3]\nlift_height: 0.0\n")
    out = tmp_path / "c.npz"
    run("trajectories", "sample", "--object", "sphere:radius=0.04", "-n", "2",
        "--out", str(out), "--config", str(config))  # fmt: skip
    loaded = load_trajectories(out)
    assert loaded.metadata["config"]["profile"] == "constant"
    for traj in loaded.trajectories:
        center = np.array(traj.metadata["object_center"])
        assert np.linalg.norm(traj.tool_positions[0] - center) == pytest.approx(0.3)
    config.write_text("radius: 0.3\n")
    with pytest.raises(UnknownNameError, match="no trajectory config field 'radius'"):
        run("trajectories", "sample", "--object", "sphere:radius=0.04", "-n", "1",
            "--out", str(out), "--config", str(config))  # fmt: skip
