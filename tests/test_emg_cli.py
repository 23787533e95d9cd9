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
