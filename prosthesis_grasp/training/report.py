"""Evaluation reports: JSON, CSV, a markdown table, plots (learning curve, per-object success)."""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np

from prosthesis_grasp.errors import DataFormatError
from prosthesis_grasp.training.evaluate import EpisodeRecord

__all__ = [
    "EVAL_FILES",
    "markdown_report",
    "plot_learning_curve",
    "plot_per_object",
    "read_monitor_logs",
    "write_eval_outputs",
]

#: Files :func:`write_eval_outputs` always writes (the learning curve only for a trained run).
EVAL_FILES = ("eval.json", "episodes.csv", "eval.md", "per_object.png")


def _clean(value: Any) -> Any:
    """Replace NaN / infinity by ``None`` so that the JSON is standard."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, Mapping):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    return value


def _pct(value: float | None) -> str:
    return "n/a" if value is None else f"{100.0 * value:.1f} %"


def _seconds(stats: Mapping[str, float | None]) -> str:
    if stats["mean"] is None:
        return "n/a"
    return f"{stats['mean']:.2f} +/- {stats['std']:.2f} s (median {stats['median']:.2f} s)"


def markdown_report(meta: Mapping[str, Any], summary: Mapping[str, Any]) -> str:
    """Return the markdown tables of one evaluation.

    Args:
        meta: what was evaluated (``policy``, ``split``, ``env_id``, ``env_kwargs``, seeds).
        summary: the output of :func:`~prosthesis_grasp.training.evaluate.summarize`.
    """
    success = summary["success"]
    lines = [
        f"# Evaluation: {meta['policy']} on {meta['split']} objects",
        "",
        f"Env `{meta['env_id']}` with `{json.dumps(meta.get('env_kwargs', {}), sort_keys=True)}`;"
        f" {summary['episodes'] // max(summary['seeds'], 1)} episodes x {summary['seeds']} seeds"
        f" (base seed {meta['base_seed']}).",
        "",
        "| policy | split | success (mean +/- std over seeds) | time to grasp | episodes |",
        "|---|---|---|---|---|",
        f"| {meta['policy']} | {meta['split']} | "
        f"{_pct(success['mean'])} +/- {_pct(success['std'])} | "
        f"{_seconds(summary['time_to_grasp'])} | {summary['episodes']} |",
        "",
        "## Outcomes",
        "",
        "| outcome | fraction |",
        "|---|---|",
    ]
    lines += [f"| {name} | {_pct(frac)} |" for name, frac in summary["outcomes"].items()]
    lines += ["", "## Per category", "", "| category | episodes | success |", "|---|---|---|"]
    lines += [
        f"| {name} | {row['episodes']} | {_pct(row['success_rate'])} |"
        for name, row in summary["per_category"].items()
    ]
    lines += [
        "",
        "## Per object",
        "",
        "| object | category | episodes | success |",
        "|---|---|---|---|",
    ]
    lines += [
        f"| {name} | {row['category']} | {row['episodes']} | {_pct(row['success_rate'])} |"
        for name, row in summary["per_object"].items()
    ]
    return "\n".join(lines) + "\n"


def plot_per_object(summary: Mapping[str, Any], path: Path, title: str) -> Path:
    """Plot the success rate of each object (bars coloured by category); return ``path``."""
    import matplotlib.pyplot as plt

    per_object = summary["per_object"]
    names = list(per_object)
    rates = [100.0 * per_object[n]["success_rate"] for n in names]
    categories = sorted({per_object[n]["category"] for n in names})
    cmap = plt.get_cmap("tab10")
    colours = [cmap(categories.index(per_object[n]["category"]) % 10) for n in names]
    fig, ax = plt.subplots(figsize=(max(4.0, 0.45 * len(names) + 2.0), 3.6))
    ax.bar(range(len(names)), rates, color=colours)
    ax.set_xticks(range(len(names)), names, rotation=60, ha="right", fontsize=8)
    ax.set_ylim(0, 100)
    ax.set_ylabel("success (%)")
    ax.set_title(title, fontsize=10)
    handles = [plt.Rectangle((0, 0), 1, 1, color=cmap(i % 10)) for i in range(len(categories))]
    ax.legend(handles, categories, fontsize=7, loc="upper right")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def read_monitor_logs(monitor_dir: Path) -> dict[str, np.ndarray]:
    """Read every ``*.monitor.csv`` in ``monitor_dir`` into arrays ordered by wall time.

    Returns:
        ``timesteps`` (cumulative env steps at each episode's end, summed over envs),
        ``episode_return``, ``episode_length`` (steps), ``time`` (s since the start) and
        ``is_success`` (1.0 / 0.0, NaN where the log has no such column).

    Raises:
        DataFormatError: no log file, or a file is not a Monitor log.
    """
    files = sorted(Path(monitor_dir).glob("*.monitor.csv"))
    if not files:
        raise DataFormatError(f"no *.monitor.csv episode log in {str(monitor_dir)!r}")
    rows: list[tuple[float, float, float, float]] = []
    for file in files:
        with file.open(encoding="utf-8", newline="") as handle:
            header = handle.readline()
            if not header.startswith("#"):
                raise DataFormatError(f"{str(file)!r} is not a Monitor log (no '#' header line)")
            reader = csv.DictReader(handle)
            for row in reader:
                try:
                    success = row.get("is_success")
                    rows.append(
                        (
                            float(row["t"]),
                            float(row["r"]),
                            float(row["l"]),
                            float("nan") if success in (None, "") else float(success == "True"),
                        )
                    )
                except (KeyError, ValueError) as exc:
                    raise DataFormatError(f"bad row in {str(file)!r}: {row!r}") from exc
    data = np.array(sorted(rows), dtype=float).reshape(-1, 4)
    return {
        "time": data[:, 0],
        "episode_return": data[:, 1],
        "episode_length": data[:, 2],
        "timesteps": np.cumsum(data[:, 2]),
        "is_success": data[:, 3],
    }


def _rolling_mean(values: np.ndarray, window: int) -> np.ndarray:
    if len(values) == 0:
        return values
    window = max(1, min(window, len(values)))
    kernel = np.ones(window) / window
    padded = np.concatenate([np.full(window - 1, values[0]), values])
    return np.convolve(padded, kernel, mode="valid")


def plot_learning_curve(monitor_dir: Path, path: Path, window: int = 50) -> Path:
    """Plot episode return and success rate (rolling means) against env steps; return ``path``.

    Raises:
        DataFormatError: the monitor logs cannot be read (see :func:`read_monitor_logs`).
    """
    import matplotlib.pyplot as plt

    logs = read_monitor_logs(monitor_dir)
    fig, (ax_r, ax_s) = plt.subplots(2, 1, figsize=(6.0, 5.0), sharex=True)
    steps = logs["timesteps"]
    ax_r.plot(steps, logs["episode_return"], ".", alpha=0.25, markersize=3)
    ax_r.plot(steps, _rolling_mean(logs["episode_return"], window), "-")
    ax_r.set_ylabel("episode return")
    success = logs["is_success"]
    if np.all(np.isfinite(success)):
        ax_s.plot(steps, 100.0 * _rolling_mean(success, window), "-")
    ax_s.set_ylim(0, 100)
    ax_s.set_ylabel(f"success (%, last {window} episodes)")
    ax_s.set_xlabel("env steps")
    fig.suptitle(f"learning curve ({len(steps)} episodes)", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def write_eval_outputs(
    out: Path,
    meta: Mapping[str, Any],
    records: Sequence[EpisodeRecord],
    summary: Mapping[str, Any],
    *,
    monitor_dir: Path | None = None,
) -> list[Path]:
    """Write ``eval.json``, ``episodes.csv``, ``eval.md``, ``per_object.png`` into ``out``.

    With ``monitor_dir`` (a trained run's episode logs) also ``learning_curve.png``.

    Returns:
        the written paths.
    """
    out.mkdir(parents=True, exist_ok=True)
    written = []
    report = {**meta, "summary": summary, "episodes": [r.to_dict() for r in records]}
    json_path = out / "eval.json"
    json_path.write_text(
        json.dumps(_clean(report), indent=2, allow_nan=False) + "\n", encoding="utf-8"
    )
    written.append(json_path)
    csv_path = out / "episodes.csv"
    names = [f.name for f in fields(EpisodeRecord)]
    with csv_path.open("w", encoding="utf-8", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=names)
        writer.writeheader()
        for record in records:
            writer.writerow({k: ("" if v is None else v) for k, v in record.to_dict().items()})
    written.append(csv_path)
    md_path = out / "eval.md"
    md_path.write_text(markdown_report(meta, summary), encoding="utf-8")
    written.append(md_path)
    title = f"{meta['policy']}: per-object success ({meta['split']})"
    written.append(plot_per_object(summary, out / "per_object.png", title))
    if monitor_dir is not None:
        written.append(plot_learning_curve(monitor_dir, out / "learning_curve.png"))
    return written
