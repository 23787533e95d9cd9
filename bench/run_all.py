"""Run every benchmark in ``bench/`` and write ``bench/REPORT.md`` (``make bench``).

Each script runs in its own subprocess, one after the other, with short settings so that the
whole run stays within about 15 minutes on 2 cores (the figures and their same-process ratios
are what the scripts print; shorter runs only widen their scatter). The report holds, per
script: the exact command, its wall time and exit status, the headline lines of its output, and
the whole output verbatim. At the top: the date, the machine (CPU, cores, memory, load before
and after), the Python and library versions, and the git commit.

Run: ``MUJOCO_GL=egl .venv/bin/python bench/run_all.py [--only env,emg] [--out bench/REPORT.md]``
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import subprocess
import sys
import time
from dataclasses import dataclass
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path

__all__ = ["BENCHES", "Bench", "BenchRun", "main", "render_report", "run_bench"]

BENCH_DIR = Path(__file__).resolve().parent
REPO = BENCH_DIR.parent
DEFAULT_OUT = BENCH_DIR / "REPORT.md"
#: Longest one script may run (s) before it is stopped and reported as timed out.
DEFAULT_TIMEOUT_S = 1200
#: Libraries whose versions the report records.
LIBRARIES = ("mujoco", "numpy", "scipy", "torch", "gymnasium", "stable-baselines3", "dm-control")


@dataclass(frozen=True)
class Bench:
    """One benchmark script and how ``make bench`` runs it.

    Attributes:
        name: short name (``--only`` takes these).
        script: file name in ``bench/``.
        args: its command-line arguments (the short settings).
        what: what it measures, one line.
        headline: regular expressions; output lines matching any are the report's headlines.
    """

    name: str
    script: str
    args: tuple[str, ...]
    what: str
    headline: tuple[str, ...]


BENCHES: tuple[Bench, ...] = (
    Bench(
        "env",
        "env.py",
        ("--steps", "3000", "--episodes", "20"),
        "env steps per second against bare physics + depth render; reset; baselines",
        (
            r"^env step",
            r"^unavoidable work",
            r"^ratio env step",
            r"^  against each part",
            r"^reset:",
            r"^\| \w+ \| (seen|un)",
        ),
    ),
    Bench(
        "approach",
        "approach.py",
        ("--episodes", "1", "--approaches", "3"),
        "seed004 against approach v2: pushes before the goal, penetrations, reset and step time",
        (r"^\| (seed004|v2) \|", r"^v2 / seed004"),
    ),
    Bench(
        "perception",
        "perception.py",
        (),
        "perception cost per observation against the bare depth render",
        (r"^bare ", r"^backend ", r"whole observation", r"ratio to bare", r"backends agree"),
    ),
    Bench(
        "emg",
        "emg.py",
        ("--trials", "50", "--minutes", "2"),
        "EMG onset latency, false triggers at rest, processing cost",
        (r"^\s*cond ", r"^\s*tkeo\s+(10|20)\s", r"^\s*block ", r"^\s+(1|20)ms \|"),
    ),
    Bench(
        "bridge",
        "bridge.py",
        ("--policy", "shipped", "--duration", "60", "--baseline", "20"),
        "50 Hz loop latency with the shipped policy through the CAN bridge against an "
        "in-process plant",
        (r"p99", r"ratio", r"overrun"),
    ),
    Bench(
        "policy",
        "policy.py",
        ("--repeats", "500"),
        "policy inference latency, 608 points (the env's default observation)",
        (r"^variant ", r"^(MLP|PointNet|PPO|loaded)"),
    ),
    Bench(
        "policy_320",
        "policy.py",
        ("--repeats", "500", "--points", "320"),
        "policy inference latency, 320 points (the shipped training config: 256 + 64)",
        (r"^variant ", r"^(MLP|PointNet|PPO|loaded)"),
    ),
    Bench(
        "trajectories",
        "trajectories.py",
        ("--n", "50"),
        "trajectory sampler rate against the pose part alone",
        (r"^object\s+case", r"minimum jerk\s+\d", r"^Trajectory\.sample"),
    ),
    Bench(
        "objects",
        "objects.py",
        (),
        "scene compile time per object; CoACD cached against uncached",
        (r"^baseline one-box", r"^mean compile", r"^CoACD"),
    ),
    Bench(
        "training",
        "training.py",
        ("--steps", "300", "--rounds", "3", "--train-steps", "8192"),
        "the privileged teacher's env against the rendering env; PPO training steps/s against "
        "n_envs x one env's",
        (r"^\| (camera|privileged) ", r"^teacher / rendering", r"^training / "),
    ),
    Bench(
        "warmstart",
        "warmstart.py",
        ("--steps", "5", "--rounds", "3"),
        "the warm start's imitation fit step on one torch thread against every core",
        (r"^\| \d+ \|", r"^fit speed-up"),
    ),
    Bench(
        "scaling",
        "scaling.py",
        ("--steps", "300", "--rounds", "3", "--k", "4"),
        "env throughput on 1 and 2 Ray workers against one process and SubprocVecEnv; Ray's "
        "per-step overhead; a projection to 64 workers",
        (
            r"^\| (single|subproc|ray) ",
            r"^  (per-step|scaling)",
            r"^one observation",
            r"round trip",
        ),
    ),
    Bench(
        "record",
        "record.py",
        ("--objects", "4", "--per-object", "5", "--rounds", "3"),
        "recording demonstrations as a Minari dataset against the same episodes without it",
        (r"^ratio recorded", r"recorder's own time", r"^dataset:"),
    ),
    Bench(
        "peers",
        "peers.py",
        ("--steps", "500"),
        "peer environments (own venvs) against ours, same run",
        (r"^\| (ours|adroit|deformable)", r"install failed"),
    ),
)


@dataclass(frozen=True)
class BenchRun:
    """The result of one script's run.

    Attributes:
        bench: what was run.
        command: the exact command line (as typed from the repository root).
        returncode: the exit status (``None``: timed out).
        wall_s: wall time (s).
        output: stdout, then stderr when not empty.
    """

    bench: Bench
    command: str
    returncode: int | None
    wall_s: float
    output: str

    @property
    def ok(self) -> bool:
        """Whether the script exited with status 0."""
        return self.returncode == 0

    def headlines(self) -> list[str]:
        """Output lines matching the bench's headline patterns, in output order."""
        patterns = [re.compile(p) for p in self.bench.headline]
        return [line for line in self.output.splitlines() if any(p.search(line) for p in patterns)]


