"""Bad input to the trajectory sampler, its files and its command: each refused with a clear
message (what was wrong, the value, what is accepted), checked before any work is done."""

from __future__ import annotations

import logging
import re

import numpy as np
import pytest
import trimesh

# The recorded-CSV helpers of the replay tests (tests/ is on sys.path under pytest).
from test_trajectories_io import mocap_rows, write_csv

from prosthesis_grasp.cli import main
from prosthesis_grasp.errors import ConfigError, MeshError, UnknownNameError
from prosthesis_grasp.objects import Catalog
from prosthesis_grasp.objects.mesh_import import read_mesh
from prosthesis_grasp.trajectories import (
    Trajectory,
    TrajectoryConfig,
    check_object_mesh,
    minimum_jerk,
    sample_trajectories,
    sample_trajectory,
)
from prosthesis_grasp.trajectories.cli import resolve_object_mesh
from prosthesis_grasp.trajectories.io import load_trajectories, save_trajectories
from prosthesis_grasp.trajectories.replay import (
    MAX_RESAMPLED_SAMPLES,
    PositionRangeError,
    TimeUnitError,
    load_csv_trajectory,
)
from prosthesis_grasp.trajectories.timing import phase, phase_rate

SPHERE = "sphere:radius=0.04"


def cli_error(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    """Run the command; check exit code 2 and return the message on stderr."""
    capsys.readouterr()
    assert main(list(argv)) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    prefix = "prosthesis-grasp: error: "
    assert captured.err.startswith(prefix) and captured.err.endswith("\n")
    return captured.err[len(prefix) : -1]


@pytest.fixture
def no_sampling(monkeypatch: pytest.MonkeyPatch) -> None:
    """Fail the test if the command starts sampling (outputs are checked before)."""

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("sampling started before the output was checked")

    monkeypatch.setattr("prosthesis_grasp.trajectories.generate.sample_trajectories", refuse)


# --- outputs ---------------------------------------------------------------------------------


def test_out_in_a_folder_that_cannot_be_created(capsys, no_sampling):
    message = cli_error(
        capsys, "trajectories", "sample", "--object", SPHERE, "--out", "/proc/nope/t.npz"
    )
    assert message == (
        "cannot write trajectory file '/proc/nope/t.npz': the folder '/proc/nope' does not "
        "exist and cannot be created in '/proc' (No such file or directory)"
    )


def test_out_in_a_folder_that_is_not_writable(capsys, no_sampling):
    message = cli_error(capsys, "trajectories", "sample", "--object", SPHERE, "--out", "/proc/t")
    assert message == (
        "cannot write trajectory file '/proc/t.npz': the folder '/proc' is not writable "
        "(No such file or directory)"
    )


def test_out_below_a_file(tmp_path, capsys, no_sampling):
    blocker = tmp_path / "notes.txt"
    blocker.write_text("not a folder\n", encoding="utf-8")
    out = blocker / "sets" / "t.npz"
    message = cli_error(capsys, "trajectories", "sample", "--object", SPHERE, "--out", str(out))
    assert message == f"cannot write trajectory file '{out}': '{blocker}' is not a folder"


def test_out_naming_a_folder_is_refused(tmp_path, capsys, no_sampling):
    folder = tmp_path / "results"
    folder.mkdir()
    message = cli_error(capsys, "trajectories", "sample", "--object", SPHERE, "--out", str(folder))
    assert message == (
        f"trajectory file '{folder}' is a folder; give a file name, e.g. "
        f"'{folder / 'trajectories.npz'}'"
    )
    assert not (tmp_path / "results.npz").exists()
    assert list(folder.iterdir()) == []


def test_plot_file_of_unknown_format(tmp_path, capsys, no_sampling):
    out = tmp_path / "t.npz"
    message = cli_error(
        capsys, "trajectories", "sample", "--object", SPHERE, "--out", str(out),
        "--plot", str(tmp_path / "t.bmp"),
    )  # fmt: skip
    assert message.startswith(
        f"plot file '{tmp_path / 't.bmp'}': the suffix '.bmp' names no image format; "
        "accepted: .avif, .eps, "
    )
    assert ".png" in message and not out.exists()


def test_a_failed_save_keeps_the_earlier_file(tmp_path, monkeypatch):
    mesh = resolve_object_mesh(SPHERE)
    first, second = sample_trajectories(mesh, 2, TrajectoryConfig(), 3)
    out = save_trajectories(tmp_path / "t.npz", [first])

    def disk_full(handle, **arrays):
        handle.write(b"PK partial")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(np, "savez_compressed", disk_full)
    with pytest.raises(
        ConfigError,
        match=re.escape(
            f"cannot write trajectory file '{out}': [Errno 28] No space left on device"
        ),
    ):
        save_trajectories(out, [second])
    assert [p.name for p in tmp_path.iterdir()] == ["t.npz"]
    assert load_trajectories(out)[0].equals(first)


@pytest.mark.parametrize("value", ["-1", "0"])
def test_plot_max_must_be_positive(tmp_path, capsys, value):
    out = tmp_path / "t.npz"
    assert main(["trajectories", "sample", "--object", SPHERE, "-n", "2", "--out", str(out)]) == 0
    message = cli_error(
        capsys, "trajectories", "plot", str(out), "--out", str(tmp_path / "p.png"), "--max", value
    )
    assert message == f"--max must be a positive integer (most trajectories drawn); got {value}"
    assert not (tmp_path / "p.png").exists()


def test_sample_count_must_be_positive(tmp_path, capsys, no_sampling):
    message = cli_error(
        capsys, "trajectories", "sample", "--object", SPHERE, "-n", "0",
        "--out", str(tmp_path / "t.npz"),
    )  # fmt: skip
    assert message == "-n must be a positive integer (trajectories to sample); got 0"


def test_negative_seed(tmp_path, capsys):
    message = cli_error(
        capsys, "trajectories", "sample", "--object", SPHERE, "--out", str(tmp_path / "t.npz"),
        "--seed", "-1",
    )  # fmt: skip
    assert message == "the seed must be a non-negative integer; got -1"


# --- objects ---------------------------------------------------------------------------------


def tiny_sphere() -> trimesh.Trimesh:
    return trimesh.creation.icosphere(subdivisions=2, radius=1e-9)


def nan_sphere() -> trimesh.Trimesh:
    mesh = trimesh.creation.icosphere(subdivisions=1, radius=0.04)
    vertices = np.array(mesh.vertices)
    vertices[5] = np.nan
    return trimesh.Trimesh(vertices, mesh.faces, process=False)


def test_a_nanometre_sphere_primitive_is_refused(tmp_path, capsys, no_sampling):
    message = cli_error(
        capsys, "trajectories", "sample", "--object", "sphere:radius=1e-9",
        "--out", str(tmp_path / "t.npz"),
    )  # fmt: skip
    assert message == (
        "object 'sphere:radius=1e-9': largest extent 2e-09 m is below 0.005 m, the smallest "
        "object the hand can pick up; a mesh in another unit must be scaled to m"
    )


def test_a_primitive_larger_than_a_hand_held_object_is_refused():
    with pytest.raises(
        MeshError,
        match=re.escape(
            "object 'box:x=1,y=0.1,z=0.1': largest extent 1 m exceeds 0.5 m, the largest "
            "hand-held object; a mesh in mm or cm must be scaled to m"
        ),
    ):
        resolve_object_mesh("box:x=1,y=0.1,z=0.1")


@pytest.mark.parametrize("make", [tiny_sphere, nan_sphere], ids=["1e-9 m", "NaN vertex"])
def test_mesh_files_the_importer_rejects_are_rejected(tmp_path, capsys, no_sampling, make):
    path = tmp_path / "object.obj"
    make().export(path)
    with pytest.raises(MeshError) as by_import:
        read_mesh(path)  # what `objects import` reads the file with
    message = cli_error(
        capsys, "trajectories", "sample", "--object", str(path), "--out", str(tmp_path / "t.npz")
    )
    assert message == str(by_import.value)
    if make is nan_sphere:
        assert message == (
            f"{path}: 1 of 42 vertices are not finite (NaN or inf); all coordinates must be finite"
        )


def test_the_sampler_checks_the_mesh_it_is_given():
    not_finite = re.escape(
        "object mesh: 1 of 42 vertices are not finite (NaN or inf); every coordinate must be a "
        "finite number of m"
    )
    with pytest.raises(MeshError, match=not_finite):
        sample_trajectories(nan_sphere(), 1, None, 0)
    with pytest.raises(MeshError, match=not_finite):
        sample_trajectory(nan_sphere(), None, 0)
    with pytest.raises(
        MeshError,
        match=re.escape("object mesh: largest extent 2e-09 m is below 0.005 m, the smallest"),
    ):
        sample_trajectories(tiny_sphere(), 1, None, 0)
    with pytest.raises(
        MeshError, match=re.escape("cup: largest extent 2e-09 m is below 0.005 m, the smallest")
    ):
        check_object_mesh(tiny_sphere(), "cup")
    # One trajectory leaves the size to its caller (the env scales checked catalog objects).
    big = trimesh.creation.box(extents=(0.6, 0.1, 0.1))
    big.apply_translation([0.0, 0.0, 0.05])
    check_object_mesh(big, check_size=False)
    with pytest.raises(MeshError, match=re.escape("largest extent 0.6 m exceeds 0.5 m")):
        check_object_mesh(big)
    with pytest.raises(MeshError, match=r"object mesh must be a non-empty trimesh\.Trimesh"):
        check_object_mesh(trimesh.Trimesh(), "object mesh")


def test_catalog_names_are_objects(tmp_path, capsys):
    catalog = Catalog.load()
    spec = catalog.get("can_00")
    mesh = resolve_object_mesh("can_00", table_height=0.2)
    np.testing.assert_allclose(mesh.extents, spec.load_mesh().extents, atol=1e-9)
    assert mesh.bounds[0, 2] == pytest.approx(0.2, abs=1e-12)
    out = tmp_path / "can.npz"
    assert main(["trajectories", "sample", "--object", "can_00", "-n", "2", "--out", str(out)]) == 0
    assert f"wrote 2 trajectories to {out}" in capsys.readouterr().out
    assert load_trajectories(out).metadata["object"] == "can_00"
    # The plot resolves the file's object name again.
    png = tmp_path / "can.png"
    assert main(["trajectories", "plot", str(out), "--out", str(png)]) == 0
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_unknown_object_lists_every_accepted_form(tmp_path, capsys, no_sampling):
    names = ", ".join(Catalog.load().names)
    message = cli_error(
        capsys, "trajectories", "sample", "--object", "mug_99", "--out", str(tmp_path / "t.npz")
    )
    assert message == (
        "no object 'mug_99'; give a primitive (box, cylinder, sphere, e.g. "
        f"cylinder:radius=0.033,height=0.12), a catalog object ({names}) or the path of a mesh "
        "file (.glb, .obj, .off, .ply, .stl)"
    )
    assert "can_00" in names


def test_unknown_object_with_an_unreadable_catalog(tmp_path):
    with pytest.raises(UnknownNameError) as error:
        resolve_object_mesh("can_00", catalog=tmp_path / "no_catalog")
    message = str(error.value)
    assert message.startswith(
        "no object 'can_00'; give a primitive (box, cylinder, sphere, e.g. "
        "cylinder:radius=0.033,height=0.12), a catalog object (the catalog cannot be read: "
    )
    assert message.endswith(") or the path of a mesh file (.glb, .obj, .off, .ply, .stl)")


def test_bare_primitive_name_asks_for_its_parameters():
    with pytest.raises(
        ConfigError,
        match=re.escape("sphere needs radius; missing radius (e.g. sphere:radius=0.05)"),
    ):
        resolve_object_mesh("sphere")


def test_table_height_outside_the_workspace(tmp_path, capsys):
    message = cli_error(
        capsys, "trajectories", "sample", "--object", SPHERE, "--out", str(tmp_path / "t.npz"),
        "--table-height", "1e300",
    )  # fmt: skip
    assert message == "table height must lie in [-10, 10] m; got 1e+300 m"


# --- recorded CSV ----------------------------------------------------------------------------


def test_csv_in_milliseconds_is_refused_with_the_unit_that_fits(tmp_path):
    rows = mocap_rows()
    rows[:, 0] *= 1000.0
    path = write_csv(tmp_path / "ms.csv", rows)
    with pytest.raises(TimeUnitError) as error:
        load_csv_trajectory(path)
    assert str(error.value) == (
        f"{path}: the times span 2000 in steps of 10 (median); read as s, that is not a "
        "recorded hand motion, which is sampled every 1e-05 to 0.2 s; read as ms they span 2 s "
        "in steps of 0.01 s: pass time_unit='ms' (--time-unit ms; accepted: s, ms, us, ns)"
    )
    traj = load_csv_trajectory(path, time_unit="ms")
    reference = load_csv_trajectory(write_csv(tmp_path / "s.csv", mocap_rows()))
    assert traj.duration == pytest.approx(2.0, abs=1e-9)
    np.testing.assert_allclose(traj.times, reference.times, atol=1e-12)
    np.testing.assert_allclose(traj.positions, reference.positions, atol=1e-9)
    assert traj.metadata["time_unit"] == "ms"


def test_csv_with_nanosecond_timestamps_allocates_nothing(tmp_path):
    rows = mocap_rows()
    rows[:, 0] = 1.7e18 + (rows[:, 0] - rows[0, 0]) * 1e9  # epoch nanoseconds
    path = write_csv(tmp_path / "ns.csv", rows)
    with pytest.raises(TimeUnitError) as error:
        load_csv_trajectory(path)
    assert str(error.value) == (
        f"{path}: the times span 2e+09 in steps of 1e+07 (median); read as s, that is not a "
        "recorded hand motion, which is sampled every 1e-05 to 0.2 s; read as ns they span 2 s "
        "in steps of 0.01 s: pass time_unit='ns' (--time-unit ns; accepted: s, ms, us, ns)"
    )
    traj = load_csv_trajectory(path, time_unit="ns")
    assert len(traj) == 41 and traj.duration == pytest.approx(2.0, abs=1e-6)


def still_rows(duration: float, rate: float) -> np.ndarray:
    t = np.arange(round(duration * rate) + 1) / rate
    return np.column_stack([t, np.full((len(t), 3), 0.3), np.tile([1.0, 0, 0, 0], (len(t), 1))])


def test_csv_longer_than_max_duration(tmp_path):
    path = write_csv(tmp_path / "long.csv", still_rows(200.0, 5.0))
    with pytest.raises(TimeUnitError) as error:
        load_csv_trajectory(path)
    assert str(error.value) == (
        f"{path}: the recording lasts 200 s, longer than max_duration 120 s; a reach and grasp "
        "takes seconds: pass a larger max_duration for a longer recording, or split it"
    )
    assert len(load_csv_trajectory(path, max_duration=300.0)) == 4001


def test_csv_resampled_sample_count_is_bounded(tmp_path):
    path = write_csv(tmp_path / "long.csv", still_rows(200.0, 5.0))
    with pytest.raises(TimeUnitError) as error:
        load_csv_trajectory(path, max_duration=300.0, control_rate=10000.0)
    assert str(error.value) == (
        f"{path}: 200 s at 10000 Hz gives 2e+06 samples; the limit is 1e+06 (112 MB of "
        "arrays): lower control_rate or split the recording"
    )
    assert MAX_RESAMPLED_SAMPLES == 1_000_000


@pytest.mark.parametrize("value", [1e300, 350.0], ids=["1e300", "mm"])
def test_csv_positions_outside_the_workspace(tmp_path, value):
    rows = mocap_rows()
    rows[7, 2] = value
    path = write_csv(tmp_path / "far.csv", rows)
    with pytest.raises(PositionRangeError) as error:
        load_csv_trajectory(path)
    x, z = float(rows[7, 1]), float(rows[7, 3])
    assert str(error.value) == (
        f"{path}: line 9: position {[x, value, z]} m lies more than 10 m from the world "
        "origin in x, y or z; positions must be in m within the workspace (the scene and a "
        "motion-capture room fit; farther is another unit such as mm, or a corrupt value)"
    )


def test_trajectory_positions_outside_the_workspace():
    n = 3
    positions = np.zeros((n, 3))
    positions[1, 0] = 1e300
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "trajectory positions must lie within 10 m of the world origin in x, y and z (the "
            "scene and a motion-capture room fit; farther is another unit such as mm, or a "
            "corrupt value); sample 1 is at [1e+300, 0.0, 0.0] m"
        ),
    ):
        Trajectory(
            times=np.arange(n) * 0.05,
            positions=positions,
            quaternions=np.tile([1.0, 0.0, 0.0, 0.0], (n, 1)),
            velocities=np.zeros((n, 3)),
            angular_velocities=np.zeros((n, 3)),
        )


