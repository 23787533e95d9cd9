"""Tests of prosthesis_grasp.emg.replay: round trips, resampling, one error per fault."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy import io as sio

from prosthesis_grasp.emg.replay import (
    ChannelMappingError,
    EmgRecording,
    EndOfRecordingError,
    IrregularSamplingError,
    MalformedValueError,
    MissingColumnError,
    MissingFieldError,
    NonFiniteSampleError,
    NonMonotonicTimeError,
    RecordingNotFoundError,
    RecordingSource,
    RecordingTooShortError,
    SampleRateError,
    UnreadableFileError,
    load_csv,
    load_ninapro_mat,
    resample,
    save_csv,
    save_ninapro_mat,
)
from prosthesis_grasp.errors import DataFormatError


def _rec(n: int = 400, fs: float = 2000.0) -> EmgRecording:
    rng = np.random.default_rng(0)
    return EmgRecording(1e-4 * rng.standard_normal((n, 2)), fs, "test")


def test_csv_round_trip(tmp_path: Path) -> None:
    rec = _rec()
    save_csv(tmp_path / "a.csv", rec)
    back = load_csv(tmp_path / "a.csv")
    assert back.fs_hz == pytest.approx(2000.0, rel=1e-9)
    np.testing.assert_allclose(back.samples, rec.samples, rtol=1e-9)


def test_csv_channel_mapping_and_scale(tmp_path: Path) -> None:
    t = np.arange(100) / 1000.0
    p = tmp_path / "b.csv"
    np.savetxt(
        p,
        np.column_stack([t, t, 2 * t, 3 * t]),
        delimiter=",",
        header="time_s,a,ext,flex",
        comments="",
    )
    rec = load_csv(p, channels=("flex", "ext"), scale=1e-3)
    np.testing.assert_allclose(rec.samples, 1e-3 * np.column_stack([3 * t, 2 * t]))
    with pytest.raises(
        MissingColumnError, match=r"no channel column \['nope'\]; columns are: a, ext, flex"
    ):
        load_csv(p, channels=("flex", "nope"))
    with pytest.raises(
        MissingColumnError, match="without a channel mapping the file must have exactly 2"
    ):
        load_csv(p)


def test_mat_round_trip_and_mapping(tmp_path: Path) -> None:
    rec = _rec()
    save_ninapro_mat(tmp_path / "s.mat", rec)
    back = load_ninapro_mat(tmp_path / "s.mat")
    assert back.fs_hz == 2000.0
    np.testing.assert_array_equal(back.samples, rec.samples)
    emg = np.arange(40 * 12, dtype=float).reshape(40, 12)
    sio.savemat(tmp_path / "n.mat", {"emg": emg})
    custom = load_ninapro_mat(tmp_path / "n.mat", fs_hz=1000.0, flexor=0, extensor=11)
    np.testing.assert_array_equal(custom.samples, emg[:, [0, 11]])


def test_resample_keeps_a_tone_and_duration() -> None:
    t = np.arange(3000) / 1500.0
    tone = np.column_stack([np.sin(2 * np.pi * 60 * t)] * 2)
    out = resample(EmgRecording(tone, 1500.0), 2000.0)
    assert out.fs_hz == 2000.0 and out.samples.shape[0] == 4000
    t2 = np.arange(4000) / 2000.0
    mid = slice(500, 3500)
    np.testing.assert_allclose(out.samples[mid, 0], np.sin(2 * np.pi * 60 * t2)[mid], atol=2e-3)
    with pytest.raises(
        SampleRateError, match=r"cannot resample 1500 Hz to 1999\.99 Hz with a ratio"
    ):
        resample(EmgRecording(tone, 1500.0), 1999.99, max_denominator=10)


def test_recording_source_reads_then_ends() -> None:
    src = RecordingSource(_rec(100))
    np.testing.assert_array_equal(src.read(60), src.recording.samples[:60])
    with pytest.raises(EndOfRecordingError, match="asked for 50 samples, 40 left of 100"):
        src.read(50)
    src.reset()
    assert src.remaining == 100


def _csv(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "f.csv"
    p.write_text(text)
    return p


def _rows(n: int, dt: float = 0.001, bad: dict[int, str] | None = None) -> str:
    lines = ["time,flexor,extensor"]
    for i in range(n):
        lines.append((bad or {}).get(i, f"{i * dt:.6f},0.1,0.2"))
    return "\n".join(lines) + "\n"


def test_each_csv_fault_has_its_own_error(tmp_path: Path) -> None:
    cases = [
        (RecordingNotFoundError, "no such EMG file", None),
        (MissingColumnError, "first header column must be 'time' or 'time_s'", "t,a,b\n0,1,2\n"),
        (MalformedValueError, "not a numeric CSV table", _rows(20, bad={5: "0.005,abc,0.2"})),
        (
            NonFiniteSampleError,
            "samples must be finite; got nan at sample 3, channel 0",
            _rows(20, bad={3: "0.003,nan,0.2"}),
        ),
        (NonMonotonicTimeError, "time must strictly increase", _rows(20, bad={4: "0.002,0.1,0.2"})),
        (
            IrregularSamplingError,
            "time steps must be uniform within 5%",
            _rows(20, bad={19: "0.030,0.1,0.2"}),
        ),
        (
            SampleRateError,
            r"sampling rate must lie in \[500, 20000\] Hz; got 100",
            _rows(20, dt=0.01),
        ),
        (RecordingTooShortError, "a recording needs at least 16 samples; got 5", _rows(5)),
    ]
    for error, message, text in cases:
        path = tmp_path / "missing.csv" if text is None else _csv(tmp_path, text)
        with pytest.raises(error, match=message) as info:
            load_csv(path)
        assert isinstance(info.value, DataFormatError)


def test_each_mat_fault_has_its_own_error(tmp_path: Path) -> None:
    p = tmp_path / "m.mat"
    sio.savemat(p, {"glove": np.zeros((3, 3))})
    with pytest.raises(MissingFieldError, match="no 'emg' field; fields are: glove"):
        load_ninapro_mat(p, fs_hz=2000.0)
    sio.savemat(p, {"emg": np.zeros((50, 4))})
    with pytest.raises(
        ChannelMappingError, match=r"flexor column must lie in \[0, 3\] for 4 electrodes; got 8"
    ):
        load_ninapro_mat(p, fs_hz=2000.0)
    with pytest.raises(SampleRateError, match="no 'frequency' field; pass fs_hz"):
        load_ninapro_mat(p, flexor=0, extensor=1)
    emg = np.zeros((50, 12))
    emg[7, 9] = np.inf
    sio.savemat(p, {"emg": emg})
    with pytest.raises(NonFiniteSampleError, match="got inf at sample 7, channel 1"):
        load_ninapro_mat(p, fs_hz=2000.0)
    (tmp_path / "junk.mat").write_bytes(b"not a mat file at all")
    with pytest.raises(UnreadableFileError, match="not a readable MATLAB file"):
        load_ninapro_mat(tmp_path / "junk.mat", fs_hz=2000.0)