def _command(bench: Bench, python: str) -> list[str]:
    return [python, str(BENCH_DIR / bench.script), *bench.args]


def _shown(command: list[str]) -> str:
    """The command as typed from the repository root (relative paths, MUJOCO_GL set)."""
    parts = []
    for part in command:
        path = Path(part)
        if path.is_absolute() and path.is_relative_to(REPO):
            part = str(path.relative_to(REPO))
        parts.append(part)
    return "MUJOCO_GL=egl " + " ".join(parts)


def run_bench(bench: Bench, python: str, timeout_s: float) -> BenchRun:
    """Run one script from the repository root; capture its output."""
    command = _command(bench, python)
    env = dict(os.environ)
    env.setdefault("MUJOCO_GL", "egl")
    env.setdefault("PYOPENGL_PLATFORM", env["MUJOCO_GL"])
    start = time.perf_counter()
    try:
        done = subprocess.run(
            command, capture_output=True, text=True, env=env, cwd=str(REPO), timeout=timeout_s
        )
        code: int | None = done.returncode
        output = done.stdout + (f"\n[stderr]\n{done.stderr}" if done.stderr.strip() else "")
    except subprocess.TimeoutExpired as exc:
        code = None
        stdout = exc.stdout.decode() if isinstance(exc.stdout, bytes) else (exc.stdout or "")
        output = stdout + f"\n[timed out after {timeout_s:.0f} s]"
    return BenchRun(bench, _shown(command), code, time.perf_counter() - start, output)


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _memory_gib() -> str:
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal"):
                return f"{int(line.split()[1]) / 2**20:.1f} GiB"
    except OSError:
        pass
    return "unknown"


def _load() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "unknown"


def _git() -> str:
    def run(*args: str) -> str | None:
        try:
            done = subprocess.run(
                ["git", *args], capture_output=True, text=True, cwd=str(REPO), timeout=10
            )
        except (OSError, subprocess.TimeoutExpired):
            return None
        return done.stdout.strip() if done.returncode == 0 else None

    commit = run("rev-parse", "--short", "HEAD")
    if commit is None:
        return "not a git checkout"
    dirty = run("status", "--porcelain", "--untracked-files=no")
    return f"{commit}{' (tracked files modified)' if dirty else ''}"