def test_import_command_takes_the_time_unit(tmp_path, capsys):
    rows = mocap_rows()
    rows[:, 0] *= 1000.0
    path = write_csv(tmp_path / "ms.csv", rows)
    out = tmp_path / "rec.npz"
    message = cli_error(capsys, "trajectories", "import", str(path), "--out", str(out))
    assert message.startswith(f"{path}: the times span 2000 in steps of 10 (median)")
    assert "pass time_unit='ms' (--time-unit ms;" in message and not out.exists()
    assert main(["trajectories", "import", str(path), "--out", str(out), "--time-unit", "ms"]) == 0
    assert capsys.readouterr().out == f"wrote {out} (41 samples at 20 Hz, 2.00 s, from 201 rows)\n"
    loaded = load_trajectories(out)
    assert len(loaded) == 1 and loaded[0].duration == pytest.approx(2.0, abs=1e-9)
    message = cli_error(
        capsys, "trajectories", "import", str(path), "--out", str(out), "--time-unit", "min"
    )
    assert message == "no time unit 'min'; time units are: ms, ns, s, us"


# --- config ----------------------------------------------------------------------------------


def test_config_numbers_yaml_reads_as_strings_are_accepted():
    config = TrajectoryConfig.from_dict({"surface_offset": "3e-2", "dome_radius": ["4e-1", 0.5]})
    assert config.surface_offset == pytest.approx(0.03)
    assert config.dome_radius == pytest.approx((0.4, 0.5))


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"min_start_height": "high"}, "field 'min_start_height' must be a number; got 'high'"),
        ({"dome_radius": 0.4}, "field 'dome_radius' must be a pair [min, max]; got 0.4"),
        ({"max_attempts": 2.5}, "field 'max_attempts' must be an integer; got 2.5"),
        ({"lift_height": True}, "field 'lift_height' must be a number; got True"),
        ({"profile": 3}, "field 'profile' must be a name; got 3"),
    ],
)
def test_config_values_of_the_wrong_type(values, message):
    with pytest.raises(ConfigError, match=re.escape("trajectory config " + message)):
        TrajectoryConfig.from_dict(values)


