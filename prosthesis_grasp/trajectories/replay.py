"""Replay of recorded hand trajectories (e.g. motion capture) from CSV, validated and resampled."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import PchipInterpolator
from scipy.spatial.transform import Slerp

from prosthesis_grasp._checks import check_choice, check_positive, check_range
from prosthesis_grasp.errors import DataFormatError
from prosthesis_grasp.trajectories.trajectory import (
    WORKSPACE_LIMIT,
    Trajectory,
    first_outside_workspace,
    root_from_tool,
)
from prosthesis_grasp.transforms import Pose, quat_from_scipy, quat_to_scipy

__all__ = [
    "CSV_COLUMNS",
    "DEFAULT_MAX_DURATION",
    "MAX_RESAMPLED_SAMPLES",
    "MAX_TIME_STEP",
    "MIN_TIME_STEP",
    "TIME_UNITS",
    "CsvColumnError",
    "CsvValueError",
    "JumpError",
    "NonMonotonicTimeError",
    "NonUnitQuaternionError",
    "PositionJumpError",
    "PositionRangeError",
    "RotationJumpError",
    "TimeUnitError",
    "TooFewSamplesError",
    "load_csv_trajectory",
]

#: Column order of a recorded trajectory: time (s), position (m, world), quaternion w-x-y-z.
CSV_COLUMNS = ("time", "x", "y", "z", "qw", "qx", "qy", "qz")
#: Default speed limit (m/s) between consecutive recorded samples. Assumption: twice the fast
#: end (1.5 m/s) of the peak reaching speeds in TrajectoryConfig; faster means a tracking jump.
DEFAULT_MAX_SPEED = 3.0
#: Default angular speed limit (rad/s) between samples. Assumption: 2 turns per second.
DEFAULT_MAX_ANGULAR_SPEED = 4.0 * np.pi
#: Default accepted |norm - 1| of a recorded quaternion (exports round to 4-6 decimals).
DEFAULT_UNIT_TOLERANCE = 1e-3
#: Units of the time column and their length in s.
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}
#: Accepted median step (s) between recorded rows: motion capture and tracked wrist cameras
#: record at 5 Hz to 100 kHz. A median step outside this range means the time column is in
#: another unit (a 100 Hz recording in ms has steps of 10).
MIN_TIME_STEP = 1e-5
MAX_TIME_STEP = 0.2
#: Default longest recording (s). A reach and grasp lasts about 0.5-2 s (Nagasaki 1989, Exp
#: Brain Res 74:319-326); two minutes holds a slow demonstration with pauses, while a 2 s
#: reach in ms reads as 2000 s. Pass ``max_duration`` for longer recordings.
DEFAULT_MAX_DURATION = 120.0
#: Most samples of a resampled trajectory: 1e6 samples are 112 MB of arrays (14 float64 per
#: sample), 14 hours at 20 Hz; anything more is a unit error, not a recording.
MAX_RESAMPLED_SAMPLES = 1_000_000


class CsvColumnError(DataFormatError):
    """A row has the wrong number of columns, or the header is not :data:`CSV_COLUMNS`."""


class CsvValueError(DataFormatError):
    """A field is not a finite number."""


class TooFewSamplesError(DataFormatError):
    """The file holds fewer than two samples."""


class NonMonotonicTimeError(DataFormatError):
    """Time does not increase strictly from one row to the next."""


class NonUnitQuaternionError(DataFormatError):
    """A quaternion's norm is farther from 1 than the tolerance."""


class TimeUnitError(DataFormatError):
    """The time column's steps or span are not those of a recording in the declared unit."""


class PositionRangeError(DataFormatError):
    """A position lies outside the workspace (:data:`~.trajectory.WORKSPACE_LIMIT`)."""


class JumpError(DataFormatError):
    """Two consecutive samples are farther apart than the speed limit allows."""


class PositionJumpError(JumpError):
    """The position moves faster than ``max_speed`` between two rows."""


class RotationJumpError(JumpError):
    """The orientation turns faster than ``max_angular_speed`` between two rows."""


