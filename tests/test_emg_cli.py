"""Tests of the ``prosthesis-grasp emg`` command (demo figure, replay of a recorded file)."""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import numpy as np
import pytest

from prosthesis_grasp.emg.cli import register
from prosthesis_grasp.emg.commands import Command
from prosthesis_grasp.emg.replay import EmgRecording, save_csv, save_ninapro_mat
from prosthesis_grasp.emg.signal import SyntheticEmg
from prosthesis_grasp.emg.user import VirtualUser


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="prosthesis-grasp")
    register(parser.add_subparsers(dest="command", required=True))
    return parser


def test_demo_writes_a_figure(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "emg.png"
    args = _parser().parse_args(["emg", "demo", "--out", str(out), "--duration", "7"])
    assert args.handler(args) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 20000
    text = capsys.readouterr().out
    assert "idle ->" in text and "initiate" in text and "confirm" in text


def _recording(fs: float = 2000.0) -> EmgRecording:
    user = VirtualUser(fs_hz=fs)
    user.schedule(Command.COCONTRACT, 2.5, level=0.3, duration_s=0.4)
    user.schedule(Command.FLEX, 4.0, level=0.3, duration_s=0.4)
    synth = SyntheticEmg()
    synth.reset(np.random.default_rng(0))
    n = int(6 * fs)
    return EmgRecording(synth.generate(user.activation(0, n)), fs)


@pytest.mark.parametrize("suffix", [".csv", ".mat"])
def test_replay_decodes_the_recorded_commands(
    tmp_path: Path, suffix: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / f"rec{suffix}"
    (save_csv if suffix == ".csv" else save_ninapro_mat)(path, _recording())
    args = _parser().parse_args(["emg", "replay", str(path), "--out", str(tmp_path / "r.png")])
    assert args.handler(args) == 0
    text = capsys.readouterr().out
    assert "2 commands" in text
    assert text.index("command cocontract") < text.index("command flex")
    assert re.search(r"idle -> engaged +initiate", text)
    assert re.search(r"engaged -> closing +confirm", text)
    assert (tmp_path / "r.png").exists()


# ---------------------------------------------------------------- bad input through the CLI


def _main_error(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    """Run the CLI; check the error exit (2) and return its stderr."""
    from prosthesis_grasp.cli import main

    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("prosthesis-grasp: error: ")
    return err


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """The 6 s recording (co-contraction at 2.5 s, flexion at 4.0 s) as CSV and .mat."""
    folder = tmp_path_factory.mktemp("emg")
    rec = _recording()
    save_csv(folder / "rec.csv", rec)
    save_ninapro_mat(folder / "rec.mat", rec)
    return folder / "rec.csv", folder / "rec.mat"


def test_replay_refuses_a_binary_csv(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "rec.csv"
    path.write_bytes(b"time,flexor,extensor\n" + bytes(range(256)))
    err = _main_error(["emg", "replay", str(path)], capsys)
    assert (
        f"{path}: not a text CSV file (byte 0x80 at offset 149 is not UTF-8); expected a header "
        f"row such as 'time,flexor,extensor' and rows of numbers, or a .mat file"
    ) in err


def test_replay_refuses_a_binary_header(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "rec.csv"
    path.write_bytes(bytes(range(128, 256)) * 4)
    err = _main_error(["emg", "replay", str(path)], capsys)
    assert f"{path}: not a text CSV file (byte 0x80 at offset 0 is not UTF-8)" in err


@pytest.mark.parametrize(
    ("frequency", "got"),
    [
        (np.zeros((0, 0)), "an empty field"),
        ("2kHz", "'2kHz'"),
        (np.array([2000, 1000]), "2 values"),
    ],
)
def test_replay_refuses_a_mat_frequency_that_is_not_one_number(
    tmp_path: Path, frequency: object, got: str, capsys: pytest.CaptureFixture[str]
) -> None:
    from scipy import io as sio

    path = tmp_path / "rec.mat"
    sio.savemat(path, {"emg": np.zeros((4000, 12)), "frequency": frequency})
    err = _main_error(["emg", "replay", str(path)], capsys)
    assert (
        f"{path}: 'frequency' must hold one number in Hz (Ninapro DB2: 2000); or pass fs_hz "
        f"(--fs); got {got}"
    ) in err


def test_replay_refuses_a_mat_column_that_is_not_an_index(
    recorded: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    err = _main_error(["emg", "replay", str(recorded[1]), "--flexor", "abc"], capsys)
    assert (
        "--flexor of a .mat file must be a 0-based column index of its 'emg' field (an integer, "
        "default 8); got 'abc'"
    ) in err


@pytest.mark.parametrize(("which", "column", "shown"), [(0, "flexor", "'flexor'"), (1, "8", "8")])
def test_replay_refuses_one_column_for_both_channels(
    recorded: tuple[Path, Path],
    which: int,
    column: str,
    shown: str,
    capsys: pytest.CaptureFixture[str],
) -> None:
    path = recorded[which]
    argv = ["emg", "replay", str(path), "--flexor", column, "--extensor", column]
    err = _main_error(argv, capsys)
    assert f"{path}: flexor and extensor columns must differ; got {shown} twice" in err


def test_replay_csv_mapping_needs_both_columns(
    recorded: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    err = _main_error(["emg", "replay", str(recorded[0]), "--flexor", "flexor"], capsys)
    assert (
        "a CSV channel mapping names both columns; got --flexor 'flexor' and --extensor None" in err
    )


@pytest.mark.parametrize(
    ("option", "span", "what"), [("--rest", "5:7", "rest"), ("--mvc", "3:9", "MVC")]
)
def test_replay_refuses_a_span_past_the_recording(
    recorded: tuple[Path, Path],
    option: str,
    span: str,
    what: str,
    capsys: pytest.CaptureFixture[str],
) -> None:
    path = recorded[0]
    err = _main_error(["emg", "replay", str(path), option, span], capsys)
    assert (
        f"{path}: {what} span {span} s ends after the recording, which is 6 s long; choose "
        f"START:END within 0:6"
    ) in err


@pytest.mark.parametrize(
    ("span", "burst"),
    [("2.4:3.2", r"from 2\.5\d to 2\.9\d s"), ("3.8:4.6", r"from 4\.0\d to 4\.4\d s")],
)
def test_replay_refuses_a_rest_span_on_a_burst(
    recorded: tuple[Path, Path], span: str, burst: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path = recorded[0]
    err = _main_error(["emg", "replay", str(path), "--rest", span], capsys)
    assert re.search(
        re.escape(f"{path}: rest span {span} s overlaps a flexor burst ")
        + burst
        + re.escape(" (its envelope reaches ")
        + r"\d+%"
        + re.escape(
            " of the recording's peak above its quiet level; a rest span must stay below 10%); "
            "choose a quiet stretch with --rest START:END"
        ),
        err,
    )


def test_replay_accepts_a_rest_span_up_to_the_burst(
    recorded: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    from prosthesis_grasp.cli import main

    assert main(["emg", "replay", str(recorded[0]), "--rest", "0:2.45"]) == 0
    assert "2 commands" in capsys.readouterr().out