def machine_info() -> dict[str, str]:
    """Date, machine, Python and library versions, git commit, load average."""
    versions = []
    for name in LIBRARIES:
        try:
            versions.append(f"{name} {metadata.version(name)}")
        except metadata.PackageNotFoundError:
            versions.append(f"{name} (not installed)")
    return {
        "date": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "machine": f"{_cpu_model()}, {os.cpu_count()} logical cores, {_memory_gib()}",
        "os": platform.platform(),
        "python": f"{platform.python_version()} ({sys.executable})",
        "libraries": ", ".join(versions),
        "git": _git(),
        "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"),
    }


def render_report(
    info: dict[str, str], runs: list[BenchRun], load_before: str, load_after: str, note: str
) -> str:
    """The markdown report."""
    total = sum(r.wall_s for r in runs)
    lines = [
        "# Benchmark report",
        "",
        f"Written by `{_shown([sys.executable, str(BENCH_DIR / 'run_all.py')])}` "
        f"(`make bench`) on {info['date']}; {len(runs)} runs in {total / 60:.1f} min.",
        "",
        f"- machine: {info['machine']}",
        f"- OS: {info['os']}",
        f"- Python: {info['python']}",
        f"- libraries: {info['libraries']}",
        f"- git: {info['git']}",
        f"- rendering: MUJOCO_GL={info['MUJOCO_GL']}",
        f"- load average (1, 5, 15 min) before: {load_before}; after: {load_after}",
    ]
    if note:
        lines.append(f"- note: {note}")
    lines += [
        "",
        "Every figure below is what the script printed; ratios are against baselines measured "
        "in the same process (or, for the peers, the same run), which is what to compare "
        "across machines.",
        "",
        "## Summary",
        "",
        "| bench | measures | command | status | wall (s) |",
        "|---|---|---|---|---|",
    ]
    for run in runs:
        status = (
            "ok" if run.ok else "timed out" if run.returncode is None else f"exit {run.returncode}"
        )
        lines.append(
            f"| [{run.bench.name}](#{run.bench.name}) | {run.bench.what} | `{run.command}` | "
            f"{status} | {run.wall_s:.0f} |"
        )
    for run in runs:
        lines += ["", f"## {run.bench.name}", "", f"`{run.command}`: {run.bench.what}.", ""]
        heads = run.headlines()
        if run.bench.name == "peers":
            out = run.output.splitlines()
            intro = [line for line in out if line.startswith("peer environments")]
            table = [line for line in out if line.startswith("|")]
            notes = [line for line in out if line.startswith("- ")]
            lines += [*intro, "", *table, "", *notes]
        elif heads:
            lines += ["Headlines:", "", "```", *heads, "```"]
        else:
            lines.append("Headlines: none found in the output (see the full output).")
        lines += ["", "<details><summary>full output</summary>", "", "```", run.output.rstrip()]
        lines += ["```", "", "</details>"]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    names = [b.name for b in BENCHES]
    parser.add_argument("--only", default=None, help=f"comma-separated subset of {names}")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="report file")
    parser.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT_S, help="s per script")
    parser.add_argument("--note", default="", help="a line for the report (e.g. other load)")
    args = parser.parse_args(argv)
    chosen = list(BENCHES)
    if args.only:
        wanted = [n for n in args.only.split(",") if n]
        unknown = sorted(set(wanted) - set(names))
        if unknown:
            parser.error(f"unknown bench(es) {unknown}; accepted: {', '.join(names)}")
        chosen = [b for b in BENCHES if b.name in wanted]
    info = machine_info()
    load_before = _load()
    runs = []
    for bench in chosen:
        print(f"[{bench.name}] {_shown(_command(bench, sys.executable))}", flush=True)
        run = run_bench(bench, sys.executable, args.timeout)
        status = "ok" if run.ok else f"FAILED (exit {run.returncode})"
        print(f"[{bench.name}] {status} in {run.wall_s:.0f} s", flush=True)
        for line in run.headlines():
            print(f"    {line}")
        runs.append(run)
    report = render_report(info, runs, load_before, _load(), args.note)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(report, encoding="utf-8")
    print(f"wrote {args.out}")
    return 0 if all(r.ok for r in runs) else 1


if __name__ == "__main__":
    sys.exit(main())