def _read_rows(source: Path) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Return the numeric rows and their 1-based line numbers; checks header and columns."""
    try:
        text = source.read_text(encoding="utf-8")
    except FileNotFoundError as exc:
        raise DataFormatError(f"{source}: no such trajectory file") from exc
    except (OSError, UnicodeDecodeError) as exc:
        raise DataFormatError(f"{source}: cannot read ({exc})") from exc
    lines = [
        (number, line.strip())
        for number, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if lines:
        first = [f.strip().lower() for f in lines[0][1].split(",")]
        try:
            [float(f) for f in first]
        except ValueError:
            if tuple(first) != CSV_COLUMNS:
                raise CsvColumnError(
                    f"{source}: line {lines[0][0]}: header {','.join(first)!r}; expected "
                    f"{','.join(CSV_COLUMNS)!r} (or no header)"
                ) from None
            lines = lines[1:]
    numbers = np.array([number for number, _ in lines], dtype=np.int64)
    if lines:
        try:
            values = np.loadtxt([line for _, line in lines], delimiter=",", ndmin=2)
        except ValueError:
            values = np.empty((0, 0))  # malformed: the scan below names the line
        if values.shape[1:] == (len(CSV_COLUMNS),) and np.all(np.isfinite(values)):
            return values, numbers
    values = np.empty((len(lines), len(CSV_COLUMNS)))
    for row, (number, line) in enumerate(lines):
        fields = line.split(",")
        if len(fields) != len(CSV_COLUMNS):
            raise CsvColumnError(
                f"{source}: line {number}: {len(fields)} columns; expected "
                f"{len(CSV_COLUMNS)} ({','.join(CSV_COLUMNS)})"
            )
        try:
            values[row] = [float(f) for f in fields]
        except ValueError:
            raise CsvValueError(
                f"{source}: line {number}: {line!r} is not numeric; expected "
                f"{len(CSV_COLUMNS)} numbers"
            ) from None
        if not np.all(np.isfinite(values[row])):
            raise CsvValueError(f"{source}: line {number}: {line!r} holds a non-finite value")
    return values, numbers


def _step_fits(step: float) -> bool:
    """True if a median step (s) is a recording's; the relative 1e-9 absorbs the rounding of
    times written in decimal (a 5 Hz recording's median step can be 0.2 + 3e-17 s)."""
    return MIN_TIME_STEP * (1.0 - 1e-9) <= step <= MAX_TIME_STEP * (1.0 + 1e-9)


def _check_time_unit(source: Path, step: float, span: float, unit: str, longest: float) -> None:
    """Refuse times whose median ``step`` and ``span`` (in ``unit``) are not a recording's.

    A time column in another unit than declared shows in the step (a 100 Hz recording in ms
    has steps of 10 "s", one in ns steps of 1e7). The message names the unit in which the
    step fits and the span stays within ``longest``, choosing the one whose step is nearest to
    10 ms (100 Hz, a common motion-capture rate) when several do. A step that fits with a span
    beyond ``longest`` is a long recording, refused with the figure and ``max_duration``.
    """
    scale = TIME_UNITS[unit]
    if _step_fits(step * scale):
        if span * scale > longest:
            raise TimeUnitError(
                f"{source}: the recording lasts {span * scale:g} s, longer than max_duration "
                f"{longest:g} s; a reach and grasp takes seconds: pass a larger max_duration "
                "for a longer recording, or split it"
            )
        return
    fitting = [u for u, f in TIME_UNITS.items() if _step_fits(step * f) and span * f <= longest]
    message = (
        f"{source}: the times span {span:g} in steps of {step:g} (median); read as {unit}, "
        f"that is not a recorded hand motion, which is sampled every {MIN_TIME_STEP:g} to "
        f"{MAX_TIME_STEP:g} s"
    )
    if fitting:
        best = min(fitting, key=lambda u: abs(np.log10(step * TIME_UNITS[u] / 0.01)))
        f = TIME_UNITS[best]
        message += (
            f"; read as {best} they span {span * f:g} s in steps of {step * f:g} s: pass "
            f"time_unit={best!r} (--time-unit {best}; accepted: {', '.join(TIME_UNITS)})"
        )
    else:
        message += f"; no time unit of {', '.join(TIME_UNITS)} fits: check the time column"
    raise TimeUnitError(message)


def load_csv_trajectory(
    path: str | Path,
    *,
    control_rate: float = 20.0,
    max_speed: float = DEFAULT_MAX_SPEED,
    max_angular_speed: float = DEFAULT_MAX_ANGULAR_SPEED,
    unit_tolerance: float = DEFAULT_UNIT_TOLERANCE,
    recorded_frame: str = "root",
    tool_frame: Pose | None = None,
    time_unit: str = "s",
    max_duration: float = DEFAULT_MAX_DURATION,
) -> Trajectory:
    """Read a recorded trajectory from CSV, validate it and resample it to the control rate.

    Columns are :data:`CSV_COLUMNS`: time (``time_unit``), x, y, z (m, world), qw, qx, qy, qz (unit
    quaternion, w-x-y-z); an optional header row must name them in that order; blank lines and
    lines starting with ``#`` are skipped. Times are shifted to start at 0 and resampled every
    ``1 / control_rate`` s up to the last recorded time: positions with a monotone cubic
    (PCHIP, no overshoot), orientations with slerp between recorded samples; velocities are
    the PCHIP derivative and the per-interval constant angular velocity.

    Args:
        path: the CSV file.
        control_rate: rate (Hz) of the resampled trajectory.
        max_speed: largest speed (m/s) between consecutive recorded rows.
        max_angular_speed: largest angular speed (rad/s) between consecutive rows.
        unit_tolerance: largest accepted ``|norm(q) - 1|``; quaternions are then normalised.
        recorded_frame: ``"root"`` if the recorded pose is the hand root's, ``"tool"`` if it is
            the tool (palm grasp) frame's; tool poses are converted with ``tool_frame``.
        tool_frame: the tool frame in the hand-root frame; default identity.
        time_unit: unit of the time column, one of :data:`TIME_UNITS` (``"s"``, ``"ms"``,
            ``"us"``, ``"ns"``).
        max_duration: longest accepted recording (s).

    Returns:
        The hand-root :class:`Trajectory` (event ``"end"``; metadata names the source).

    Raises:
        CsvColumnError, CsvValueError, TooFewSamplesError, NonMonotonicTimeError,
        NonUnitQuaternionError, PositionJumpError, RotationJumpError, PositionRangeError: one
            class per fault, each naming the file and line.
        TimeUnitError: the median step is outside [:data:`MIN_TIME_STEP`,
            :data:`MAX_TIME_STEP`] s or the span exceeds ``max_duration`` once converted from
            ``time_unit`` (the message gives the figures and the unit they fit, if one does), or
            the resampled trajectory would exceed :data:`MAX_RESAMPLED_SAMPLES`.
    """
    source = Path(path)
    rate = check_range("control_rate", control_rate, 1.0, 10000.0, unit="Hz")
    v_max = check_positive("max_speed", max_speed, unit="m/s")
    w_max = check_positive("max_angular_speed", max_angular_speed, unit="rad/s")
    tol = check_range("unit_tolerance", unit_tolerance, 0.0, 0.5)
    check_choice("recorded frame", recorded_frame, ("root", "tool"))
    check_choice("time unit", time_unit, TIME_UNITS)
    longest = check_positive("max_duration", max_duration, unit="s")
    frame = Pose() if tool_frame is None else tool_frame
    values, lines = _read_rows(source)
    if values.shape[0] < 2:
        raise TooFewSamplesError(f"{source}: {values.shape[0]} samples; a trajectory needs >= 2")
    t, p, q = values[:, 0], values[:, 1:4], values[:, 4:8]
    k = first_outside_workspace(p)
    if k is not None:
        raise PositionRangeError(
            f"{source}: line {lines[k]}: position {p[k].tolist()} m lies more than "
            f"{WORKSPACE_LIMIT:g} m from the world origin in x, y or z; positions must be in m "
            "within the workspace (the scene and a motion-capture room fit; farther is another "
            "unit such as mm, or a corrupt value)"
        )
    dt = np.diff(t)
    if np.any(dt <= 0.0):
        k = int(np.flatnonzero(dt <= 0.0)[0])
        raise NonMonotonicTimeError(
            f"{source}: line {lines[k + 1]}: time {float(t[k + 1])!r} {time_unit} does not "
            f"increase after {float(t[k])!r} {time_unit} (line {lines[k]}); times must increase "
            "strictly"
        )
    _check_time_unit(source, float(np.median(dt)), float(t[-1] - t[0]), time_unit, longest)
    scale = TIME_UNITS[time_unit]
    t = (t - t[0]) * scale
    dt = np.diff(t)
    norms = np.linalg.norm(q, axis=1)
    bad = np.abs(norms - 1.0) > tol
    if np.any(bad):
        k = int(np.flatnonzero(bad)[0])
        raise NonUnitQuaternionError(
            f"{source}: line {lines[k]}: quaternion norm {float(norms[k])!r}; "
            f"expected 1 within {tol:g}"
        )
    q = q / norms[:, None]
    speed = np.linalg.norm(np.diff(p, axis=0), axis=1) / dt
    if np.any(speed > v_max):
        k = int(np.flatnonzero(speed > v_max)[0])
        raise PositionJumpError(
            f"{source}: line {lines[k + 1]}: position jumps at {speed[k]:.3g} m/s from line "
            f"{lines[k]}; the limit is {v_max:g} m/s"
        )
    rotations = quat_to_scipy(q)
    steps = rotations[1:] * rotations[:-1].inv()
    rotvecs = steps.as_rotvec()  # world axes, angle in [0, pi]
    angular = np.linalg.norm(rotvecs, axis=1) / dt
    if np.any(angular > w_max):
        k = int(np.flatnonzero(angular > w_max)[0])
        raise RotationJumpError(
            f"{source}: line {lines[k + 1]}: orientation turns at {angular[k]:.3g} rad/s from "
            f"line {lines[k]}; the limit is {w_max:g} rad/s"
        )
    count = np.floor(t[-1] * rate + 1e-9) + 1
    if count > MAX_RESAMPLED_SAMPLES:
        raise TimeUnitError(
            f"{source}: {t[-1]:g} s at {rate:g} Hz gives {count:.4g} samples; the limit is "
            f"{MAX_RESAMPLED_SAMPLES:g} ({MAX_RESAMPLED_SAMPLES * 14 * 8 / 1e6:.0f} MB of "
            "arrays): lower control_rate or split the recording"
        )
    n_out = int(count)
    if n_out < 2:
        raise TooFewSamplesError(
            f"{source}: lasts {t[-1]:g} s, shorter than one control period ({1.0 / rate:g} s)"
        )
    grid = np.arange(n_out) / rate
    spline = PchipInterpolator(t, p, axis=0)
    positions, velocities = spline(grid), spline(grid, 1)
    quats = quat_from_scipy(Slerp(t, rotations)(grid)).reshape(-1, 4)
    segment = np.clip(np.searchsorted(t, grid, side="right") - 1, 0, len(dt) - 1)
    omegas = rotvecs[segment] / dt[segment, None]
    if recorded_frame == "tool":
        root_p, quats = root_from_tool(positions, quats, frame)
        velocities = velocities + np.cross(omegas, root_p - positions)
        positions = root_p
    return Trajectory(
        times=grid,
        positions=positions,
        quaternions=quats,
        velocities=velocities,
        angular_velocities=omegas,
        tool_frame=frame,
        events={"end": float(grid[-1])},
        metadata={
            "source": str(source),
            "recorded_samples": int(values.shape[0]),
            "control_rate": rate,
            "recorded_frame": recorded_frame,
            "time_unit": time_unit,
        },
    )