# --- progress and logging --------------------------------------------------------------------


def test_sampling_many_trajectories_shows_progress_and_logs(capsys, caplog):
    mesh = resolve_object_mesh(SPHERE)
    with caplog.at_level(logging.INFO, logger="prosthesis_grasp.trajectories.generate"):
        quiet = sample_trajectories(mesh, 3, None, 11)
    assert capsys.readouterr().err == ""
    assert re.fullmatch(r"sampled 3 trajectories in \d+ attempts", caplog.messages[-1])
    shown = sample_trajectories(mesh, 3, None, 11, progress=True)
    err = capsys.readouterr().err
    assert "sampling trajectories: 100%" in err and "3/3" in err
    assert all(a.equals(b) for a, b in zip(quiet, shown, strict=True))


# --- minimum jerk ----------------------------------------------------------------------------


def test_minimum_jerk_profile():
    assert isinstance(minimum_jerk(0.5), float)
    assert minimum_jerk(0.5) == pytest.approx(0.5, abs=1e-15)
    assert minimum_jerk(0.0) == 0.0 and minimum_jerk(1.0) == 1.0
    assert minimum_jerk(-0.3) == 0.0 and minimum_jerk(1.7) == 1.0
    assert minimum_jerk(0.25) == pytest.approx(10 / 64 - 15 / 256 + 6 / 1024, abs=1e-15)
    tau = np.linspace(-0.2, 1.2, 140).reshape(7, 20)
    s = minimum_jerk(tau)
    assert isinstance(s, np.ndarray) and s.shape == (7, 20)
    np.testing.assert_allclose(s, phase("minimum_jerk", tau), atol=0.0)
    # Its derivative is phase_rate: zero speed at both ends, 1.875 at the middle.
    fine = np.linspace(0.0, 1.0, 20001)
    numeric = np.gradient(minimum_jerk(fine), fine)
    np.testing.assert_allclose(numeric[1:-1], phase_rate("minimum_jerk", fine)[1:-1], atol=1e-6)
    assert phase_rate("minimum_jerk", 0.5) == pytest.approx(1.875)
    with pytest.raises(ConfigError, match="normalised time must be finite"):
        minimum_jerk(float("nan"))
